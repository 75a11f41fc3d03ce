#include "mesh_distance.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace glint::tools {
namespace {

bool finite(const glm::vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

double segment_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

// Through the plane when p projects inside the triangle, else the nearest
// edge (which also serves a degenerate triangle).
double triangle_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 n = glm::cross(b - a, c - a);
  const double n2 = glm::dot(n, n);
  if (n2 > 0 && std::isfinite(n2)) {
    const bool inside = glm::dot(glm::cross(b - a, p - a), n) >= 0 && glm::dot(glm::cross(c - b, p - b), n) >= 0 &&
                        glm::dot(glm::cross(a - c, p - c), n) >= 0;
    if (inside) return std::fabs(glm::dot(p - a, n)) / std::sqrt(n2);
  }
  return std::min({segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
}

}  // namespace

MeshDistance::MeshDistance(const Mesh& mesh, std::span<const std::uint32_t> order,
                           std::span<const std::pair<std::uint32_t, std::uint32_t>> groups)
    : mesh_(mesh) {
  for (const glm::vec3& p : mesh.positions)
    if (finite(p))
      for (int k = 0; k < 3; ++k) max_coordinate_ = std::max(max_coordinate_, double(std::fabs(p[k])));
  // Only triangles with finite corners (Embree never hits the others).
  for (const auto& [first, count] : groups) {
    Group g{glm::dvec3(0), 0, std::uint32_t(order_.size()), 0};
    glm::dvec3 lo(INFINITY), hi(-INFINITY);
    for (std::uint32_t i = first; i < first + count; ++i) {
      const std::uint32_t* v = mesh.indices.data() + 3 * std::size_t(order[i]);
      if (!finite(mesh.positions[v[0]]) || !finite(mesh.positions[v[1]]) || !finite(mesh.positions[v[2]])) continue;
      order_.push_back(order[i]);
      for (int k = 0; k < 3; ++k) lo = glm::min(lo, glm::dvec3(mesh.positions[v[k]])), hi = glm::max(hi, glm::dvec3(mesh.positions[v[k]]));
    }
    g.count = std::uint32_t(order_.size()) - g.first;
    if (g.count == 0) continue;
    g.centre = (lo + hi) * 0.5;
    for (std::uint32_t i = g.first; i < g.first + g.count; ++i)
      for (int k = 0; k < 3; ++k)
        g.radius = std::max(g.radius, glm::length(glm::dvec3(mesh.positions[mesh.indices[3 * std::size_t(order_[i]) + k]]) - g.centre));
    g.radius *= 1.0 + 1e-12;  // over the rounding of the lengths
    groups_.push_back(g);
  }
}

double MeshDistance::to(const glm::dvec3& p) const {
  if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) return 0.0;
  // A bound every group's sphere gives from above, then the groups whose
  // sphere may come nearer, triangle by triangle.
  double best = INFINITY;
  for (const Group& g : groups_) best = std::min(best, glm::length(p - g.centre) + g.radius);
  for (const Group& g : groups_) {
    if (glm::length(p - g.centre) - g.radius >= best) continue;
    for (std::uint32_t i = g.first; i < g.first + g.count; ++i) {
      const std::uint32_t* v = mesh_.indices.data() + 3 * std::size_t(order_[i]);
      best = std::min(best, triangle_distance(p, glm::dvec3(mesh_.positions[v[0]]), glm::dvec3(mesh_.positions[v[1]]),
                                              glm::dvec3(mesh_.positions[v[2]])));
    }
  }
  if (!std::isfinite(best)) return INFINITY;  // no drawable triangle
  return std::max(0.0, best - 1e-12 * (best + max_coordinate_ + glm::length(p)));
}

}  // namespace glint::tools
