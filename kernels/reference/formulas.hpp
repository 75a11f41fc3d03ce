// The paper's formulas (1)-(3), one small function each (docs/method.md §3).
//
// A line in the projection plane is y = k*x + b. A chord steeper than 45°
// cannot be written that way without a huge k, so it is stored as
// x = k*y + b instead and flagged `steep` (docs/method.md §3): every line keeps
// |k| <= 1. In the line's own frame a point has a `primary` coordinate (y, or
// x when steep) and a `secondary` one (x, or y when steep), and the line is
// primary = k * secondary + b.
#pragma once

#include "geometry.hpp"

namespace glint::reference {

struct Line {
  float k;     // slope in the line's own frame, |k| <= 1
  float b;     // intercept in the line's own frame
  bool steep;  // true: x = k*y + b; false: y = k*x + b
};

inline float primary(const vec2& p, bool steep) { return steep ? p.x : p.y; }
inline float secondary(const vec2& p, bool steep) { return steep ? p.y : p.x; }

// primary - k * secondary: the intercept of the parallel to `line` through p.
// Formula (2) for a parallel through one point (x0, y0): b = y0 - k*x0.
inline float intercept_through(const vec2& p, float k, bool steep) {
  return primary(p, steep) - k * secondary(p, steep);
}

// Formula (1): the slope of the chord through p and q,
// k = (yq - yp) / (xq - xp), or the steep form k = (xq - xp) / (yq - yp) when
// |xq - xp| < |yq - yp|. Coincident points (0/0) get k = 0: any slope bounds
// a point, and a NaN would silently turn every test into a rejection.
inline Line chord_slope(const vec2& p, const vec2& q) {
  const float dx = q.x - p.x;
  const float dy = q.y - p.y;
  const bool steep = std::fabs(dx) < std::fabs(dy);
  const float num = steep ? dx : dy;
  const float den = steep ? dy : dx;
  return {den != 0.0f ? num / den : 0.0f, 0.0f, steep};
}

// Formula (2): the chord line itself, b = yp - k*xp (equivalently
// (xp*yq - xq*yp) / (xp - xq)).
inline Line chord_line(const vec2& p, const vec2& q) {
  Line line = chord_slope(p, q);
  line.b = intercept_through(p, line.k, line.steep);
  return line;
}

// Formula (3): the unit vector halfway along the arc from na to nb,
// N_1/2 = (Na + Nb) / (2 cos(phi/2)) = normalize(Na + Nb).
inline Unit bisector(const vec3& na, const vec3& nb) { return normalize(na + nb); }

// Signed distance-like value of p from `line` in the line's own frame:
// >= 0 on the side where primary >= k * secondary + b.
inline float side_value(const vec2& p, const Line& line) {
  return intercept_through(p, line.k, line.steep) - line.b;
}

// The per-edge half-plane test of docs/method.md §3: p is on the kept side (inclusive).
inline bool on_kept_side(float side_value_of_p, bool keep_positive) {
  return keep_positive ? side_value_of_p >= 0.0f : side_value_of_p <= 0.0f;
}

}  // namespace glint::reference
