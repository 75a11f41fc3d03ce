// Internal: packed frame verdicts (PreparedFrames::*_bits) as ascending
// indices, for the index's scans (src/normal_index.cpp, src/scan_blocks.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

namespace glint::detail {

// Room set_bit_indices needs in `out` past the count it returns.
inline constexpr std::size_t kSetBitIndicesSlack = 1;

// Writes first + i, ascending, for every set bit i of words[0, (count + 63)
// / 64), whose bits past count are zero; returns how many. out has room for
// the count + kSetBitIndicesSlack: entries past the count are scratch.
//
// Each word takes one tzcnt step unconditionally, k advancing only past a
// real bit (mask | 1 << 63 keeps tzcnt defined on an empty word), and loops
// only while bits remain. A sparse frame's words (a scan's hits are spread
// thin: about 1.4 per nonzero 64 on the scanned dragon, fewer on small
// meshes) hold none or one, so the loop's branch is predictable and an
// empty word costs no more than a hit: a branch on each word's emptiness
// mispredicted at every hit and cost the plain scan a tenth of its time.
inline std::size_t set_bit_indices(const std::uint64_t* words, std::size_t count, std::uint32_t first,
                                   std::uint32_t* out) {
  constexpr std::uint64_t top = std::uint64_t{1} << 63;
  std::size_t k = 0;
  for (std::size_t w = 0; 64 * w < count; ++w) {
    std::uint64_t bits = words[w];
    const std::uint32_t base = first + std::uint32_t(64 * w);
    out[k] = base + std::uint32_t(__builtin_ctzll(bits | top));
    k += bits != 0;
    bits &= bits - 1;
    while (bits) {
      out[k++] = base + std::uint32_t(__builtin_ctzll(bits));
      bits &= bits - 1;
    }
  }
  return k;
}

}  // namespace glint::detail
