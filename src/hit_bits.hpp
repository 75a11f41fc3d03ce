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
// A word that holds hits (a scanned mesh's are spread thin: about 1.4 per
// nonzero 64 on the dragon) takes four tzcnt steps unconditionally, k
// advancing only past real bits, so a word of at most four costs no
// mispredicted loop exit; mask | 1 << 63 keeps tzcnt defined past the last
// bit. An empty word costs a load and a predictable branch.
inline std::size_t set_bit_indices(const std::uint64_t* words, std::size_t count, std::uint32_t first,
                                   std::uint32_t* out) {
  constexpr std::uint64_t top = std::uint64_t{1} << 63;
  std::size_t k = 0;
  for (std::size_t w = 0; 64 * w < count; ++w) {
    std::uint64_t bits = words[w];
    if (!bits) continue;
    const std::uint32_t base = first + std::uint32_t(64 * w);
    do {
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
