// Teeth for place()'s corner-reach margins from their proof
// (docs/margins.md §5 and docs/margins.md §7, "Enclosures"), as test_cone_enclosure.cpp gives cone's: the
// corner test of kernels/reference/placement.cpp, dot(h - n, h - n) <=
// reach_chord2 with h and the corner n normalized by the kernel (normalize()
// of geometry.hpp), is re-evaluated in long double from the same float
// inputs, every rounding an error of exactly +u or -u
// (support/rounding_model.hpp), the signs chosen one operation at a time to
// push the comparison the wrong way for a corner truly within rho of h.
// reach_chord2 is src/spot_limits.hpp's own, computed in double and rounded
// to float as place() gets it (those roundings are real ones). What that uses
// of spot_absolute is need = computed |h - n| - (sqrt(reach_chord2) -
// spot_absolute): the computed chord less the limit's share that is not the
// absolute margin, chord(rho) (1 + spot_relative) up to the limit's own
// roundings; the test accepts the corner exactly when need <= spot_absolute.
// docs/margins.md §5's crossing term, the lengths of h and n disagreeing across the chord,
// is the whole chord for a spot narrower than a few u, so the domain is the
// margin search's spot_corner start (1e-8..1 rad, the rim just beyond the
// exact chord). The margin must cover the worst need (else the count is
// wrong) and a quarter of it must not (so cutting it is caught).
// No main here: it comes from another translation unit.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "kernels/margins.hpp"
#include "src/spot_limits.hpp"
#include "support/rounding_model.hpp"
#include "support/rounding_starts.hpp"
#include "support/small_run.hpp"

namespace {

using namespace glint::test::rounding_model;

// place_one's corner chord: to = h.n - n, dot(to, to), h and n each
// normalize()d; need as above against the float limit. The same operations
// in the same order under every choice of signs.
struct Evaluation {
  real need;
  std::size_t operations;
};
Evaluation evaluate(glm::vec3 corner_in, glm::vec3 h_in, real limit_share, const std::vector<int>* signs) {
  Rounding r{signs};
  const R3 h = normalized(of(h_in), r), n = normalized(of(corner_in), r);
  R3 to;
  for (int c = 0; c < 3; ++c) to.v[c] = r(h.v[c] - n.v[c]);
  return {std::sqrt(dot(to, to, r)) - limit_share, r.next};
}

// The exact direction of a float vector, in long double.
R3 direction(glm::vec3 v) {
  const R3 x = of(v);
  const real length = std::sqrt(x.v[0] * x.v[0] + x.v[1] * x.v[1] + x.v[2] * x.v[2]);
  return {{x.v[0] / length, x.v[1] / length, x.v[2] / length}};
}
real distance(const R3& a, const R3& b) {
  real s = 0;
  for (int c = 0; c < 3; ++c) s += (a.v[c] - b.v[c]) * (a.v[c] - b.v[c]);
  return std::sqrt(s);
}

}  // namespace

TEST_CASE("place's corner-reach margins cover the worst rounding their proof allows (enclosure), and a quarter of spot_absolute does not") {
  using namespace glint::test;
  // Under emulation (GLINT_TEST_SMALL, as test_margins.cpp) a fifth of the inputs.
  const int wanted = glint::test::small_run() ? 120 : 600;
  const real absolute = real(glint::margins::spot_absolute);
  std::mt19937_64 rng(20261216);
  real worst = -INFINITY, worst_chord = 0;
  int inputs = 0;
  for (int i = 0; inputs < wanted && i < 100000; ++i) {
    const margins::Case k = margins::rounding::spot_corner(rng);
    const glint::Spot spot{k.shininess, k.cutoff};
    if (!(k.shininess > 0) || !std::isfinite(k.shininess)) continue;
    const double rho = glint::spot_radius(spot);
    // Truly within rho: the exact chord of the float inputs' directions at
    // most the exact chord(rho) of the double rho place() uses.
    const real D = distance(direction(k.h), direction(k.a));
    const real chord = 2 * std::sin(real(rho) / 2);
    if (!(D > 0) || D > chord) continue;
    ++inputs;
    const real limit = std::sqrt(real(glint::detail::spot_limits(spot).reach_chord2));
    const real share = limit - absolute;
    const auto need = [&](const std::vector<int>* signs) { return evaluate(k.a, k.h, share, signs); };
    const std::size_t operations = need(nullptr).operations;
    // Two greedy searches from random starts: the worse of them.
    for (int start = 0; start < 2; ++start) {
      const real w = worst_signs(operations, [&](const std::vector<int>& s) { return need(&s).need; }, rng);
      if (w > worst) worst = w, worst_chord = chord;
    }
  }
  REQUIRE(inputs == wanted);
  MESSAGE("place's corner test needs at most " << double(worst / kU) << "u of spot_absolute's "
                                               << double(absolute / kU) << "u (at a spot of chord "
                                               << double(worst_chord / kU) << "u)");
  CHECK(worst <= absolute);
  CHECK(worst > absolute / 4);
}

// place's "the foot of h falls between p and q" test, dot(cross(p, h), n) >=
// -spot_between (|n| + |h - p|), n = cross(p, q - p) as analyse() forms it,
// for h on or a hair inside the exact boundary: the great circle through P̂
// perpendicular to the arc, (P̂ x Ĥ).(P̂ x Q̂) = 0. What that uses of
// spot_between is need = -computed (p x h).n / computed (|n| + |h - p|);
// docs/margins.md §5 counts at most 9.2u. The q end is the mirror image.
namespace {

real between_need(glm::vec3 p_in, glm::vec3 q_in, glm::vec3 h_in, const std::vector<int>* signs,
                  std::size_t* operations) {
  Rounding r{signs};
  const R3 p = normalized(of(p_in), r), q = normalized(of(q_in), r), h = normalized(of(h_in), r);
  const R3 n = cross(p, minus(q, p, r), r);
  const real value = dot(cross(p, h, r), n, r);
  const real normal_length = r(std::sqrt(dot(n, n, r)));
  const R3 to = minus(h, p, r);
  const real d_p = r(std::sqrt(dot(to, to, r)));
  const real scale = r(normal_length + d_p);
  if (operations) *operations = r.next;
  return -value / scale;
}

R3 scaled(const R3& a, real s) { return {{a.v[0] * s, a.v[1] * s, a.v[2] * s}}; }
R3 plus(const R3& a, const R3& b) { return {{a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2]}}; }
R3 unit(const R3& a) { return scaled(a, 1 / std::sqrt(a.v[0] * a.v[0] + a.v[1] * a.v[1] + a.v[2] * a.v[2])); }
R3 cross_exact(const R3& a, const R3& b) {
  return {{a.v[1] * b.v[2] - a.v[2] * b.v[1], a.v[2] * b.v[0] - a.v[0] * b.v[2], a.v[0] * b.v[1] - a.v[1] * b.v[0]}};
}
real dot_exact(const R3& a, const R3& b) { return a.v[0] * b.v[0] + a.v[1] * b.v[1] + a.v[2] * b.v[2]; }
glm::vec3 to_float(const R3& a) { return {float(a.v[0]), float(a.v[1]), float(a.v[2])}; }

// A random direction; half of them near a diagonal, where normalize() can
// turn a vector most (docs/margins.md §3), then scaled by 2^-20..2^20.
glm::vec3 random_input(const R3& direction, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> exponent(-20, 20);
  return to_float(scaled(direction, std::ldexp(real(1), exponent(rng))));
}
R3 random_direction(std::mt19937_64& rng, bool diagonal) {
  std::normal_distribution<double> g(0.0, 1.0);
  if (diagonal) {
    R3 d{{rng() & 1 ? 1.0L : -1.0L, rng() & 1 ? 1.0L : -1.0L, rng() & 1 ? 1.0L : -1.0L}};
    for (real& x : d.v) x += real(0.01 * g(rng));
    return unit(d);
  }
  return unit(R3{{real(g(rng)), real(g(rng)), real(g(rng))}});
}

}  // namespace

TEST_CASE("place's between margin covers the worst rounding its proof allows (enclosure), and a quarter of it does not") {
  using namespace glint::test;
  const int wanted = glint::test::small_run() ? 300 : 1500;
  const real margin = real(glint::margins::spot_between);
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  real worst = -INFINITY, worst_arc = 0, worst_beta = 0;
  int inputs = 0;
  for (int i = 0; inputs < wanted && i < 100000; ++i) {
    // The arc p..q (1e-5 to 3 rad) and h at angle beta from p on the
    // boundary circle (up to 3.1 rad either way, half of them within 1 rad).
    const R3 P0 = random_direction(rng, uniform(rng) < 0.5);
    const glm::vec3 p_in = random_input(P0, rng);
    const R3 P = direction(p_in);
    const R3 side = unit(cross_exact(P, random_direction(rng, false)));
    const real theta = uniform(rng) < 0.5 ? real(0.5 + 2.6 * uniform(rng)) : real(std::pow(10.0, -5 + 4.7 * uniform(rng)));
    const glm::vec3 q_in = random_input(plus(scaled(P, std::cos(theta)), scaled(side, std::sin(theta))), rng);
    const R3 Q = direction(q_in);
    const R3 N = unit(cross_exact(P, Q)), tangent = unit(cross_exact(N, P));
    const real beta = (rng() & 1 ? 1 : -1) *
                      (uniform(rng) < 0.5 ? real(3.1 * uniform(rng)) : real(std::pow(10.0, -6 + 6 * uniform(rng))));
    const glm::vec3 h0 = random_input(plus(scaled(P, std::cos(beta)), scaled(N, std::sin(beta))), rng);
    // Of the float vectors a ulp or none from h0 per component, the one truly
    // between (exactly, for the floats' directions) and nearest the boundary.
    glm::vec3 h_in{};
    real nearest = INFINITY;
    for (int k = 0; k < 27; ++k) {
      glm::vec3 c = h0;
      for (int axis = 0, code = k; axis < 3; ++axis, code /= 3)
        if (code % 3) c[axis] = std::nextafter(c[axis], code % 3 == 1 ? INFINITY : -INFINITY);
      const real exact = dot_exact(direction(c), tangent);  // (P x H).(P x Q) / |P x Q|
      if (exact >= 0 && exact < nearest) nearest = exact, h_in = c;
    }
    if (!(nearest < INFINITY)) continue;
    ++inputs;
    std::size_t operations = 0;
    between_need(p_in, q_in, h_in, nullptr, &operations);
    for (int start = 0; start < 2; ++start) {
      const real w = worst_signs(
          operations, [&](const std::vector<int>& s) { return between_need(p_in, q_in, h_in, &s, nullptr); }, rng);
      if (w > worst) worst = w, worst_arc = theta, worst_beta = beta;
    }
  }
  REQUIRE(inputs == wanted);
  MESSAGE("place's between test needs at most " << double(worst / kU) << "u of spot_between's "
                                                << double(margin / kU) << "u (an arc of " << double(worst_arc)
                                                << " rad, h " << double(worst_beta) << " rad from its end)");
  CHECK(worst <= margin);
  CHECK(worst > margin / 4);
}

// place's great-circle test, |n.h| <= reach_sine |n| + tolerance, for h
// truly within rho of the arc's great circle with its foot between p and q
// (the rim just beyond h's exact distance). The limit is a sum of the
// margins' terms: spot_corner's and spot_edge's ((|h - p| + |h - q|) + |q -
// p|) spot_corner + |q - p| spot_edge, spot_normal's reach_sine (spot_normal
// + |q - p| spot_normal_per_length), and reach_sine |n|, which carries
// spot_relative. What the rounding uses of one group is its share
// (computed |n.h| - the rest of the computed limit) / its term: the
// comparison holds while the share is at most 1, and with the group cut to
// a quarter only while it is at most about 1/4. spot_corner's and
// spot_edge's must exceed 1/4 (docs/margins.md §5: the arithmetic, 7.16u
// |q - p| of spot_edge's 8u, is theirs alone). spot_normal's is only
// reported: at the rim the error of |n| it pays for appears on both sides
// and cancels, so no rounding needs it (docs/margins.md §7).
namespace {

struct ArcShares {
  real great_circle, normal;
};
ArcShares arc_shares(glm::vec3 p_in, glm::vec3 q_in, glm::vec3 h_in, real reach_sine, real reach_chord2,
                     const std::vector<int>* signs, std::size_t* operations) {
  using glint::margins::spot_corner, glint::margins::spot_edge, glint::margins::spot_normal,
      glint::margins::spot_normal_per_length;
  Rounding r{signs};
  const R3 p = normalized(of(p_in), r), q = normalized(of(q_in), r), h = normalized(of(h_in), r);
  const R3 to_p = minus(h, p, r), to_q = minus(h, q, r);
  const real p2 = dot(to_p, to_p, r), q2 = dot(to_q, to_q, r);
  const real d_p = r(std::sqrt(p2)), d_q = r(std::sqrt(q2));
  const R3 edge = minus(q, p, r);
  const R3 n = cross(p, edge, r);
  const real length = r(std::sqrt(dot(edge, edge, r)));
  const real normal_length = r(std::sqrt(dot(n, n, r)));
  const real corners = r(r(r(d_p + d_q) + length) * spot_corner), edges = r(length * spot_edge);
  const real normals = r(reach_sine * r(real(spot_normal) + r(length * spot_normal_per_length)));
  const real tolerance = r(r(corners + edges) + normals);
  const real limit = r(r(reach_sine * normal_length) + tolerance);
  const real value = std::fabs(dot(n, h, r));
  if (operations) *operations = r.next;
  // A corner the spot reaches by its own test makes the triangle crossing
  // whatever this test says; spot_corner's count relies on both failing
  // (docs/margins.md §5), so such a rounding is outside the domain.
  if (p2 <= reach_chord2 || q2 <= reach_chord2) return {-INFINITY, -INFINITY};
  return {(value - (limit - (corners + edges))) / (corners + edges), (value - (limit - normals)) / normals};
}

}  // namespace

TEST_CASE("place's great-circle margins cover the worst rounding their proof allows (enclosure), and a quarter of spot_corner and spot_edge does not") {
  using namespace glint::test;
  const int wanted = glint::test::small_run() ? 200 : 5000;
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  real worst_great_circle = -INFINITY, worst_normal = -INFINITY;
  int inputs = 0;
  for (int i = 0; inputs < wanted && i < 100000; ++i) {
    // An arc of 1e-5 to 2 rad (a quarter of them 1e-7 to 1e-5, a few u to a
    // few hundred: there the corners' tests leave spot_corner's count its
    // least computed chords, 9u), the foot of h on it, h 1e-8 to 1 rad off.
    const glm::vec3 p_in = random_input(random_direction(rng, uniform(rng) < 0.5), rng);
    const R3 P = direction(p_in);
    const R3 side = unit(cross_exact(P, random_direction(rng, false)));
    const real theta = real(uniform(rng) < 0.25 ? std::pow(10.0, -7 + 2 * uniform(rng)) : std::pow(10.0, -5 + 5.3 * uniform(rng)));
    const glm::vec3 q_in = random_input(plus(scaled(P, std::cos(theta)), scaled(side, std::sin(theta))), rng);
    const R3 Q = direction(q_in);
    const R3 N = unit(cross_exact(P, Q)), tangent = unit(cross_exact(N, P));
    const real along = theta * real(0.02 + 0.96 * uniform(rng));
    const R3 foot = plus(scaled(P, std::cos(along)), scaled(tangent, std::sin(along)));
    const real beta = (rng() & 1 ? 1 : -1) * real(std::pow(10.0, -8 + 8 * uniform(rng)));
    const glm::vec3 h_in = random_input(plus(scaled(foot, std::cos(beta)), scaled(N, std::sin(beta))), rng);
    const R3 H = direction(h_in);
    // Truly: the foot between P and Q, the distance to the great circle
    // asin |H.N|; the spot's rim at or just beyond it.
    if (dot_exact(H, tangent) < 0 || dot_exact(H, unit(cross_exact(Q, N))) < 0) continue;
    const real sine = std::fabs(dot_exact(H, N));
    const double distance = double(std::asin(sine));
    const float cutoff = 1.0f / 255.0f;
    const glint::Spot spot{margins::rounding::shininess_for_chord(2 * std::sin(distance / 2), cutoff), cutoff};
    if (!(spot.shininess > 0) || !std::isfinite(spot.shininess) || !(std::sin(glint::spot_radius(spot)) >= sine))
      continue;
    ++inputs;
    const glint::placement::SpotLimits limits = glint::detail::spot_limits(spot);
    const real reach_sine = limits.reach_sine, reach_chord2 = limits.reach_chord2;
    std::size_t operations = 0;
    arc_shares(p_in, q_in, h_in, reach_sine, reach_chord2, nullptr, &operations);
    for (int start = 0; start < 2; ++start) {
      worst_great_circle = std::max(worst_great_circle, worst_signs(operations, [&](const std::vector<int>& s) {
                                      return arc_shares(p_in, q_in, h_in, reach_sine, reach_chord2, &s, nullptr).great_circle;
                                    }, rng));
      worst_normal = std::max(worst_normal, worst_signs(operations, [&](const std::vector<int>& s) {
                                return arc_shares(p_in, q_in, h_in, reach_sine, reach_chord2, &s, nullptr).normal;
                              }, rng));
    }
  }
  REQUIRE(inputs == wanted);
  MESSAGE("place's great-circle test uses at most " << double(worst_great_circle)
                                                    << " of spot_corner's and spot_edge's terms and "
                                                    << double(worst_normal) << " of spot_normal's");
  CHECK(worst_great_circle <= 1);
  CHECK(worst_great_circle > 0.25);
  CHECK(worst_normal <= 1);
}
