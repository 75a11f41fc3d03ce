// Independent double-precision check of glint::Mesh: is a triangle lit by a
// light's spot anywhere? It samples points p of the triangle densely
// (corners, edges, a barycentric grid), forms h(p) in double from the float
// positions, light and eye, and takes the exact best shading normal for each
// h(p): the angular distance from h(p) to the spherical triangle of the
// vertex normals (0 when h(p) is inside it), since N(p) may be any positive
// combination of them. "Lit" = that distance <= rho. Sampling can only
// under-report light, so a triangle it finds lit must never get a 0 bit.
// It does not include or use glint's kernels.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "spot_oracle.hpp"

namespace glint::test {

// A light or the eye in double: w = 1 a point, w = 0 the direction towards it.
struct SourceD {
  glm::dvec3 xyz;
  double w;
};

// Direction from p to the source; nullopt where it is undefined.
inline std::optional<glm::dvec3> towards(const SourceD& s, const glm::dvec3& p) {
  const glm::dvec3 d = s.w != 0.0 ? s.xyz - p : s.xyz;
  const double l = glm::length(d);
  if (!(l > 0.0) || !std::isfinite(l)) return std::nullopt;
  return d / l;
}

inline std::optional<glm::dvec3> halfway_at(const SourceD& light, const SourceD& eye, const glm::dvec3& p) {
  const auto l = towards(light, p), v = towards(eye, p);
  if (!l || !v) return std::nullopt;
  const glm::dvec3 w = *l + *v;
  const double len = glm::length(w);
  if (!(len > 1e-300)) return std::nullopt;
  return w / len;
}

// Angular distance from unit H to the spherical triangle of a, b, c (unit).
//
// Inside (distance 0) when H is a non-negative combination of a, b, c: the
// three triple products (a x b) . H etc. share the sign of det. Each has an
// absolute rounding error of a few 1e-16 (the cross products' own), so the
// test needs the triangle to be more than rounding away from flat: its
// smallest height, |det| / the longest |p x q|, above 1e-12 rad. A sliver
// thinner than that (normals coplanar within rounding: huge components next
// to subnormal ones, as a fuzzer built) gives an H on its great circle three
// products that all round to 0, which would read as inside even 117° away.
// Such a sliver is within its height of its edges, so the arc distances
// alone measure it. Above the threshold, an H on the great circle of two
// edges is at least about the height from the third edge's plane, whose
// product is then far above rounding; and a small but fat triangle (edges of
// 1e-6 rad) keeps its exact inside test.
inline double distance_to_spherical_triangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                                             const glm::dvec3& H) {
  const double det = glm::dot(glm::cross(a, b), c);
  const double longest = std::max({glm::length(glm::cross(a, b)), glm::length(glm::cross(b, c)),
                                   glm::length(glm::cross(c, a))});
  if (std::fabs(det) > 1e-12 * longest) {
    const double s = det > 0 ? 1.0 : -1.0;
    if (s * glm::dot(glm::cross(a, b), H) >= 0 && s * glm::dot(glm::cross(b, c), H) >= 0 &&
        s * glm::dot(glm::cross(c, a), H) >= 0)
      return 0.0;
  }
  return std::min({arc_distance(a, b, H), arc_distance(b, c, H), arc_distance(c, a, H)});
}

// Sample points of a triangle: its corners, `edge` points along each edge,
// and a barycentric grid of `grid` steps.
inline std::vector<std::array<double, 3>> sample_weights(int grid) {
  std::vector<std::array<double, 3>> w;
  for (int i = 0; i <= grid; ++i)
    for (int j = 0; i + j <= grid; ++j) w.push_back({double(grid - i - j) / grid, double(i) / grid, double(j) / grid});
  return w;
}

// The smallest sampled angle between h(p) and the triangle's normals, or
// nullopt when some sample has no h (undefined: the caller must expect 1).
inline std::optional<double> closest_approach(const std::array<glm::vec3, 3>& positions,
                                              const std::array<glm::vec3, 3>& normals, const SourceD& light,
                                              const SourceD& eye, const std::vector<std::array<double, 3>>& weights) {
  const glm::dvec3 a = glm::normalize(glm::dvec3(normals[0])), b = glm::normalize(glm::dvec3(normals[1])),
                   c = glm::normalize(glm::dvec3(normals[2]));
  double best = 4.0;
  for (const auto& w : weights) {
    const glm::dvec3 p =
        w[0] * glm::dvec3(positions[0]) + w[1] * glm::dvec3(positions[1]) + w[2] * glm::dvec3(positions[2]);
    const auto h = halfway_at(light, eye, p);
    if (!h) return std::nullopt;
    best = std::min(best, distance_to_spherical_triangle(a, b, c, *h));
  }
  return best;
}

}  // namespace glint::test
