#include "render_frame.hpp"

#include <meshoptimizer.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace glint::tools {
namespace {

glint::Mesh build_timed(const Mesh& mesh, double& seconds) {
  const auto start = std::chrono::steady_clock::now();
  glint::Mesh m = glint::Mesh::build(mesh.positions, mesh.normals, mesh.indices);
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return m;
}

}  // namespace

Mesh in_locality_order(const Mesh& mesh) {
  for (const glm::vec3& p : mesh.positions)
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) return mesh;
  Mesh out;
  out.indices.resize(mesh.indices.size());
  meshopt_spatialSortTriangles(out.indices.data(), mesh.indices.data(), mesh.indices.size(), &mesh.positions[0].x,
                               mesh.positions.size(), sizeof(glm::vec3));
  std::vector<unsigned> remap(mesh.positions.size());
  const std::size_t used = meshopt_optimizeVertexFetchRemap(remap.data(), out.indices.data(), out.indices.size(),
                                                            mesh.positions.size());
  out.positions.resize(used);
  out.normals.resize(used);
  for (std::size_t v = 0; v < remap.size(); ++v)
    if (remap[v] != ~0u) out.positions[remap[v]] = mesh.positions[v], out.normals[remap[v]] = mesh.normals[v];
  meshopt_remapIndexBuffer(out.indices.data(), out.indices.data(), out.indices.size(), remap.data());
  return out;
}

RenderFrame::RenderFrame(Mesh mesh, const Lighting& lighting, const Camera& camera, int width, int height)
    : mesh_(std::move(mesh)),
      lighting_(lighting),
      camera_(camera),
      width_(width),
      height_(height),
      classifier_(build_timed(mesh_, mesh_build_seconds_)),
      rays_(mesh_),
      shader_(mesh_, lighting, camera.eye),
      masks_(classifier_.size()),
      no_masks_(classifier_.size(), 0) {
  if (lighting.lights.empty()) throw std::invalid_argument("no lights");
  for (const PointLight& l : lighting.lights) lights_.push_back(glint::Light::point(l.position));
}

void RenderFrame::visibility() { rays_.trace(camera_, width_, height_, vb_); }

void RenderFrame::classification() {
  // Cutoffs from where the lights and the eye are (docs/render.md §3), then
  // every light's bit of every triangle.
  cutoffs_ = choose_cutoffs(lighting_, rays_, camera_.eye);
  spots_.clear();
  always_ = 0;
  for (std::size_t j = 0; j < cutoffs_.size(); ++j) {
    spots_.push_back(cutoffs_[j].spot);
    always_ |= std::uint64_t(cutoffs_[j].always_evaluated) << j;
  }
  classifier_.specular_masks(lights_, eye(), spots_, masks_, glint::Threads::all);
}

void RenderFrame::reference_shading(Image& out, std::uint8_t* evaluated) const {
  shader_.shade(vb_, nullptr, 0, out, evaluated);
}

void RenderFrame::glint_shading(Image& out, std::uint8_t* evaluated) const {
  shader_.shade(vb_, masks_.data(), always_, out, evaluated);
}

void RenderFrame::no_specular_shading(Image& out) const { shader_.shade(vb_, no_masks_.data(), 0, out); }

}  // namespace glint::tools
