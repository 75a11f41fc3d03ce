// How close a kernel came to a miss on one input: the measure the
// worst-case search (tests/margin_search.cpp) maximises and the corpus test
// (tests/test_margins.cpp) bounds, one check per rounding margin family of
// kernels/margins.hpp (docs/margins.md) and per filing allowance of the index
// (src/region_caps.hpp, docs/index.md).
//
// Every margin guards one comparison `computed <= computed_limit` that must
// hold whenever its exact counterpart `exact <= exact_limit` holds (h truly in
// the triangle, a corner truly within the spot, ...). For an input on which
// the exact counterpart holds, the closeness is
//
//     (computed - exact_limit) / (computed_limit - exact_limit)
//
// the share of the margin (computed_limit - exact_limit) that the kernel's
// rounding used up; it is at most error / margin (error = computed - exact,
// since exact <= exact_limit), equals it for an input exactly on the
// boundary, and exceeds 1 exactly when the kernel gets it wrong (a miss).
// The computed side is what the scalar reference computes (every SIMD path
// writes its bytes: ctest -L conformance); the exact side is the float
// inputs' exact geometry (margin_truth.hpp). nullopt: the input is outside the
// check's domain (its exact counterpart does not hold, or another branch of
// the kernel decides it).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>

#include "kernels/margins.hpp"
#include "kernels/reference/reference.hpp"
#include "margin_case.hpp"
#include "margin_truth.hpp"
#include "mesh_margin_checks.hpp"
#include "oracle.hpp"
#include "src/region_caps.hpp"
#include "src/spot_limits.hpp"

namespace glint::test::margins {


enum class Check {
  exact_edge,       // exact_corner, exact_edge: s det(a,b,h) >= -tau for h inside
  exact_det,        // exact_corner, degenerate_area: |det(a,b,c) - exact| <= its bound
  cone,             // cone_relative, cone_absolute: |h - axis|^2 <= limit2 for h inside
  safe_line,        // safe_absolute, safe_per_bisector: h' on each line's kept side
  spot_corner,      // spot_relative, spot_absolute: a corner within rho is reached
  spot_arc,         // spot_corner, spot_edge, spot_normal*, spot_relative/absolute: the great-circle distance
  spot_between,     // spot_between: the foot of h between the arc's ends
  cap_exact,        // filing::tau_relative, dot_rounding: an accepted h in the pushed planes
  cap_projected,    // filing::line_rounding: an accepted h' within the pushed lines
  cap_cone,         // filing::cone_relative, cone_absolute: an accepted h in the pushed cap
  // glint::Mesh (docs/margins.md §6; what the fields of Case mean: mesh_margin_checks.hpp)
  mesh_turn_absolute,  // turn_absolute: |w_f - w(c)|, the float halfway sum against the true one
  mesh_turn_relative,  // turn_relative: the true turn's sine bound within the float turn
  mesh_limit,          // limit_relative: the widened spot limits at least their true value
  mesh_beyond,         // beyond_relative, beyond_absolute: a cap within reach is not "beyond"
  mesh_cluster,        // cluster_cosine: a cluster cone within reach is not ruled out
};
inline constexpr Check all_checks[] = {Check::exact_edge,   Check::exact_det,    Check::cone,
                                       Check::safe_line,    Check::spot_corner,  Check::spot_arc,
                                       Check::spot_between, Check::cap_exact,    Check::cap_projected,
                                       Check::cap_cone,     Check::mesh_turn_absolute, Check::mesh_turn_relative,
                                       Check::mesh_limit,   Check::mesh_beyond,        Check::mesh_cluster};
inline std::string_view name(Check c) {
  constexpr std::string_view names[] = {"exact_edge",  "exact_det",    "cone",      "safe_line",
                                        "spot_corner", "spot_arc",     "spot_between", "cap_exact",
                                        "cap_projected", "cap_cone", "mesh_turn_absolute", "mesh_turn_relative",
                                        "mesh_limit", "mesh_beyond", "mesh_cluster"};
  return names[int(c)];
}

namespace detail {

using truth::real;
using truth::V;
namespace ref = glint::reference;

inline V of(const glm::vec3& v) { return truth::of(v); }
inline bool truly_inside(const Case& k) { return inside_double(k.a, k.b, k.c, k.h).value_or(false); }
inline std::optional<double> best(std::optional<double> x, real y) {
  return x ? std::max(*x, double(y)) : double(y);
}

// The analysed triangle and unit h of a case whose triangle is valid and not
// degenerate and whose h is usable (the exact and projected tests decide it).
struct Decided {
  ref::SphericalTriangle t;
  ref::Unit h;
};
inline std::optional<Decided> decided(const Case& k) {
  Decided d{ref::analyse(k.a, k.b, k.c), ref::normalize(k.h)};
  if (!d.t.valid || d.t.degenerate || !d.h.ok) return std::nullopt;
  return d;
}
// ... and safe decides it in projection: its plane and lines.
struct Projected {
  ref::Projection p;
  ref::BoundingLines lines;
};
inline std::optional<Projected> projected(const Decided& d) {
  const ref::Projection p = ref::dominant_projection(d.t);
  if (!ref::safe_decidable(d.t, p)) return std::nullopt;
  return Projected{p, ref::safe_lines(d.t, p)};
}

// exact: for h inside, the kernel's dot(normal_e, h) >= -tolerance_e on every
// edge (the exact value s det(â, b̂, ĥ) >= 0).
inline std::optional<double> exact_edge(const Case& k) {
  const auto d = decided(k);
  if (!d || !truly_inside(k)) return std::nullopt;
  const ref::Unit& h = d->h;
  const ref::EdgePlanes e = ref::exact_planes(d->t);
  std::optional<double> worst;
  for (int l = 0; l < 3; ++l) worst = best(worst, -real(ref::dot(e.normal[l], h.n)) / e.tolerance[l]);
  return worst;
}

// det(a, b, c) within its bound (the orientation and degeneracy decision):
// an error ratio, both signs (its exact counterpart is the value itself).
inline std::optional<double> exact_det(const Case& k) {
  const ref::SphericalTriangle t = ref::analyse(k.a, k.b, k.c);
  if (!t.valid) return std::nullopt;
  // The part of analyse()'s bound that covers det's rounding: one of its two
  // normalization terms (the other is the reserve that lets exact's near
  // form rely on |det| of a non-degenerate triangle; docs/margins.md).
  const float perimeter = (t.length_ab + t.length_bc) + t.length_ca;
  const float bound = (perimeter + 3.0f * glint::margins::exact_length_slack) * glint::margins::exact_corner +
                      (t.length_ab * t.length_ca) * glint::margins::degenerate_area;
  // Against det(â, b̂, ĉ) scaled by the lengths of the kernel's unit vectors:
  // their length's rounding scales det, which the sign does not see.
  const real scale = truth::length(of(t.a)) * truth::length(of(t.b)) * truth::length(of(t.c));
  return double(std::fabs(real(t.det) - scale * truth::unit_det(k.a, k.b, k.c)) / bound);
}

// cone: for h inside, |h - axis| <= sqrt(limit2); exactly, |ĥ - X̂| <= the
// largest |N̂ - X̂| over the corners (X̂ the direction of the kernel's axis).
inline std::optional<double> cone(const Case& k) {
  const ref::SphericalTriangle t = ref::analyse(k.a, k.b, k.c);
  const ref::Unit h = ref::normalize(k.h);
  const ref::ConeCap cap = ref::cone_cap(t);
  if (!h.ok || !std::isfinite(cap.limit2) || !truly_inside(k)) return std::nullopt;
  const V axis = truth::unit(of(cap.axis));
  const real farthest = std::max({truth::length(truth::direction(k.a) - axis),
                                  truth::length(truth::direction(k.b) - axis),
                                  truth::length(truth::direction(k.c) - axis)});
  const glm::vec3 to_h = h.n - cap.axis;
  const real computed = std::sqrt(real(ref::dot(to_h, to_h)));
  return double((computed - farthest) / (std::sqrt(real(cap.limit2)) - farthest));
}

// safe: for h inside, the share of each line's margin mu that rounding used.
// Write g(x) = w . x for the line's kept side (w = s (primary - k secondary),
// the float k) and X_J for the least of the nine exact hull points (built
// from the inputs' exact directions; docs/margins.md §4). Exactly,
// K = g(ĥ') - g(X_J) >= 0 (the hull holds the projected triangle for any k);
// without rounding the kernel's kept value s side_value(h', line) would be
// K + mu. So (K + mu - kept) / mu = (e_J + r_b - e_h) / mu is the rounding
// docs/margins.md §4 counts (the hull point's error, b's, h's) over the margin that pays for
// it, wherever h is: above 1 the margin failed to cover it (a miss when h
// sits at X_J). Lines whose X_J is another edge's far corner are left out:
// there a first-order part of X_J's error is paid by the gap between that
// point and the arc (docs/margins.md §4, "When the far corner is another edge's"), which
// this measure does not see.
inline std::optional<double> safe_line(const Case& k) {
  const auto d = decided(k);
  const auto pr = d && truly_inside(k) ? projected(*d) : std::nullopt;
  if (!pr) return std::nullopt;
  const ref::Projection& p = pr->p;
  const ref::BoundingLines& lines = pr->lines;
  const real mu = ref::projected_construction(d->t, p).safe_margin;
  const glm::vec2 hp = ref::project(d->h.n, p.axis);
  const V H = truth::direction(k.h);
  const V corner[3] = {truth::direction(k.a), truth::direction(k.b), truth::direction(k.c)};
  // The exact hull (projected_construction()'s order): the corners, then each
  // edge's far corners M -/+ (q - p)/2, M the exact bisector; in 3D, since g
  // ignores the projection axis.
  V hull[9];
  for (int i = 0; i < 3; ++i) {
    const V& from = corner[i];
    const V& to = corner[(i + 1) % 3];
    const V m = truth::unit(from + to), half_chord = real(0.5) * (to - from);
    hull[i] = from;
    hull[3 + 2 * i] = m - half_chord;
    hull[4 + 2 * i] = m + half_chord;
  }
  std::optional<double> worst;
  for (int l = 0; l < 3; ++l) {
    const ref::Line& line = lines.line[l];
    const real s = lines.keep_positive[l] ? 1 : -1;
    // g(x) = w . x in 3D: primary and secondary are coordinates (axis+2)%3
    // and (axis+1)%3 (project(): x' = (v[axis+1], v[axis+2])), swapped when steep.
    real w[3] = {0, 0, 0};
    const int first = (p.axis + 1) % 3, second = (p.axis + 2) % 3;
    w[line.steep ? first : second] = s;
    w[line.steep ? second : first] = -s * real(line.k);
    const V W{w[0], w[1], w[2]};
    int least = 0;
    for (int j = 1; j < 9; ++j)
      if (truth::dot(W, hull[j]) < truth::dot(W, hull[least])) least = j;
    // Line l is edge l's (a'b', b'c', c'a'): its far corners are 3 + 2l, 4 + 2l.
    if (least >= 3 && (least - 3) / 2 != l) continue;
    const real K = truth::dot(W, H) - truth::dot(W, hull[least]);
    const real kept = s * real(ref::side_value(hp, line));
    worst = best(worst, double((K + mu - kept) / mu));
  }
  return worst;
}

struct Spot {
  placement::SpotLimits limits;
  double rho, chord;
};
inline std::optional<Spot> spot_of(const Case& k) {
  if (!(k.shininess > 0.0f) || !std::isfinite(k.shininess) || !(k.cutoff > 0.0f && k.cutoff < 1.0f))
    return std::nullopt;
  const double rho = glint::spot_radius({k.shininess, k.cutoff});
  return Spot{glint::detail::spot_limits({k.shininess, k.cutoff}), rho, 2.0 * std::sin(rho / 2.0)};
}

// place: a corner truly within rho of h (|ĥ - N̂| <= chord(rho)) must pass
// |h - corner|^2 <= reach_chord2.
inline std::optional<double> spot_corner(const Case& k) {
  const auto spot = spot_of(k);
  const ref::SphericalTriangle t = ref::analyse(k.a, k.b, k.c);
  const ref::Unit h = ref::normalize(k.h);
  if (!spot || !t.valid || !h.ok) return std::nullopt;
  const V H = truth::direction(k.h);
  const glm::vec3 corners[3] = {t.a, t.b, t.c}, inputs[3] = {k.a, k.b, k.c};
  std::optional<double> worst;
  for (int i = 0; i < 3; ++i) {
    if (truth::length(H - truth::direction(inputs[i])) > spot->chord) continue;
    const glm::vec3 d = h.n - corners[i];
    const real computed = std::sqrt(real(ref::dot(d, d)));
    worst = best(worst, (computed - spot->chord) / (std::sqrt(real(spot->limits.reach_chord2)) - spot->chord));
  }
  return worst;
}

// place's arc test, for an edge whose great circle is truly within rho of h
// with the foot of h between its ends: the distance comparison (spot_arc) and
// the two "between" comparisons (spot_between) must pass.
inline std::optional<double> spot_arc(const Case& k, bool between_part) {
  const auto spot = spot_of(k);
  const ref::SphericalTriangle t = ref::analyse(k.a, k.b, k.c);
  const ref::Unit h = ref::normalize(k.h);
  if (!spot || !t.valid || !h.ok) return std::nullopt;
  const V H = truth::direction(k.h);
  const glm::vec3 corner[3] = {t.a, t.b, t.c}, input[3] = {k.a, k.b, k.c};
  const glm::vec3 normal[3] = {t.normal_ab, t.normal_bc, t.normal_ca};
  const float length[3] = {t.length_ab, t.length_bc, t.length_ca};
  std::optional<double> worst;
  for (int e = 0; e < 3; ++e) {
    const glm::vec3 &p = corner[e], &q = corner[(e + 1) % 3], &n = normal[e];
    const V P = truth::direction(input[e]), Q = truth::direction(input[(e + 1) % 3]);
    const real sine = std::sin(real(spot->rho));
    if (!truth::foot_between(P, Q, H) || truth::great_circle_sine(P, Q, H) > sine) continue;
    const glm::vec3 to_p = h.n - p, to_q = h.n - q;
    const float p2 = ref::dot(to_p, to_p), q2 = ref::dot(to_q, to_q);
    // Where a corner's own test reaches it the triangle is crossing whatever
    // the arc test says, and spot_corner's count relies on both failing
    // (docs/margins.md §5).
    if (!between_part && (p2 <= spot->limits.reach_chord2 || q2 <= spot->limits.reach_chord2)) continue;
    const float d_p = std::sqrt(p2), d_q = std::sqrt(q2);
    const float normal_length = std::sqrt(ref::dot(n, n));
    if (between_part) {
      // Exactly, (P x H).(P x Q) >= 0 and (H x Q).(P x Q) >= 0.
      const real from_p = -real(ref::dot(ref::cross(p, h.n), n)) /
                          real(glint::margins::spot_between * (normal_length + d_p));
      const real to_q_end = -real(ref::dot(ref::cross(h.n, q), n)) /
                            real(glint::margins::spot_between * (normal_length + d_q));
      worst = best(worst, std::max(from_p, to_q_end));
      continue;
    }
    const float tolerance = ((d_p + d_q) + length[e]) * glint::margins::spot_corner +
                            length[e] * glint::margins::spot_edge +
                            spot->limits.reach_sine *
                                (glint::margins::spot_normal + length[e] * glint::margins::spot_normal_per_length);
    const float limit = spot->limits.reach_sine * normal_length + tolerance;
    // Exactly, |det(P, Q, H)| <= sin(rho) |P x Q|.
    const real exact_limit = sine * truth::length(truth::cross(P, Q));
    const real computed = std::fabs(real(ref::dot(n, h.n)));
    worst = best(worst, (computed - exact_limit) / (real(limit) - exact_limit));
  }
  return worst;
}

// The index's caps: an h the kernel accepts lies within the pushed planes,
// lines or cap that the cap's proof starts from (docs/index.md). Exact side:
// dir(h) = h/|h| of the kernel's float unit h.
inline std::optional<double> cap_exact(const Case& k) {
  const auto d = decided(k);
  if (!d) return std::nullopt;
  const ref::EdgePlanes e = ref::exact_planes(d->t);
  if (!ref::exact_test(e, d->h.n)) return std::nullopt;
  const V dir = truth::unit(of(d->h.n));
  std::optional<double> worst;
  for (int l = 0; l < 3; ++l) {
    const glm::vec3& n = e.normal[l];
    const real tau = e.tolerance[l];
    const real allowance = tau * glint::detail::filing::tau_relative +
                           glint::detail::filing::dot_rounding *
                               (real(std::fabs(n.x)) + std::fabs(n.y) + std::fabs(n.z));
    worst = best(worst, (-truth::dot(of(n), dir) - tau) / allowance);
  }
  return worst;
}

inline std::optional<double> cap_projected(const Case& k) {
  const auto d = decided(k);
  const auto pr = d ? projected(*d) : std::nullopt;
  if (!pr) return std::nullopt;
  const ref::Projection& p = pr->p;
  const ref::BoundingLines& lines = pr->lines;
  const ref::Unit& h = d->h;
  if (!ref::same_hemisphere(p, h.n) || !ref::inside_lines(lines, ref::project(h.n, p.axis))) return std::nullopt;
  const V dir = truth::unit(of(h.n));
  const real x = truth::component(dir, (p.axis + 1) % 3), y = truth::component(dir, (p.axis + 2) % 3);
  std::optional<double> worst;
  for (int l = 0; l < 3; ++l) {
    const ref::Line& line = lines.line[l];
    const real s = lines.keep_positive[l] ? 1 : -1;
    const real g = (line.steep ? x - line.k * y : y - line.k * x) - line.b;
    const real allowance = glint::detail::filing::line_rounding * (std::fabs(line.k) + 4 * std::fabs(line.b));
    worst = best(worst, -s * g / allowance);
  }
  return worst;
}

inline std::optional<double> cap_cone(const Case& k) {
  const ref::SphericalTriangle t = ref::analyse(k.a, k.b, k.c);
  const ref::Unit h = ref::normalize(k.h);
  const ref::ConeCap cap = ref::cone_cap(t);
  if (!h.ok || !std::isfinite(cap.limit2) || !ref::cone_test(cap, h.n)) return std::nullopt;
  const real limit = std::sqrt(real(cap.limit2));
  const real allowance = limit * glint::detail::filing::cone_relative + glint::detail::filing::cone_absolute;
  const real chord = truth::length(truth::unit(of(h.n)) - truth::unit(of(cap.axis)));
  return double((chord - limit) / allowance);
}

}  // namespace detail

inline std::optional<double> closeness(Check check, const Case& k) {
  switch (check) {
    case Check::exact_edge: return detail::exact_edge(k);
    case Check::exact_det: return detail::exact_det(k);
    case Check::cone: return detail::cone(k);
    case Check::safe_line: return detail::safe_line(k);
    case Check::spot_corner: return detail::spot_corner(k);
    case Check::spot_arc: return detail::spot_arc(k, false);
    case Check::spot_between: return detail::spot_arc(k, true);
    case Check::cap_exact: return detail::cap_exact(k);
    case Check::cap_projected: return detail::cap_projected(k);
    case Check::cap_cone: return detail::cap_cone(k);
    case Check::mesh_turn_absolute: return mesh::turn_absolute(k);
    case Check::mesh_turn_relative: return mesh::turn_relative(k);
    case Check::mesh_limit: return mesh::limit(k);
    case Check::mesh_beyond: return mesh::beyond(k);
    case Check::mesh_cluster: return mesh::cluster(k);
  }
  return std::nullopt;
}

}  // namespace glint::test::margins
