// TEMPORARY: see mesh_standin.hpp.
#include "mesh_standin.hpp"

#include <tbb/parallel_for.h>

#include <stdexcept>
#include <vector>

#include "culling.hpp"
#include "default_scene.hpp"

namespace glint {

struct Mesh::Data {
  tools::Mesh mesh;
  TriangleNormals tris;
  std::vector<Cluster> clusters;
  std::vector<std::uint32_t> order;
};

Mesh::Mesh() noexcept = default;
Mesh::Mesh(Mesh&&) noexcept = default;
Mesh& Mesh::operator=(Mesh&&) noexcept = default;
Mesh::~Mesh() = default;

Mesh Mesh::build(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                 std::span<const std::uint32_t> indices) {
  if (normals.size() != positions.size()) throw std::invalid_argument("Mesh::build: one normal per position");
  if (indices.size() % 3) throw std::invalid_argument("Mesh::build: indices.size() is not a multiple of 3");
  if (positions.size() >= (std::size_t(1) << 32) || indices.size() / 3 >= (std::size_t(1) << 32))
    throw std::length_error("Mesh::build: 2^32 or more vertices or triangles");
  for (std::uint32_t i : indices)
    if (i >= positions.size()) throw std::out_of_range("Mesh::build: index out of range");
  Mesh m;
  m.data_ = std::make_unique<Data>();
  Data& d = *m.data_;
  d.mesh.positions.assign(positions.begin(), positions.end());
  d.mesh.normals.assign(normals.begin(), normals.end());
  d.mesh.indices.assign(indices.begin(), indices.end());
  d.tris = TriangleNormals::gather(d.mesh.normals, d.mesh.indices);
  const std::size_t n = indices.size() / 3;
  for (std::size_t first = 0; first < n; first += 64)
    d.clusters.push_back({std::uint32_t(first), std::uint32_t(std::min<std::size_t>(64, n - first))});
  d.order.resize(n);
  for (std::size_t t = 0; t < n; ++t) d.order[t] = std::uint32_t(t);
  return m;
}

std::size_t Mesh::size() const noexcept { return data_ ? data_->tris.size() : 0; }

std::size_t Mesh::memory_bytes() const noexcept {
  if (!data_) return 0;
  const Data& d = *data_;
  return d.mesh.positions.size() * 24 + d.mesh.indices.size() * 4 + d.tris.size() * 36 +
         d.clusters.size() * sizeof(Cluster) + d.order.size() * 4;
}

std::size_t Mesh::cluster_count() const noexcept { return data_ ? data_->clusters.size() : 0; }
std::span<const Mesh::Cluster> Mesh::clusters() const noexcept {
  return data_ ? std::span<const Cluster>(data_->clusters) : std::span<const Cluster>();
}
std::span<const std::uint32_t> Mesh::cluster_order() const noexcept {
  return data_ ? std::span<const std::uint32_t>(data_->order) : std::span<const std::uint32_t>();
}

namespace {

// One light's classes; conservative (outside_crossing everywhere) for what
// the old pipeline cannot do: a directional light or a distant eye.
void classify_one(const Mesh::Data& d, const Light& light, const Eye& eye, Spot spot, std::vector<Placement>& out) {
  if (light.w != 1.0f || eye.w != 1.0f) {
    out.assign(d.tris.size(), Placement::outside_crossing);
    return;
  }
  tools::Culling culling;
  tools::classify(d.mesh, d.tris, light.xyz, eye.xyz, spot, culling);
  out = std::move(culling.classes);
}

}  // namespace

void Mesh::place(const Light& light, const Eye& eye, Spot spot, std::span<Placement> out, Threads) const {
  spot_radius(spot);  // throws for an invalid Spot
  if (out.size() < size()) throw std::invalid_argument("Mesh::place: out is shorter than size()");
  if (!data_) return;
  std::vector<Placement> classes;
  classify_one(*data_, light, eye, spot, classes);
  std::copy(classes.begin(), classes.end(), out.begin());
}

void Mesh::specular_masks(std::span<const Light> lights, const Eye& eye, Spot spot, std::span<std::uint64_t> out,
                          Threads threads) const {
  specular_masks(lights, eye, std::span<const Spot>(&spot, 1), out, threads);
}

void Mesh::specular_masks(std::span<const Light> lights, const Eye& eye, std::span<const Spot> spots,
                          std::span<std::uint64_t> out, Threads threads) const {
  if (lights.size() > max_lights) throw std::invalid_argument("Mesh::specular_masks: more than max_lights lights");
  if (spots.size() != 1 && spots.size() != lights.size())
    throw std::invalid_argument("Mesh::specular_masks: spots.size() is neither 1 nor lights.size()");
  for (const Spot& s : spots) spot_radius(s);
  if (out.size() < size()) throw std::invalid_argument("Mesh::specular_masks: out is shorter than size()");
  const std::size_t n = size();
  std::fill(out.begin(), out.begin() + std::ptrdiff_t(n), 0);
  if (!data_ || lights.empty()) return;
  std::vector<std::vector<Placement>> classes(lights.size());
  const auto one = [&](std::size_t j) {
    classify_one(*data_, lights[j], eye, spots[spots.size() == 1 ? 0 : j], classes[j]);
  };
  if (threads == Threads::all)
    tbb::parallel_for(std::size_t(0), lights.size(), one);
  else
    for (std::size_t j = 0; j < lights.size(); ++j) one(j);
  for (std::size_t j = 0; j < lights.size(); ++j)
    for (std::size_t t = 0; t < n; ++t) out[t] |= std::uint64_t(classes[j][t] != Placement::outside) << j;
}

void Mesh::cluster_masks(std::span<const Light> lights, const Eye& eye, Spot spot, std::span<std::uint64_t> out,
                         Threads threads) const {
  cluster_masks(lights, eye, std::span<const Spot>(&spot, 1), out, threads);
}

void Mesh::cluster_masks(std::span<const Light> lights, const Eye& eye, std::span<const Spot> spots,
                         std::span<std::uint64_t> out, Threads threads) const {
  if (out.size() < cluster_count()) throw std::invalid_argument("Mesh::cluster_masks: out is shorter than cluster_count()");
  std::vector<std::uint64_t> masks(size());
  specular_masks(lights, eye, spots, masks, threads);
  for (std::size_t k = 0; k < cluster_count(); ++k) {
    std::uint64_t any = 0;
    const Cluster c = data_->clusters[k];
    for (std::uint32_t i = c.first; i < c.first + c.count; ++i) any |= masks[data_->order[i]];
    out[k] = any;
  }
}

}  // namespace glint
