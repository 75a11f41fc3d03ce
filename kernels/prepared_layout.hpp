// The prepared (two-phase) form of each method (docs/method.md §8), shared by the
// reference, the SIMD kernels and src/prepared.cpp. Everything is SoA: one
// array per field, `count` entries each.
//
// Projected methods (paper_xoy, paper, safe): 6 floats + a 16-bit code per
// triangle (below). Per frame, for each line i: (sigma*primary -
// k'[i]*secondary) - b'[i] >= 0; plus the hemisphere check on the axis
// coordinate.
// exact: three oriented edge normals and their tolerances: 12 floats.
// cone: the cap's axis and squared chord limit: 4 floats.
//
// Triangles the main form cannot decide (degenerate ones: the cone rule;
// those safe cannot decide in projection: exact) are routed at prepare time
// to a side table holding that form for just them, evaluated after the main
// pass. Their main form rejects every h (projected: k' = 0, b' = +inf on
// every line; exact: zero normals, tolerance -inf), so a frame writing bits
// only sets the side table's hits (src/prepared.cpp, set_side_hits). Hostile
// triangles (non-finite, zero) are encoded to accept always.
#pragma once

#include <cstdint>

namespace glint::prepared {

// The 16-bit code of a projected triangle. h's components are named by
// index 0, 1, 2 (x, y, z); a triangle drops axis a and keeps u = (a + 1) % 3,
// v = (a + 2) % 3 as its plane's (x, y) (kernels/reference/projection.cpp).
//
//   bits 0-2   hemisphere: 2a + (triangle on the axis's negative side)
//   bits 3-14  line l in bits 3 + 4l ... 6 + 4l:
//                +0  the line keeps its <= 0 side (its sign: sigma = -1)
//                +1, +2  P, the h component that is the line's primary
//                    coordinate (v, or u when steep), in binary
//                +3  the line is not steep (then its secondary is u, else v)
//   bit 15     accept every h (a hostile triangle)
//
// A line's k and b are stored multiplied by its sigma (+1 keeps >= 0), so the
// frame tests one inequality, fl(fl(sigma*p - fl(k'*s)) - b') >= 0, instead of
// choosing between >= 0 and <= 0. That is the reference's f = fl(fl(p -
// fl(k*s)) - b) times sigma, exactly: round-to-nearest is symmetric (fl(-x)
// = -fl(x), also when results flush to zero), so with k' = -k, b' = -b the
// three roundings are those of f negated, except that an exact zero
// difference is +0 on both sides; a comparison with 0 does not see the sign
// of a zero, and NaN fails both tests. So f <= 0 holds exactly when the
// folded value is >= 0. The hemisphere test is sigma_h * h_a >= 0 likewise
// (h_a >= 0 or h_a <= 0, signed zeros passing both).
//
// Both indices are ready to serve as table lookups of a frame with one h:
// sigma*p is entry (code >> (3 + 4l)) & 7 of T1 = (hx, -hx, hy, -hy, hz,
// -hz, 1, 1), s is entry (code >> (4 + 4l)) & 7 of T2 = (hy, hz, hx, 0, hz,
// hx, hy, 0), and sigma_h * h_a is entry code & 7 of T1.
inline constexpr int line_shift0 = 3;   // line l's field starts at bit line_shift0 + 4l
inline constexpr std::uint16_t hemisphere_negative = 1u << 0;
inline constexpr std::uint16_t accept_all = 1u << 15;
inline constexpr std::uint16_t line_negative(int l) { return std::uint16_t(1u << (line_shift0 + 4 * l)); }
inline constexpr std::uint16_t line_not_steep(int l) { return std::uint16_t(1u << (line_shift0 + 4 * l + 3)); }
inline constexpr int axis_of(std::uint16_t code) { return (code >> 1) & 3; }
inline constexpr int primary_of(std::uint16_t code, int l) { return (code >> (line_shift0 + 4 * l + 1)) & 3; }
// The code of a triangle that drops `axis`, on its positive side or not,
// whose line l is steep[l] and keeps its >= 0 side when keep[l].
inline constexpr std::uint16_t code_of(int axis, bool positive, const bool steep[3], const bool keep[3]) {
  unsigned c = unsigned(2 * axis) | (positive ? 0u : 1u);
  for (int l = 0; l < 3; ++l) {
    const unsigned p = unsigned(steep[l] ? (axis + 1) % 3 : (axis + 2) % 3);
    c |= ((keep[l] ? 0u : 1u) | (p << 1) | (steep[l] ? 0u : 8u)) << (line_shift0 + 4 * l);
  }
  return std::uint16_t(c);
}

// Where prepare sends a triangle.
enum Route : std::uint8_t { main_pass = 0, to_cone = 1, to_exact = 2 };

struct ProjectedLines {
  float* k[3];  // sigma * k of line l
  float* b[3];  // sigma * b of line l
  std::uint16_t* flags;  // the code above
};
struct ExactPlanes {
  float* normal[9];  // n_ab.xyz, n_bc.xyz, n_ca.xyz, oriented inward
  float* tolerance[3];
};
struct ConeCaps {
  float* axis[3];
  float* limit2;  // +inf: accept every h
};

}  // namespace glint::prepared
