// Division and square root, correctly rounded (IEEE 754, round to nearest) on
// every ISA, so that each lane rounds as the scalar reference's `/` and
// std::sqrt do. The kernels call these, never xsimd's operator/ or
// xsimd::sqrt on floats.
//
// Why not xsimd's own (docs/xsimd.md §6): on x86 they are divps/sqrtps (and their AVX, AVX-512
// forms), correctly rounded. On AArch64, xsimd 8.1 is not: neon64 overrides
// division and sqrt only for double (vdivq_f64, vsqrtq_f64) and inherits the
// float versions of its 32-bit ARM base, xsimd/arch/xsimd_neon.hpp, written for
// ARMv7 NEON, which has no vector divide or square root: there a / b is
// a * (vrecpeq_f32(b) refined by two vrecpsq_f32 Newton steps), and sqrt(x) is
// x times a vrsqrteq_f32 estimate refined by vrsqrtsq_f32 steps. Those are
// not correctly rounded. Measured under qemu-aarch64 on 400,000 random floats
// in [0.1, 10): 40% of the quotients (by up to 2 ulp) and 35% of the roots
// differ from the correctly rounded ones, 1 / 1e-39 gives -inf and sqrt(inf)
// NaN; with them, conformance.neon found 408 differing results. AArch64's own
// FDIV and FSQRT vector instructions (vdivq_f32, vsqrtq_f32) are correctly
// rounded: those are used there.
//
// The other xsimd operations the kernels use are exact on NEON as on x86:
// + - * (vaddq/vsubq/vmulq_f32; kept unfused by -ffp-contract=off, since GCC's
// arm_neon.h writes them as plain C operators), abs (vabsq_f32: sign bit only), comparisons (vceqq/vcltq/vcleq/vcgtq/vcgeq_f32,
// != as NOT of ==: true for NaN as on x86 and in C++), select (vbslq_f32, a
// bitwise blend), the mask logic (vandq/vorrq/vmvnq_u32), any (vmaxvq_u32)
// and batch_cast<int32_t> of small integral floats (vcvtq_s32_f32, exact). xsimd's
// min and max (vminq/vmaxq_f32, which treat NaN unlike x86's minps) are not
// used: kernels/simd/geometry.hpp takes larger/smaller with select, as the
// reference does.
//
// Unary minus is not used either: xsimd 8.1's AVX-512 negation is 0 - x
// (xsimd_avx512f.hpp's generic neg), which turns +0 into +0 and keeps a NaN's
// sign, where the scalar -x flips the sign bit of every value (SSE, AVX and
// NEON flip it too). Prepared data stored -k as +0 on AVX-512 where the
// reference stored -0. negated() flips the sign bit on every ISA.
#pragma once

#include <xsimd/xsimd.hpp>

#ifndef GLINT_ISA_NAMESPACE
#error "kernels/simd is compiled per ISA: define GLINT_ISA_NAMESPACE before including it"
#endif

namespace glint::GLINT_ISA_NAMESPACE {

// -x as C++ computes it for a float or double: the sign bit flipped, zeros
// and NaNs included.
template <class T, class A>
xsimd::batch<T, A> negated(const xsimd::batch<T, A>& x) {
  return x ^ xsimd::batch<T, A>(T(-0.0));
}

#if defined(__aarch64__)
template <class A>
xsimd::batch<float, A> divide(const xsimd::batch<float, A>& a, const xsimd::batch<float, A>& b) {
  return vdivq_f32(a, b);
}
template <class A> xsimd::batch<float, A> square_root(const xsimd::batch<float, A>& x) { return vsqrtq_f32(x); }
#else
template <class A>
xsimd::batch<float, A> divide(const xsimd::batch<float, A>& a, const xsimd::batch<float, A>& b) {
  return a / b;
}
template <class A> xsimd::batch<float, A> square_root(const xsimd::batch<float, A>& x) { return xsimd::sqrt(x); }
#endif

}  // namespace glint::GLINT_ISA_NAMESPACE
