// The culled scan's block tests (src/scan_blocks.cpp): which of n caps,
// each given by a centre and the square of its chord limit, hold a unit h,
// as one bit per cap. The arithmetic is the scalar reference's, lane by lane
// (kernels/reference/prepared.cpp, chord_tests), so every ISA sets the same
// bits.
#pragma once

#include <cstddef>
#include <cstdint>

#include "lanes.hpp"

namespace glint::GLINT_ISA_NAMESPACE {

template <class Arch>
struct ChordKernel {
  using L = Lanes<Arch>;
  using F = typename L::F;
  static constexpr std::size_t width = L::width;
  static_assert(64 % width == 0, "a word's 64 caps are whole steps");

  // bits[w] bit j: cap 64 w + j holds h, for caps [0, n); a word's bits past
  // n are zero.
  static void chord_tests(const float* x, const float* y, const float* z, const float* limit2, std::size_t n,
                          const float h[3], std::uint64_t* bits) {
    const F hx(h[0]), hy(h[1]), hz(h[2]);
    for (std::size_t w = 0; 64 * w < n; ++w) {
      std::uint64_t word = 0;
      for (std::size_t j = 0; j < 64 && 64 * w + j < n; j += width) {
        const std::size_t i = 64 * w + j, m = n - i < width ? n - i : width;
        const F dx = L::load(x + i, m) - hx, dy = L::load(y + i, m) - hy, dz = L::load(z + i, m) - hz;
        const auto holds = (dx * dx + dy * dy) + dz * dz <= L::load(limit2 + i, m);
        const std::uint64_t lanes = m == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << m) - 1;
        word |= (std::uint64_t(L::bits(holds)) & lanes) << j;
      }
      bits[w] = word;
    }
  }
};

}  // namespace glint::GLINT_ISA_NAMESPACE
