// A Spot turned into the limits the placement kernels compare against, once
// per call, in double (so every ISA gets the same floats). Shared by place()
// and NormalIndex::query_spot(), which must classify exactly alike.
#pragma once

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

}  // namespace glint::detail
