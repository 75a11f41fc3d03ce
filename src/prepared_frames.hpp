// Internal: the frame of detect(Prepared, h) over a range of its triangles,
// for callers that consume its bytes block by block while they are in L1
// (the index's scan, src/normal_index.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "glint/glint.hpp"

namespace glint::detail {

struct PreparedFrames {
  // Writes out[0..count) = the bytes detect(p, h, out) writes for triangles
  // [first, first + count), side tables included. unit_h is unit length
  // (the caller handles a hostile h); first + count <= p.size().
  static void detect_range(const Prepared& p, const float unit_h[3], std::size_t first, std::size_t count,
                           std::uint8_t* out);
  // The main frame alone over [first, first + count): detect_range's bytes
  // for the triangles whose route is prepared::main_pass (the others' bytes
  // are the main frame's, which their side table would replace).
  static void main_range(const Prepared& p, const float unit_h[3], std::size_t first, std::size_t count,
                         std::uint8_t* out);
  // detect_range and main_range as bits (bit j % 64 of words[j / 64] for
  // triangle first + j; (count + 63) / 64 words, bits past count zero): the
  // index's scans read them as indices (src/hit_bits.hpp), without a byte
  // per triangle written and read back.
  static void detect_range_bits(const Prepared& p, const float unit_h[3], std::size_t first, std::size_t count,
                                std::uint64_t* words);
  static void main_range_bits(const Prepared& p, const float unit_h[3], std::size_t first, std::size_t count,
                              std::uint64_t* words);
  // Entries [entry, entry + count) of side table `route` (prepared::to_cone
  // or prepared::to_exact): out[e] = the byte of the triangle at
  // side_positions(p, route)[entry + e].
  static void side_entries(const Prepared& p, std::uint8_t route, const float unit_h[3], std::size_t entry,
                           std::size_t count, std::uint8_t* out);
  // The same as bits: bit e % 64 of words[e / 64] for entry entry + e
  // ((count + 63) / 64 words, bits past count zero).
  static void side_entries_bits(const Prepared& p, std::uint8_t route, const float unit_h[3], std::size_t entry,
                                std::size_t count, std::uint64_t* words);
  // Asks the memory system for the data main_range (route prepared::main_pass,
  // from position `at`) or side_entries (a side route, from entry `at`) will
  // read for `count` triangles, without waiting for it: the culled scan's
  // runs are short and far apart, so the hardware prefetchers never see
  // them coming (docs/index.md §1, "The scan's blocks").
  static void prefetch(const Prepared& p, std::uint8_t route, std::size_t at, std::size_t count);
  // The positions side table `route` holds, ascending.
  static std::span<const std::uint32_t> side_positions(const Prepared& p, std::uint8_t route);
};

}  // namespace glint::detail
