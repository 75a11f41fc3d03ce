// Starts built from the worst roundings of normalize() (docs/margins.md §1)
// for the checks whose margin covers the normalization of two inputs compared
// as a chord: cone (h against the farthest corner) and spot_corner (h against
// a corner). normalize() of a float vector depends only on its exact
// direction (the pre-scale makes it scale-free), so the roundings to choose
// from are those of the float directions next to the wanted one: every float
// vector of a box of ulps around it is tried and the one that pushes the
// compared chord furthest is kept (the corner inwards, h outwards), h exactly
// where the exact side allows it (on the farthest corner's rim, the spot's rim
// tuned to the pair). Triangles and spots go down to a few u, where the
// disagreement of the two lengths (a rounding across the chord) counts too,
// and for the cone below a u (cone_cells: the cells of normalize()).
// mesh_cluster's, spot_between's and spot_arc's starts (at the end) likewise
// choose their inputs' roundings.
// margin_search.hpp draws on these in those checks' branches only.
#pragma once

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "generators.hpp"
#include "glint/glint.hpp"
#include "margin_case.hpp"
#include "margin_checks.hpp"

namespace glint::test::margins::rounding {

using glm::dvec3;

inline float ulps_from(float x, int steps) {
  for (int i = 0, n = std::abs(steps); i < n; ++i) x = std::nextafter(x, steps > 0 ? INFINITY : -INFINITY);
  return x;
}

// Replaces the vector `which` (0..3: a, b, c, h) of k by the float vector of
// the box of `radius` ulps around it that maximises score(k) (nullopt: out of
// the domain); keeps k if none scores.
template <class Score>
std::optional<double> best_in_box(Case& k, int which, int radius, Score score) {
  glm::vec3* v[4] = {&k.a, &k.b, &k.c, &k.h};
  const glm::vec3 centre = *v[which];
  std::optional<double> best;
  glm::vec3 kept = centre;
  for (int dx = -radius; dx <= radius; ++dx)
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dz = -radius; dz <= radius; ++dz) {
        *v[which] = {ulps_from(centre.x, dx), ulps_from(centre.y, dy), ulps_from(centre.z, dz)};
        const auto s = score(k);
        if (s && (!best || *s > *best)) best = s, kept = *v[which];
      }
  *v[which] = kept;
  return best;
}

inline glm::vec3 at(std::mt19937_64& rng, dvec3 unit) {
  return test::detail::to_f(unit * log_uniform(rng, 0.5, 2.0));
}

// Replaces the vector `which` of k by the best float vector of the boxes of
// `radius` ulps about its direction at `scales` random scales (each rounds
// the direction afresh), by score(k); keeps k's if none scores.
template <class Score>
void best_at_scales(std::mt19937_64& rng, Case& k, int which, int scales, int radius, Score score) {
  glm::vec3* v[4] = {&k.a, &k.b, &k.c, &k.h};
  const dvec3 d = test::detail::unit_d(*v[which]);
  std::optional<double> best;
  glm::vec3 chosen = *v[which];
  for (int scale = 0; scale < scales; ++scale) {
    *v[which] = at(rng, d);
    const auto s = best_in_box(k, which, radius, score);
    if (s && (!best || *s > *best)) best = s, chosen = *v[which];
  }
  *v[which] = chosen;
}

// cone: a triangle of chord 1e-8..1e-4 about its axis whose corner a is the
// farthest; the corners the float directions of their boxes whose computed
// chord to the kernel's axis falls shortest of the exact one (that shrinks
// the limit: the case a cut margin misses) or, half the time, longest (the
// share of the margin the rounding uses, h then on a), then h the float
// direction of a's box, truly inside, that reads farthest beyond it.
inline Case cone(std::mt19937_64& rng, int force = -1, double smallest = 1e-8, double largest = 1e-4) {
  Case k;
  const dvec3 A = random_unit_d(rng);
  dvec3 e1, e2;
  test::detail::frame(A, e1, e2);
  const double phi = uniform(rng, 0, 2 * test::detail::pi);
  const dvec3 out = std::cos(phi) * e1 + std::sin(phi) * e2;  // from the axis towards A
  const double D = log_uniform(rng, smallest, largest);
  const dvec3 X0 = glm::normalize(A - D * out);
  const dvec3 side = glm::normalize(glm::cross(X0, out));
  const double r = D * uniform(rng, 0.5, 0.9), s = std::sqrt(0.75), w = uniform(rng, -0.3, 0.3);
  k.a = at(rng, A);
  k.b = at(rng, glm::normalize(X0 + r * ((-0.5 + w) * out + s * side)));
  k.c = at(rng, glm::normalize(X0 + r * ((-0.5 - w) * out - s * side)));
  k.h = k.a;
  const auto limit_excess = [](const Case& x) -> std::optional<double> {
    const reference::ConeCap cap = reference::cone_cap(reference::analyse(x.a, x.b, x.c));
    if (!std::isfinite(cap.limit2)) return std::nullopt;
    const truth::V axis = truth::unit(truth::of(cap.axis));
    const truth::real farthest = std::max({truth::length(truth::direction(x.a) - axis),
                                           truth::length(truth::direction(x.b) - axis),
                                           truth::length(truth::direction(x.c) - axis)});
    return -double(std::sqrt(truth::real(cap.limit2)) - farthest);
  };
  const bool pull_in = force >= 0 ? force == 1 : uniform01(rng) < 0.5;
  const auto aim = [&](const Case& x) {
    const auto e = limit_excess(x);
    return e && !pull_in ? std::optional<double>(-*e) : e;
  };
  // a, then b and c (they move the axis's length), then a again.
  for (int which : {0, 1, 2, 0}) best_in_box(k, which, 3, aim);
  k.h = k.a;
  best_in_box(k, 3, 6, [](const Case& x) { return closeness(Check::cone, x); });
  return k;
}

// One of the corners or h, re-rounded: the float vector of its direction
// (half the time first pulled a random part of the way towards the kernel's
// axis, which shrinks the cap) at another scale, a direction within a
// rounding of it (a few tenths of u, in any cell of cone_cells below). Half
// the cone's climbing moves (margin_search.hpp) are these: an ulp step turns
// a vector by half a u or more, as much as a cap of a few u.
inline void reround_one(std::mt19937_64& rng, Case& k) {
  glm::vec3* vectors[4] = {&k.a, &k.b, &k.c, &k.h};
  glm::vec3& v = *vectors[uniform_int(rng, 4)];
  dvec3 d = test::detail::unit_d(v);
  if (uniform01(rng) < 0.5) {
    const glm::vec3 axis = reference::cone_cap(reference::analyse(k.a, k.b, k.c)).axis;
    if (axis != glm::vec3(0.0f)) d = glm::normalize(d + uniform01(rng) * (test::detail::unit_d(axis) - d));
  }
  v = test::detail::to_f(d * log_uniform(rng, 0.5, 2.0));
}

// cone, across the cells of normalize(): its result depends only on the
// floats s = v / max |v_i| (the largest exactly ±1), so the directions near a
// given one fall into cells, one per pair of the other two floats, each
// normalized alike, and a neighbouring cell's result can be a few u longer
// or shorter (docs/margins.md §3: the disagreement of two lengths across a
// chord). Of 300 directions whose components are alike in size (the squared
// length then sums three rounded terms of one size), the one whose 3x3 cells'
// results spread most in length; of its cells, every triangle of three cells' grid vectors s and
// every other cell's s as h: the highest closeness. On such a cap (below a u)
// h's and the axis's lengths cross the chord; the climb (re-rounding as
// above) then shrinks the cap around h.
inline Case cone_cells(std::mt19937_64& rng) {
  glm::vec3 cells[9];
  double widest = -1;
  for (int candidate = 0; candidate < 300; ++candidate) {
    dvec3 D;
    for (int i = 0; i < 3; ++i) D[i] = (uniform01(rng) < 0.5 ? -1 : 1) * uniform(rng, 0.7, 1.0);
    int m = 0;
    for (int i = 1; i < 3; ++i)
      if (std::fabs(D[i]) > std::fabs(D[m])) m = i;
    glm::vec3 centre, around[9];
    for (int i = 0; i < 3; ++i) centre[i] = float(D[i] / std::fabs(D[m]));
    truth::real shortest = INFINITY, longest = -INFINITY;
    for (int i = 0; i < 9; ++i) {
      around[i] = centre;
      around[i][(m + 1) % 3] = ulps_from(centre[(m + 1) % 3], i % 3 - 1);
      around[i][(m + 2) % 3] = ulps_from(centre[(m + 2) % 3], i / 3 - 1);
      const truth::real length = truth::length(truth::of(reference::normalize(around[i]).n));
      shortest = std::min(shortest, length), longest = std::max(longest, length);
    }
    if (double(longest - shortest) > widest) {
      widest = double(longest - shortest);
      std::copy(around, around + 9, cells);
    }
  }
  Case best{cells[0], cells[1], cells[2], cells[0]};
  std::optional<double> value;
  for (int a = 0; a < 9; ++a)
    for (int b = a + 1; b < 9; ++b)
      for (int c = b + 1; c < 9; ++c)
        for (int h = 0; h < 9; ++h) {
          if (h == a || h == b || h == c) continue;
          const Case k{cells[a], cells[b], cells[c], cells[h]};
          const auto v = closeness(Check::cone, k);
          if (v && (!value || *v > *value)) best = k, value = v;
        }
  return best;
}

// The shininess (for the given cutoff) whose spot chord is the least float
// step at or above D (the spot's rim just beyond |ĥ - â|).
inline float shininess_for_chord(double D, float cutoff) {
  const double rho = 2 * std::asin(D / 2);
  const double cosine = std::cos(rho);
  float n = cosine < 1 ? float(std::log(double(cutoff)) / std::log(cosine) * (1 + 1e-5))
                       : float(std::log(1 / double(cutoff)) * 2 / (rho * rho) * (1 + 1e-5));
  // A chord below ~1e-19 needs a shininess past float's range: returned as
  // it is (infinite), which every caller skips as an invalid Spot.
  if (!std::isfinite(n) || !(n > 0.0f)) return n;
  const auto chord = [&](float x) { return 2.0 * std::sin(glint::spot_radius({x, cutoff}) / 2.0); };
  for (int i = 0; i < 1024 && chord(n) < D; ++i) n = std::nextafter(n, 0.0f);
  return n;
}

// spot_corner: h at 1e-8..1 rad from the corner a (from a few u, where the
// lengths' disagreement counts, up); a and h each the float direction of its
// box whose rounding lengthens the kernel's chord most, then the spot's rim
// just beyond their exact chord.
inline Case spot_corner(std::mt19937_64& rng) {
  Case k;
  const dvec3 A = random_unit_d(rng);
  dvec3 e1, e2;
  test::detail::frame(A, e1, e2);
  const double phi = uniform(rng, 0, 2 * test::detail::pi);
  const dvec3 towards = std::cos(phi) * e1 + std::sin(phi) * e2;
  const double angle = uniform01(rng) < 0.5 ? log_uniform(rng, 1e-8, 1e-6) : log_uniform(rng, 1e-6, 1.0);
  k.cutoff = uniform01(rng) < 0.5 ? 1.0f / 255.0f : float(log_uniform(rng, 1e-4, 0.5));
  k.a = at(rng, A);
  k.b = test::detail::to_f(glm::normalize(A + 0.1 * e1));
  k.c = test::detail::to_f(glm::normalize(A + 0.1 * e2));
  k.h = at(rng, std::cos(angle) * A + std::sin(angle) * towards);
  // What the rounding adds to the chord (the kernel's, as place_one computes
  // it, against the exact one), for a and then h; the rim is tuned after.
  const auto excess = [](const Case& x) -> std::optional<double> {
    const reference::Unit h = reference::normalize(x.h), a = reference::normalize(x.a);
    const glm::vec3 d = h.n - a.n;
    return double(std::sqrt(truth::real(reference::dot(d, d))) -
                  truth::length(truth::direction(x.h) - truth::direction(x.a)));
  };
  const int radius = angle < 1e-6 ? 8 : 3;  // the lengths' disagreement: the wider, the rarer extremes
  best_in_box(k, 0, radius, excess);
  best_in_box(k, 3, radius, excess);
  const double D = double(truth::length(truth::direction(k.h) - truth::direction(k.a)));
  if (!(D > 0)) return k;  // the same direction: out of the domain, the next attempt
  k.shininess = shininess_for_chord(D, k.cutoff);
  return k;
}

// mesh_cluster: docs/margins.md §6's count is largest where theta, rho and
// sigma are all small (cos g near 1): a cone of 1e-4..0.3 rad whose cos is
// a float, a spot of 1e-3..0.3 rad whose cos is a hair above one (the
// pair's rounding costs nothing, the spot's rounding up lifts cos g by an
// ulp), a turn of 1e-4..0.1. The axis is the float vector of its box whose length
// falls shortest (within u of unit, as Mesh stores it); w, at about g from
// the axis, the float vector of the boxes about eight lengths whose computed
// axis . h_f falls furthest below the exact cosine; then the stored pair the neighbour of its
// rounding, and the turn the float that puts the rim at w, that the check
// finds closest to a miss.
inline Case cluster(std::mt19937_64& rng) {
  using truth::real;
  Case k;
  k.cutoff = uniform01(rng) < 0.5 ? 1.0f / 255.0f : float(log_uniform(rng, 1e-4, 0.5));
  // cos rho a hair above a float, so that its rounding up lifts cos g by
  // nearly an ulp (cos rho = cutoff^(1/n)).
  const float below = std::nextafter(glint::detail::round_up(std::cos(log_uniform(rng, 1e-3, 0.3))), 0.0f);
  k.shininess = float(std::log(double(k.cutoff)) / std::log(double(below) + 0x1p-30));
  // cos theta on a float, so that its rounding down costs nothing.
  const double theta = std::acos(double(glint::detail::round_down(std::cos(log_uniform(rng, 1e-4, 0.3)))));
  k.b = {glint::detail::round_down(std::cos(theta)), glint::detail::round_up(std::sin(theta)),
         float(log_uniform(rng, 1e-4, 0.1))};
  const auto cosines = mesh::cluster_cosines(k);
  if (!cosines) return k;  // out of the domain: the next attempt
  k.a = test::detail::to_f(random_unit_d(rng));
  best_in_box(k, 0, 1, [](const Case& x) -> std::optional<double> {
    const real shortfall = 1 - truth::length(truth::of(x.a));
    return std::fabs(shortfall) <= real(glint::margins::u) ? std::optional<double>(double(shortfall)) : std::nullopt;
  });
  const truth::V axis = truth::direction(k.a);
  const dvec3 X(double(axis.x), double(axis.y), double(axis.z));
  dvec3 e1, e2;
  test::detail::frame(X, e1, e2);
  const double phi = uniform(rng, 0, 2 * test::detail::pi), g = double(std::acos(cosines->exact));
  const dvec3 W = std::cos(g) * X + std::sin(g) * (std::cos(phi) * e1 + std::sin(phi) * e2);
  // The kernel's axis . h_f against the exact cosine (the cluster test's):
  // the best of the boxes about eight lengths of w (each rounds |w| afresh).
  const auto cosine = [](const Case& x) { return truth::dot(truth::direction(x.a), truth::direction(x.h)); };
  const auto shortfall = [&](const Case& x) -> std::optional<double> {
    const float dot_w = reference::dot(x.h, x.h);
    const glm::vec3 h = x.h * (1.0f / std::sqrt(dot_w));
    return double(cosine(x) - real(reference::dot(x.a, h)));
  };
  std::optional<double> deepest;
  glm::vec3 chosen{};
  for (int i = 0; i < 8; ++i) {
    Case x = k;
    x.h = test::detail::to_f(W * uniform(rng, 0.05, 2.0));
    const auto d = best_in_box(x, 3, 2, shortfall);
    if (d && (!deepest || *d > *deepest)) deepest = d, chosen = x.h;
  }
  k.h = chosen;
  // The rim tuned to w by the turn: the least float sigma whose g reaches w's
  // exact angle (its float steps move g by far less than u). Each stored
  // pair of the box about the first (its ulps move theta far more) gets its
  // own turn; the one the check finds closest to a miss is kept.
  const real angle = std::acos(cosine(k)), rho = glint::spot_radius({k.shininess, k.cutoff});
  const auto tuned = [&](Case x) -> std::optional<Case> {
    const real theta_star = std::min(std::acos(real(x.b.x)), std::asin(real(x.b.y)));
    const real rest = angle - theta_star - rho;
    if (!(rest > 0 && rest < 0.5)) return std::nullopt;
    const auto reaches = [&](float t) { return theta_star + rho + std::asin(real(t)) >= angle; };
    float t = float(std::sin(rest));
    for (int i = 0; i < 64 && !reaches(t); ++i) t = std::nextafter(t, 1.0f);
    for (int i = 0; i < 64 && reaches(std::nextafter(t, 0.0f)); ++i) t = std::nextafter(t, 0.0f);
    x.b.z = t;
    return x;
  };
  const Case centre = k;
  std::optional<double> best;
  for (int dc = -2; dc <= 2; ++dc)
    for (int ds = -2; ds <= 2; ++ds) {
      Case x = centre;
      x.b.x = ulps_from(x.b.x, dc), x.b.y = ulps_from(x.b.y, ds);
      const auto y = tuned(x);
      const auto c = y ? closeness(Check::mesh_cluster, *y) : std::nullopt;
      if (c && (!best || *c > *best)) best = c, k = *y;
    }
  return k;
}

// spot_between: docs/margins.md §5 counts the error of (p x h).n at the p end
// of the arc, for h on the exact boundary H = cos(phi) P + sin(phi) N (the
// great circle through P perpendicular to the arc; P, Q, N, T the exact
// directions, the normal and the tangent at P towards Q), as the turns of p
// (weighted by sin(theta) cos(phi) T + cos(theta) sin(phi) N), of q across the
// arc (sin(phi)) and of h along it (sin(theta)), plus the arithmetic of
// n = p x (q - p) and of the products. A start (spot_between below) takes an
// arc of 1e-3..2.2 rad and h at phi 1e-6..1e-3 or 0.05..1.4 rad (either
// side); p the float vector of 48 boxes about a direction (at random scales)
// whose normalization turns most, the arc oriented so that p's turn lies along its weight; q (for
// the far phi) the float vector of its boxes whose turn and n's arithmetic
// push (p x H).n furthest below 0; then, of ~10,000 floats next to boundary
// points about phi, truly past it, the eight whose computed value on edge ab
// is lowest, and of those the one the check finds closest to a miss; the
// spot's rim just beyond phi.
inline truth::V between_boundary(const Case& k, truth::real phi) {
  const truth::V P = truth::direction(k.a), N = truth::unit(truth::cross(P, truth::direction(k.b)));
  return std::cos(phi) * P + std::sin(phi) * N;
}
// h's angle from p along the exact boundary (0 at p, the sign of N).
inline truth::real between_angle(const Case& k) {
  const truth::V P = truth::direction(k.a), N = truth::unit(truth::cross(P, truth::direction(k.b)));
  const truth::V H = truth::direction(k.h);
  return std::atan2(truth::dot(H, N), truth::dot(H, P));
}
// h re-placed at the boundary point at phi: the best of `tries` float
// roundings of it at random scales and (all, or one at random) their
// neighbours a ulp away, truly between (closeness's domain), by the check's
// closeness; keeps k.h if none. One random candidate is a climbing move of
// spot_between (margin_search.hpp), after a ulp step of p or q half the time.
inline std::optional<double> reseat_between(std::mt19937_64& rng, Case& k, truth::real phi, int tries, bool box) {
  const truth::V H = between_boundary(k, phi);
  std::optional<double> best;
  glm::vec3 kept = k.h;
  for (int i = 0; i < tries; ++i) {
    const truth::real scale = log_uniform(rng, 0.5, 2.0);
    const glm::vec3 h0(float(H.x * scale), float(H.y * scale), float(H.z * scale));
    for (int code = box ? 0 : int(uniform_int(rng, 27)), last = box ? 26 : code; code <= last; ++code) {
      glm::vec3 h = h0;
      for (int axis = 0, c = code; axis < 3; ++axis, c /= 3) h[axis] = ulps_from(h0[axis], c % 3 - 1);
      k.h = h;
      const auto v = closeness(Check::spot_between, k);
      if (v && (!best || *v > *best)) best = v, kept = h;
    }
  }
  k.h = kept;
  return best;
}
// The check's value on edge ab alone, its exact side (h truly past p's
// boundary) taken as given: what the start ranks h's candidates by.
inline double between_at_p(const reference::SphericalTriangle& t, const glm::vec3& h_in) {
  const glm::vec3 h = reference::normalize(h_in).n, to_p = h - t.a;
  const float d_p = std::sqrt(reference::dot(to_p, to_p));
  const float normal_length = std::sqrt(reference::dot(t.normal_ab, t.normal_ab));
  return -double(reference::dot(reference::cross(t.a, h), t.normal_ab)) / double(normal_length + d_p);
}
inline Case spot_between(std::mt19937_64& rng) {
  using truth::real;
  Case k;
  k.cutoff = uniform01(rng) < 0.5 ? 1.0f / 255.0f : float(log_uniform(rng, 1e-4, 0.5));
  const bool near = uniform01(rng) < 0.5;
  const double theta = log_uniform(rng, 1e-3, 2.2);
  const double phi = (uniform01(rng) < 0.5 ? -1 : 1) * (near ? log_uniform(rng, 1e-6, 1e-3) : uniform(rng, 0.05, 1.4));
  // p: of boxes about a direction (half the time with components alike in
  // size, where normalize() turns most) at several scales, the float vector
  // whose normalization turns furthest.
  dvec3 D = random_unit_d(rng);
  if (uniform01(rng) < 0.5) {
    for (int i = 0; i < 3; ++i) D[i] = (uniform01(rng) < 0.5 ? -1 : 1) * uniform(rng, 0.7, 1.0);
    D = glm::normalize(D);
  }
  const auto turn_of = [](const glm::vec3& v) {
    const truth::V V = truth::direction(v), n = truth::of(reference::normalize(v).n);
    return n - truth::dot(n, V) * V;
  };
  std::optional<double> widest;
  glm::vec3 turned{};
  for (int scale = 0; scale < 48; ++scale) {
    Case x;
    x.a = at(rng, D);
    best_in_box(x, 0, 3, [&](const Case& y) { return std::optional<double>(double(truth::length(turn_of(y.a)))); });
    const double w = double(truth::length(turn_of(x.a)));
    if (!widest || w > *widest) widest = w, turned = x.a;
  }
  k.a = turned;
  // The arc oriented so that p's turn tau lies along the weight of p's turn in
  // the count, sin(theta) cos(phi) T + cos(theta) sin(phi) N: the computed
  // value then falls by that much.
  const dvec3 P = test::detail::unit_d(k.a);
  const truth::V tau_l = turn_of(k.a);
  dvec3 tau(double(tau_l.x), double(tau_l.y), double(tau_l.z));
  tau = glm::normalize(tau - glm::dot(tau, P) * P);
  const dvec3 sigma = glm::cross(P, tau);
  const double psi = std::atan2(std::cos(theta) * std::sin(phi), std::sin(theta) * std::cos(phi));
  const dvec3 T = std::cos(psi) * tau - std::sin(psi) * sigma, N = glm::cross(P, T);
  k.b = at(rng, std::cos(theta) * P + std::sin(theta) * T);
  k.c = at(rng, glm::normalize(std::cos(theta / 2) * P + std::sin(theta / 2) * T - (phi > 0 ? 0.4 : -0.4) * theta * N));
  // q (its turn across the arc counts sin(phi)): what its rounding and n's
  // arithmetic do to (p x H).n over the computed |n| + |H - p| (H exact on
  // the boundary: its own rounding comes after), the best of its boxes.
  const auto lowered = [phi](const Case& x) -> std::optional<double> {
    const reference::SphericalTriangle t = reference::analyse(x.a, x.b, x.c);
    if (!t.valid || t.degenerate) return std::nullopt;
    const truth::V H = between_boundary(x, phi), p = truth::of(t.a), n = truth::of(t.normal_ab);
    return -double(truth::dot(truth::cross(p, H), n) / (truth::length(n) + truth::length(H - p)));
  };
  if (!near) best_at_scales(rng, k, 1, 8, 3, lowered);
  const real rim = std::min(1.5, std::fabs(phi) * (1 + 1e-3) + 1e-5);
  k.shininess = shininess_for_chord(double(2 * std::sin(rim / 2)), k.cutoff);
  // h: of the floats next to boundary points about phi at random scales, the
  // few that rank best on edge ab, then the check's own choice.
  const reference::SphericalTriangle t = reference::analyse(k.a, k.b, k.c);
  const truth::V P_ = truth::direction(k.a), Q_ = truth::direction(k.b);
  const truth::V n_exact = truth::cross(P_, Q_);
  std::vector<std::pair<double, glm::vec3>> ranked;
  for (int i = 0; i < 400; ++i) {
    const real at_phi = near ? phi * uniform(rng, 0.5, 1.5) : phi + uniform(rng, -1e-4, 1e-4);
    const truth::V H = between_boundary(k, at_phi);
    const real scale = log_uniform(rng, 0.5, 2.0);
    const glm::vec3 h0(float(H.x * scale), float(H.y * scale), float(H.z * scale));
    for (int code = 0; code < 27; ++code) {
      glm::vec3 h = h0;
      for (int axis = 0, c = code; axis < 3; ++axis, c /= 3) h[axis] = ulps_from(h0[axis], c % 3 - 1);
      if (truth::dot(truth::cross(P_, truth::direction(h)), n_exact) < 0) continue;
      ranked.emplace_back(between_at_p(t, h), h);
    }
  }
  std::sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::optional<double> best;
  glm::vec3 kept = k.h;
  for (std::size_t i = 0; i < std::min<std::size_t>(8, ranked.size()); ++i) {
    k.h = ranked[i].second;
    const auto v = closeness(Check::spot_between, k);
    if (v && (!best || *v > *best)) best = v, kept = k.h;
  }
  k.h = kept;
  return k;
}


// spot_arc: docs/margins.md §5 counts the error of |n . h| (n = p x (q - p))
// against the exact |det(P, Q, H)| as the turns of p, q and h across the arc
// (1.70u times |h - q|, |h - p| and |q - p|) plus the arithmetic of q - p,
// the cross and the dot product, and pays them with the tolerance
// 4u (|h - p| + |h - q| + |q - p|) + 8u |q - p|; the sine limit's own terms
// are sin(rho) times a few u, so they vanish for a spot tuned to h's exact
// sine sigma: then the closeness is the signed error over the tolerance,
// which every rounding can push the same way. A start (spot_arc below) takes
// an arc of 1e-4..1 rad and a place s along it; its direction, of 64, the one
// whose arithmetic can add most (arc_arithmetic); p the float vector of 48
// boxes about it whose normalization turns furthest across the arc, which
// fixes the sign every other choice pushes; q the float of its boxes at 8
// scales (then p's box again) whose turn and n's arithmetic push n . H most
// (H the exact point at s); h, of ~27,000 floats next to points about s a
// hair off the circle on the error's side (so that |det| grows with it), the
// eight whose (|n . h| - |det|) / tolerance is largest, each polished by the
// boxes of p, q and h and their re-roundings at other scales, the spot tuned
// to its sigma; of those the one the check finds closest to a miss.
// The spot whose sine is the least at or above sigma (h on the spot's rim).
inline void tune_arc_spot(Case& k) {
  const truth::real sigma = truth::great_circle_sine(truth::direction(k.a), truth::direction(k.b), truth::direction(k.h));
  const auto reaches = [&](std::uint32_t bits) {
    return std::sin(truth::real(glint::spot_radius({std::bit_cast<float>(bits), k.cutoff}))) >= sigma;
  };
  // rho falls as the shininess grows: bisect the bits of positive floats,
  // which are ordered as the floats are.
  std::uint32_t lo = std::bit_cast<std::uint32_t>(1.0f), hi = std::bit_cast<std::uint32_t>(FLT_MAX);
  if (reaches(lo))
    while (hi - lo > 1) {
      const std::uint32_t mid = lo + (hi - lo) / 2;
      (reaches(mid) ? lo : hi) = mid;
    }
  k.shininess = std::bit_cast<float>(lo);
}
// What the spot_arc check reads on edge ab with the spot tuned to h
// ((|n . h| - |det(P, Q, H)|) over the tolerance without its sine terms);
// nullopt when h's foot is not between p and q.
inline std::optional<double> arc_excess(const reference::SphericalTriangle& t, const Case& k) {
  const truth::V P = truth::direction(k.a), Q = truth::direction(k.b), H = truth::direction(k.h);
  if (!truth::foot_between(P, Q, H)) return std::nullopt;
  const glm::vec3 h = reference::normalize(k.h).n, to_p = h - t.a, to_q = h - t.b;
  const float d_p = std::sqrt(reference::dot(to_p, to_p)), d_q = std::sqrt(reference::dot(to_q, to_q));
  const float tolerance = ((d_p + d_q) + t.length_ab) * glint::margins::spot_corner + t.length_ab * glint::margins::spot_edge;
  const truth::real exact = std::fabs(truth::dot(H, truth::cross(P, Q)));
  return double((std::fabs(truth::real(reference::dot(t.normal_ab, h))) - exact) / truth::real(tolerance));
}
// The most the roundings of n = p x (q - p) and of n . h can add to n . h,
// in u |q - p|, for a short arc along the unit tangent T at P (h near p): the
// cross product's products and differences and the dot product's products
// and first sum, each at its largest; their sizes depend on the arc's
// direction in the coordinates.
inline double arc_arithmetic(dvec3 P, dvec3 T) {
  const dvec3 n = glm::cross(P, T);
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, l = (i + 2) % 3;
    sum += std::fabs(P[i]) * (std::fabs(P[j] * T[l]) + std::fabs(P[l] * T[j]) + 2 * std::fabs(n[i]));
  }
  return sum + std::fabs(n.x * P.x + n.y * P.y);
}
inline Case spot_arc(std::mt19937_64& rng) {
  using truth::real;
  Case k;
  k.cutoff = uniform01(rng) < 0.5 ? 1.0f / 255.0f : float(log_uniform(rng, 1e-4, 0.5));
  const double theta = log_uniform(rng, 1e-4, 1.0), s = uniform(rng, 0.0, 1.0);
  // The arc's direction: of 64, the one whose arithmetic can add most.
  dvec3 D, T;
  double most = -1;
  for (int i = 0; i < 64; ++i) {
    dvec3 d = random_unit_d(rng);
    if (uniform01(rng) < 0.5) {
      for (int c = 0; c < 3; ++c) d[c] = (uniform01(rng) < 0.5 ? -1 : 1) * uniform(rng, 0.7, 1.0);
      d = glm::normalize(d);
    }
    dvec3 e1, e2;
    test::detail::frame(d, e1, e2);
    const double psi = uniform(rng, 0, 2 * test::detail::pi);
    const dvec3 t = std::cos(psi) * e1 + std::sin(psi) * e2;
    const double w = arc_arithmetic(d, t);
    if (w > most) most = w, D = d, T = t;
  }
  // p: of boxes about D at 48 scales, the float whose normalization turns
  // furthest across the arc; the sign it gives det(p, q, h) (alpha_p . (Q x H)
  // = -sin((1 - s) theta) alpha_p . N) is the one every other choice pushes.
  const dvec3 N0 = glm::cross(D, T);
  const auto across = [&](const glm::vec3& v) {
    const truth::V V = truth::direction(v), n = truth::of(reference::normalize(v).n);
    return double(truth::dot(n - truth::dot(n, V) * V, truth::V{N0.x, N0.y, N0.z}));
  };
  std::optional<double> widest;
  glm::vec3 turned{};
  for (int scale = 0; scale < 48; ++scale) {
    Case x;
    x.a = at(rng, D);
    best_in_box(x, 0, 3, [&](const Case& y) { return std::optional<double>(std::fabs(across(y.a))); });
    const double w = std::fabs(across(x.a));
    if (!widest || w > *widest) widest = w, turned = x.a;
  }
  k.a = turned;
  const double sign = across(k.a) > 0 ? -1 : 1;
  const dvec3 P = test::detail::unit_d(k.a), N = glm::normalize(glm::cross(P, T)), Tp = glm::cross(N, P);
  k.b = at(rng, std::cos(theta) * P + std::sin(theta) * Tp);
  k.c = at(rng, glm::normalize(std::cos(theta / 2) * P + std::sin(theta / 2) * Tp - 0.5 * theta * N));
  // n . H for the exact point H at s of the current p and q, signed, over
  // the tolerance: the turns of p and q and n's arithmetic.
  const auto pushed = [sign, s](const Case& x) -> std::optional<double> {
    const reference::SphericalTriangle t = reference::analyse(x.a, x.b, x.c);
    if (!t.valid) return std::nullopt;
    const truth::V P_ = truth::direction(x.a), Q_ = truth::direction(x.b);
    const truth::V T_ = truth::unit(Q_ - truth::dot(P_, Q_) * P_);
    const real span = std::atan2(truth::length(truth::cross(P_, Q_)), truth::dot(P_, Q_));
    const truth::V H = std::cos(s * span) * P_ + std::sin(s * span) * T_;
    const real tolerance = (truth::length(H - truth::of(t.a)) + truth::length(H - truth::of(t.b)) + t.length_ab) *
                               real(glint::margins::spot_corner) + t.length_ab * real(glint::margins::spot_edge);
    return double(sign * truth::dot(truth::of(t.normal_ab), H) / tolerance);
  };
  best_at_scales(rng, k, 1, 8, 3, pushed);
  best_in_box(k, 0, 2, pushed);
  // h: floats next to points about s, a hair off the circle on the error's side.
  const reference::SphericalTriangle t = reference::analyse(k.a, k.b, k.c);
  const truth::V P_ = truth::direction(k.a), Q_ = truth::direction(k.b);
  const truth::V N_ = truth::unit(truth::cross(P_, Q_)), T_ = truth::cross(N_, P_);
  const real span = std::atan2(truth::length(truth::cross(P_, Q_)), truth::dot(P_, Q_));
  std::vector<std::pair<double, glm::vec3>> ranked;
  for (int i = 0; i < 1000; ++i) {
    const real along = span * std::clamp(s + uniform(rng, -0.02, 0.02), 0.0, 1.0);
    const real off = sign * span * log_uniform(rng, 1e-6, 1e-3);
    const truth::V H = truth::unit(std::cos(along) * P_ + std::sin(along) * T_ + off * N_);
    const real scale = log_uniform(rng, 0.5, 2.0);
    const glm::vec3 h0(float(H.x * scale), float(H.y * scale), float(H.z * scale));
    for (int code = 0; code < 27; ++code) {
      Case x = k;
      for (int axis = 0, c = code; axis < 3; ++axis, c /= 3) x.h[axis] = ulps_from(h0[axis], c % 3 - 1);
      if (const auto v = arc_excess(t, x)) ranked.emplace_back(*v, x.h);
    }
  }
  std::sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  // Of the eight best, each polished by the boxes of p, q and h in turn
  // (scored as the check would read them with the spot tuned), the one the
  // check finds closest to a miss.
  const auto excess = [](const Case& x) { return arc_excess(reference::analyse(x.a, x.b, x.c), x); };
  std::optional<double> best;
  Case kept = k;
  for (std::size_t i = 0; i < std::min<std::size_t>(8, ranked.size()); ++i) {
    Case x = k;
    x.h = ranked[i].second;
    auto value = excess(x);
    for (int round = 0; round < 2; ++round)
      for (int which : {0, 1, 3}) {
        value = best_in_box(x, which, 1, excess);
        // ... and re-rounded: the float vector of its direction at other
        // scales (every product of its components rounds afresh).
        glm::vec3* v[4] = {&x.a, &x.b, &x.c, &x.h};
        for (int i = 0; i < 32; ++i) {
          Case y = x;
          glm::vec3* w[4] = {&y.a, &y.b, &y.c, &y.h};
          *w[which] = at(rng, test::detail::unit_d(*v[which]));
          const auto e = excess(y);
          if (e && (!value || *e > *value)) x = y, value = e;
        }
      }
    tune_arc_spot(x);
    const auto v = closeness(Check::spot_arc, x);
    if (v && (!best || *v > *best)) best = v, kept = x;
  }
  return kept;
}

}  // namespace glint::test::margins::rounding
