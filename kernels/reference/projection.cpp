// The projection methods (docs/method.md §3, §5.4): `paper` and `paper_xoy` build the
// paper's straight triangle abc; `safe` keeps its slopes and moves each line
// out until it provably contains the projected spherical triangle (the proof:
// docs/safe.md, whose steps the code below follows).
#include "../margins.hpp"
#include "reference.hpp"

namespace glint::reference {

Projection dominant_projection(const SphericalTriangle& t) {
  const vec3 sum = (t.a + t.b) + t.c;
  const float x = std::fabs(sum.x), y = std::fabs(sum.y), z = std::fabs(sum.z);
  int axis = 0;  // ties go to the lower axis
  if (y > x) axis = 1;
  if (z > larger(x, y)) axis = 2;
  return {axis, along_axis(sum, axis) >= 0.0f};
}

vec2 project(const vec3& v, int axis) {
  switch (axis) {
    case 0: return vec2(v.y, v.z);
    case 1: return vec2(v.z, v.x);
    default: return vec2(v.x, v.y);
  }
}

float along_axis(const vec3& v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

bool same_hemisphere(const Projection& p, const vec3& h) {
  const float w = along_axis(h, p.axis);
  return p.positive ? w >= 0.0f : w <= 0.0f;
}

namespace {

struct Edge {
  const vec3* from;
  const vec3* to;
  const vec3* opposite;
};

// Edges in the order of BoundingLines: a'b' (line c), b'c' (line a), c'a' (line b).
void edges(const SphericalTriangle& t, Edge out[3]) {
  out[0] = {&t.a, &t.b, &t.c};
  out[1] = {&t.b, &t.c, &t.a};
  out[2] = {&t.c, &t.a, &t.b};
}

}  // namespace

BoundingLines paper_lines(const SphericalTriangle& t, const Projection& p) {
  Edge e[3];
  edges(t, e);
  BoundingLines lines;
  for (int i = 0; i < 3; ++i) {
    // Formula (1): the slope of the chord; formula (3): the arc bisector;
    // formula (2): the parallel to the chord through the bisector's projection.
    Line line = chord_slope(project(*e[i].from, p.axis), project(*e[i].to, p.axis));
    const vec2 m = project(bisector(*e[i].from, *e[i].to).n, p.axis);
    line.b = intercept_through(m, line.k, line.steep);
    lines.line[i] = line;
    lines.keep_positive[i] = side_value(project(*e[i].opposite, p.axis), line) >= 0.0f;
  }
  return lines;
}

bool safe_decidable(const SphericalTriangle& t, const Projection& p) {
  const auto inside = [&](const vec3& n) {
    const float w = along_axis(n, p.axis);
    return (p.positive ? w : -w) > margins::safe_min_axis;
  };
  return inside(t.a) && inside(t.b) && inside(t.c);
}

namespace {

// Nine points whose convex hull holds the projected spherical triangle: the
// three corners and, for each arc p'q' with projected bisector M, the far
// corners M -/+ (q'-p')/2 of the parallelogram p', q', q'+v, p'+v that holds
// the projected arc (v = M - (p'+q')/2; docs/safe.md §2, §3). Also the smallest
// |from + to|^2 over the edges, which sizes the rounding margin.
float safe_hull(const SphericalTriangle& t, const Projection& p, vec2 hull[9], vec2 bisectors[3]) {
  Edge e[3];
  edges(t, e);
  float shortest_sum2 = 0.0f;
  for (int i = 0; i < 3; ++i) {
    const vec3 sum = *e[i].from + *e[i].to;
    const float sum2 = dot(sum, sum);
    shortest_sum2 = i == 0 ? sum2 : smaller(shortest_sum2, sum2);
    const vec2 m = project(normalize(sum).n, p.axis);  // formula (3)
    const vec2 from = project(*e[i].from, p.axis), to = project(*e[i].to, p.axis);
    const vec2 half_chord = (to - from) * 0.5f;
    bisectors[i] = m;
    hull[i] = from;
    hull[3 + 2 * i] = m - half_chord;
    hull[4 + 2 * i] = m + half_chord;
  }
  return shortest_sum2;
}

// The rounding margin of safe's lines (docs/margins.md §4, docs/safe.md §8).
float margin_for(float shortest_sum2) {
  return margins::safe_absolute + margins::safe_per_bisector / std::sqrt(shortest_sum2);
}

}  // namespace

ProjectedConstruction projected_construction(const SphericalTriangle& t, const Projection& p) {
  ProjectedConstruction c;
  c.safe_margin = margin_for(safe_hull(t, p, c.hull, c.bisector));
  for (int i = 0; i < 3; ++i) c.corner[i] = c.hull[i];
  return c;
}

BoundingLines safe_lines(const SphericalTriangle& t, const Projection& p) {
  Edge e[3];
  edges(t, e);
  vec2 hull[9], bisectors[3];
  const float margin = margin_for(safe_hull(t, p, hull, bisectors));

  BoundingLines lines;
  for (int i = 0; i < 3; ++i) {
    const vec2 from = project(*e[i].from, p.axis);
    Line line = chord_slope(from, project(*e[i].to, p.axis));
    const bool keep_positive =
        intercept_through(project(*e[i].opposite, p.axis), line.k, line.steep) -
            intercept_through(from, line.k, line.steep) >= 0.0f;
    // The supporting line of the nine points on the side away from the
    // opposite corner, pushed out by the rounding margin.
    float lowest = intercept_through(hull[0], line.k, line.steep), highest = lowest;
    for (int j = 1; j < 9; ++j) {
      const float b = intercept_through(hull[j], line.k, line.steep);
      lowest = smaller(lowest, b);
      highest = larger(highest, b);
    }
    line.b = keep_positive ? lowest - margin : highest + margin;
    lines.line[i] = line;
    lines.keep_positive[i] = keep_positive;
  }
  return lines;
}

bool inside_lines(const BoundingLines& lines, const vec2& h) {
  return on_kept_side(side_value(h, lines.line[0]), lines.keep_positive[0]) &&
         on_kept_side(side_value(h, lines.line[1]), lines.keep_positive[1]) &&
         on_kept_side(side_value(h, lines.line[2]), lines.keep_positive[2]);
}

}  // namespace glint::reference
