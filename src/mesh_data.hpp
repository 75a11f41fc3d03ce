// What a glint::Mesh holds (docs/mesh.md §2): per triangle and per cluster
// SoA arrays in the padded layout of kernels/mesh_layout.hpp, the clusters'
// ranges and the permutation back to the caller's triangle order.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "aligned_floats.hpp"
#include "glint/mesh.hpp"
#include "kernels/mesh_layout.hpp"

namespace glint {

namespace detail {
// The smallest float >= x (x >= 0 or +inf): bounds computed in double and
// stored in float stay bounds.
inline float round_up(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, INFINITY);
  return f;
}
// The largest float <= x.
inline float round_down(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -INFINITY);
  return f;
}
}  // namespace detail

struct Mesh::Data {
  // Triangle arrays, in this order: normals ax ay az bx by bz cx cy cz, the
  // centroid px py pz, the radius, the cone cap's axis and radius.
  enum { kNormals = 0, kCentroid = 9, kRadius = 12, kCapAxis = 13, kCap = 16, kTriangleArrays = 17 };
  // Cluster arrays: centre px py pz, radius, axis ax ay az, cos and sin of theta.
  enum { kCentre = 0, kBallRadius = 3, kAxis = 4, kCos = 7, kSin = 8, kClusterArrays = 9 };

  std::size_t triangles = 0;
  detail::AlignedFloats triangle;  // kTriangleArrays x padded slots
  detail::AlignedFloats cluster;   // kClusterArrays x padded clusters
  std::vector<Cluster> ranges;     // per cluster: its triangles in `order`
  std::vector<std::uint32_t> slot; // per cluster: its first padded triangle slot
  std::vector<std::uint32_t> order;  // cluster order -> caller's triangle index

  std::size_t padded_clusters() const {
    return (ranges.size() + mesh::block - 1) / mesh::block * mesh::block;
  }
  static std::size_t padded(std::size_t count) { return (count + mesh::block - 1) / mesh::block * mesh::block; }

  mesh::Triangles triangle_view() const {
    const auto& t = triangle;
    return {t[0], t[1], t[2], t[3], t[4], t[5], t[6], t[7], t[8], t[9], t[10], t[11], t[12], t[13], t[14], t[15], t[16]};
  }
  mesh::Clusters cluster_view() const {
    const auto& k = cluster;
    return {k[0], k[1], k[2], k[3], k[4], k[5], k[6], k[7], k[8]};
  }
};

namespace detail {
struct MeshAccess {
  static const Mesh::Data* data(const Mesh& m) { return m.data_.get(); }
};
}  // namespace detail

}  // namespace glint
