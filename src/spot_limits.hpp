// A Spot turned into the limits the placement kernels compare against, once
// per call, in double (so every ISA gets the same floats). Shared by place()
// and NormalIndex::query_spot(), which must classify exactly alike; and how
// far from h those limits let place() reach, for query_spot's cells.
#pragma once

#include <algorithm>
#include <cmath>

#include "glint/glint.hpp"
#include "kernels/margins.hpp"
#include "kernels/placement_limits.hpp"

namespace glint::detail {

// Throws std::invalid_argument for an invalid Spot (through spot_radius).
inline placement::SpotLimits spot_limits(Spot spot) {
  const double rho = spot_radius(spot);
  const double chord = 2.0 * std::sin(rho / 2.0);
  const double rel = 1.0 + double(margins::spot_relative), abs = double(margins::spot_absolute);
  placement::SpotLimits s;
  s.cover_chord2 = float(chord * chord);
  const double reach = chord * rel + abs;
  s.reach_chord = float(reach);
  s.reach_chord2 = float(reach * reach);
  // The sine needs no absolute part: the great-circle test's own tolerance
  // pays every absolute error there (docs/margins.md §5).
  s.reach_sine = float(std::sin(rho) * rel);
  return s;
}

// NormalIndex::query_spot's search radius (docs/index.md §2, "query_spot's
// reach"): place() says something other than `outside` for a triangle only
// within this angle of the centre of a cap of radius rho that holds the
// directions of its float corners and every dir(h) its inside test
// (detect(exact), or the cone rule) accepts, h the kernels' float unit
// vector. Beyond "inside", every other answer needs a corner p with
// fl(|h - p|) <= fl(fl(reach_chord + fl(|q - p|)) + spot_absolute) (the
// corner tests need less). Unwinding the roundings (|h|, |p|, |q| = 1 +-
// 3.5u; a length error is radial, so it shortens a chord by at most its own
// share and adds at most 7u across a chord |q - p| <= 2 sin rho), the
// directions are within
//   (reach_chord + spot_absolute) (1 + 9u) + 2 sin rho (1 + 16u) + 7u
// of each other: kNearRelative, kEdgeRelative and kNearAbsolute pay 1.11x,
// 1.125x and 1.14x of that, and the chord's arc adds to rho. The double
// arithmetic here errs by ~1e-16, far inside the 1u the constants round up.
// tests/test_spot_reach.cpp finds lit h using a third of the pad, and the
// rounding model's worst signs 0.55-0.83 of each term where it dominates.
inline constexpr double kNearRelative = 10 * double(margins::u);
inline constexpr double kEdgeRelative = 18 * double(margins::u);
inline constexpr double kNearAbsolute = 8 * double(margins::u);

inline double spot_cap_reach(const placement::SpotLimits& s, double rho) {
  constexpr double pi = 3.14159265358979323846;
  // The longest chord between two points of the cap (two antipodes once it
  // is a hemisphere or more).
  const double edge = 2 * std::sin(std::min(rho, pi / 2));
  const double chord = (double(s.reach_chord) + double(margins::spot_absolute)) * (1 + kNearRelative) +
                       edge * (1 + kEdgeRelative) + kNearAbsolute;
  return rho + (chord >= 2 ? pi : 2 * std::asin(chord / 2));
}

}  // namespace glint::detail
