// Per-ISA conformance of the prepare kernels' stored bytes (part of
// glint_conformance): every array prepare_projected, prepare_exact and
// prepare_cone write, and every route, compared with the scalar reference's
// byte for byte. The frames' verdicts (tests/conformance.cpp) cannot see a
// zero's sign or a NaN's payload, which the stored data still must share:
// xsimd 8.1's AVX-512 negation is 0 - x, and prepared safe data stored
// -(+0) as +0 there until the kernels negated by sign bit
// (kernels/simd/ieee_ops.hpp, negated()). Only what no frame reads is free:
// an accept_all triangle's lines and its code's other bits.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "dispatch/kernels.hpp"
#include "support/conformance.hpp"
#include "support/soa.hpp"

namespace {

using glint::Method;

// n floats per array, `arrays` arrays, filled with a guard pattern.
struct Arrays {
  std::vector<std::vector<float>> a;
  Arrays(int arrays, std::size_t n) : a(std::size_t(arrays), std::vector<float>(n, -1.2345e-38f)) {}
  float* operator[](int i) { return a[std::size_t(i)].data(); }
};

// First (array, index) whose bytes differ, or (-1, 0); entries where
// unread(j) are skipped.
template <class Unread>
std::pair<int, std::size_t> first_difference(const Arrays& x, const Arrays& y, std::size_t n, Unread unread) {
  for (std::size_t i = 0; i < x.a.size(); ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (!unread(j) && std::memcmp(&x.a[i][j], &y.a[i][j], sizeof(float))) return {int(i), j};
  return {-1, 0};
}
std::pair<int, std::size_t> first_difference(const Arrays& x, const Arrays& y, std::size_t n) {
  return first_difference(x, y, n, [](std::size_t) { return false; });
}

// CHECKs that no array differs; on failure names the array, the triangle and
// both values.
void check_no_difference(std::pair<int, std::size_t> found, const Arrays& x, const Arrays& y,
                         const glint::test::Soa& s, const char* what) {
  const auto [array, at] = found;
  const std::string where = array >= 0 ? std::string(what) + ": array " + std::to_string(array) + ", " +
                                             s.describe(at) + ", reference " + std::to_string(x.a[std::size_t(array)][at]) +
                                             ", ISA's " + std::to_string(y.a[std::size_t(array)][at])
                                       : "";
  CAPTURE(where);
  CHECK(array == -1);
}

void require_same_bytes(const glint::test::Soa& s, const std::string& corpus) {
  CAPTURE(corpus);
  const std::size_t n = s.size();
  const glint::dispatch::Kernels& ref = glint::dispatch::scalar_kernels();
  const glint::dispatch::Kernels& simd = glint::dispatch::kernels_for(glint::test::g_isa);
  for (Method m : {Method::paper_xoy, Method::paper, Method::safe}) {
    CAPTURE(glint::to_string(m));
    Arrays x(6, n), y(6, n);
    std::vector<std::uint16_t> fx(n, 0xBEEF), fy(n, 0xBEEF);
    std::vector<std::uint8_t> rx(n, 0xAB), ry(n, 0xAB);
    ref.prepare_projected(m, s.view(), {{x[0], x[1], x[2]}, {x[3], x[4], x[5]}, fx.data()}, rx.data());
    simd.prepare_projected(m, s.view(), {{y[0], y[1], y[2]}, {y[3], y[4], y[5]}, fy.data()}, ry.data());
    // A triangle coded accept_all (hostile: NaN, Inf, zero corners) has lines
    // no frame reads (kernels/prepared_layout.hpp): the reference leaves NaN
    // there, the SIMD paths whatever their selects give. The code itself
    // must match (below).
    check_no_difference(
        first_difference(x, y, n, [&](std::size_t j) { return (fx[j] & glint::prepared::accept_all) != 0; }), x, y,
        s, "prepare_projected");
    // The code: whole, except that an accept_all triangle's other bits are
    // read by no frame either (its line bits follow its NaN lines).
    const auto code_differs = [&](std::size_t j) {
      constexpr std::uint16_t all = glint::prepared::accept_all;
      return (fx[j] & all) != (fy[j] & all) || (!(fx[j] & all) && fx[j] != fy[j]);
    };
    std::size_t flag_at = 0;
    while (flag_at < n && !code_differs(flag_at)) ++flag_at;
    const std::string flag_where = flag_at < n ? s.describe(flag_at) + " reference code " + std::to_string(fx[flag_at]) +
                                                     ", ISA's " + std::to_string(fy[flag_at])
                                               : "";
    CAPTURE(flag_where);
    CHECK(flag_at == n);
    CHECK(rx == ry);
  }
  {
    Arrays x(12, n), y(12, n);
    std::vector<std::uint8_t> rx(n, 0xAB), ry(n, 0xAB);
    glint::prepared::ExactPlanes px, py;
    for (int i = 0; i < 9; ++i) px.normal[i] = x[i], py.normal[i] = y[i];
    for (int i = 0; i < 3; ++i) px.tolerance[i] = x[9 + i], py.tolerance[i] = y[9 + i];
    ref.prepare_exact(s.view(), px, rx.data());
    simd.prepare_exact(s.view(), py, ry.data());
    check_no_difference(first_difference(x, y, n), x, y, s, "prepare_exact");
    CHECK(rx == ry);
  }
  {
    Arrays x(4, n), y(4, n);
    ref.prepare_cone(s.view(), {{x[0], x[1], x[2]}, x[3]});
    simd.prepare_cone(s.view(), {{y[0], y[1], y[2]}, y[3]});
    check_no_difference(first_difference(x, y, n), x, y, s, "prepare_cone");
  }
}

}  // namespace

TEST_CASE("prepare kernels: every stored byte is the scalar reference's (signed zeros, NaNs)") {
  std::mt19937_64 rng(1216);
  require_same_bytes(glint::test::random_corpus(rng, glint::test::g_random_count / 10), "random");
  require_same_bytes(glint::test::adversarial_corpus(), "adversarial");
  // Zero components of every sign in otherwise ordinary triangles: k and b
  // of axis-aligned chords are +-0.
  glint::test::Soa zeros;
  for (float a : {0.0f, -0.0f})
    for (float b : {0.0f, -0.0f})
      for (float c : {0.0f, -0.0f}) {
        zeros.push({a, b, 1}, {0.01f, b, 1}, {a, 0.01f, 1}, {0, 0, 1});
        zeros.push({1, a, b}, {1, 0.02f, c}, {1, a, 0.02f}, {1, 0, 0});
        zeros.push({a, 1, c}, {0.03f, 1, c}, {a, 1, -0.03f}, {0, 1, 0});
        zeros.push({a, b, -1}, {-0.01f, b, -1}, {a, -0.01f, -1}, {0, 0, -1});
      }
  require_same_bytes(zeros, "signed zeros");
}
