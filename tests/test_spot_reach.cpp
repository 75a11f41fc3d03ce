// Teeth for NormalIndex::query_spot's search radius, spot_cap_reach
// (src/spot_limits.hpp; docs/index.md §2, "query_spot's reach"): every h
// that place() lights (any answer but `outside`, other than plain `inside`,
// which the triangle's region cap answers for) must lie within
// spot_cap_reach(limits, rho) of the centre of a cap of radius rho holding
// the directions of the triangle's float corners; and some must use more
// than a quarter of what spot_cap_reach adds to the error-free reach
// rho + 2 asin((reach_chord + 2 sin rho + spot_absolute) / 2), so that
// cutting its pad to a quarter is caught.
//
// Probes: triangles from a few ulps across (corners that are float
// neighbours, some picked for the most opposite length errors of
// normalize(), which is what the pad's absolute part pays) to 1.5 rad, two
// corners on the cap's edge at opposite ends of a diameter (the longest
// edge the cap allows), inputs scaled over many binades; spots from
// shininess 2 at cutoff 0.5 (about 0.8 rad) to 1e30 at 0.99 (none wider
// than a rounding). Along rays from the cap's centre, beyond each corner
// and at random, h is bisected to the last lit point, and that point's
// float neighbours are classified.
// The second test case checks the same pad's count under the rounding
// model, where each of its three terms can be shown to be needed.
// No main here: it comes from another translation unit.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "kernels/reference/reference.hpp"
#include "src/spot_limits.hpp"
#include "support/rounding_model.hpp"
#include "support/small_run.hpp"

namespace {

using glm::dvec3;
using glm::vec3;

double angle(const dvec3& a, const dvec3& b) { return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)); }
dvec3 direction(const vec3& v) { return glm::normalize(dvec3(v)); }

// v moved by steps[c] ulps in component c.
vec3 nudged(vec3 v, const int steps[3]) {
  for (int c = 0; c < 3; ++c)
    for (int s = 0; s < std::abs(steps[c]); ++s) v[c] = std::nextafter(v[c], steps[c] > 0 ? INFINITY : -INFINITY);
  return v;
}

// The k-th of the side^3 nudges by -side/2..side/2 ulps in each component.
void nudge_steps(int k, int side, int steps[3]) {
  for (int c = 0; c < 3; ++c, k /= side) steps[c] = k % side - side / 2;
}

// |normalize(v)| - 1, in double: the length error of the kernels' unit vector.
double length_error(const vec3& v) { return glm::length(dvec3(glint::reference::normalize(v).n)) - 1; }

}  // namespace

TEST_CASE("spot reach: every lit h lies within spot_cap_reach of its cap's centre, and the pad is tight") {
  const double sa = double(glint::margins::spot_absolute);
  constexpr double pi = 3.14159265358979323846;
  std::mt19937_64 rng(2028);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto random_unit = [&] {
    dvec3 v;
    do v = dvec3(2 * unit(rng) - 1, 2 * unit(rng) - 1, 2 * unit(rng) - 1);
    while (glm::length(v) > 1 || glm::length(v) < 0.1);
    return glm::normalize(v);
  };
  const char* small = std::getenv("GLINT_TEST_SMALL");  // the emulated AArch64 run
  const int triangles = small && *small && *small != '0' ? 400 : 1000;
  double most_used = 0;  // the largest share of the pad a lit h needed
  std::size_t lit_probes = 0;
  // (shininess, cutoff): from about a radian to a spot no wider than a rounding.
  const std::pair<float, float> spots[] = {{2.0f, 0.5f}, {8.0f, 1.0f / 255}, {64.0f, 1.0f / 255}, {512.0f, 1.0f / 255},
                                           {1e4f, 1.0f / 255}, {1e6f, 1.0f / 255}, {1e9f, 1.0f / 255}, {3e12f, 1.0f / 255},
                                           {1e30f, 0.99f}};
  for (const auto& [shininess, cutoff] : spots) {
    const glint::placement::SpotLimits limits = glint::detail::spot_limits(glint::Spot{shininess, cutoff});
    for (int t = 0; t < triangles; ++t) {
      const int kind = t % 5;
      dvec3 c = random_unit();
      double scale[3];
      for (double& s : scale) s = kind == 3 ? 1.0 : std::ldexp(1 + unit(rng), int(rng() % 61) - 30);
      vec3 raw[3];
      if (kind == 0) {  // a few ulps across
        for (int i = 0; i < 3; ++i) {
          int steps[3];
          nudge_steps(int(rng() % 729), 9, steps);
          raw[i] = nudged(vec3(c * scale[i]), steps);
        }
      } else if (kind == 4) {
        // Float neighbours whose computed edge is longest against the chord
        // between their directions: the one normalize() leaves shortest,
        // and of the rest the one farthest from it by that measure.
        const vec3 v(c * scale[0]);
        vec3 shortest = v;
        double least = 1;
        for (int k = 0; k < 729; ++k) {
          int steps[3];
          nudge_steps(k, 9, steps);
          const vec3 w = nudged(v, steps);
          const double e = length_error(w);
          if (e < least) least = e, shortest = w;
        }
        const glint::reference::Unit p = glint::reference::normalize(shortest);
        vec3 farthest = shortest;
        double most = -1;
        for (int k = 0; k < 729; ++k) {
          int steps[3];
          nudge_steps(k, 9, steps);
          const vec3 w = nudged(v, steps);
          const glint::reference::Unit q = glint::reference::normalize(w);
          const vec3 d = q.n - p.n;
          const double excess = double(std::sqrt(glint::reference::dot(d, d))) - glm::length(direction(q.n) - direction(p.n));
          if (excess > most) most = excess, farthest = w;
        }
        raw[0] = shortest;
        raw[1] = farthest;
        raw[2] = t / 5 % 2 ? shortest : farthest;
      } else {  // two corners at the ends of a diameter of the cap, the third inside
        const double radius = std::exp(std::log(1e-9) + unit(rng) * (std::log(kind == 2 ? 1.5 : 1e-3) - std::log(1e-9)));
        const dvec3 across = glm::normalize(glm::cross(c, random_unit()));
        const dvec3 along = glm::cross(c, across);
        const double inner = unit(rng) * radius;
        raw[0] = vec3((std::cos(radius) * c + std::sin(radius) * across) * scale[0]);
        raw[1] = vec3((std::cos(radius) * c - std::sin(radius) * across) * scale[1]);
        raw[2] = vec3((std::cos(inner) * c + std::sin(inner) * along) * scale[2]);
      }
      const glint::reference::SphericalTriangle tri = glint::reference::analyse(raw[0], raw[1], raw[2]);
      if (!tri.valid) continue;
      const vec3 corner[3] = {tri.a, tri.b, tri.c};
      const dvec3 corner_dir[3] = {direction(tri.a), direction(tri.b), direction(tri.c)};
      if (kind == 0) c = glm::normalize(corner_dir[0] + corner_dir[1] + corner_dir[2]);
      if (kind == 4) c = glm::normalize(corner_dir[0] + corner_dir[1]);
      // The cap (c, rho) through the farthest corner.
      double rho = 0;
      for (const dvec3& d : corner_dir) rho = std::max(rho, angle(c, d));
      // What the reach rests on: the triangle's inside test accepts its own
      // corners, so the region cap holds them.
      const auto inside = [&](const vec3& h) {
        return tri.degenerate ? glint::reference::cone_accepts(tri, h) : glint::reference::exact_accepts(tri, h);
      };
      for (const vec3& p : corner) REQUIRE(inside(p));
      const double reach = glint::detail::spot_cap_reach(limits, rho);
      const double bare = rho + 2 * std::asin(std::min(1.0, (double(limits.reach_chord) + 2 * std::sin(std::min(rho, pi / 2)) + sa) / 2));
      if (!(reach < pi)) continue;  // (the whole sphere)
      const dvec3 e1 = glm::normalize(glm::cross(c, std::fabs(c.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0)));
      const dvec3 e2 = glm::cross(c, e1);
      const auto lit = [&](const vec3& h) {
        const glint::Placement p = glint::reference::place_one(tri, glint::reference::normalize(h), limits);
        return p != glint::Placement::outside && p != glint::Placement::inside;
      };
      for (int ray = 0; ray < 6; ++ray) {
        dvec3 out;  // the ray's direction at c
        if (ray < 3) {  // beyond a corner
          out = corner_dir[ray] - glm::dot(corner_dir[ray], c) * c;
          if (glm::length(out) < 1e-13) out = e1;
          out = glm::normalize(out - glm::dot(out, c) * c);
        } else {
          const double a = 2 * pi * unit(rng);
          out = std::cos(a) * e1 + std::sin(a) * e2;
        }
        const auto at = [&](double theta) { return vec3(std::cos(theta) * c + std::sin(theta) * out); };
        double lo = 0, hi = reach + 1e-5;
        if (!lit(at(lo))) continue;
        if (lit(at(hi))) {  // lit past the reach
          CAPTURE(shininess);
          CAPTURE(t);
          CAPTURE(rho);
          CHECK(!lit(at(hi)));
          continue;
        }
        for (int step = 0; step < 60; ++step) (lit(at((lo + hi) / 2)) ? lo : hi) = (lo + hi) / 2;
        const vec3 edge = at(lo);
        const int side = kind == 4 ? 7 : 5;  // (the pad's absolute part is used at short edges)
        for (int k = 0; k < side * side * side; ++k) {
          int steps[3];
          nudge_steps(k, side, steps);
          // (scaled by a factor that is not a power of 2, which normalize()
          // would undo exactly: the product rounds, a neighbour of its own)
          const vec3 h = nudged(edge, steps) * float(std::ldexp(1 + unit(rng), int(rng() % 41) - 20));
          if (!lit(h)) continue;
          ++lit_probes;
          const double from_centre = angle(direction(glint::reference::normalize(h).n), c);
          if (!(from_centre <= reach)) {  // (one CHECK per probe costs more than the probe)
            CAPTURE(shininess);
            CAPTURE(t);
            CAPTURE(rho);
            CAPTURE(from_centre - reach);
            CHECK(from_centre <= reach);
          }
          most_used = std::max(most_used, (from_centre - bare) / (reach - bare));
        }
      }
    }
  }
  MESSAGE("lit probes " << lit_probes << ", the largest share of the pad used " << most_used);
  CHECK(lit_probes > 100000);
  // Above a quarter, so a pad cut to a quarter fails the check above. (Over
  // eight other seeds the share was 0.28-0.39, small runs included: real
  // roundings reach the absolute part's bound only partly.)
  CHECK(most_used > 0.26);
}

// The same reach under the per-operation rounding model of the enclosure
// tests (support/rounding_model.hpp; docs/margins.md §7, "Enclosures"):
// place()'s "near" chain re-evaluated in long double from float h, p, q,
// every rounding +u or -u, the signs chosen to use the most of the pad. The
// chain: h, p, q normalize()d; d_p = sqrt(dot(h - p, h - p)); |q - p| the
// same way (analyse()); the limit (reach_chord + |q - p|) + spot_absolute.
// What an h on that limit uses of the pad is need = |dir(h) - dir(p)| + (limit
// - d_p) - (reach_chord + |dir(q) - dir(p)| + spot_absolute): the true chord
// it would have once moved out to d_p = limit, less the bare chord. For
// the cap centred between dir(p) and dir(q), |dir(q) - dir(p)| is its 2 sin
// rho, and the pad in chord is spot_cap_reach's: (reach_chord +
// spot_absolute) kNearRelative + 2 sin rho kEdgeRelative + kNearAbsolute.
// Its three terms dominate in turn: a spot of about a radian, edges up to
// the cap's diameter, edges a few ulps long; each must be used beyond a
// quarter (so that cutting any one to a quarter is caught), none beyond the
// whole.
namespace {

using namespace glint::test::rounding_model;

struct NearChain {
  real need, pad;
  std::size_t operations;
};

NearChain near_chain(vec3 h_in, vec3 p_in, vec3 q_in, float reach_chord, const std::vector<int>* signs) {
  Rounding r{signs};
  const R3 h = normalized(of(h_in), r), p = normalized(of(p_in), r), q = normalized(of(q_in), r);
  const R3 to = minus(h, p, r), edge = minus(q, p, r);
  const real d_p = r(std::sqrt(dot(to, to, r)));
  const real length = r(std::sqrt(dot(edge, edge, r)));
  const real spot_absolute = real(glint::margins::spot_absolute);
  const real limit = r(r(real(reach_chord) + length) + spot_absolute);
  const auto direction_of = [](const R3& v) {
    const real n = std::sqrt(v.v[0] * v.v[0] + v.v[1] * v.v[1] + v.v[2] * v.v[2]);
    return R3{{v.v[0] / n, v.v[1] / n, v.v[2] / n}};
  };
  const auto distance = [](const R3& a, const R3& b) {
    real s = 0;
    for (int c = 0; c < 3; ++c) s += (a.v[c] - b.v[c]) * (a.v[c] - b.v[c]);
    return std::sqrt(s);
  };
  const R3 dh = direction_of(h), dp = direction_of(p), dq = direction_of(q);
  const real diameter = distance(dq, dp);
  const real bare = real(reach_chord) + diameter + spot_absolute;
  const real pad = (real(reach_chord) + spot_absolute) * real(glint::detail::kNearRelative) +
                   diameter * real(glint::detail::kEdgeRelative) + real(glint::detail::kNearAbsolute);
  return {distance(dh, dp) + (limit - d_p) - bare, pad, r.next};
}

}  // namespace

TEST_CASE("spot reach: the near chain's worst rounding stays within spot_cap_reach's pad, and each of its terms is needed") {
  std::mt19937_64 rng(2029);
  std::normal_distribution<double> normal;
  const int cases = glint::test::small_run() ? 15 : 200;
  const auto random_unit = [&] { return glm::normalize(dvec3(normal(rng), normal(rng), normal(rng))); };
  // The largest share of the pad used, and of each term when it dominates.
  double worst = 0, worst_spot = 0, worst_edge = 0, worst_short = 0;
  for (const float shininess : {8.0f, 1e4f, 3e12f}) {
    const float reach_chord = glint::detail::spot_limits(glint::Spot{shininess}).reach_chord;
    for (const double edge_angle : {0.0, 1e-6, 1e-3, 0.1, 1.0, 2.0, 3.0}) {
      for (int i = 0; i < cases; ++i) {
        const dvec3 p = random_unit();
        const dvec3 across = glm::normalize(glm::cross(p, random_unit()));
        const vec3 p_in(p);
        vec3 q_in;
        if (edge_angle == 0) {  // a few ulps away
          int steps[3];
          nudge_steps(int(rng() % 343), 7, steps);
          q_in = nudged(p_in, steps);
        } else {
          q_in = vec3(std::cos(edge_angle) * p + std::sin(edge_angle) * across);
        }
        // h out from p at the bare chord, in a random direction.
        const double chord = double(reach_chord) + glm::length(direction(q_in) - direction(p_in)) +
                             double(glint::margins::spot_absolute);
        if (chord >= 2) continue;
        const dvec3 away = glm::normalize(glm::cross(p, random_unit()));
        const double angle_out = 2 * std::asin(chord / 2);
        const vec3 h_in(std::cos(angle_out) * p + std::sin(angle_out) * away);
        const std::size_t operations = near_chain(h_in, p_in, q_in, reach_chord, nullptr).operations;
        const auto share = [&](const std::vector<int>& s) {
          const NearChain c = near_chain(h_in, p_in, q_in, reach_chord, &s);
          return c.need / c.pad;
        };
        const double w = double(worst_signs(operations, share, rng));
        if (!(w <= 1)) {
          CAPTURE(shininess);
          CAPTURE(edge_angle);
          CAPTURE(i);
          CHECK(w <= 1);
        }
        worst = std::max(worst, w);
        if (shininess == 8.0f && edge_angle == 0) worst_spot = std::max(worst_spot, w);
        if (shininess == 3e12f && edge_angle >= 2) worst_edge = std::max(worst_edge, w);
        if (shininess == 3e12f && edge_angle == 0) worst_short = std::max(worst_short, w);
      }
    }
  }
  MESSAGE("the largest share of the pad used " << worst << "; a spot of a radian and short edges " << worst_spot
                                               << ", long edges " << worst_edge << ", short edges " << worst_short);
  CHECK(worst_spot > 0.3);
  CHECK(worst_edge > 0.3);
  CHECK(worst_short > 0.3);
}
