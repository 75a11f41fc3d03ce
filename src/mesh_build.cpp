// Mesh::build: cluster the triangles with meshoptimizer, then compute, in
// double and rounded outwards, each triangle's ball and each cluster's ball
// and normal cone (docs/mesh.md §2, §5).
#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "kernels/reference/reference.hpp"
#include "mesh_data.hpp"

namespace glint {
namespace {

using detail::round_down;
using detail::round_up;
using glm::dvec3;

constexpr const char* kWho = "glint::Mesh::build";
// A coordinate beyond this marks its triangle hostile: every distance the
// kernels form from such points stays far from float overflow (docs/mesh.md §4).
constexpr float kMaxCoordinate = 0x1p60f;
// meshopt_buildMeshlets' vertex limit per cluster (its maximum is 255): three
// per triangle, so that meshes whose triangles share no vertex (STL files,
// flat-shaded exports) still fill clusters of 64 triangles; a connected grid
// patch of 64 triangles needs about 45.
constexpr std::size_t kMaxClusterVertices = 3 * mesh::max_cluster_triangles;
// meshopt's weight of its triangles' face-normal cone against compactness.
constexpr float kConeWeight = 0.5f;

bool usable_position(const glm::vec3& p) {
  return std::fabs(p.x) <= kMaxCoordinate && std::fabs(p.y) <= kMaxCoordinate && std::fabs(p.z) <= kMaxCoordinate;
}
bool usable_normal(const glm::vec3& n) {
  const float m = std::max({std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)});
  return m > 0.0f && m <= std::numeric_limits<float>::max();
}
dvec3 unit(const glm::vec3& v) { return glm::normalize(dvec3(v)); }

// The angle between two unit vectors, accurately at every size.
double angle(const dvec3& a, const dvec3& b) { return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)); }

// meshopt's clusters, as lists of the caller's triangle indices. Its output
// names each triangle by its three vertices, in their original order; the
// triangle itself is found among those whose first corner is that vertex.
std::vector<std::vector<std::uint32_t>> meshlets(std::span<const glm::vec3> positions,
                                                 std::span<const std::uint32_t> indices,
                                                 const std::vector<std::uint32_t>& good) {
  std::vector<std::uint32_t> good_indices;
  good_indices.reserve(good.size() * 3);
  for (std::uint32_t t : good) good_indices.insert(good_indices.end(), indices.begin() + 3 * t, indices.begin() + 3 * t + 3);
  // Vertices used only by hostile triangles may hold anything: meshopt gets
  // a copy with those zeroed, so it never reads a NaN.
  std::vector<glm::vec3> finite_positions;
  const float* vertex_data = &positions[0].x;
  if (!std::all_of(positions.begin(), positions.end(), usable_position)) {
    finite_positions.assign(positions.begin(), positions.end());
    for (auto& p : finite_positions)
      if (!usable_position(p)) p = glm::vec3(0.0f);
    vertex_data = &finite_positions[0].x;
  }
  const std::size_t bound =
      meshopt_buildMeshletsBound(good_indices.size(), kMaxClusterVertices, mesh::max_cluster_triangles);
  std::vector<meshopt_Meshlet> lets(bound);
  std::vector<unsigned> let_vertices(bound * kMaxClusterVertices);
  std::vector<unsigned char> let_triangles(bound * mesh::max_cluster_triangles * 3);
  lets.resize(meshopt_buildMeshlets(lets.data(), let_vertices.data(), let_triangles.data(), good_indices.data(),
                                    good_indices.size(), vertex_data, positions.size(), sizeof(glm::vec3),
                                    kMaxClusterVertices, mesh::max_cluster_triangles, kConeWeight));

  // The good triangles by first corner (compressed rows), to find each one.
  std::vector<std::uint32_t> row(positions.size() + 1, 0), by_first(good.size());
  for (std::uint32_t t : good) ++row[indices[3 * t] + 1];
  for (std::size_t v = 0; v < positions.size(); ++v) row[v + 1] += row[v];
  {
    std::vector<std::uint32_t> next(row.begin(), row.end() - 1);
    for (std::uint32_t t : good) by_first[next[indices[3 * t]]++] = t;
  }
  std::vector<std::uint8_t> taken(indices.size() / 3, 0);
  std::vector<std::vector<std::uint32_t>> clusters(lets.size());
  std::size_t found = 0;
  for (std::size_t k = 0; k < lets.size(); ++k) {
    const meshopt_Meshlet& m = lets[k];
    for (std::size_t i = 0; i < m.triangle_count; ++i) {
      const unsigned char* local = &let_triangles[m.triangle_offset + 3 * i];
      const std::uint32_t a = let_vertices[m.vertex_offset + local[0]], b = let_vertices[m.vertex_offset + local[1]],
                          c = let_vertices[m.vertex_offset + local[2]];
      for (std::uint32_t r = row[a]; r < row[a + 1]; ++r) {
        const std::uint32_t t = by_first[r];
        if (!taken[t] && indices[3 * t + 1] == b && indices[3 * t + 2] == c) {
          taken[t] = 1;
          clusters[k].push_back(t);
          ++found;
          break;
        }
      }
    }
  }
  // meshopt emits every triangle once; should a future version not, the
  // rest still gets clusters of its own, in the caller's order.
  if (found != good.size()) {
    std::vector<std::uint32_t> rest;
    for (std::uint32_t t : good)
      if (!taken[t]) rest.push_back(t);
    for (std::size_t i = 0; i < rest.size(); i += mesh::max_cluster_triangles)
      clusters.emplace_back(rest.begin() + i, rest.begin() + std::min(rest.size(), i + mesh::max_cluster_triangles));
  }
  std::erase_if(clusters, [](const auto& c) { return c.empty(); });
  return clusters;
}

}  // namespace

Mesh Mesh::build(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                 std::span<const std::uint32_t> indices) {
  if (normals.size() != positions.size())
    throw std::invalid_argument(std::string(kWho) + ": " + std::to_string(normals.size()) + " normals for " +
                                std::to_string(positions.size()) + " positions (want one per position)");
  if (indices.size() % 3 != 0)
    throw std::invalid_argument(std::string(kWho) + ": index count " + std::to_string(indices.size()) +
                                " is not a multiple of 3");
  constexpr std::size_t limit = std::numeric_limits<std::uint32_t>::max();
  if (positions.size() >= limit || indices.size() / 3 >= limit)
    throw std::length_error(std::string(kWho) + ": 2^32 or more vertices or triangles");
  for (std::size_t i = 0; i < indices.size(); ++i)
    if (indices[i] >= positions.size())
      throw std::out_of_range(std::string(kWho) + ": index " + std::to_string(indices[i]) + " at position " +
                              std::to_string(i) + " is out of range (" + std::to_string(positions.size()) +
                              " positions)");

  const std::size_t n = indices.size() / 3;
  std::vector<std::uint32_t> good, hostile;
  for (std::uint32_t t = 0; t < n; ++t) {
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = indices[3 * t + k];
      ok = ok && usable_position(positions[v]) && usable_normal(normals[v]);
    }
    (ok ? good : hostile).push_back(t);
  }
  std::vector<std::vector<std::uint32_t>> clusters;
  if (!good.empty()) clusters = meshlets(positions, indices, good);
  const std::size_t good_clusters = clusters.size();
  for (std::size_t i = 0; i < hostile.size(); i += mesh::max_cluster_triangles)
    clusters.emplace_back(hostile.begin() + i,
                          hostile.begin() + std::min(hostile.size(), i + mesh::max_cluster_triangles));

  Mesh result;
  result.data_ = std::make_unique<Data>();
  Data& d = *result.data_;
  d.triangles = n;
  d.ranges.reserve(clusters.size());
  d.slot.reserve(clusters.size());
  d.order.reserve(n);
  std::size_t slots = 0;
  for (const auto& c : clusters) {
    d.ranges.push_back({std::uint32_t(d.order.size()), std::uint32_t(c.size())});
    d.slot.push_back(std::uint32_t(slots));
    d.order.insert(d.order.end(), c.begin(), c.end());
    slots += Data::padded(c.size());
  }
  d.triangle = detail::AlignedFloats(Data::kTriangleArrays, slots);
  d.cluster = detail::AlignedFloats(Data::kClusterArrays, d.padded_clusters());

  const auto& tri = d.triangle;
  const auto& clu = d.cluster;
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    const bool bounded = k < good_clusters;
    dvec3 axis_sum(0.0);
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (std::size_t i = 0; i < clusters[k].size(); ++i) {
      const std::uint32_t t = clusters[k][i];
      const std::size_t s = d.slot[k] + i;
      // Normalized once here, as every kernel's analyse() would each frame
      // (the same function, so the same floats); NaN where it fails.
      reference::Unit corner_unit[3];
      for (int corner = 0; corner < 3; ++corner) {
        corner_unit[corner] = reference::normalize(normals[indices[3 * t + corner]]);
        if (!corner_unit[corner].ok) corner_unit[corner].n = glm::vec3(NAN);
        for (int k = 0; k < 3; ++k) tri[Data::kNormals + 3 * corner + k][s] = corner_unit[corner].n[k];
      }
      // The cone rule's cap, as cone_cap() computes it every frame otherwise.
      const reference::ConeCap cap = reference::cone_cap(reference::analyse_units(corner_unit[0], corner_unit[1], corner_unit[2]));
      for (int k = 0; k < 3; ++k) tri[Data::kCapAxis + k][s] = cap.axis[k];
      tri[Data::kCap][s] = std::sqrt(cap.limit2);
      if (!bounded) {
        tri[Data::kRadius][s] = INFINITY;  // centroid stays 0: the ball bounds nothing
        continue;
      }
      const dvec3 p[3] = {dvec3(positions[indices[3 * t]]), dvec3(positions[indices[3 * t + 1]]),
                          dvec3(positions[indices[3 * t + 2]])};
      const glm::vec3 centroid((p[0] + p[1] + p[2]) / 3.0);
      double r = 0.0;
      for (const dvec3& q : p) {
        r = std::max(r, glm::length(q - dvec3(centroid)));
        lo = glm::min(lo, glm::vec3(q)), hi = glm::max(hi, glm::vec3(q));
      }
      tri[Data::kCentroid][s] = centroid.x;
      tri[Data::kCentroid + 1][s] = centroid.y;
      tri[Data::kCentroid + 2][s] = centroid.z;
      // Double's own error is ~1e-16 relative: the factor rounds past it.
      tri[Data::kRadius][s] = round_up(r * (1.0 + 0x1p-40));
      for (int corner = 0; corner < 3; ++corner) axis_sum += unit(normals[indices[3 * t + corner]]);
    }
    // Padding lanes keep zero normals (hostile) and a zero ball.
    if (!bounded || !(glm::length(axis_sum) > 0.0)) {
      clu[Data::kBallRadius][k] = INFINITY;
      clu[Data::kCos][k] = -1.0f;
      clu[Data::kSin][k] = 0.0f;
      continue;
    }
    // The ball: about the box's centre, through the farthest corner.
    const glm::vec3 centre((dvec3(lo) + dvec3(hi)) * 0.5);
    double radius = 0.0;
    for (std::uint32_t t : clusters[k])
      for (int corner = 0; corner < 3; ++corner)
        radius = std::max(radius, glm::length(dvec3(positions[indices[3 * t + corner]]) - dvec3(centre)));
    // The cone: about the normalized mean of the unit normals, through the
    // farthest, measured from the float axis actually stored.
    const glm::vec3 axis(glm::normalize(axis_sum));
    const dvec3 stored_axis = unit(axis);
    double theta = 0.0;
    for (std::uint32_t t : clusters[k])
      for (int corner = 0; corner < 3; ++corner)
        theta = std::max(theta, angle(stored_axis, unit(normals[indices[3 * t + corner]])));
    theta += 0x1p-30;  // past double's error of the angles
    for (int c = 0; c < 3; ++c) clu[Data::kCentre + c][k] = centre[c], clu[Data::kAxis + c][k] = axis[c];
    clu[Data::kBallRadius][k] = round_up(radius * (1.0 + 0x1p-40));
    // A cone of 90° or more does not hold the blends of its normals (it is
    // not convex): such a cluster is decided per triangle only.
    const bool convex = theta < M_PI / 2 - 1e-6;
    // Rounded outwards: the stored cone itself holds every normal.
    clu[Data::kCos][k] = convex ? round_down(std::cos(theta)) : -1.0f;
    clu[Data::kSin][k] = convex ? round_up(std::sin(theta)) : 0.0f;
  }
  for (std::size_t k = clusters.size(); k < d.padded_clusters(); ++k) {
    clu[Data::kBallRadius][k] = INFINITY;
    clu[Data::kCos][k] = -1.0f;
  }
  return result;
}

Mesh::Mesh() noexcept = default;
Mesh::Mesh(Mesh&&) noexcept = default;
Mesh& Mesh::operator=(Mesh&&) noexcept = default;
Mesh::~Mesh() = default;

std::size_t Mesh::size() const noexcept { return data_ ? data_->triangles : 0; }
std::size_t Mesh::cluster_count() const noexcept { return data_ ? data_->ranges.size() : 0; }
std::span<const Mesh::Cluster> Mesh::clusters() const noexcept {
  return data_ ? std::span<const Cluster>(data_->ranges) : std::span<const Cluster>();
}
std::span<const std::uint32_t> Mesh::cluster_order() const noexcept {
  return data_ ? std::span<const std::uint32_t>(data_->order) : std::span<const std::uint32_t>();
}
std::size_t Mesh::memory_bytes() const noexcept {
  if (!data_) return 0;
  const Data& d = *data_;
  return sizeof(Data) + d.triangle.bytes() + d.cluster.bytes() + d.ranges.capacity() * sizeof(Cluster) +
         d.slot.capacity() * sizeof(std::uint32_t) + d.order.capacity() * sizeof(std::uint32_t);
}

}  // namespace glint
