// The paper's formulas (1)-(3), lane-parallel (kernels/reference/formulas.hpp
// explains them). The steep/non-steep choice is a per-lane mask, never a branch.
#pragma once

#include "geometry.hpp"

namespace glint::GLINT_ISA_NAMESPACE {

template <class F>
struct Line {
  F k, b;
  typename F::batch_bool_type steep;
};

template <class F, class M> F primary(const V2<F>& p, const M& steep) { return xsimd::select(steep, p.x, p.y); }
template <class F, class M> F secondary(const V2<F>& p, const M& steep) { return xsimd::select(steep, p.y, p.x); }

template <class F, class M> F intercept_through(const V2<F>& p, const F& k, const M& steep) {
  return primary(p, steep) - k * secondary(p, steep);
}

// Formula (1), with coincident points giving k = 0.
template <class F> Line<F> chord_slope(const V2<F>& p, const V2<F>& q) {
  const F dx = q.x - p.x;
  const F dy = q.y - p.y;
  const auto steep = xsimd::abs(dx) < xsimd::abs(dy);
  const F num = xsimd::select(steep, dx, dy);
  const F den = xsimd::select(steep, dy, dx);
  return {xsimd::select(den != F(0.0f), divide(num, den), F(0.0f)), F(0.0f), steep};
}

// Formula (3).
template <class F> Unit<F> bisector(const V3<F>& na, const V3<F>& nb) { return normalize(na + nb); }

template <class F> F side_value(const V2<F>& p, const Line<F>& line) {
  return intercept_through(p, line.k, line.steep) - line.b;
}

template <class F, class M> M on_kept_side(const F& value, const M& keep_positive) {
  return (keep_positive & (value >= F(0.0f))) | ((!keep_positive) & (value <= F(0.0f)));
}

}  // namespace glint::GLINT_ISA_NAMESPACE
