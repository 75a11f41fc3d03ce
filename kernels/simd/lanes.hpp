// Moving data between SoA arrays and registers, `n` <= width lanes at a time.
// A full block is one unaligned load or store; a partial one (the tail of a
// batch) goes through a zero-filled aligned buffer, so no array is read or
// written past its `count`.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>

#include <xsimd/xsimd.hpp>

#ifndef GLINT_ISA_NAMESPACE
#error "kernels/simd is compiled per ISA: define GLINT_ISA_NAMESPACE before including it"
#endif

// The kernels' entry points inline everything they call, so that no xsimd
// batch goes through the stack between helpers (docs/xsimd.md §4). Off in
// sanitized builds (cmake/GlintKernels.cmake, GLINT_FLATTEN_KERNELS): there
// the instrumented, flattened functions took ASan + UBSan 50x the compile
// time of a Release build, and speed is not what those builds are for. The
// bytes are the same either way (-ffp-contract=off holds whatever is inlined).
#if !defined(GLINT_FLATTEN_KERNELS) || GLINT_FLATTEN_KERNELS
#define GLINT_FLATTEN [[gnu::flatten]]
#else
#define GLINT_FLATTEN
#endif

namespace glint::detail {
// One byte (0 or 1) per bit of an 8-bit mask, little-endian: byte i = bit i.
// Data defined once in dispatch/byte_of_bit.cpp, shared by every ISA.
extern const std::array<std::uint64_t, 256> kByteOfBit;
}  // namespace glint::detail

namespace glint::GLINT_ISA_NAMESPACE {

// The ISA-specific pieces, for the one ISA this translation unit targets
// (each dispatch/<isa>.cpp is compiled with its own -m flags; AArch64 builds
// have one, NEON, which needs none). widen: 4/8/16 flag words to int32 lanes;
// as_float_mask: an int32 comparison's mask as a float mask, no conversion;
// mask_bits: bit i = lane i of a float mask.
#if defined(__AVX512F__)
inline constexpr std::size_t kIntrinsicWidth = 16;
// Table lookups with a per-lane index (the prepared projected frame): the
// 8-entry table is held twice, as vpermps reads the index's low 4 bits.
inline constexpr bool kHasLookup = true;
inline constexpr bool kHasByteLookup = false;
inline constexpr bool kSignBitSelect = false;  // masks are mask registers
inline __m512 lookup(__m512 table, __m512i index) { return _mm512_permutexvar_ps(index, table); }
inline __m512i widen(const std::uint16_t* p) {
  return _mm512_cvtepu16_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
}
inline __mmask16 as_float_mask(__mmask16 m) { return m; }
inline unsigned mask_bits(__mmask16 m) { return m; }  // the mask register already is the bits
#elif defined(__AVX2__)
inline constexpr std::size_t kIntrinsicWidth = 8;
inline constexpr bool kHasLookup = true;  // vpermps reads the index's low 3 bits
inline constexpr bool kHasByteLookup = false;
inline constexpr bool kSignBitSelect = true;  // vblendvps and vmovmskps read the sign bit only
inline __m256 lookup(__m256 table, __m256i index) { return _mm256_permutevar8x32_ps(table, index); }
inline __m256i widen(const std::uint16_t* p) {
  return _mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
}
inline __m256 as_float_mask(__m256i m) { return _mm256_castsi256_ps(m); }
inline unsigned mask_bits(__m256 m) { return static_cast<unsigned>(_mm256_movemask_ps(m)); }
#elif defined(__aarch64__)
inline constexpr std::size_t kIntrinsicWidth = 4;
inline constexpr bool kHasLookup = false;
inline constexpr bool kHasByteLookup = false;
inline constexpr bool kSignBitSelect = false;  // vbslq selects bit by bit: masks must be whole lanes
inline int32x4_t widen(const std::uint16_t* p) { return vreinterpretq_s32_u32(vmovl_u16(vld1_u16(p))); }
// xsimd's batch_bool<float, neon64> and batch_bool<int32_t, neon64> both hold
// a uint32x4_t of all-ones/all-zeros lanes: the same register serves both.
inline uint32x4_t as_float_mask(uint32x4_t m) { return m; }
// NEON has no movemask: keep lane i's bit i (lanes are all-ones or zero) and
// add the four lanes across the register.
inline unsigned mask_bits(uint32x4_t m) {
  static constexpr std::uint32_t lane_bit[4] = {1, 2, 4, 8};
  return vaddvq_u32(vandq_u32(m, vld1q_u32(lane_bit)));
}
#else
inline constexpr std::size_t kIntrinsicWidth = 4;
inline constexpr bool kHasLookup = false;
inline constexpr bool kSignBitSelect = true;  // blendvps and movmskps read the sign bit only
// No per-lane float lookup, but pshufb (SSSE3) is a per-byte one within 16
// bytes: it reads bits 0-3 of each index byte (and zeroes the byte for bit
// 7). Enough for a 4-float table (byte indices 4e .. 4e + 3 pick entry e)
// and for a table of 8 sign bits.
inline constexpr bool kHasByteLookup = true;
// Lane i: entry (code[i] >> 1) & 3 of a 4-float table. (code & 6) times
// 0x02020202 is 4e in every byte of the lane (no carries: 4e <= 12), and
// or-ing 0x03020100 numbers the bytes. The factor is hidden from GCC, which
// otherwise spells the multiplication as six shifts and adds.
inline __m128 entry_lookup(__m128 table, __m128i code) {
  __m128i in_every_byte = _mm_set1_epi32(0x02020202);
  __asm__("" : "+x"(in_every_byte));
  const __m128i base = _mm_mullo_epi32(_mm_and_si128(code, _mm_set1_epi32(6)), in_every_byte);
  const __m128i bytes = _mm_or_si128(base, _mm_set1_epi32(0x03020100));
  return _mm_castsi128_ps(_mm_shuffle_epi8(_mm_castps_si128(table), bytes));
}
// Lane i's sign bit: byte code[i] & 7 of the table. That index goes to byte
// 3 of its lane, the sign bit's byte; the other bytes read byte 0, which
// only the sign-bit readers of the result ignore.
inline __m128 sign_lookup(__m128i table, __m128i code) {
  const __m128i at_sign_byte = _mm_and_si128(_mm_slli_epi32(code, 24), _mm_set1_epi32(0x07000000));
  return _mm_castsi128_ps(_mm_shuffle_epi8(table, at_sign_byte));
}
inline __m128i widen(const std::uint16_t* p) {
  return _mm_cvtepu16_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)));
}
inline __m128 as_float_mask(__m128i m) { return _mm_castsi128_ps(m); }
inline unsigned mask_bits(__m128 m) { return static_cast<unsigned>(_mm_movemask_ps(m)); }
#endif

template <class Arch>
struct Lanes {
  using F = xsimd::batch<float, Arch>;
  using I = xsimd::batch<std::int32_t, Arch>;
  using M = xsimd::batch_bool<float, Arch>;
  static constexpr std::size_t width = F::size;
  static_assert(width == kIntrinsicWidth, "the xsimd arch must match this TU's -m flags");

  static F load(const float* p, std::size_t n) {
    if (n == width) return xsimd::load_unaligned<Arch>(p);
    alignas(64) float buffer[width] = {};
    std::memcpy(buffer, p, n * sizeof(float));
    return xsimd::load_aligned<Arch>(buffer);
  }

  static void store(float* p, const F& v, std::size_t n) {
    if (n == width) return v.store_unaligned(p);
    alignas(64) float buffer[width];
    v.store_aligned(buffer);
    std::memcpy(p, buffer, n * sizeof(float));
  }

  // Flag words, zero-extended to one int32 lane each.
  static I load_flags(const std::uint16_t* p, std::size_t n) {
    alignas(64) std::uint16_t buffer[width] = {};
    if (n < width) {
      std::memcpy(buffer, p, n * sizeof(std::uint16_t));
      p = buffer;
    }
    return widen(p);
  }
  // Lanes whose flag word has `bit` set, as a float mask (a reinterpretation
  // of the integer comparison's register, no conversion).
  static M flag(const I& flags, std::uint16_t bit) {
    return as_float_mask((flags & I(std::int32_t(bit))) == I(std::int32_t(bit)));
  }

  // The same lanes as flag(), as a mask only for xsimd::select and for & |
  // ! with other masks whose result goes to select or store_bytes: where
  // those read just the sign bit (SSE4.1, AVX2), the flag bit shifted there,
  // one instruction instead of two.
  static M select_flag(const I& flags, std::uint16_t bit) {
    if constexpr (kSignBitSelect) {
      const I moved = flags << (31 - __builtin_ctz(bit));
      return M(as_float_mask(static_cast<typename I::register_type>(moved)));
    } else {
      return flag(flags, bit);
    }
  }

  // Where `bit` is set, the float sign bit alone (-0.0f), else +0.0f: x ^
  // sign_where(...) is x negated exactly in those lanes (the bits of -x).
  static F sign_where(const I& flags, std::uint16_t bit) {
    const I moved = flags << (31 - __builtin_ctz(bit));
    return xsimd::bitwise_cast<F>(moved & I(std::int32_t(0x80000000u)));
  }

  // A 4-float table for entry_lookup4 (only where kHasByteLookup).
  static F table4(const float (&t)[4]) {
    static_assert(width == 4, "one pshufb table: a 16-byte register");
    return xsimd::load_unaligned<Arch>(t);
  }
  // Lane i: entry (code[i] >> 1) & 3 of the table (bits 1-2 of a flag word).
  static F entry_lookup4(const F& table, const I& code) {
    return F(entry_lookup(static_cast<typename F::register_type>(table), static_cast<typename I::register_type>(code)));
  }

  // A table of 8 truths for sign_lookup8 (only where kHasByteLookup): byte j
  // of the pshufb table has its top bit set when t[j & 7].
  static I sign_table8(const bool (&t)[8]) {
    static_assert(width == 4, "one pshufb table: a 16-byte register");
    std::uint8_t bytes[16];
    for (int j = 0; j < 16; ++j) bytes[j] = t[j & 7] ? 0x80 : 0;
    alignas(16) std::int32_t words[width];
    std::memcpy(words, bytes, sizeof bytes);
    return xsimd::load_aligned<Arch>(words);
  }
  // Lane i: t[code[i] & 7], as a mask valid only where select_flag's is
  // (its sign bit is the truth, its other bits are unspecified).
  static M sign_lookup8(const I& table, const I& code) {
    return M(sign_lookup(static_cast<typename I::register_type>(table), static_cast<typename I::register_type>(code)));
  }

  // An 8-entry table for lookup(): entry i & 7 for every index i the
  // instruction can read.
  static F table8(const float (&t)[8]) {
    alignas(64) float buffer[width];
    for (std::size_t i = 0; i < width; ++i) buffer[i] = t[i % 8];
    return xsimd::load_aligned<Arch>(buffer);
  }
  // Lane i: entry (index[i] & 7) of the table (only where kHasLookup).
  static F lookup8(const F& table, const I& index) {
    return F(lookup(static_cast<typename F::register_type>(table), static_cast<typename I::register_type>(index)));
  }
  // The inverse: bit where m is set, 0 elsewhere, as int32 lanes.
  static I bit_where(const M& m, std::uint16_t bit) {
    return xsimd::batch_cast<std::int32_t>(xsimd::select(m, F(float(bit)), F(0.0f)));
  }
  static void store_flags(std::uint16_t* p, const I& flags, std::size_t n) {
    alignas(64) std::int32_t buffer[width];
    flags.store_aligned(buffer);
    for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint16_t>(buffer[i]);
  }

  static unsigned bits(const M& m) { return mask_bits(static_cast<typename M::register_type>(m)); }

  // One byte per lane, 1 where m is set.
  static void store_bytes(std::uint8_t* out, const M& m, std::size_t n) {
    const unsigned mask = bits(m);
    std::uint8_t bytes[16];
    for (std::size_t i = 0; i < width; i += 8) {
      const std::uint64_t eight = detail::kByteOfBit[(mask >> i) & 0xffu];
      std::memcpy(bytes + i, &eight, 8);
    }
    if (n == width)
      std::memcpy(out, bytes, width);  // a constant size: one store, not a call
    else
      std::memcpy(out, bytes, n);
  }
  // One Placement code per lane: covering -> 4; else inside*2 + crossing.
  static void store_placements(std::uint8_t* out, const M& covering, const M& inside, const M& crossing,
                               std::size_t n) {
    const unsigned c = bits(covering), i = bits(inside) & ~c, x = bits(crossing) & ~c;
    std::uint8_t bytes[16];
    for (std::size_t k = 0; k < width; k += 8) {
      // Bytes are 0/1 in each word, so the shifts and adds never carry.
      const std::uint64_t word = (detail::kByteOfBit[(c >> k) & 0xffu] << 2) +
                                 (detail::kByteOfBit[(i >> k) & 0xffu] << 1) + detail::kByteOfBit[(x >> k) & 0xffu];
      std::memcpy(bytes + k, &word, 8);
    }
    std::memcpy(out, bytes, n);
  }
};

}  // namespace glint::GLINT_ISA_NAMESPACE
