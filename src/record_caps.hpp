// A cell record's own cap, in 8 bytes: the query tests it against h before
// it stages the record's normals for the fused kernel (docs/index.md §1,
// "A record's cap"; why skipping a record is exact: docs/index.md §2).
//
// A query reads every record of the cells within a level's cap radius of h,
// but only about one in five of those records has h inside its own cap (on
// the default scene at 983K triangles, 21 of 96 for `safe`): the others'
// caps lie elsewhere in the cells read. The fused kernel on a record costs
// about 9 ns for `safe` (3 for `exact`); the cap test, a float chord test
// of a decoded centre, a few tenths of a nanosecond.
//
// The centre is quantized to int16 components (k / 32767); the limit is
// the squared chord bound below, rounded up to a bfloat16 (the upper 16 bits
// of a float). Decoding is exact integer-to-float arithmetic plus one float
// product, the same in the build (which sizes the limit for the decoded
// centre) and in the query.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include "cube_map.hpp"

namespace glint::detail {

struct RecordCap {
  std::int16_t x, y, z;   // the centre, component * 32767, rounded
  std::uint16_t limit2;   // the squared chord limit's upper 16 bits, rounded up
};
static_assert(sizeof(RecordCap) == 8);

// The pad of a record's chord bound (docs/index.md §2, "Why skipping a
// record is exact"): the kernels' float unit h is within 5.5u (3.3e-7) of
// dir(h) as the block test's proof bounds it, and the float chord test
// rounds the chord by a factor below 1 + 1.8e-7 (1e-13 more for subnormal
// squares). Unlike a block's float-rounded centre, the decoded centre's
// offset is measured exactly, so 3.6e-7 and 2e-7 cover both. Probes on caps'
// edges (tests/test_index_scan.cpp, "a record's cap test") spend over a
// quarter of the pad, so a quarter of it fails them.
inline constexpr double kRecordChordPad = 3.6e-7, kRecordChordSlope = 2e-7;

inline float decode_component(std::int16_t q) { return float(q) * (1.0f / 32767.0f); }
inline float decode_limit2(std::uint16_t bits) { return std::bit_cast<float>(std::uint32_t(bits) << 16); }

// The record cap of the widened cap `cap` (unit centre, radius in [0, pi]):
// every h whose direction is within cap.radius of cap.centre passes the
// float chord test (x - h0)^2 + (y - h1)^2 + (z - h2)^2 <= limit2 against
// the decoded centre (x, y, z) (docs/index.md §2, "Why skipping a record is
// exact").
inline RecordCap record_cap(const Cap& cap) {
  // (Any rounding of the centre will do: the limit is sized for the decoded
  // centre. Truncation of x + 1/2 toward zero, not lround, a libm call that
  // cost the build a tenth of its time.)
  // A unit centre's components lie in [-1, 1], so c * 32767 + 1/2 stays
  // below 32768; anything else (no filed cap has it) is clamped to 0 and
  // stores +inf, which passes every h.
  const auto usable = [](double c) { return c >= -1.0 && c <= 1.0; };
  const bool centred = usable(cap.centre[0]) && usable(cap.centre[1]) && usable(cap.centre[2]);
  const auto quantize = [&](double c) {
    return centred ? std::int16_t(c * 32767.0 + (c < 0 ? -0.5 : 0.5)) : std::int16_t(0);
  };
  RecordCap r;
  r.x = quantize(cap.centre[0]);
  r.y = quantize(cap.centre[1]);
  r.z = quantize(cap.centre[2]);
  constexpr double kPi = 3.14159265358979323846;
  if (!centred || !(cap.radius < kPi - 1e-6)) {
    r.limit2 = 0x7f80;  // +inf: every h passes
    return r;
  }
  // |dir(h) - c| <= 2 sin(radius / 2) <= radius, and the decoded centre is
  // `off` from c: by the triangle inequality |dir(h) - q| <= radius + off.
  const double dx = double(decode_component(r.x)) - cap.centre[0], dy = double(decode_component(r.y)) - cap.centre[1],
               dz = double(decode_component(r.z)) - cap.centre[2];
  const double off = std::sqrt(dx * dx + dy * dy + dz * dz) * (1 + 1e-15);
  const double chord = cap.radius + off, limit = chord + kRecordChordPad + kRecordChordSlope * chord;
  const double limit2 = limit * limit * (1 + 1e-15);
  // Rounded up to a float (a positive float's next bit pattern is the next
  // float up), then to its upper 16 bits the same way.
  std::uint32_t bits = std::bit_cast<std::uint32_t>(float(limit2));
  bits += double(std::bit_cast<float>(bits)) < limit2;
  r.limit2 = std::uint16_t((bits >> 16) + ((bits & 0xffffu) != 0));
  return r;
}

}  // namespace glint::detail
