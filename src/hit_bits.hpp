// Internal: packed frame verdicts (PreparedFrames::*_bits) as ascending
// indices, for the index's scans (src/normal_index.cpp, src/scan_blocks.cpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace glint::detail {

// Room set_bit_indices needs in `out` past the count it returns.
inline constexpr std::size_t kSetBitIndicesSlack = 4;

// Writes first + i, ascending, for every set bit i of words[0, (count + 63)
// / 64), whose bits past count are zero; returns how many. out has room for
// the count + kSetBitIndicesSlack: entries past the count are scratch.
//
// Two passes per 64 words. The first lists the words that hold a bit, one
// step per word and no branch (the position is written always, the count
// advances only past a nonzero word). The second takes four tzcnt steps per
// listed word unconditionally, k advancing only past real bits (mask |
// 1 << 63 keeps tzcnt defined past the last one), and loops only while bits
// remain: a word of up to four hits, nearly every nonzero word of a scan
// (about 1.4 per nonzero word on the scanned dragon, 3 on the spider's 5%
// hits), costs no mispredicted branch. A branch on each word's emptiness,
// or a loop per bit, mispredicted at every hit and cost the plain scan a
// tenth of its time; four steps on every word, empty or not, cost the
// bunny's sparse hits (10 in 58 words) 12% of its query, where the list
// costs a quarter of that.
inline std::size_t set_bit_indices(const std::uint64_t* words, std::size_t count, std::uint32_t first,
                                   std::uint32_t* out) {
  constexpr std::uint64_t top = std::uint64_t{1} << 63;
  const std::size_t word_count = (count + 63) / 64;
  std::size_t k = 0;
  for (std::size_t w0 = 0; w0 < word_count; w0 += 64) {
    const std::size_t end = std::min<std::size_t>(word_count, w0 + 64);
    std::uint8_t live[64];
    std::size_t lives = 0;
    for (std::size_t w = w0; w < end; ++w) {
      live[lives] = std::uint8_t(w - w0);
      lives += words[w] != 0;
    }
    for (std::size_t j = 0; j < lives; ++j) {
      const std::size_t w = w0 + live[j];
      std::uint64_t bits = words[w];
      const std::uint32_t base = first + std::uint32_t(64 * w);
      do {
#pragma GCC unroll 4  // -O2 keeps loops rolled
        for (int r = 0; r < 4; ++r) {
          out[k] = base + std::uint32_t(__builtin_ctzll(bits | top));
          k += bits != 0;
          bits &= bits - 1;
        }
      } while (bits);
    }
  }
  return k;
}

}  // namespace glint::detail
