// Independent reference ("oracle") for the question glint answers: does the
// direction H lie in the closed spherical triangle spanned by the vertex
// normals Na, Nb, Nc? It does not include or use glint, only the standard
// library and GLM's vector types. Written for the tests; the tool includes it
// too, as the ground truth of `glint detect --truth-samples` and the figures
// (tools/truth.cpp), so the shipped numbers and the tests share one oracle.
//
// Definition used (docs/method.md §1, §5.2 `exact` without τ). The closed spherical
// triangle is the positive hull {αNa + βNb + γNc : α, β, γ >= 0} of the three
// normals. With D = det(Na, Nb, Nc) != 0, write H = αNa + βNb + γNc; then
//   det(Na, Nb, H) = γ·D,  det(Nb, Nc, H) = α·D,  det(Nc, Na, H) = β·D,
// so with s = sign(D):
//   inside  <=>  s·det(Na,Nb,H) >= 0 && s·det(Nb,Nc,H) >= 0 && s·det(Nc,Na,H) >= 0.
// Signs of determinants are invariant under positive scaling of any argument,
// so the float inputs are used as given: no normalization, no rounding.
//
// Precision. Every answer of this header is the *exact* answer for the float
// inputs as given (all finite floats, normal or denormal, any magnitude):
// - det3() evaluates a determinant in plain double. A product of two floats is
//   exact in double; the rest is rounded. Its error is bounded by
//   det3_error_bound() = 8·2^-53 · Σ|a_i·b_j·c_k| over the six terms (the
//   analysis gives γ_4 = 4u/(1-4u) with u = 2^-53; 8u leaves room for the
//   rounding of the bound itself and for FMA contraction). For unit vectors
//   that is <= ~1e-15 absolute: far below float's relative rounding of 6e-8, so a
//   configuration that double decides by more than the bound is decided, and
//   far below anything a float kernel can resolve.
// - But a *plain* double evaluation is not enough for an oracle: H exactly at
//   a corner or exactly on an edge makes a determinant exactly zero, and
//   double may compute it as ±1e-17 and call a corner "outside" (the
//   octant corners are computed exactly, but generic float corners are not).
//   So det3_sign() uses det3() only when |det3| > det3_error_bound() (then the
//   sign is certain) and otherwise decides the sign with an error-free
//   expansion (det3_expansion(): each term as an FMA-exact two-double product,
//   summed with Shewchuk's Grow-Expansion). The expansion is exact for all
//   finite float inputs: float·float·float products lie in [2^-447, 2^384] or
//   are zero, far from double's overflow and underflow.
// - inside_double() therefore returns the same answer as inside_exact() (pure
//   expansion, kept for cross-checking the filter), at plain-double cost in
//   all but boundary cases. "Degenerate" means D == 0 exactly (for the float
//   inputs), which is also what "D == 0 in double" means once double's answer
//   is certified.
//
// Requirements: IEEE double with round-to-nearest, evaluated in double
// (FLT_EVAL_METHOD 0: x86-64 SSE, AArch64) and no -ffast-math; checked below.
#pragma once

#include <array>
#include <cfloat>
#include <cmath>
#include <limits>
#include <optional>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#if defined(__FAST_MATH__)
#error "tests/support/oracle.hpp needs IEEE arithmetic: do not build tests with -ffast-math"
#endif
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD != 0
#error "tests/support/oracle.hpp needs double evaluated in double (FLT_EVAL_METHOD == 0)"
#endif

namespace glint::test {

static_assert(std::numeric_limits<double>::is_iec559, "oracle needs IEEE-754 double");
static_assert(std::numeric_limits<float>::is_iec559, "oracle needs IEEE-754 float");

// True when every component is finite and at least one is non-zero.
inline bool usable(glm::vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) &&
         (v.x != 0.0f || v.y != 0.0f || v.z != 0.0f);
}

// det(a, b, c) = a · (b × c), in plain double (products of two floats exact,
// everything after rounded). Error: see det3_error_bound().
inline double det3(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const double ax = a.x, ay = a.y, az = a.z;
  const double bx = b.x, by = b.y, bz = b.z;
  const double cx = c.x, cy = c.y, cz = c.z;
  return ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx);
}

// Bound on |det3(a,b,c) - det(a,b,c)| (exact det of the float inputs).
inline double det3_error_bound(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const double ax = std::fabs(double(a.x)), ay = std::fabs(double(a.y)), az = std::fabs(double(a.z));
  const double bx = std::fabs(double(b.x)), by = std::fabs(double(b.y)), bz = std::fabs(double(b.z));
  const double cx = std::fabs(double(c.x)), cy = std::fabs(double(c.y)), cz = std::fabs(double(c.z));
  const double permanent =
      ax * (by * cz + bz * cy) + ay * (bz * cx + bx * cz) + az * (bx * cy + by * cx);
  constexpr double u = 0x1p-53;
  return 8.0 * u * permanent;
}

// A nonoverlapping expansion: the exact value is the sum of c[0..n), stored in
// increasing magnitude (zeros may be interspersed).
struct Expansion {
  std::array<double, 12> c{};
  int n = 0;
  // Sign of the exact sum: that of the largest-magnitude non-zero component.
  int sign() const {
    for (int i = n - 1; i >= 0; --i) {
      if (c[i] > 0.0) return 1;
      if (c[i] < 0.0) return -1;
    }
    return 0;
  }
  // The sum rounded (summing from the smallest component, in long double):
  // accurate to far better than double's rounding, for diagnostics only.
  long double estimate() const {
    long double s = 0.0L;
    for (int i = 0; i < n; ++i) s += c[i];
    return s;
  }
};

namespace detail {

// Knuth's TwoSum: s + e == a + b exactly, |e| <= ulp(s)/2.
inline void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bv = s - a;
  const double av = s - bv;
  e = (a - av) + (b - bv);
}

// p + e == a * b exactly (no underflow/overflow in our ranges).
inline void two_prod(double a, double b, double& p, double& e) {
  p = a * b;
  e = std::fma(a, b, -p);
}

// Shewchuk's Grow-Expansion: add q to the expansion x, exactly.
inline void grow(Expansion& x, double q) {
  for (int i = 0; i < x.n; ++i) {
    double s, e;
    two_sum(q, x.c[i], s, e);
    x.c[i] = e;
    q = s;
  }
  x.c[x.n++] = q;
}

inline void add_term(Expansion& x, float f1, float f2, float f3, bool negate) {
  const double p12 = double(f1) * double(f2);  // exact: 24+24 bits <= 53
  double p, e;
  two_prod(p12, double(f3), p, e);
  if (negate) {
    p = -p;
    e = -e;
  }
  grow(x, e);
  grow(x, p);
}

}  // namespace detail

// det(a, b, c) as an exact expansion of the six float triple products.
inline Expansion det3_expansion(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  Expansion x;
  detail::add_term(x, a.x, b.y, c.z, false);
  detail::add_term(x, a.x, b.z, c.y, true);
  detail::add_term(x, a.y, b.z, c.x, false);
  detail::add_term(x, a.y, b.x, c.z, true);
  detail::add_term(x, a.z, b.x, c.y, false);
  detail::add_term(x, a.z, b.y, c.x, true);
  return x;
}

// Exact sign of det(a, b, c) by expansion only (for finite inputs).
inline int det3_sign_exact(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  return det3_expansion(a, b, c).sign();
}

// Exact sign of det(a, b, c): double when certain, expansion otherwise.
inline int det3_sign(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const double d = det3(a, b, c);
  const double bound = det3_error_bound(a, b, c);
  if (d > bound) return 1;
  if (d < -bound) return -1;
  return det3_sign_exact(a, b, c);
}

namespace detail {

template <class SignFn>
std::optional<bool> inside_with(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 h,
                                SignFn sign) {
  if (!usable(a) || !usable(b) || !usable(c) || !usable(h)) return std::nullopt;
  const int s = sign(a, b, c);
  if (s == 0) return std::nullopt;
  return s * sign(a, b, h) >= 0 && s * sign(b, c, h) >= 0 && s * sign(c, a, h) >= 0;
}

}  // namespace detail

// Truth: H in the closed spherical triangle (positive hull of a, b, c).
// nullopt when an input has a non-finite component or is the zero vector, or
// when det(a, b, c) == 0 (three normals on one great circle, or repeated):
// undecidable by this oracle. Exact for the float inputs (see top of file);
// invariant under positive scaling of any input and under the orientation of
// (a, b, c).
inline std::optional<bool> inside_double(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 h) {
  return detail::inside_with(a, b, c, h, [](glm::vec3 p, glm::vec3 q, glm::vec3 r) {
    return det3_sign(p, q, r);
  });
}

// Same answer, computed by expansion only (no double filter): a cross-check
// of inside_double()'s filter.
inline std::optional<bool> inside_exact(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 h) {
  return detail::inside_with(a, b, c, h, [](glm::vec3 p, glm::vec3 q, glm::vec3 r) {
    return det3_sign_exact(p, q, r);
  });
}

}  // namespace glint::test
