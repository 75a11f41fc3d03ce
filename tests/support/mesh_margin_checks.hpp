// The closeness (margin_checks.hpp) of glint::Mesh's margins
// (kernels/margins.hpp, docs/margins.md §6) on one input. A Case's fourteen
// floats mean, per check:
// - mesh_turn_absolute, mesh_turn_relative: a = the light, b = the eye (both
//   points), c = the ball's centre, shininess = its radius r;
// - mesh_limit: shininess, cutoff = the spot, h.x = the turn sigma (in [0, 1));
// - mesh_beyond: a, b, c = the triangle's normals, h = the float halfway sum
//   w_f (the kernel's h is w_f (1 / |w_f|)), shininess, cutoff = the spot
//   (turn 0);
// - mesh_cluster: a = the cluster cone's stored axis, b = its stored
//   (cos theta, sin theta) and the turn sigma, h = w_f, shininess, cutoff =
//   the spot.
// The exact side is the proof's own quantity for the float inputs, in long
// double (margin_truth.hpp): the float sum's distance from the true w(c), the
// chord bound x (1 + x^2 / 2) of the true sine x = r / |source - c|, the
// widened limits of the float spot and turn, the exact chord from dir(w_f) to
// the cap's axis.
#pragma once

#include <cmath>
#include <optional>

#include "kernels/margins.hpp"
#include "kernels/reference/mesh.hpp"
#include "margin_case.hpp"
#include "margin_truth.hpp"
#include "src/mesh_data.hpp"
#include "src/spot_limits.hpp"

namespace glint::test::margins::mesh {

using truth::real;
using truth::V;
namespace ref = glint::reference;

inline glint::mesh::Source point(const glm::vec3& p) { return {p.x, p.y, p.z, 1.0f}; }
// x (1 + x^2 / 2): the chord bound docs/mesh.md §3 derives, exactly.
inline real chord_bound(real x) { return x + x * x * x / 2; }

struct Sighted {
  ref::Sighting light, eye;
  ref::HalfwayOverBall hb;
};
inline std::optional<Sighted> sighted(const Case& k) {
  const float r = k.shininess;
  if (!(r >= 0.0f) || !std::isfinite(r)) return std::nullopt;
  Sighted s{ref::sight(point(k.a), k.c, r), ref::sight(point(k.b), k.c, r), {}};
  if (!s.light.direction.ok || !s.eye.direction.ok || !(s.light.sine <= 1.0f) || !(s.eye.sine <= 1.0f))
    return std::nullopt;
  s.hb = ref::halfway_over_ball(s.light, s.eye);
  if (!s.hb.ok || !(s.hb.turn < 1.0f)) return std::nullopt;
  return s;
}
inline V from_centre(const glm::vec3& p, const glm::vec3& c) { return truth::of(p) - truth::of(c); }

// turn_absolute bounds |w_f - w(c)|, w(c) = l(c) + v(c) of the true unit
// directions from the centre (the 17u of docs/margins.md §6).
inline std::optional<double> turn_absolute(const Case& k) {
  const auto s = sighted(k);
  if (!s) return std::nullopt;
  const glm::vec3 w = s->light.direction.n + s->eye.direction.n;
  const V exact = truth::unit(from_centre(k.a, k.c)) + truth::unit(from_centre(k.b, k.c));
  return double(truth::length(truth::of(w) - exact) / real(glint::margins::turn_absolute));
}

// turn_relative: the float turn is at least (K(x_L) + K(x_V) + turn_absolute)
// / |w_f| of the true sines x; the share of the margin between the float
// quotient (before the factor 1 + turn_relative) and the float turn.
inline std::optional<double> turn_relative(const Case& k) {
  const auto s = sighted(k);
  if (!s) return std::nullopt;
  const real r = k.shininess;
  const real x_light = r / truth::length(from_centre(k.a, k.c)), x_eye = r / truth::length(from_centre(k.b, k.c));
  if (x_light > 1 || x_eye > 1) return std::nullopt;
  const glm::vec3 w = s->light.direction.n + s->eye.direction.n;
  const float inv_length = 1.0f / std::sqrt(ref::dot(w, w));
  const float reach = (ref::chord_of_turn(s->light.sine) + ref::chord_of_turn(s->eye.sine)) +
                      glint::margins::turn_absolute;
  const real quotient = reach * inv_length;  // the kernel's, before 1 + turn_relative
  const real need = (chord_bound(x_light) + chord_bound(x_eye) + real(glint::margins::turn_absolute)) /
                    truth::length(truth::of(w));
  return double((need - quotient) / (real(s->hb.turn) - quotient));
}

inline std::optional<glint::mesh::SpotShape> shape(const Case& k) {
  if (!(k.shininess > 0.0f) || !std::isfinite(k.shininess) || !(k.cutoff > 0.0f && k.cutoff < 1.0f))
    return std::nullopt;
  const double rho = glint::spot_radius({k.shininess, k.cutoff});
  return glint::mesh::SpotShape{glint::detail::round_up(2.0 * std::sin(rho / 2.0)),
                                glint::detail::round_up(std::sin(rho)), glint::detail::round_up(std::cos(rho))};
}

// limit_relative: widened_spot()'s chord and sine limits are at least
// (chord + K(sigma)) (1 + spot_relative) + spot_absolute and (sine + cosine
// sigma) (1 + spot_relative), exactly, for the float spot and
// sigma; the share of the margin between the same float evaluation without
// limit_relative and the kernel's.
inline std::optional<double> limit(const Case& k) {
  const auto spot = shape(k);
  const float turn = k.h.x;
  if (!spot || !(turn >= 0.0f && turn < 1.0f)) return std::nullopt;
  const placement::SpotLimits s = ref::widened_spot(*spot, turn);
  const float plain = 1.0f + glint::margins::spot_relative;
  const real widen = 1 + real(glint::margins::spot_relative), absolute = glint::margins::spot_absolute;
  const float chord_plain = (spot->chord + ref::chord_of_turn(turn)) * plain + glint::margins::spot_absolute;
  const float sine_plain = (spot->sine + spot->cosine * turn) * plain;
  const real chord_need = (real(spot->chord) + chord_bound(turn)) * widen + absolute;
  const real sine_need = (real(spot->sine) + real(spot->cosine) * turn) * widen;
  return double(std::max((chord_need - chord_plain) / (real(s.reach_chord) - chord_plain),
                         (sine_need - sine_plain) / (real(s.reach_sine) - sine_plain)));
}

// beyond_relative, beyond_absolute: when dir(w_f) is within the cap's radius
// plus the chord reach of the cap's axis (exactly: |dir(w_f) - X̂| <= radius +
// reach_chord, X̂ the float axis's direction; the cone's margins keep every
// normal of the triangle within the radius), beyond_reach() says no.
inline std::optional<double> beyond(const Case& k) {
  const auto spot = shape(k);
  if (!spot) return std::nullopt;
  const ref::ConeCap cone = ref::cone_cap(ref::analyse(k.a, k.b, k.c));
  if (!std::isfinite(cone.limit2)) return std::nullopt;
  const ref::CapBound cap{cone.axis, std::sqrt(cone.limit2)};
  const placement::SpotLimits s = ref::widened_spot(*spot, 0.0f);
  const glm::vec3 w = k.h;
  const float dot_w = ref::dot(w, w);
  if (!(dot_w > 0x1p-120f) || !(dot_w <= 4.0f)) return std::nullopt;
  const glm::vec3 h = w * (1.0f / std::sqrt(dot_w));
  const real exact_limit = real(cap.radius) + real(s.reach_chord);
  if (truth::length(truth::direction(w) - truth::direction(cap.axis)) > exact_limit) return std::nullopt;
  // The kernel keeps the triangle while dot(to_h, to_h) <= limit * limit (in float).
  const glm::vec3 to_h = h - cap.axis;
  const real computed = std::sqrt(real(ref::dot(to_h, to_h)));
  const float limit =
      (cap.radius + s.reach_chord) * (1.0f + glint::margins::beyond_relative) + glint::margins::beyond_absolute;
  const real computed_limit = std::sqrt(real(limit * limit));
  return double((computed - exact_limit) / (computed_limit - exact_limit));
}

// The cluster test's two cosines at k: the kernel's float cos g
// (kernels/reference/mesh.cpp) and the exact cos g, g = theta + rho +
// asin(sigma), theta the widest angle the stored, outward-rounded cos and sin
// allow, rho the spot's exact radius; nullopt outside the check's domain or
// where the kernel keeps the cluster without a comparison (g >= 180°).
struct ClusterCosines {
  float computed;
  real exact;
};
inline std::optional<ClusterCosines> cluster_cosines(const Case& k) {
  const auto spot = shape(k);
  const float cos_theta = k.b.x, sin_theta = k.b.y, turn = k.b.z;
  if (!spot || !(cos_theta >= 0.0f && cos_theta <= 1.0f && sin_theta >= 0.0f && sin_theta <= 1.0f) ||
      !(turn >= 0.0f && turn <= glint::margins::cluster_max_turn))
    return std::nullopt;
  // The stored pair is (round_down(cos theta), round_up(sin theta)) of one
  // theta (src/mesh_build.cpp): the thetas that round to it, the widest of them.
  const real theta = std::min(std::acos(real(cos_theta)), std::asin(real(sin_theta)));
  const real narrowest = std::max(std::acos(real(std::nextafter(cos_theta, 2.0f))),
                                  std::asin(real(std::nextafter(sin_theta, -1.0f))));
  if (!(narrowest < theta)) return std::nullopt;
  const real g = theta + glint::spot_radius({k.shininess, k.cutoff}) + std::asin(real(turn));
  if (!(g < 3.14159265358979323846264338327950288L)) return std::nullopt;
  const float cos_sum = cos_theta * spot->cosine - sin_theta * spot->sine;
  const float sin_sum = sin_theta * spot->cosine + cos_theta * spot->sine;
  const float cos_turn = std::sqrt(1.0f - turn * turn);
  const float cos_g = cos_sum * cos_turn - sin_sum * turn;
  const float sin_g = sin_sum * cos_turn + cos_sum * turn;
  if (!(sin_g > 0.0f)) return std::nullopt;  // g >= 180°: kept without a comparison
  return ClusterCosines{cos_g, std::cos(g)};
}

// cluster_cosine: when dir(w_f) is truly within g of the axis's direction,
// cluster_may_reach() says yes: dot(axis, h_f) >= cos_g - cluster_cosine,
// against cos g exactly. The axis is as Mesh stores it, a double unit vector
// rounded per component: within u of unit (docs/margins.md §6 counts that u).
inline std::optional<double> cluster(const Case& k) {
  const auto cosines = cluster_cosines(k);
  if (!cosines) return std::nullopt;
  const real axis_length = truth::length(truth::of(k.a));
  if (!(std::fabs(axis_length - 1) <= real(glint::margins::u) * (1 + 0x1p-20L))) return std::nullopt;
  const glm::vec3 w = k.h;
  const float dot_w = ref::dot(w, w);
  if (!(dot_w > 0x1p-120f) || !(dot_w <= 4.0f)) return std::nullopt;
  const glm::vec3 h = w * (1.0f / std::sqrt(dot_w));
  const real cos_angle = truth::dot(truth::unit(truth::of(k.a)), truth::direction(w));
  if (cos_angle < cosines->exact) return std::nullopt;
  const real computed = -real(ref::dot(k.a, h)), exact_limit = -cosines->exact;
  const real computed_limit = -(real(cosines->computed - glint::margins::cluster_cosine));
  return double((computed - exact_limit) / (computed_limit - exact_limit));
}

}  // namespace glint::test::margins::mesh
