#include "render_frame.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace glint::tools {
namespace {

// Runs of equal exponent, each with a glint::Mesh of its triangles alone
// (re-indexed: only the vertices they use).
std::vector<ShininessGroup> build_groups(const Mesh& mesh, const std::vector<float>& shininess, double& seconds) {
  std::vector<ShininessGroup> groups;
  std::vector<std::uint32_t> local(mesh.positions.size(), ~0u), indices;
  std::vector<glm::vec3> positions, normals;
  seconds = 0;
  for (std::uint32_t first = 0; first < shininess.size();) {
    std::uint32_t end = first;
    while (end < shininess.size() && shininess[end] == shininess[first]) ++end;
    const auto start = std::chrono::steady_clock::now();
    positions.clear(), normals.clear(), indices.clear();
    for (std::size_t i = 3 * std::size_t(first); i < 3 * std::size_t(end); ++i) {
      const std::uint32_t v = mesh.indices[i];
      if (local[v] == ~0u) local[v] = std::uint32_t(positions.size()), positions.push_back(mesh.positions[v]),
                           normals.push_back(mesh.normals[v]);
      indices.push_back(local[v]);
    }
    for (std::size_t i = 3 * std::size_t(first); i < 3 * std::size_t(end); ++i) local[mesh.indices[i]] = ~0u;
    ShininessGroup g{shininess[first], first, end - first, glint::Mesh::build(positions, normals, indices, glint::Threads::all)};
    g.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    seconds += g.build_seconds;
    groups.push_back(std::move(g));
    first = end;
  }
  return groups;
}

std::vector<float> checked_shininess(std::vector<float> s, const Mesh& mesh, const Lighting& lighting) {
  const std::size_t n = mesh.indices.size() / 3;
  if (s.empty()) s.assign(n, lighting.material.shininess);
  if (s.size() != n) throw std::invalid_argument("one shininess per triangle");
  for (float x : s)
    if (!(x > 0.0f) || !std::isfinite(x)) throw std::invalid_argument("a shininess that is not > 0 and finite");
  return s;
}

}  // namespace

LocalityOrder locality_order(const Mesh& mesh, std::span<const float> group) {
  const std::size_t n = mesh.indices.size() / 3;
  if (!group.empty() && group.size() != n) throw std::invalid_argument("one group key per triangle");
  for (float k : group)
    if (std::isnan(k)) throw std::invalid_argument("a NaN group key");
  // Each triangle's place along the curve (meshoptimizer sorts the centroids).
  std::vector<unsigned> rank(n);
  bool finite = true;
  for (const glm::vec3& p : mesh.positions) finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  if (finite && n > 0) {
    std::vector<glm::vec3> centroids(n);
    for (std::size_t t = 0; t < n; ++t) {
      const std::uint32_t* v = &mesh.indices[3 * t];
      centroids[t] = (mesh.positions[v[0]] + mesh.positions[v[1]] + mesh.positions[v[2]]) / 3.0f;
    }
    meshopt_spatialSortRemap(rank.data(), &centroids[0].x, n, sizeof(glm::vec3));
  } else {
    std::iota(rank.begin(), rank.end(), 0u);
  }
  LocalityOrder out;
  out.source_triangle.resize(n);
  std::iota(out.source_triangle.begin(), out.source_triangle.end(), 0u);
  std::sort(out.source_triangle.begin(), out.source_triangle.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (!group.empty() && group[a] != group[b]) return group[a] < group[b];
    return rank[a] < rank[b];
  });
  out.mesh.indices.resize(3 * n);
  for (std::size_t t = 0; t < n; ++t)
    std::copy_n(&mesh.indices[3 * std::size_t(out.source_triangle[t])], 3, &out.mesh.indices[3 * t]);
  if (!finite) {
    out.mesh.positions = mesh.positions, out.mesh.normals = mesh.normals;
    return out;
  }
  std::vector<unsigned> remap(mesh.positions.size());
  const std::size_t used = meshopt_optimizeVertexFetchRemap(remap.data(), out.mesh.indices.data(), out.mesh.indices.size(),
                                                            mesh.positions.size());
  out.mesh.positions.resize(used);
  out.mesh.normals.resize(used);
  for (std::size_t v = 0; v < remap.size(); ++v)
    if (remap[v] != ~0u) out.mesh.positions[remap[v]] = mesh.positions[v], out.mesh.normals[remap[v]] = mesh.normals[v];
  meshopt_remapIndexBuffer(out.mesh.indices.data(), out.mesh.indices.data(), out.mesh.indices.size(), remap.data());
  return out;
}

RenderFrame::RenderFrame(Mesh mesh, const Lighting& lighting, const Camera& camera, int width, int height,
                         std::vector<float> triangle_shininess)
    : mesh_(std::move(mesh)),
      lighting_(lighting),
      camera_(camera),
      width_(width),
      height_(height),
      shininess_(checked_shininess(std::move(triangle_shininess), mesh_, lighting)),
      groups_(build_groups(mesh_, shininess_, mesh_build_seconds_)),
      rays_(mesh_),
      shader_(mesh_, lighting, camera.eye, shininess_),
      masks_(shininess_.size()),
      no_masks_(shininess_.size(), 0) {
  if (lighting.lights.empty()) throw std::invalid_argument("no lights");
  for (const PointLight& l : lighting.lights) lights_.push_back(glint::Light::point(l.position));
}

std::size_t RenderFrame::group_of(std::uint32_t triangle) const {
  const auto g = std::upper_bound(groups_.begin(), groups_.end(), triangle,
                                  [](std::uint32_t t, const ShininessGroup& x) { return t < x.first; });
  return std::size_t(g - groups_.begin()) - 1;
}

std::size_t RenderFrame::cluster_count() const {
  std::size_t n = 0;
  for (const ShininessGroup& g : groups_) n += g.classifier.cluster_count();
  return n;
}

void RenderFrame::visibility() { rays_.trace(camera_, width_, height_, vb_); }

void RenderFrame::classification() {
  // What bounds each light's terms, from where the lights and the eye are
  // (docs/render.md §3); then per exponent group its cutoffs and every
  // light's bit of its triangles, the always-evaluated lights' bits set.
  budgets_ = light_budgets(lighting_, rays_, camera_.eye);
  for (ShininessGroup& g : groups_) {
    g.cutoffs.clear(), g.spots.clear();
    g.always = 0;
    for (std::size_t j = 0; j < budgets_.size(); ++j) {
      g.cutoffs.push_back(cutoff_for(budgets_[j], g.shininess));
      g.spots.push_back(g.cutoffs.back().spot);
      g.always |= std::uint64_t(g.cutoffs.back().always_evaluated) << j;
    }
    const std::span<std::uint64_t> out(masks_.data() + g.first, g.count);
    g.classifier.specular_masks(lights_, eye(), g.spots, out, glint::Threads::all);
    if (g.always)
      for (std::uint64_t& m : out) m |= g.always;
  }
}

void RenderFrame::reference_shading(Image& out, std::uint8_t* evaluated) const {
  shader_.shade(vb_, nullptr, out, evaluated);
}

void RenderFrame::glint_shading(Image& out, std::uint8_t* evaluated) const {
  shader_.shade(vb_, masks_.data(), out, evaluated);
}

void RenderFrame::no_specular_shading(Image& out) const { shader_.shade(vb_, no_masks_.data(), out); }

}  // namespace glint::tools
