// Mesh::place, specular_masks and cluster_masks: each call turns its lights,
// eye and spots into one mesh::Frame, then per block of clusters decides
// every (cluster, light) pair from the cones and runs the triangle kernel on
// the clusters that survive, for the lights that survive (docs/mesh.md §6).

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "dispatch/kernels.hpp"
#include "mesh_data.hpp"
#include "parallel_ranges.hpp"

namespace glint {
namespace {

mesh::Source source_of(const glm::vec3& xyz, float w, const char* who, const char* what) {
  if (!(w == 0.0f || w == 1.0f))
    throw std::invalid_argument(std::string(who) + ": " + what + " has w = " + std::to_string(w) +
                                " (want 1 for a point, 0 for a direction)");
  return {xyz.x, xyz.y, xyz.z, w};
}

mesh::SpotShape shape_of(Spot spot) {
  const double rho = spot_radius(spot);  // throws for an invalid Spot
  return {detail::round_up(2.0 * std::sin(rho / 2.0)), detail::round_up(std::sin(rho)),
          detail::round_up(std::cos(rho))};
}

mesh::Frame frame_of(std::span<const Light> lights, const Eye& eye, std::span<const Spot> spots, const char* who) {
  if (lights.size() > max_lights)
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(lights.size()) + " lights (at most " +
                                std::to_string(max_lights) + ")");
  if (!(spots.size() == 1 || spots.size() == lights.size()))
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(spots.size()) + " spots for " +
                                std::to_string(lights.size()) + " lights (want 1, or one per light)");
  for (const Spot& s : spots) spot_radius(s);  // throws for an invalid Spot, used or not
  mesh::Frame f;
  f.eye = source_of(eye.xyz, eye.w, who, "the eye");
  f.lights = lights.size();
  for (std::size_t j = 0; j < lights.size(); ++j) {
    f.light[j] = source_of(lights[j].xyz, lights[j].w, who, ("light " + std::to_string(j)).c_str());
    f.spot[j] = shape_of(spots[spots.size() == 1 ? 0 : j]);
  }
  return f;
}

void check_output(std::size_t size, std::size_t need, const char* who, const char* what) {
  if (size < need)
    throw std::invalid_argument(std::string(who) + ": out holds " + std::to_string(size) + " entries but the mesh has " +
                                std::to_string(need) + " " + what);
}

// job(first cluster of a block) for every block of mesh::block clusters, on
// the calling thread or on oneTBB's. Blocks are independent and write
// disjoint outputs, so the result does not depend on the split.
template <class Job>
void for_each_block(std::size_t padded_clusters, Threads threads, Job&& job) {
  const std::size_t blocks = padded_clusters / mesh::block;
  if (threads == Threads::calling || blocks < 2) {
    for (std::size_t b = 0; b < blocks; ++b) job(b * mesh::block);
    return;
  }
  detail::parallel_ranges(blocks, 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t b = begin; b != end; ++b) job(b * mesh::block);
  });
}

template <class T>
void fill_zero(T* out, std::size_t n, Threads threads) {
  constexpr std::size_t chunk = std::size_t(1) << 16;
  if (threads == Threads::calling || n < 2 * chunk) {
    std::memset(out, 0, n * sizeof(T));
    return;
  }
  detail::parallel_ranges((n + chunk - 1) / chunk, 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c != end; ++c) std::memset(out + c * chunk, 0, std::min(chunk, n - c * chunk) * sizeof(T));
  });
}

// Per surviving cluster of each block: triangles(cluster, its light bits).
template <class Triangles>
void run(const Mesh::Data& d, const dispatch::Kernels& k, const mesh::Frame& f, Threads threads,
         Triangles&& triangles) {
  const mesh::Clusters clusters = d.cluster_view();
  for_each_block(d.padded_clusters(), threads, [&](std::size_t first) {
    std::uint64_t reach[mesh::block];
    k.mesh_cluster_masks(clusters, first, mesh::block, f, reach);
    const std::size_t end = std::min(first + mesh::block, d.ranges.size());
    for (std::size_t c = first; c < end; ++c)
      if (reach[c - first] != 0) triangles(c, reach[c - first]);
  });
}

}  // namespace

void Mesh::place(const Light& light, const Eye& eye, Spot spot, std::span<Placement> out, Threads threads) const {
  constexpr const char* who = "glint::Mesh::place";
  const mesh::Frame f = frame_of(std::span(&light, 1), eye, std::span(&spot, 1), who);
  check_output(out.size(), size(), who, "triangles");
  if (empty()) return;
  const Data& d = *data_;
  const dispatch::Kernels& k = dispatch::active_kernels();
  static_assert(static_cast<int>(Placement::outside) == 0);
  fill_zero(out.data(), d.triangles, threads);
  const mesh::Triangles tris = d.triangle_view();
  run(d, k, f, threads, [&](std::size_t c, std::uint64_t) {
    std::uint8_t classes[mesh::max_cluster_triangles];
    const Cluster range = d.ranges[c];
    k.mesh_place(tris, d.slot[c], Data::padded(range.count), f, classes);
    for (std::uint32_t i = 0; i < range.count; ++i) out[d.order[range.first + i]] = Placement(classes[i]);
  });
}

void Mesh::specular_masks(std::span<const Light> lights, const Eye& eye, Spot spot, std::span<std::uint64_t> out,
                          Threads threads) const {
  specular_masks(lights, eye, std::span(&spot, 1), out, threads);
}

void Mesh::specular_masks(std::span<const Light> lights, const Eye& eye, std::span<const Spot> spots,
                          std::span<std::uint64_t> out, Threads threads) const {
  constexpr const char* who = "glint::Mesh::specular_masks";
  const mesh::Frame f = frame_of(lights, eye, spots, who);
  check_output(out.size(), size(), who, "triangles");
  if (empty()) return;
  const Data& d = *data_;
  const dispatch::Kernels& k = dispatch::active_kernels();
  fill_zero(out.data(), d.triangles, threads);
  if (lights.empty()) return;
  const mesh::Triangles tris = d.triangle_view();
  run(d, k, f, threads, [&](std::size_t c, std::uint64_t reach) {
    std::uint64_t bits[mesh::max_cluster_triangles];
    const Cluster range = d.ranges[c];
    k.mesh_masks(tris, d.slot[c], Data::padded(range.count), f, reach, bits);
    for (std::uint32_t i = 0; i < range.count; ++i) out[d.order[range.first + i]] = bits[i];
  });
}

void Mesh::cluster_masks(std::span<const Light> lights, const Eye& eye, Spot spot, std::span<std::uint64_t> out,
                         Threads threads) const {
  cluster_masks(lights, eye, std::span(&spot, 1), out, threads);
}

void Mesh::cluster_masks(std::span<const Light> lights, const Eye& eye, std::span<const Spot> spots,
                         std::span<std::uint64_t> out, Threads threads) const {
  constexpr const char* who = "glint::Mesh::cluster_masks";
  const mesh::Frame f = frame_of(lights, eye, spots, who);
  check_output(out.size(), cluster_count(), who, "clusters");
  if (empty()) return;
  const Data& d = *data_;
  const dispatch::Kernels& k = dispatch::active_kernels();
  if (lights.empty()) return fill_zero(out.data(), d.ranges.size(), Threads::calling);
  const mesh::Clusters clusters = d.cluster_view();
  for_each_block(d.padded_clusters(), threads, [&](std::size_t first) {
    std::uint64_t reach[mesh::block];
    k.mesh_cluster_masks(clusters, first, mesh::block, f, reach);
    const std::size_t end = std::min(first + mesh::block, d.ranges.size());
    std::copy(reach, reach + (end - first), out.begin() + first);
  });
}

}  // namespace glint
