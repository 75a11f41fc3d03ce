// The indices of a frame's accepting triangles: the nonzero bytes of a block
// of kernel output, 64 at a time as a 64-bit mask (one compare per register
// and the ISA's movemask, test or lane sum), then one index per set bit
// (tzcnt), or, on AVX-512 where a 16-lane group keeps many, a compress. The
// index's scan (src/normal_index.cpp) calls it on each block of bytes the
// prepared frame has just written, while they are in L1.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__aarch64__)
#include <arm_neon.h>
#else
#include <immintrin.h>
#endif

#ifndef GLINT_ISA_NAMESPACE
#error "kernels/simd is compiled per ISA: define GLINT_ISA_NAMESPACE before including it"
#endif

namespace glint::GLINT_ISA_NAMESPACE {

struct IndexKernel {
  // Bit i set where b[i] != 0, for b[0..64).
  static std::uint64_t nonzero_mask64(const std::uint8_t* b) {
#if defined(__AVX512BW__)
    const __m512i v = _mm512_loadu_si512(b);
    return _mm512_test_epi8_mask(v, v);
#elif defined(__AVX2__)
    const __m256i zero = _mm256_setzero_si256();
    const auto zeros = [&](int half) {
      const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b + 32 * half));
      return std::uint64_t(std::uint32_t(_mm256_movemask_epi8(_mm256_cmpeq_epi8(v, zero))));
    };
    return ~(zeros(0) | zeros(1) << 32);
#elif defined(__aarch64__)
    // No movemask: vtst makes each nonzero byte 0xff, the AND keeps its bit
    // of a byte's place value (1 << i % 8), and an across-lanes add of each
    // 8-byte half sums those distinct bits into the half's mask byte.
    static constexpr std::uint8_t place[8] = {1, 2, 4, 8, 16, 32, 64, 128};
    const uint8x8_t weight = vld1_u8(place);
    std::uint64_t m = 0;
    for (int q = 0; q < 4; ++q) {
      const uint8x16_t v = vld1q_u8(b + 16 * q);
      const uint8x16_t set = vtstq_u8(v, v);
      m |= std::uint64_t(vaddv_u8(vand_u8(vget_low_u8(set), weight))) << (16 * q);
      m |= std::uint64_t(vaddv_u8(vand_u8(vget_high_u8(set), weight))) << (16 * q + 8);
    }
    return m;
#else
    const __m128i zero = _mm_setzero_si128();
    std::uint64_t zeros = 0;
    for (int q = 0; q < 4; ++q) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + 16 * q));
      zeros |= std::uint64_t(std::uint32_t(_mm_movemask_epi8(_mm_cmpeq_epi8(v, zero)))) << (16 * q);
    }
    return ~zeros;
#endif
  }

  // Whether any of b[0..256) is nonzero: the OR of the stretch's registers
  // and one test, so that an empty stretch (most of them: hits come in runs)
  // costs four to sixteen loads and no mask arithmetic.
  static bool any_nonzero256(const std::uint8_t* b) {
#if defined(__AVX512BW__)
    const auto load = [&](int q) { return _mm512_loadu_si512(b + 64 * q); };
    const __m512i v = _mm512_or_si512(_mm512_or_si512(load(0), load(1)), _mm512_or_si512(load(2), load(3)));
    return _mm512_test_epi8_mask(v, v) != 0;
#elif defined(__AVX2__)
    const auto load = [&](int q) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b + 32 * q)); };
    __m256i v = load(0);
    for (int q = 1; q < 8; ++q) v = _mm256_or_si256(v, load(q));
    return !_mm256_testz_si256(v, v);
#elif defined(__aarch64__)
    uint8x16_t v = vld1q_u8(b);
    for (int q = 1; q < 16; ++q) v = vorrq_u8(v, vld1q_u8(b + 16 * q));
    return vmaxvq_u8(v) != 0;
#else
    const auto load = [&](int q) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + 16 * q)); };
    __m128i v = load(0);
    for (int q = 1; q < 16; ++q) v = _mm_or_si128(v, load(q));
    return _mm_movemask_epi8(_mm_cmpeq_epi8(v, _mm_setzero_si128())) != 0xffff;
#endif
  }

  // Writes base + i for every set bit i of `mask`, ascending; returns the end.
  // Four at a time, the first four unconditionally: a mask with a few bits
  // (a scanned mesh's hits are spread thin, ~1.4 per nonzero mask on the
  // dragon) costs no mispredicted loop exit and few instructions. Entries
  // past the end are scratch: up to 3 more (within out's slack of 8). Past the last bit,
  // mask | 1 << 63 keeps tzcnt defined (63: a scratch value).
  static std::uint32_t* write_bits(std::uint64_t mask, std::uint32_t base, std::uint32_t* to) {
    const int count = __builtin_popcountll(mask);
    std::uint32_t* const end = to + count;
#if defined(__AVX512F__)
    // A dense mask (many hits, or a hostile all-accepting stretch): 16
    // indices per compress, stored under a mask of exactly their count.
    if (count > 16) {
      const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
      for (int q = 0; q < 4; ++q) {
        const auto group = __mmask16((mask >> (16 * q)) & 0xffffu);
        const __m512i index = _mm512_add_epi32(_mm512_set1_epi32(int(base + 16u * unsigned(q))), lane);
        const int kept = __builtin_popcount(unsigned(group));
        _mm512_mask_storeu_epi32(to, __mmask16((1u << kept) - 1u), _mm512_maskz_compress_epi32(group, index));
        to += kept;
      }
      return end;
    }
#endif
    do {
#pragma GCC unroll 4  // -O2 keeps loops rolled
      for (int k = 0; k < 4; ++k) {
        to[k] = base + std::uint32_t(__builtin_ctzll(mask | std::uint64_t{1} << 63));
        mask &= mask - 1;
      }
      to += 4;
    } while (to < end);
    return end;
  }

  // kernels/reference: nonzero_indices. out has room for n + 8 entries
  // (dispatch::kNonzeroIndicesSlack); those past the count are scratch.
  static std::size_t nonzero_indices(const std::uint8_t* bytes, std::size_t n, std::uint32_t first,
                                     std::uint32_t* out) {
    std::uint32_t* to = out;
    std::size_t i = 0;
    // 256 bytes per branch: a scanned mesh's hits come in runs (its
    // triangles are ordered along the surface), so most such stretches are
    // empty and cost one predictable branch instead of four.
    for (; i + 256 <= n; i += 256) {
      if (!any_nonzero256(bytes + i)) continue;
      for (int q = 0; q < 4; ++q)
        if (const std::uint64_t mask = nonzero_mask64(bytes + i + 64 * q))
          to = write_bits(mask, first + std::uint32_t(i + 64 * q), to);
    }
    for (; i + 64 <= n; i += 64) {
      const std::uint64_t mask = nonzero_mask64(bytes + i);
      if (mask) to = write_bits(mask, first + std::uint32_t(i), to);
    }
    if (i < n) {  // the ragged tail, zero-padded: no read past bytes[n)
      std::uint8_t tail[64] = {};
      std::memcpy(tail, bytes + i, n - i);
      to = write_bits(nonzero_mask64(tail), first + std::uint32_t(i), to);
    }
    return std::size_t(to - out);
  }
};

}  // namespace glint::GLINT_ISA_NAMESPACE
