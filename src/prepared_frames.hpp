// Internal: the frame of detect(Prepared, h) over a range of its triangles,
// for callers that consume its bytes block by block while they are in L1
// (the index's scan, src/normal_index.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "glint/glint.hpp"

namespace glint::detail {

struct PreparedFrames {
  // Writes out[0..count) = the bytes detect(p, h, out) writes for triangles
  // [first, first + count), side tables included. unit_h is unit length
  // (the caller handles a hostile h); first + count <= p.size().
  static void detect_range(const Prepared& p, const float unit_h[3], std::size_t first, std::size_t count,
                           std::uint8_t* out);
};

}  // namespace glint::detail
