// Internal: packed frame verdicts (PreparedFrames::*_bits) as ascending
// indices, for the index's scans (src/normal_index.cpp, src/scan_blocks.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

namespace glint::detail {

// Room set_bit_indices needs in `out` past the count it returns.
inline constexpr std::size_t kSetBitIndicesSlack = 4;

// Writes first + i, ascending, for every set bit i of words[0, (count + 63)
// / 64), whose bits past count are zero; returns how many. out has room for
// the count + kSetBitIndicesSlack: entries past the count are scratch.
//
// Each word takes four tzcnt steps unconditionally, k advancing only past
// real bits (mask | 1 << 63 keeps tzcnt defined past the last one), and
// loops only while bits remain: a word of up to four hits, nearly every
// word of a scan (about 1.4 per nonzero word on the scanned dragon, 3 on
// the spider's 5% hits), costs no mispredicted branch. A branch on each
// word's emptiness, or a loop per bit, mispredicted at every hit and cost
// the plain scan a tenth of its time.
inline std::size_t set_bit_indices(const std::uint64_t* words, std::size_t count, std::uint32_t first,
                                   std::uint32_t* out) {
  constexpr std::uint64_t top = std::uint64_t{1} << 63;
  std::size_t k = 0;
  for (std::size_t w = 0; 64 * w < count; ++w) {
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
  return k;
}

}  // namespace glint::detail
