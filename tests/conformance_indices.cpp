// Per-ISA conformance of nonzero_indices (part of glint_conformance), the
// kernel that turns a frame's bytes into the index's hits: the ISA's table
// entry against the scalar reference's, index for index, over every count
// from 0 to 200 and around 4096, every start offset from alignment, kept
// patterns empty, full, single, alternating, dense in one 16-lane group,
// block by block all or nothing, and random, with bytes of every nonzero
// value; nothing written past its scratch slack.
#include <doctest/doctest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "dispatch/kernels.hpp"
#include "support/conformance.hpp"

namespace {

using Pattern = std::vector<std::uint8_t>;

std::vector<Pattern> patterns(std::size_t n, std::mt19937_64& rng) {
  std::vector<Pattern> p(8, Pattern(n, 0));
  std::uniform_int_distribution<int> value(1, 255);
  std::bernoulli_distribution rare(0.05), dense(0.9);
  for (std::size_t i = 0; i < n; ++i) {
    p[1][i] = std::uint8_t(value(rng));                                       // all kept
    p[2][i] = i == 0 ? 1 : 0;                                                  // first only
    p[3][i] = i + 1 == n ? 0x80 : 0;                                           // last only
    p[4][i] = i % 2 ? 4 : 0;                                                   // alternate
    p[5][i] = i % 64 >= 16 && i % 64 < 33 ? 1 : 0;                             // one group and a lane
    p[6][i] = (i / 64) % 2 ? 0 : 0xff;                                         // 64-byte blocks
    p[7][i] = std::uint8_t((i % 3 == 0 ? rare(rng) : dense(rng)) ? value(rng) : 0);  // random
  }
  return p;  // p[0]: none kept
}

}  // namespace

TEST_CASE("nonzero_indices: every count, offset and kept pattern") {
  const glint::dispatch::Kernels& scalar = glint::dispatch::scalar_kernels();
  const glint::dispatch::Kernels& simd = glint::dispatch::kernels_for(glint::test::g_isa);
  REQUIRE(simd.isa == glint::test::g_isa);
  std::mt19937_64 rng(19);
  std::vector<std::size_t> counts;
  for (std::size_t n = 0; n <= 200; ++n) counts.push_back(n);
  for (std::size_t n : {1023, 1024, 1025, 4095, 4096, 4097}) counts.push_back(n);
  constexpr std::uint32_t guard = 0xDEADBEEF;
  for (std::size_t n : counts) {
    for (const Pattern& pattern : patterns(n, rng)) {
      for (std::size_t offset : {0, 1, 15, 33, 63}) {
        // The bytes `offset` into an allocation, nonzero bytes after them
        // that must not be collected; and an exact-size copy, so a read
        // past n is a sanitizer report.
        std::vector<std::uint8_t> storage(offset + n + 64, 0x5A);
        std::uint8_t* bytes = storage.data() + offset;
        std::copy(pattern.begin(), pattern.end(), bytes);
        const std::vector<std::uint8_t> exact_size(pattern);
        const std::uint32_t first = offset == 33 ? 0xFFFF0000u : std::uint32_t(offset * 1000);
        // Past n + slack, guards: the kernel's scratch ends there.
        const std::size_t room = n + glint::dispatch::kNonzeroIndicesSlack;
        std::vector<std::uint32_t> expect(room + 16, guard), got(room + 16, guard);
        const std::size_t e = scalar.nonzero_indices(exact_size.data(), n, first, expect.data());
        const std::size_t g = simd.nonzero_indices(exact_size.data(), n, first, got.data());
        const std::size_t g2 = simd.nonzero_indices(bytes, n, first, got.data());
        CAPTURE(n);
        CAPTURE(offset);
        REQUIRE(e == g);
        REQUIRE(e == g2);
        std::size_t ones = 0;
        for (std::uint8_t b : pattern) ones += b != 0;
        REQUIRE(e == ones);  // the reference against the pattern itself
        REQUIRE(std::equal(expect.begin(), expect.begin() + std::ptrdiff_t(e), got.begin()));
        for (std::size_t i = e; i < room + 16; ++i) REQUIRE(expect[i] == guard);  // the reference writes no scratch
        for (std::size_t i = room; i < room + 16; ++i) REQUIRE(got[i] == guard);
      }
    }
  }
}
