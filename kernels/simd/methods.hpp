// The five methods, lane-parallel: kernels/reference/{triangle,cone,exact,
// projection}.cpp step for step. Every per-lane decision is a mask.
#pragma once

#include <cmath>

#include "../margins.hpp"
#include "formulas.hpp"

namespace glint::GLINT_ISA_NAMESPACE {

template <class F>
struct SphericalTriangle {
  using M = typename F::batch_bool_type;
  V3<F> a, b, c;
  V3<F> ab, bc, ca;
  V3<F> normal_ab, normal_bc, normal_ca;
  F length_ab, length_bc, length_ca;
  F det;
  M valid;
  M degenerate;
};

template <class F>
SphericalTriangle<F> analyse_units(const Unit<F>& ua, const Unit<F>& ub, const Unit<F>& uc) {
  SphericalTriangle<F> t;
  t.a = ua.n;
  t.b = ub.n;
  t.c = uc.n;
  t.valid = ua.ok & ub.ok & uc.ok;
  t.ab = t.b - t.a;
  t.bc = t.c - t.b;
  t.ca = t.a - t.c;
  t.normal_ab = cross(t.a, t.ab);
  t.normal_bc = cross(t.b, t.bc);
  t.normal_ca = cross(t.c, t.ca);
  t.length_ab = square_root(dot(t.ab, t.ab));
  t.length_bc = square_root(dot(t.bc, t.bc));
  t.length_ca = square_root(dot(t.ca, t.ca));
  t.det = negated(dot(t.normal_ab, t.ca));
  const F perimeter = (t.length_ab + t.length_bc) + t.length_ca;
  const F det_error = (perimeter + F(3.0f * margins::exact_length_slack)) * F(2.0f * margins::exact_corner) +
                      (t.length_ab * t.length_ca) * F(margins::degenerate_area);
  t.degenerate = !(xsimd::abs(t.det) > det_error);
  return t;
}

template <class F>
SphericalTriangle<F> analyse(const V3<F>& na, const V3<F>& nb, const V3<F>& nc) {
  return analyse_units(normalize(na), normalize(nb), normalize(nc));
}

template <class F>
struct ConeCap {
  V3<F> axis;
  F limit2;
};

template <class F> ConeCap<F> cone_cap(const SphericalTriangle<F>& t) {
  const Unit<F> axis = normalize((t.a + t.b) + t.c);
  const V3<F> to_a = t.a - axis.n, to_b = t.b - axis.n, to_c = t.c - axis.n;
  const F farthest2 = larger(larger(dot(to_a, to_a), dot(to_b, to_b)), dot(to_c, to_c));
  const F farthest = square_root(farthest2);
  const F limit = (farthest + farthest * F(margins::cone_relative)) + F(margins::cone_absolute);
  const F limit2 = limit * limit;
  const auto bounds_nothing = (!t.valid) | (!axis.ok) | (limit2 >= F(margins::cone_hemisphere));
  const V3<F> zero{F(0.0f), F(0.0f), F(0.0f)};
  return {pick(bounds_nothing, zero, axis.n), xsimd::select(bounds_nothing, F(INFINITY), limit2)};
}

// cone_test and exact_test are also the prepared frames' per-block tests
// (kernels/simd/prepared.hpp): always inlined, so that their batches stay in
// registers there too (docs/xsimd.md §4).
template <class F>
[[gnu::always_inline]] inline typename F::batch_bool_type cone_test(const ConeCap<F>& cap, const V3<F>& h) {
  const V3<F> to_h = h - cap.axis;
  return dot(to_h, to_h) <= cap.limit2;
}

template <class F>
typename F::batch_bool_type cone_accepts(const SphericalTriangle<F>& t, const V3<F>& h) {
  return cone_test(cone_cap(t), h);
}

template <class F> F reach_from_corner(const F& chord1, const F& chord2) {
  const F farther = larger(chord1, chord2);
  return xsimd::select(farther < F(margins::convex_cap_chord), farther, F(2.0f));
}

template <class F> F edge_tolerance(const F& reach_from, const F& reach_to, const F& chord) {
  const F widened = chord + F(margins::exact_length_slack);
  const F far = (((reach_from + reach_to) + widened) + F(2.0f * margins::exact_length_slack)) * F(margins::exact_corner) +
                widened * F(margins::exact_edge);
  const F reach = larger(reach_from, reach_to);
  const F g = divide(F(1.0f), F(1.0f) - F(0.5f) * (reach * reach));
  const F near = ((F(1.0f) + g) * F(margins::exact_corner) + F(margins::exact_edge)) * widened;
  return xsimd::select(reach < F(margins::convex_cap_chord), smaller(near, far), far);
}

template <class F>
struct EdgePlanes {
  V3<F> normal[3];
  F tolerance[3];
};

template <class F> EdgePlanes<F> exact_planes(const SphericalTriangle<F>& t) {
  const auto positive = t.det > F(0.0f);
  const auto hostile = !t.valid;
  const V3<F> zero{F(0.0f), F(0.0f), F(0.0f)};
  const F reach_a = reach_from_corner(t.length_ab, t.length_ca);
  const F reach_b = reach_from_corner(t.length_ab, t.length_bc);
  const F reach_c = reach_from_corner(t.length_bc, t.length_ca);
  EdgePlanes<F> e;
  e.normal[0] = pick(hostile, zero, pick(positive, t.normal_ab, -t.normal_ab));
  e.normal[1] = pick(hostile, zero, pick(positive, t.normal_bc, -t.normal_bc));
  e.normal[2] = pick(hostile, zero, pick(positive, t.normal_ca, -t.normal_ca));
  e.tolerance[0] = xsimd::select(hostile, F(INFINITY), edge_tolerance(reach_a, reach_b, t.length_ab));
  e.tolerance[1] = xsimd::select(hostile, F(INFINITY), edge_tolerance(reach_b, reach_c, t.length_bc));
  e.tolerance[2] = xsimd::select(hostile, F(INFINITY), edge_tolerance(reach_c, reach_a, t.length_ca));
  return e;
}

template <class F>
[[gnu::always_inline]] inline typename F::batch_bool_type exact_test(const EdgePlanes<F>& e, const V3<F>& h) {
  return (dot(e.normal[0], h) >= negated(e.tolerance[0])) & (dot(e.normal[1], h) >= negated(e.tolerance[1])) &
         (dot(e.normal[2], h) >= negated(e.tolerance[2]));
}

template <class F>
typename F::batch_bool_type exact_accepts(const SphericalTriangle<F>& t, const V3<F>& h) {
  return exact_test(exact_planes(t), h);
}

// The projection plane per lane: which coordinate is dropped, as two masks
// (axis 1 = y, axis 2 = z; neither = x), and the triangle's side of it.
template <class F>
struct Projection {
  using M = typename F::batch_bool_type;
  M axis_y, axis_z;
  M positive;
};

template <class F> V2<F> project(const V3<F>& v, const Projection<F>& p) {
  return {xsimd::select(p.axis_z, v.x, xsimd::select(p.axis_y, v.z, v.y)),
          xsimd::select(p.axis_z, v.y, xsimd::select(p.axis_y, v.x, v.z))};
}
template <class F> F along_axis(const V3<F>& v, const Projection<F>& p) {
  return xsimd::select(p.axis_z, v.z, xsimd::select(p.axis_y, v.y, v.x));
}

template <class F> Projection<F> dominant_projection(const SphericalTriangle<F>& t) {
  const V3<F> sum = (t.a + t.b) + t.c;
  const F x = xsimd::abs(sum.x), y = xsimd::abs(sum.y), z = xsimd::abs(sum.z);
  Projection<F> p;
  p.axis_z = z > larger(x, y);
  p.axis_y = (y > x) & !p.axis_z;
  p.positive = along_axis(sum, p) >= F(0.0f);
  return p;
}

template <class F> Projection<F> xoy_projection(const SphericalTriangle<F>& t) {
  Projection<F> p;
  p.axis_z = F(0.0f) == F(0.0f);  // all lanes true
  p.axis_y = !p.axis_z;
  p.positive = (t.a.z + t.b.z) + t.c.z >= F(0.0f);
  return p;
}

template <class F>
typename F::batch_bool_type same_hemisphere(const Projection<F>& p, const V3<F>& h) {
  return on_kept_side(along_axis(h, p), p.positive);
}

template <class F>
struct BoundingLines {
  Line<F> line[3];
  typename F::batch_bool_type keep_positive[3];
};

template <class F>
BoundingLines<F> paper_lines(const SphericalTriangle<F>& t, const Projection<F>& p) {
  const V3<F>* from[3] = {&t.a, &t.b, &t.c};
  const V3<F>* to[3] = {&t.b, &t.c, &t.a};
  const V3<F>* opposite[3] = {&t.c, &t.a, &t.b};
  BoundingLines<F> lines;
  for (int i = 0; i < 3; ++i) {
    Line<F> line = chord_slope(project(*from[i], p), project(*to[i], p));
    const V2<F> m = project(bisector(*from[i], *to[i]).n, p);
    line.b = intercept_through(m, line.k, line.steep);
    lines.line[i] = line;
    lines.keep_positive[i] = side_value(project(*opposite[i], p), line) >= F(0.0f);
  }
  return lines;
}

template <class F>
typename F::batch_bool_type safe_decidable(const SphericalTriangle<F>& t, const Projection<F>& p) {
  const auto inside = [&](const V3<F>& n) {
    const F w = along_axis(n, p);
    return xsimd::select(p.positive, w, negated(w)) > F(margins::safe_min_axis);
  };
  return inside(t.a) & inside(t.b) & inside(t.c);
}

template <class F>
BoundingLines<F> safe_lines(const SphericalTriangle<F>& t, const Projection<F>& p) {
  const V3<F>* from[3] = {&t.a, &t.b, &t.c};
  const V3<F>* to[3] = {&t.b, &t.c, &t.a};
  const V3<F>* opposite[3] = {&t.c, &t.a, &t.b};
  V2<F> hull[9];
  F shortest_sum2;
  for (int i = 0; i < 3; ++i) {
    const V3<F> sum = *from[i] + *to[i];
    const F sum2 = dot(sum, sum);
    shortest_sum2 = i == 0 ? sum2 : smaller(shortest_sum2, sum2);
    const V2<F> m = project(normalize(sum).n, p);
    const V2<F> a = project(*from[i], p), b = project(*to[i], p);
    const V2<F> half_chord = (b - a) * F(0.5f);
    hull[i] = a;
    hull[3 + 2 * i] = m - half_chord;
    hull[4 + 2 * i] = m + half_chord;
  }
  const F margin =
      F(margins::safe_absolute) + divide(F(margins::safe_per_bisector), square_root(shortest_sum2));

  BoundingLines<F> lines;
  for (int i = 0; i < 3; ++i) {
    const V2<F> a = project(*from[i], p);
    Line<F> line = chord_slope(a, project(*to[i], p));
    const auto keep_positive = intercept_through(project(*opposite[i], p), line.k, line.steep) -
                                   intercept_through(a, line.k, line.steep) >= F(0.0f);
    F lowest = intercept_through(hull[0], line.k, line.steep), highest = lowest;
    for (int j = 1; j < 9; ++j) {
      const F b = intercept_through(hull[j], line.k, line.steep);
      lowest = smaller(lowest, b);
      highest = larger(highest, b);
    }
    line.b = xsimd::select(keep_positive, lowest - margin, highest + margin);
    lines.line[i] = line;
    lines.keep_positive[i] = keep_positive;
  }
  return lines;
}

template <class F>
typename F::batch_bool_type inside_lines(const BoundingLines<F>& lines, const V2<F>& h) {
  return on_kept_side(side_value(h, lines.line[0]), lines.keep_positive[0]) &
         on_kept_side(side_value(h, lines.line[1]), lines.keep_positive[1]) &
         on_kept_side(side_value(h, lines.line[2]), lines.keep_positive[2]);
}

}  // namespace glint::GLINT_ISA_NAMESPACE
