// Vector helpers of the SIMD kernels: the reference's kernels/reference/
// geometry.hpp, lane-parallel. Same operations, same order, so every lane
// rounds exactly as the reference does. Compiled once per ISA inside
// namespace glint::GLINT_ISA_NAMESPACE (set by the including dispatch/ file).
#pragma once

#include <cfloat>

#include <xsimd/xsimd.hpp>

#include "ieee_ops.hpp"

#ifndef GLINT_ISA_NAMESPACE
#error "kernels/simd is compiled per ISA: define GLINT_ISA_NAMESPACE before including it"
#endif

namespace glint::GLINT_ISA_NAMESPACE {

template <class F>
struct V3 {
  F x, y, z;
};
template <class F>
struct V2 {
  F x, y;
};

template <class F> V3<F> operator+(const V3<F>& a, const V3<F>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class F> V3<F> operator-(const V3<F>& a, const V3<F>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class F> V3<F> operator-(const V3<F>& a) { return {negated(a.x), negated(a.y), negated(a.z)}; }
template <class F> V3<F> operator/(const V3<F>& a, const F& s) {
  return {divide(a.x, s), divide(a.y, s), divide(a.z, s)};
}
template <class F> V3<F> operator*(const V3<F>& a, const F& s) { return {a.x * s, a.y * s, a.z * s}; }
template <class F> V2<F> operator+(const V2<F>& a, const V2<F>& b) { return {a.x + b.x, a.y + b.y}; }
template <class F> V2<F> operator-(const V2<F>& a, const V2<F>& b) { return {a.x - b.x, a.y - b.y}; }
template <class F> V2<F> operator*(const V2<F>& a, const F& s) { return {a.x * s, a.y * s}; }

template <class F> F dot(const V3<F>& a, const V3<F>& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
template <class F> V3<F> cross(const V3<F>& a, const V3<F>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

template <class F> F larger(const F& a, const F& b) { return xsimd::select(a > b, a, b); }
template <class F> F smaller(const F& a, const F& b) { return xsimd::select(a < b, a, b); }

template <class F, class M> V3<F> pick(const M& m, const V3<F>& a, const V3<F>& b) {
  return {xsimd::select(m, a.x, b.x), xsimd::select(m, a.y, b.y), xsimd::select(m, a.z, b.z)};
}

template <class F> auto finite(const F& x) { return xsimd::abs(x) <= F(FLT_MAX); }
template <class F> auto finite(const V3<F>& v) { return finite(v.x) & finite(v.y) & finite(v.z); }

template <class F>
struct Unit {
  V3<F> n;
  typename F::batch_bool_type ok;
};

// See reference::normalize: pre-scale by the largest |component|, then divide.
template <class F> Unit<F> normalize(const V3<F>& v) {
  const F m = larger(larger(xsimd::abs(v.x), xsimd::abs(v.y)), xsimd::abs(v.z));
  const V3<F> s = v / m;
  const F length = square_root(dot(s, s));
  return {s / length, finite(v) & (m > F(0.0f))};
}

}  // namespace glint::GLINT_ISA_NAMESPACE
