// The truth the worst-case corpus (tests/support/margin_checks.hpp) measures
// the kernels' rounding against: the float inputs' exact directions, in long
// double. Test support only: it uses the independent oracle (oracle.hpp) for
// exact determinant signs and values, not glint.
//
// Why long double is enough. Every quantity here is a unit-vector quantity
// (a coordinate, a chord, a determinant of unit vectors) evaluated with a few
// dozen operations from the float inputs: its error is below 1e-17 absolute
// (x86-64's 64-bit long double mantissa; AArch64's is 113 bits), while the
// margins it is compared with are at least ~1e-13 (a few u times the length
// of a 1e-6 rad edge). Determinants of three inputs, where cancellation is
// the whole point, are taken from the oracle's exact expansion instead.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/vec3.hpp>

#include "oracle.hpp"

namespace glint::test::truth {

using real = long double;

struct V {
  real x, y, z;
};

inline V operator+(V a, V b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V operator-(V a, V b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V operator*(real s, V a) { return {s * a.x, s * a.y, s * a.z}; }
inline real dot(V a, V b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V cross(V a, V b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline real length(V a) { return std::sqrt(dot(a, a)); }
inline V unit(V a) { return (1 / length(a)) * a; }
inline V of(glm::vec3 v) { return {v.x, v.y, v.z}; }
// The exact direction of a float vector (squares and sums of floats are
// exact or nearly so in long double).
inline V direction(glm::vec3 v) { return unit(of(v)); }
inline real component(V v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

// det(â, b̂, ĉ) of the inputs' exact directions: the exact determinant of
// the floats (an error-free expansion, rounded once) over their lengths.
inline real unit_det(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  return det3_expansion(a, b, c).estimate() / (length(of(a)) * length(of(b)) * length(of(c)));
}

// The minimum of dot(w, x) over the closed minor arc p..q (unit p, q, not
// antipodal): at an end, or where the arc's tangent is perpendicular to w.
inline real arc_minimum(V w, V p, V q) {
  real best = std::min(dot(w, p), dot(w, q));
  const V t = unit(q - dot(p, q) * p);  // unit tangent at p towards q
  const real span = std::atan2(length(cross(p, q)), dot(p, q));
  const real A = dot(w, p), B = dot(w, t);
  // A cos(s) + B sin(s) is least at s = atan2(B, A) + pi.
  real s = std::atan2(B, A) + 3.14159265358979323846264338327950288L;
  if (s > 2 * 3.14159265358979323846264338327950288L) s -= 2 * 3.14159265358979323846264338327950288L;
  if (s >= 0 && s <= span) best = std::min(best, A * std::cos(s) + B * std::sin(s));
  return best;
}

// The minimum of dot(w, x) over the closed spherical triangle p, q, r (unit
// corners), given that -w/|w| is not inside it: then the minimum is on an
// edge (a linear function has no other critical point on the sphere).
inline real triangle_minimum(V w, V p, V q, V r) {
  return std::min({arc_minimum(w, p, q), arc_minimum(w, q, r), arc_minimum(w, r, p)});
}

// The foot of unit h on the great circle of p, q falls between p and q
// (on the minor arc), and h's angular distance from that great circle.
inline bool foot_between(V p, V q, V h) {
  const V n = cross(p, q);
  return dot(cross(p, h), n) >= 0 && dot(cross(h, q), n) >= 0;
}
inline real great_circle_sine(V p, V q, V h) {
  return std::fabs(dot(h, unit(cross(p, q))));
}

}  // namespace glint::test::truth
