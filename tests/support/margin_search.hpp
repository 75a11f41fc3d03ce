// The worst-case search behind tests/data/margins/: for one check of
// margin_checks.hpp, start from random and near-degenerate inputs placed
// where the check's margin is needed (h on or next to an edge, a corner, the
// farthest corner, the spot's rim) and climb over ulps of the float inputs,
// keeping a step whenever the closeness does not drop and the input stays in
// the check's domain. Deterministic: a seed and the step counts give the same
// cases on every run (up to libm's last bits in the starting geometry).
// Used by tests/margin_search.cpp (writes the corpus) and
// tests/test_margins.cpp (a short search that must reach the corpus's level).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "generators.hpp"
#include "margin_checks.hpp"
#include "rounding_starts.hpp"

namespace glint::test::margins {

struct Found {
  Case input;
  double closeness;
};

namespace search {

using glm::dvec3;
using test::detail::to_f;

inline float ulp_step(float x, int steps) {
  // Walk `steps` representable floats away from x (either sign), staying finite.
  const float towards = steps > 0 ? INFINITY : -INFINITY;
  for (int i = 0, n = std::abs(steps); i < n; ++i) x = std::nextafter(x, towards);
  return std::isfinite(x) ? x : std::nextafter(x, -towards);
}

inline float* field(Case& k, int i) {
  float* v[14] = {&k.a.x, &k.a.y, &k.a.z, &k.b.x, &k.b.y, &k.b.z, &k.c.x,
                  &k.c.y, &k.c.z, &k.h.x, &k.h.y, &k.h.z, &k.shininess, &k.cutoff};
  return v[i];
}

inline bool uses_spot(Check c) {
  return c == Check::spot_corner || c == Check::spot_arc || c == Check::spot_between || c == Check::mesh_limit ||
         c == Check::mesh_beyond || c == Check::mesh_cluster;
}
inline bool mesh_turn(Check c) { return c == Check::mesh_turn_absolute || c == Check::mesh_turn_relative; }
// Whether h (fields 9..11) is where the check's input sits.
inline bool h_decides(Check c) { return !mesh_turn(c) && c != Check::mesh_limit; }

// The fields a climb moves (mesh_margin_checks.hpp gives the Mesh checks'
// fields their meaning).
inline int random_field(std::mt19937_64& rng, Check check) {
  if (mesh_turn(check)) {  // light, eye, centre, radius
    const int f = uniform_int(rng, 10);
    return f == 9 ? 12 : f;
  }
  if (check == Check::mesh_limit) {  // sigma, the spot
    const int f = uniform_int(rng, 3);
    return f == 0 ? 9 : 11 + f;
  }
  if (uniform01(rng) < 0.5) return 9 + uniform_int(rng, 3);
  if (check == Check::mesh_cluster) {  // the axis, the stored pair and sigma, the spot (c is unused)
    const int f = uniform_int(rng, 8);
    return f < 6 ? f : 6 + f;
  }
  return uniform_int(rng, uses_spot(check) ? 14 : 12);
}

// Starts of the Mesh checks.
inline glm::vec3 point_f(dvec3 p) { return to_f(p); }
inline Case start_mesh_turn(std::mt19937_64& rng, Check check) {
  Case k;
  const dvec3 centre = random_unit_d(rng) * log_uniform(rng, 1e-2, 1e3);
  const dvec3 u = random_unit_d(rng);
  dvec3 v = random_unit_d(rng);
  if (uniform01(rng) < 0.5) v = glm::normalize(u + 0.3 * v);  // eye and light on one side: |w| near 2
  if (glm::dot(u, v) < -0.9) v = -v;
  const double d_light = log_uniform(rng, 1e-2, 1e4), d_eye = log_uniform(rng, 1e-2, 1e4);
  const double x = check == Check::mesh_turn_absolute ? log_uniform(rng, 1e-9, 1e-6) : log_uniform(rng, 1e-3, 0.9);
  const double r = x * std::min(d_light, d_eye);
  k.a = point_f(centre + d_light * u);
  k.b = point_f(centre + d_eye * v);
  k.c = point_f(centre);
  k.h = {0.0f, 0.0f, 0.0f};
  k.shininess = float(r);
  return k;
}
inline void start_spot(std::mt19937_64& rng, Case& k) {
  k.shininess = float(log_uniform(rng, 1.0, 1e5));
  k.cutoff = uniform01(rng) < 0.5 ? 1.0f / 255.0f : float(log_uniform(rng, 1e-4, 0.5));
}

// Corners scaled as the public API allows (the kernels normalize): unit,
// or log-uniform in [1e-30, 1e30] so normalization rounds differently.
inline glm::vec3 scaled(std::mt19937_64& rng, dvec3 unit_dir, bool nonunit) {
  const double s = nonunit ? log_uniform(rng, 1e-30, 1e30) : 1.0;
  return to_f(unit_dir * s);
}

// A triangle: random_triangle's shapes, or a sliver whose third corner sits
// a log-uniform 1e-7..1e-2 of the long edge off it.
inline Tri start_triangle(std::mt19937_64& rng) {
  const double radius = log_uniform(rng, 1e-5, 1.2);
  const bool nonunit = uniform01(rng) < 0.3;
  if (uniform01(rng) < 0.25) {
    const dvec3 c0 = random_unit_d(rng);
    dvec3 e1, e2;
    test::detail::frame(c0, e1, e2);
    const double along = uniform(rng, -0.8, 0.8) * radius, off = log_uniform(rng, 1e-7, 1e-2) * radius;
    const auto at = [&](double x, double y) { return glm::normalize(c0 + std::tan(x) * e1 + std::tan(y) * e2); };
    return {scaled(rng, at(-radius, 0), nonunit), scaled(rng, at(radius, 0), nonunit),
            scaled(rng, at(along, off), nonunit)};
  }
  Tri t = random_triangle(rng, radius, false);
  if (nonunit) {
    t.a = scaled(rng, test::detail::unit_d(t.a), true);
    t.b = scaled(rng, test::detail::unit_d(t.b), true);
    t.c = scaled(rng, test::detail::unit_d(t.c), true);
  }
  return t;
}

// A float with its last 4 significand bits cleared, so that 3x .. 15x are exact.
inline float short_significand(float x) {
  const int e = std::ilogb(x);
  const float quantum = std::ldexp(1.0f, e - 19);
  return std::isfinite(x) && x != 0.0f ? std::round(x / quantum) * quantum : x;
}
inline glm::vec3 short_significand(glm::vec3 v) {
  return {short_significand(v.x), short_significand(v.y), short_significand(v.z)};
}

// safe_line's worst case, built as docs/margins.md §4 says the errors add up:
// a triangle of 1e-5..1e-4 rad near a direction n whose projection has
// |n_p| ~ |n_s| (so that g of a unit vector is near its largest, 2/sqrt 3),
// edge ab's projected chord perpendicular to n' (slope ~ +-1: a vector's
// scaling by its normalization's rounding moves g the most), the third corner
// on the side that keeps the other edges' parallelograms inside the line, and
// h exactly at a corner (an odd multiple of its input: the same direction,
// normalized with other roundings) or on edge ab. The climb then finds the
// roundings that lift the corner and lower h.
inline Case start_safe_aligned(std::mt19937_64& rng, double shortest = 1e-5, double longest = 1e-4) {
  dvec3 n;
  for (int i = 0; i < 3; ++i) n[i] = (uniform01(rng) < 0.5 ? -1 : 1) * uniform(rng, 0.85, 1.15);
  n = glm::normalize(n);
  int w = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(n[i]) > std::fabs(n[w])) w = i;
  dvec3 axis(0.0);
  axis[w] = 1.0;
  const dvec3 t = glm::normalize(glm::cross(axis, n));  // t_w = 0, t' perpendicular to n'
  const dvec3 across = glm::cross(n, t);
  // (across)' . n' = -across_w n_w: the side of the chord n' points to.
  const double towards_n = -across[w] * n[w] > 0 ? 1.0 : -1.0;
  const double side = uniform01(rng) < 0.8 ? towards_n : -towards_n;
  const double L = log_uniform(rng, shortest, longest);
  const auto corner = [&](dvec3 d) {
    const double scale = uniform01(rng) < 0.5 ? 1.0 : log_uniform(rng, 1e-3, 1e3);
    return short_significand(to_f(glm::normalize(d) * scale));
  };
  Case k;
  k.a = corner(n - 0.5 * L * t);
  k.b = corner(n + 0.5 * L * t);
  k.c = corner(n + uniform(rng, -0.5, 0.5) * L * t + side * uniform(rng, 0.5, 1.0) * L * across);
  const double pick = uniform01(rng);
  const float odd = float(3 + 2 * uniform_int(rng, 7));
  if (pick < 0.7) {
    k.h = (pick < 0.35 ? k.a : k.b) * odd;
    // Each vector's rounding, reshuffled at once: the best of 48 rescalings
    // of each corner (h following its corner) and of h's odd multiple.
    const int at = pick < 0.35 ? 0 : 1;
    auto value = closeness(Check::safe_line, k);
    for (int round = 0; round < 2; ++round)
      for (int v = 0; v < 4; ++v)
        for (int i = 0; i < 48; ++i) {
          Case next = k;
          glm::vec3* vs[4] = {&next.a, &next.b, &next.c, &next.h};
          if (v == 3) {
            next.h = (at == 0 ? next.a : next.b) * float(3 + 2 * uniform_int(rng, 7));
          } else {
            *vs[v] = short_significand(to_f(test::detail::to_d(*vs[v]) * log_uniform(rng, 0.5, 2.0)));
            if (v == at) next.h = *vs[v] * odd;
          }
          const auto c = closeness(Check::safe_line, next);
          if (c && (!value || *c > *value)) k = next, value = c;
        }
  } else {
    const dvec3 A = test::detail::unit_d(k.a), B = test::detail::unit_d(k.b);
    const dvec3 C = test::detail::unit_d(k.c);
    const dvec3 F = glm::normalize(A + uniform01(rng) * (B - A));
    k.h = to_f((F + log_uniform(rng, 1e-12, 1e-9) * test::detail::inward_normal(A, B, C)) *
               (uniform01(rng) < 0.5 ? 1.0 : log_uniform(rng, 1e-3, 1e3)));
  }
  return k;
}

// safe_line's share of the margin, (e_J + r_b - e_h) / mu
// (margin_checks.hpp), does not depend on where h is, only on how the hull
// point X_J and h round: start_safe_aligned's triangle, h anywhere inside,
// then each vector's rounding chosen by rescaling it (the same direction at
// another scale rounds otherwise): the best of 300 scales per corner and
// 1,000 for h, three rounds.
inline Case start_safe_rescaled(std::mt19937_64& rng) {
  Case k = start_safe_aligned(rng, 5e-3, 0.3);
  const dvec3 A = test::detail::unit_d(k.a), B = test::detail::unit_d(k.b), C = test::detail::unit_d(k.c);
  const double wa = uniform01(rng), wb = uniform01(rng), wc = uniform01(rng);
  k.h = to_f(glm::normalize(wa * A + wb * B + wc * C) * log_uniform(rng, 1e-3, 1e3));
  auto value = closeness(Check::safe_line, k);
  for (int round = 0; round < 3; ++round)
    for (int v = 0; v < 4; ++v)
      for (int i = 0; i < (v == 3 ? 1000 : 300); ++i) {
        Case next = k;
        glm::vec3* vs[4] = {&next.a, &next.b, &next.c, &next.h};
        *vs[v] = to_f(test::detail::to_d(*vs[v]) * log_uniform(rng, 0.5, 2.0));
        const auto c = closeness(Check::safe_line, next);
        if (c && (!value || *c > *value)) k = next, value = c;
      }
  return k;
}

// h placed where `check`'s margin is needed, a hair inside (or, for the
// caps, outside: they bound what the kernel accepts).
inline Case start_case(std::mt19937_64& rng, Check check) {
  Case k;
  if (mesh_turn(check)) return start_mesh_turn(rng, check);
  if (check == Check::mesh_limit) {
    start_spot(rng, k);
    k.h = {float(uniform01(rng) < 0.2 ? 0.0 : log_uniform(rng, 1e-6, 0.95)), 0.0f, 0.0f};
    return k;
  }
  if (check == Check::mesh_cluster) {
    // Half the starts: the roundings chosen (rounding_starts.hpp).
    if (uniform01(rng) < 0.5) return rounding::cluster(rng);
    // dir(w_f) a hair inside theta + rho + asin(sigma) of the axis.
    start_spot(rng, k);
    const dvec3 axis = random_unit_d(rng);
    const double theta = log_uniform(rng, 1e-4, 1.2), turn = log_uniform(rng, 1e-6, 0.5);
    k.a = to_f(axis);
    k.b = {glint::detail::round_down(std::cos(theta)), glint::detail::round_up(std::sin(theta)), float(turn)};
    const double g =
        (theta + glint::spot_radius({k.shininess, k.cutoff}) + std::asin(double(k.b.z))) * (1 - log_uniform(rng, 1e-9, 1e-6));
    if (!(g < 3.1)) return k;  // out of the domain: the next attempt
    dvec3 e1, e2;
    test::detail::frame(axis, e1, e2);
    const double phi = uniform(rng, 0, 6.283185307179586);
    const dvec3 dir = std::cos(g) * axis + std::sin(g) * (std::cos(phi) * e1 + std::sin(phi) * e2);
    k.h = to_f(dir * uniform(rng, 0.05, 2.0));
    return k;
  }
  if (check == Check::safe_line) {
    const double pick = uniform01(rng);
    if (pick < 0.25) return start_safe_aligned(rng);
    if (pick < 0.6) return start_safe_rescaled(rng);
  }
  // Half the cone and spot_corner starts: the worst roundings of normalize()
  // chosen and aimed along the chord (rounding_starts.hpp); a third of the
  // cone's, the cells of normalize() around a direction, h and the axis in
  // cells whose lengths disagree.
  if (check == Check::cone) {
    const double pick = uniform01(rng);
    if (pick < 1.0 / 3.0) return rounding::cone(rng);
    if (pick < 2.0 / 3.0) return rounding::cone_cells(rng);
  }
  if (check == Check::spot_corner && uniform01(rng) < 0.5) return rounding::spot_corner(rng);
  // Half the spot_between starts: h on the exact boundary at p's end, p's and
  // q's roundings chosen to push the computed value below it.
  if (check == Check::spot_between && uniform01(rng) < 0.5) return rounding::spot_between(rng);
  // Half the spot_arc starts: the spot tuned to h's sine, every rounding
  // pushing |n . h| the same way.
  if (check == Check::spot_arc && uniform01(rng) < 0.5) return rounding::spot_arc(rng);
  const Tri t = start_triangle(rng);
  if (check == Check::mesh_beyond) {
    // dir(w_f) a hair inside the cap's radius plus the spot's chord reach.
    k.a = t.a, k.b = t.b, k.c = t.c;
    start_spot(rng, k);
    const auto spot = mesh::shape(k);
    const reference::ConeCap cone = reference::cone_cap(reference::analyse(k.a, k.b, k.c));
    if (!spot || !std::isfinite(cone.limit2)) return k;  // out of the domain: the next attempt
    const double reach = double(std::sqrt(cone.limit2)) + double(reference::widened_spot(*spot, 0.0f).reach_chord);
    const double chord = reach * (1 - log_uniform(rng, 1e-9, 1e-6));
    if (!(chord < 1.9)) return k;
    const dvec3 axis = test::detail::unit_d(cone.axis);
    dvec3 e1, e2;
    test::detail::frame(axis, e1, e2);
    const double theta = 2 * std::asin(chord / 2), phi = uniform(rng, 0, 6.283185307179586);
    const dvec3 dir = std::cos(theta) * axis + std::sin(theta) * (std::cos(phi) * e1 + std::sin(phi) * e2);
    k.h = to_f(dir * uniform(rng, 0.05, 2.0));
    return k;
  }
  k.a = t.a;
  k.b = t.b;
  k.c = t.c;
  const auto v = test::detail::corners_d(t);
  const int e = uniform_int(rng, 3);
  const dvec3 P = v[e], Q = v[(e + 1) % 3], R = v[(e + 2) % 3];
  const dvec3 n_in = test::detail::inward_normal(P, Q, R);
  const double inside = check == Check::cap_exact || check == Check::cap_projected || check == Check::cap_cone
                            ? -log_uniform(rng, 1e-9, 1e-5)
                            : log_uniform(rng, 1e-12, 1e-7);
  const double s = uniform01(rng);
  const double L = test::detail::angle_d(P, Q);
  const dvec3 T = test::detail::tangent_towards(P, Q);
  const double pick = uniform01(rng);
  dvec3 h;
  if (uses_spot(check)) {
    k.shininess = float(log_uniform(rng, 1.0, 1e5));
    k.cutoff = uniform01(rng) < 0.5 ? 1.0f / 255.0f : float(log_uniform(rng, 1e-4, 0.5));
    const double rho = glint::spot_radius({k.shininess, k.cutoff}) * (1 - log_uniform(rng, 1e-9, 1e-5));
    if (check == Check::spot_corner) {
      dvec3 e1, e2;
      test::detail::frame(P, e1, e2);
      const double phi = uniform(rng, 0, 6.283185307179586);
      h = std::cos(rho) * P + std::sin(rho) * (std::cos(phi) * e1 + std::sin(phi) * e2);
    } else {
      const dvec3 F = std::cos(s * L) * P + std::sin(s * L) * T;
      h = std::cos(rho) * F - std::sin(rho) * n_in;
    }
  } else if (check == Check::cone || check == Check::cap_cone || pick < 0.3) {
    // At (or next to) a corner: the cone's limit is a corner's distance.
    h = P + inside * (n_in + test::detail::inward_normal(R, P, Q));
  } else if (check == Check::safe_line && pick < 0.65) {
    // The arc's bisector: where safe's line touches a convex edge.
    h = glm::normalize(P + Q) + inside * n_in;
  } else {
    const dvec3 F = std::cos(s * L) * P + std::sin(s * L) * T;
    h = F + inside * n_in;
  }
  k.h = scaled(rng, glm::normalize(h), uniform01(rng) < 0.3);
  return k;
}

// The best h among the floats within `radius` ulps of k.h in each
// coordinate (for the checks where h decides: the grid of representable
// directions next to an edge or corner is where the worst rounding hides).
inline void best_h_nearby(Check check, Case& k, std::optional<double>& value, int radius) {
  const Case centre = k;
  for (int dx = -radius; dx <= radius; ++dx)
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dz = -radius; dz <= radius; ++dz) {
        Case next = centre;
        next.h = {ulp_step(centre.h.x, dx), ulp_step(centre.h.y, dy), ulp_step(centre.h.z, dz)};
        const auto v = closeness(check, next);
        if (v && (!value || *v > *value)) {
          k = next;
          value = v;
        }
      }
}

// One climb: `steps` ulp moves of one input each (1 to 2^10 ulps, either
// way; h most often, since most margins are about where h sits).
inline std::optional<Found> climb(std::mt19937_64& rng, Check check, Case k, int steps) {
  auto value = closeness(check, k);
  if (!value) return std::nullopt;
  for (int i = 0; i < steps; ++i) {
    Case next = k;
    if (check == Check::cone && uniform01(rng) < 0.5) {
      rounding::reround_one(rng, next);  // a turn finer than an ulp's
    } else if (check == Check::spot_between && uniform01(rng) < 0.5) {
      // h kept on the exact boundary (at its angle from p) while p or q move.
      const auto phi = rounding::between_angle(next);
      if (uniform01(rng) < 0.5) {
        const int f = uniform_int(rng, 6);
        *field(next, f) = ulp_step(*field(next, f), uniform01(rng) < 0.5 ? 1 + uniform_int(rng, 4) : -1 - uniform_int(rng, 4));
      }
      rounding::reseat_between(rng, next, phi, 1, false);
    } else if (check == Check::spot_arc && uniform01(rng) < 0.5) {
      // A few ulps of a corner of ab or of h, the spot re-tuned to h's sine.
      const int f = uniform_int(rng, 9), at = f < 6 ? f : f + 3;
      const bool up = uniform01(rng) < 0.5;
      const int steps = 1 + uniform_int(rng, 4);
      *field(next, at) = ulp_step(*field(next, at), up ? steps : -steps);
      rounding::tune_arc_spot(next);
    } else {
      const int f = random_field(rng, check);
      const int size = 1 << uniform_int(rng, 11);
      *field(next, f) = ulp_step(*field(next, f), uniform01(rng) < 0.5 ? size : -size);
    }
    const auto v = closeness(check, next);
    if (v && *v >= *value) {
      k = next;
      value = v;
    }
    if (i % 256 == 255 && h_decides(check)) best_h_nearby(check, k, value, 2);
  }
  return Found{k, *value};
}

// The best case of each of `starts` climbs, the worst first.
inline std::vector<Found> run(Check check, std::uint64_t seed, int starts, int steps) {
  std::mt19937_64 rng(seed ^ (std::uint64_t(check) * 0x9E3779B97F4A7C15ull));
  std::vector<Found> found;
  for (int s = 0; s < starts; ++s) {
    std::optional<Found> f;
    for (int attempt = 0; attempt < 50 && !f; ++attempt) f = climb(rng, check, start_case(rng, check), steps);
    if (f) found.push_back(*f);
  }
  const auto worst_first = [](const Found& x, const Found& y) { return x.closeness > y.closeness; };
  std::sort(found.begin(), found.end(), worst_first);
  // Polish: the best tenth climbs ten times as long.
  for (std::size_t i = 0; i < found.size() / 10; ++i)
    if (const auto f = climb(rng, check, found[i].input, 10 * steps)) found[i] = *f;
  std::sort(found.begin(), found.end(), worst_first);
  return found;
}

}  // namespace search
}  // namespace glint::test::margins
