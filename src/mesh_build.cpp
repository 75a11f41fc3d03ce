// Mesh::build: cluster the triangles (src/mesh_clusters.hpp), then compute, in
// double and rounded outwards, each triangle's ball and each cluster's ball
// and normal cone (docs/mesh.md §2, §5).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "kernels/reference/reference.hpp"
#include "mesh_clusters.hpp"
#include "mesh_data.hpp"
#include "parallel_ranges.hpp"

namespace glint {
namespace {

using detail::round_down;
using detail::round_up;
using glm::dvec3;

constexpr const char* kWho = "glint::Mesh::build";
// A coordinate beyond this marks its triangle hostile: every distance the
// kernels form from such points stays far from float overflow (docs/mesh.md §4).
constexpr float kMaxCoordinate = 0x1p60f;
// Clusters per oneTBB range of the bounds' pass (about 0.7 ms of work each:
// 4,096 triangles at about 180 ns).
constexpr std::size_t kClusterGrain = 64;
bool usable_position(const glm::vec3& p) {
  return std::fabs(p.x) <= kMaxCoordinate && std::fabs(p.y) <= kMaxCoordinate && std::fabs(p.z) <= kMaxCoordinate;
}
bool usable_normal(const glm::vec3& n) {
  const float m = std::max({std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)});
  return m > 0.0f && m <= std::numeric_limits<float>::max();
}
dvec3 unit(const glm::vec3& v) { return glm::normalize(dvec3(v)); }

// The angle of a chord between two unit vectors. A difference of unit
// vectors is accurate at every size (to a few units of 2^-53), and the angle
// grows with the chord, so a cluster's widest normal is found by its chord
// and only that one is turned into an angle (one asin a cluster, not an
// atan2 a corner). Up to 90 degrees, where cones are kept, the angle's error
// stays within 1.5 times the chord's, far below the 2^-30 added to it.
double chord_angle(double chord) { return 2 * std::asin(std::min(1.0, chord / 2)); }

}  // namespace

Mesh Mesh::build(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                 std::span<const std::uint32_t> indices, Threads threads) {
  if (normals.size() != positions.size())
    throw std::invalid_argument(std::string(kWho) + ": " + std::to_string(normals.size()) + " normals for " +
                                std::to_string(positions.size()) + " positions (want one per position)");
  if (indices.size() % 3 != 0)
    throw std::invalid_argument(std::string(kWho) + ": index count " + std::to_string(indices.size()) +
                                " is not a multiple of 3");
  constexpr std::size_t limit = std::numeric_limits<std::uint32_t>::max();
  if (positions.size() >= limit || indices.size() / 3 >= limit)
    throw std::length_error(std::string(kWho) + ": 2^32 - 1 or more vertices or triangles");
  for (std::size_t i = 0; i < indices.size(); ++i)
    if (indices[i] >= positions.size())
      throw std::out_of_range(std::string(kWho) + ": index " + std::to_string(indices[i]) + " at position " +
                              std::to_string(i) + " is out of range (" + std::to_string(positions.size()) +
                              " positions)");

  const std::size_t n = indices.size() / 3;
  std::vector<std::uint32_t> good, hostile;
  for (std::size_t t = 0; t < n; ++t) {  // (3 * t in size_t: t may pass 2^32 / 3)
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = indices[3 * t + k];
      ok = ok && usable_position(positions[v]) && usable_normal(normals[v]);
    }
    (ok ? good : hostile).push_back(std::uint32_t(t));
  }
  // Clusters: meshoptimizer's of the good triangles, then the hostile ones
  // in clusters of their own, in order.
  detail::MeshClusters clusters = detail::cluster_triangles(positions, indices, good, threads);
  const std::size_t good_clusters = clusters.count();
  for (std::size_t i = 0; i < hostile.size(); i += mesh::max_cluster_triangles) {
    const std::size_t end = std::min(hostile.size(), i + mesh::max_cluster_triangles);
    clusters.order.insert(clusters.order.end(), hostile.begin() + std::ptrdiff_t(i),
                          hostile.begin() + std::ptrdiff_t(end));
    clusters.first.push_back(std::uint32_t(clusters.order.size()));
  }

  Mesh result;
  result.data_ = std::make_unique<Data>();
  Data& d = *result.data_;
  d.triangles = n;
  d.ranges.reserve(clusters.count());
  d.slot.reserve(clusters.count());
  std::size_t slots = 0;
  for (std::size_t k = 0; k < clusters.count(); ++k) {
    const std::uint32_t size = clusters.first[k + 1] - clusters.first[k];
    d.ranges.push_back({clusters.first[k], size});
    d.slot.push_back(std::uint32_t(slots));
    slots += Data::padded(size);
  }
  d.order = std::move(clusters.order);
  // (Every entry written below, padding lanes too, by the threads that
  // write the clusters.)
  d.triangle = detail::AlignedFloats(Data::kTriangleArrays, slots, detail::AlignedFloats::Unfilled{});
  d.cluster = detail::AlignedFloats(Data::kClusterArrays, d.padded_clusters());

  // Each cluster's bounds and its triangles' are its own: with Threads::all
  // clusters run on oneTBB's workers, writing the same floats.
  const auto& tri = d.triangle;
  const auto& clu = d.cluster;
  const auto bound_clusters = [&](std::size_t first_cluster, std::size_t end_cluster) {
    for (std::size_t k = first_cluster; k < end_cluster; ++k) {
      const bool bounded = k < good_clusters;
      const std::span<const std::uint32_t> members(d.order.data() + d.ranges[k].first, d.ranges[k].count);
      dvec3 axis_sum(0.0);
      glm::vec3 lo(INFINITY), hi(-INFINITY);
      for (std::size_t i = 0; i < members.size(); ++i) {
        const std::size_t t = members[i];
        const std::size_t s = d.slot[k] + i;
        // Normalized once here, as every kernel's analyse() would each frame
        // (the same function, so the same floats); NaN where it fails.
        reference::Unit corner_unit[3];
        for (int corner = 0; corner < 3; ++corner) {
          corner_unit[corner] = reference::normalize(normals[indices[3 * t + corner]]);
          if (!corner_unit[corner].ok) corner_unit[corner].n = glm::vec3(NAN);
          for (int e = 0; e < 3; ++e) tri[Data::kNormals + 3 * corner + e][s] = corner_unit[corner].n[e];
        }
        // The cone rule's cap, as cone_cap() computes it every frame otherwise.
        const reference::ConeCap cap = reference::cone_cap(reference::analyse_units(corner_unit[0], corner_unit[1], corner_unit[2]));
        for (int e = 0; e < 3; ++e) tri[Data::kCapAxis + e][s] = cap.axis[e];
        tri[Data::kCap][s] = std::sqrt(cap.limit2);
        if (!bounded) {
          for (int e = 0; e < 3; ++e) tri[Data::kCentroid + e][s] = 0.0f;
          tri[Data::kRadius][s] = INFINITY;  // the ball bounds nothing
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
      // Padding lanes: zero normals (hostile) and a zero ball. (And after the
      // last cluster, the arrays' own padding to their stride.)
      const std::size_t pad_end = k + 1 == d.ranges.size() ? tri.stride() : d.slot[k] + Data::padded(members.size());
      for (std::size_t a = 0; a < Data::kTriangleArrays; ++a)
        std::fill(tri[a] + d.slot[k] + members.size(), tri[a] + pad_end, 0.0f);
      if (!bounded || !(glm::length(axis_sum) > 0.0)) {
        clu[Data::kBallRadius][k] = INFINITY;
        clu[Data::kCos][k] = -1.0f;
        clu[Data::kSin][k] = 0.0f;
        continue;
      }
      // The ball: about the box's centre, through the farthest corner.
      const glm::vec3 centre((dvec3(lo) + dvec3(hi)) * 0.5);
      double radius = 0.0;
      for (const std::size_t t : members)
        for (int corner = 0; corner < 3; ++corner)
          radius = std::max(radius, glm::length(dvec3(positions[indices[3 * t + corner]]) - dvec3(centre)));
      // The cone: about the normalized mean of the unit normals, through the
      // farthest, measured from the float axis actually stored.
      const glm::vec3 axis(glm::normalize(axis_sum));
      const dvec3 stored_axis = unit(axis);
      double chord = 0.0;
      for (const std::size_t t : members)
        for (int corner = 0; corner < 3; ++corner)
          chord = std::max(chord, glm::length(stored_axis - unit(normals[indices[3 * t + corner]])));
      const double theta = chord_angle(chord) + 0x1p-30;  // past double's error of the angle
      for (int c = 0; c < 3; ++c) clu[Data::kCentre + c][k] = centre[c], clu[Data::kAxis + c][k] = axis[c];
      clu[Data::kBallRadius][k] = round_up(radius * (1.0 + 0x1p-40));
      // A cone of 90° or more does not hold the blends of its normals (it is
      // not convex): such a cluster is decided per triangle only.
      const bool convex = theta < M_PI / 2 - 1e-6;
      // Rounded outwards: the stored cone itself holds every normal.
      clu[Data::kCos][k] = convex ? round_down(std::cos(theta)) : -1.0f;
      clu[Data::kSin][k] = convex ? round_up(std::sin(theta)) : 0.0f;
    }
  };
  detail::for_ranges(d.ranges.size(), threads, kClusterGrain, bound_clusters);
  for (std::size_t k = d.ranges.size(); k < d.padded_clusters(); ++k) {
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
