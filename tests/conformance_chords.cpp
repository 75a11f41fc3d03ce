// Per-ISA conformance of chord_tests (part of glint_conformance), the culled
// scan's block tests (src/scan_blocks.cpp): the ISA's table entry against
// the scalar reference's, bit for bit, for every count from 0 to 200 and
// around 1024 and 4096, unaligned starts, caps whose squared chord to h
// equals their limit exactly or lies one float either side of it, limits
// of 0, +inf and NaN, and random caps; the reference against its formula;
// and no word written past (n + 63) / 64, no bit set past n.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "dispatch/kernels.hpp"
#include "support/conformance.hpp"

namespace {

struct Caps {
  std::vector<float> x, y, z, limit2;
  void push(float cx, float cy, float cz, float l) { x.push_back(cx), y.push_back(cy), z.push_back(cz), limit2.push_back(l); }
};

// n caps around h: a third on their limit's edge (the limit is the float
// squared chord itself, or one float below or above it), the rest random,
// with the special limits sprinkled in.
Caps caps_around(std::size_t n, const float h[3], std::mt19937_64& rng) {
  std::normal_distribution<float> normal;
  std::uniform_real_distribution<float> uniform(0.0f, 4.5f);
  Caps c;
  for (std::size_t i = 0; i < n; ++i) {
    float v[3] = {normal(rng), normal(rng), normal(rng)};
    const float len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (float& e : v) e /= len > 0 ? len : 1.0f;
    const float dx = v[0] - h[0], dy = v[1] - h[1], dz = v[2] - h[2];
    const float d2 = (dx * dx + dy * dy) + dz * dz;  // the kernels' own order
    float limit = uniform(rng);
    switch (i % 9) {
      case 0: limit = d2; break;
      case 1: limit = std::nextafter(d2, 0.0f); break;
      case 2: limit = std::nextafter(d2, INFINITY); break;
      case 3: limit = i % 2 ? 0.0f : INFINITY; break;
      case 4: limit = i % 4 == 0 ? NAN : limit; break;
      default: break;
    }
    c.push(v[0], v[1], v[2], limit);
  }
  return c;
}

}  // namespace

TEST_CASE("chord_tests: every count, offset, edge-of-limit cap and special limit") {
  const glint::dispatch::Kernels& scalar = glint::dispatch::scalar_kernels();
  const glint::dispatch::Kernels& simd = glint::dispatch::kernels_for(glint::test::g_isa);
  REQUIRE(simd.isa == glint::test::g_isa);
  std::mt19937_64 rng(23);
  std::vector<std::size_t> counts;
  for (std::size_t n = 0; n <= 200; ++n) counts.push_back(n);
  for (std::size_t n : {1023, 1024, 1025, 4095, 4096, 4097}) counts.push_back(n);
  const float hs[3][3] = {{0.0f, 0.0f, 1.0f}, {0.6f, -0.8f, 0.0f}, {0.267261f, 0.534522f, -0.801784f}};
  constexpr std::uint64_t guard = 0xDEADBEEFDEADBEEFull;
  std::size_t set_bits = 0;
  for (std::size_t n : counts)
    for (const auto& h : hs)
      for (std::size_t offset : {0, 1, 7}) {
        const Caps caps = caps_around(n + offset, h, rng);
        const float* x = caps.x.data() + offset;
        const float* y = caps.y.data() + offset;
        const float* z = caps.z.data() + offset;
        const float* l = caps.limit2.data() + offset;
        const std::size_t words = (n + 63) / 64;
        std::vector<std::uint64_t> expect(words + 2, guard), got(words + 2, guard);
        scalar.chord_tests(x, y, z, l, n, h, expect.data());
        simd.chord_tests(x, y, z, l, n, h, got.data());
        CAPTURE(n);
        CAPTURE(offset);
        REQUIRE(expect == got);
        REQUIRE(got[words] == guard);
        REQUIRE(got[words + 1] == guard);
        for (std::size_t i = 0; i < n; ++i) {
          const bool bit = expect[i / 64] >> (i % 64) & 1;
          const float dx = x[i] - h[0], dy = y[i] - h[1], dz = z[i] - h[2];
          const float d2 = (dx * dx + dy * dy) + dz * dz;
          REQUIRE(bit == (d2 <= l[i]));  // the reference is its formula
          if (std::isnan(l[i])) REQUIRE(!bit);
          if (l[i] == 0.0f) REQUIRE(bit == (d2 == 0.0f));
          if (std::isinf(l[i])) REQUIRE(bit);
          set_bits += bit;
        }
        if (n % 64) REQUIRE((expect[words - 1] >> (n % 64)) == 0u);  // nothing past n
      }
  CHECK(set_bits > 10000);
}
