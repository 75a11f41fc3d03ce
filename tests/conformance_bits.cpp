// Per-ISA conformance of the prepared frames' packed form (part of
// glint_conformance): PreparedFrames::detect_range_bits and main_range_bits,
// which the index's scans read as indices, against the bytes of the fused
// scalar reference (detect_range_bits) and of the ISA's own byte frame
// (main_range_bits, whose side-route triangles hold the main frame's
// verdict, 0 for every h). Every method, random and adversarial triangles, special h,
// whole ranges and ranges at every awkward start and length; each word
// written whole (bits past the count zero) and none written past
// (count + 63) / 64.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "kernels/prepared_layout.hpp"
#include "kernels/reference/geometry.hpp"
#include "src/hit_bits.hpp"
#include "src/prepared_frames.hpp"
#include "src/ranked_ids.hpp"
#include "src/scan_blocks.hpp"
#include "support/conformance.hpp"
#include "support/generators.hpp"
#include "support/soa.hpp"

namespace {

using glint::Isa;
using glint::Method;
using glint::detail::PreparedFrames;

constexpr std::uint64_t kGuard = 0xA5A5A5A5A5A5A5A5ull;

// The bits one of the *_bits frames writes for [first, first + count), in
// words that start out as guards, checked for what lies past the range.
template <class Frame>
std::vector<std::uint64_t> bits_of(std::size_t first, std::size_t count, Frame frame) {
  const std::size_t words = (count + 63) / 64;
  std::vector<std::uint64_t> w(words + 2, kGuard);
  frame(first, count, w.data());
  CHECK(w[words] == kGuard);  // nothing past the range's words
  CHECK(w[words + 1] == kGuard);
  if (count % 64) CHECK((w[words - 1] >> (count % 64)) == 0);  // bits past count zero
  w.resize(words);
  return w;
}

// First j in [0, count) whose bit differs from (bytes[first + j] != 0), or -1.
long first_mismatch(const std::vector<std::uint64_t>& w, const std::uint8_t* bytes, std::size_t first,
                    std::size_t count) {
  for (std::size_t j = 0; j < count; ++j)
    if (bool(w[j / 64] >> (j % 64) & 1) != (bytes[first + j] != 0)) return long(j);
  return -1;
}

// Ranges of an n-triangle frame: the whole, and starts and lengths around
// words and SIMD blocks (the sink's word boundaries), and random ones.
std::vector<std::pair<std::size_t, std::size_t>> ranges(std::size_t n, std::mt19937_64& rng) {
  std::vector<std::pair<std::size_t, std::size_t>> r = {{0, n}};
  for (std::size_t first : {std::size_t{1}, std::size_t{3}, std::size_t{15}, std::size_t{16}, std::size_t{63},
                            std::size_t{64}, std::size_t{65}, n / 3})
    for (std::size_t count : {std::size_t{1}, std::size_t{7}, std::size_t{63}, std::size_t{64}, std::size_t{65},
                              std::size_t{200}, std::size_t{4097}})
      if (first + count <= n) r.emplace_back(first, count);
  for (int i = 0; i < 8 && n > 0; ++i) {
    const std::size_t first = rng() % n, count = 1 + rng() % (n - first);
    r.emplace_back(first, count);
  }
  return r;
}

void require_bits(const glint::test::Soa& s, const std::vector<glm::vec3>& hs, const char* corpus) {
  std::mt19937_64 rng(23);
  for (Method m : glint::all_methods) {
    CAPTURE(glint::to_string(m));
    CAPTURE(corpus);
    glint::force_isa(glint::test::g_isa);
    const glint::Prepared p = glint::prepare(m, s.view());
    for (const glm::vec3& h : hs) {
      const glint::reference::Unit unit = glint::reference::normalize(h);
      if (!unit.ok) continue;  // detect's own answer (all 1), never a frame
      const float u[3] = {unit.n.x, unit.n.y, unit.n.z};
      std::vector<std::uint8_t> expect(s.size()), main_bytes(s.size());
      glint::force_isa(Isa::scalar);
      glint::detect(m, s.view(), h, expect);
      glint::force_isa(glint::test::g_isa);
      if (s.size()) PreparedFrames::main_range(p, u, 0, s.size(), main_bytes.data());
      // A side-table triangle's main form rejects every h: detect_range_bits
      // only sets its side hits (src/prepared.cpp, set_side_hits).
      for (const std::uint8_t route : {glint::prepared::to_cone, glint::prepared::to_exact})
        for (const std::uint32_t at : PreparedFrames::side_positions(p, route)) {
          CAPTURE(at);
          CHECK(main_bytes[at] == 0);
        }
      for (auto [first, count] : ranges(s.size(), rng)) {
        CAPTURE(first);
        CAPTURE(count);
        const auto detected = bits_of(first, count, [&](std::size_t f, std::size_t c, std::uint64_t* w) {
          PreparedFrames::detect_range_bits(p, u, f, c, w);
        });
        CHECK(first_mismatch(detected, expect.data(), first, count) == -1);
        const auto main = bits_of(first, count, [&](std::size_t f, std::size_t c, std::uint64_t* w) {
          PreparedFrames::main_range_bits(p, u, f, c, w);
        });
        CHECK(first_mismatch(main, main_bytes.data(), first, count) == -1);
      }
    }
  }
}

}  // namespace

TEST_CASE("prepared frames as bits: every method, random and adversarial, every range") {
  std::mt19937_64 rng(20261216);
  const glint::test::Soa random = glint::test::random_corpus(rng, glint::test::g_random_count / 10);  // 10^5; 10^4 with --small (qemu)
  std::vector<glm::vec3> hs;
  for (int i = 0; i < 3; ++i) hs.push_back(glint::test::detail::to_f(glint::test::random_unit_d(rng)));
  require_bits(random, hs, "random");
  require_bits(glint::test::adversarial_corpus(), glint::test::special_vectors(), "adversarial");
}

// src/hit_bits.hpp against a loop over every bit: counts around words,
// first near 2^32, words empty, full, with bit 63 alone, sparse and dense;
// words mostly empty (the bunny's scan: a hit in one word of six); nothing
// written past the count plus its slack.
TEST_CASE("set_bit_indices: every count around words, every kind of word") {
  std::mt19937_64 rng(64);
  for (std::size_t count : {0, 1, 63, 64, 65, 127, 128, 129, 300, 4096, 4097, 4160, 16384}) {
    for (int kind = 0; kind < 7; ++kind) {
      std::vector<std::uint64_t> words((count + 63) / 64);
      for (std::uint64_t& w : words)
        w = kind == 0 ? 0 : kind == 1 ? ~0ull : kind == 2 ? 1ull << 63 : kind == 3 ? (rng() & rng() & rng() & rng())
                : kind == 6 ? (rng() % 6 == 0 ? rng() & rng() & rng() : 0)
                            : rng();
      if (count % 64 && !words.empty()) words.back() &= (1ull << (count % 64)) - 1;  // the contract: bits past count zero
      for (std::uint32_t first : {0u, 1000u, std::uint32_t(0xFFFFFFFFu - count)}) {
        std::vector<std::uint32_t> expect;
        for (std::size_t i = 0; i < count; ++i)
          if (words[i / 64] >> (i % 64) & 1) expect.push_back(first + std::uint32_t(i));
        std::vector<std::uint32_t> out(count + glint::detail::kSetBitIndicesSlack + 1, 0xDEADBEEF);
        const std::size_t k = glint::detail::set_bit_indices(words.data(), count, first, out.data());
        CAPTURE(count);
        CAPTURE(kind);
        REQUIRE(k == expect.size());
        CHECK(std::equal(expect.begin(), expect.end(), out.begin()));
        CHECK(out.back() == 0xDEADBEEF);  // past count + slack
      }
    }
  }
}

// src/scan_blocks.cpp's sort of the culled scan's hits against std::sort:
// distinct ids in any order, a word of 1 to 64 of them, ids at the ends of
// words and of the 4096-id summary words, n from 1 to past 2^20; one thread's
// calls in a row, larger and smaller n mixed (its bitmap must be all zero
// again after each call, whatever it held).
TEST_CASE("sort_by_bitmap: distinct ids in any order, words of every density, calls in a row") {
  std::mt19937_64 rng(4096);
  for (int call = 0; call < 400; ++call) {
    const std::size_t n = call % 7 == 0 ? 1 + rng() % 64 : call % 7 == 1 ? (std::size_t{1} << 20) + rng() % 100000
                                                                          : 1 + rng() % 300000;
    std::vector<std::uint32_t> ids;
    const int kind = call % 5;
    if (kind == 0) {  // sparse, uniform
      for (std::size_t m = rng() % 2000; m; --m) ids.push_back(std::uint32_t(rng() % n));
    } else if (kind == 1) {  // whole words, and their neighbours
      for (int w = int(rng() % 20); w; --w) {
        const std::size_t base = (rng() % ((n + 63) / 64)) * 64;
        for (std::size_t i = base; i < std::min(n, base + 64); ++i) ids.push_back(std::uint32_t(i));
      }
    } else if (kind == 2) {  // the ends: 0, n - 1, words' and summary words' first and last ids
      for (std::size_t i : {std::size_t{0}, n - 1, std::size_t{63}, std::size_t{64}, std::size_t{4095},
                            std::size_t{4096}, std::size_t{4159}, n / 2})
        if (i < n) ids.push_back(std::uint32_t(i));
    } else if (kind == 3) {  // clustered runs of 1 to 8 bits a word
      for (int r = int(rng() % 300); r; --r) {
        const std::size_t at = rng() % n;
        for (std::size_t j = 0, len = 1 + rng() % 8; j < len && at + j < n; ++j) ids.push_back(std::uint32_t(at + j));
      }
    } else {  // dense: most of a small n
      for (std::size_t i = 0; i < n && i < 5000; ++i)
        if (rng() % 4) ids.push_back(std::uint32_t(i));
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    std::vector<std::uint32_t> hits = ids;
    std::shuffle(hits.begin(), hits.end(), rng);
    glint::detail::sort_by_bitmap(n, hits);
    CAPTURE(call);
    CAPTURE(n);
    REQUIRE(hits == ids);
  }
}

// src/ranked_ids.cpp's merge of the always-hit triangles into a query's
// sorted hits: disjoint ascending lists of every size from 0, one all below
// or all above the other, interleaved one by one and in runs (longer and
// shorter than the kCopy entries each copy moves, and exactly that long),
// and a bound n just above the largest index or far above it.
TEST_CASE("RankedIds: rank, and merge_into for disjoint ascending lists of every shape") {
  using glint::detail::RankedIds;
  std::mt19937_64 rng(8);
  for (int call = 0; call < 800; ++call) {
    const std::size_t total = call < 20 ? std::size_t(call) : std::size_t(rng() % 3000);
    std::vector<std::uint32_t> hits, more;
    const int shape = call % 5;
    const std::size_t run = shape == 4 ? RankedIds::kCopy : 1 + rng() % 40;
    for (std::size_t i = 0; i < total; ++i) {
      const bool to_hits = shape == 0   ? rng() % 2 == 0                // one by one
                           : shape == 1 ? (i / run) % 2 == 0            // runs
                           : shape == 2 ? i < total / 3                 // hits below
                           : shape == 3 ? i >= total - total / 5        // hits above
                                        : (i % (run + 1)) == run;       // runs of exactly kCopy
      (to_hits ? hits : more).push_back(std::uint32_t(3 * i + rng() % 3));
    }
    const std::size_t n = 3 * total + 3 + (call % 3 == 0 ? rng() % 5000 : 0);
    const RankedIds ranked(more, n);
    REQUIRE(ranked.size() == more.size());
    for (int probe = 0; probe < 20 && n > 0; ++probe) {
      const std::uint32_t t = std::uint32_t(rng() % n);
      const auto below = std::size_t(std::lower_bound(more.begin(), more.end(), t) - more.begin());
      REQUIRE(ranked.rank(t) == below);
    }
    std::vector<std::uint32_t> expect = hits;
    expect.insert(expect.end(), more.begin(), more.end());
    std::sort(expect.begin(), expect.end());
    ranked.merge_into(hits);
    CAPTURE(call);
    REQUIRE(hits == expect);
  }
  REQUIRE_THROWS_AS(RankedIds({3, 2}, 10), std::logic_error);
  REQUIRE_THROWS_AS(RankedIds({3, 10}, 10), std::logic_error);
}
