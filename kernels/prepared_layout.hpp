// The prepared (two-phase) form of each method (docs/method.md §8), shared by the
// reference, the SIMD kernels and src/prepared.cpp. Everything is SoA: one
// array per field, `count` entries each.
//
// Projected methods (paper_xoy, paper, safe): 6 floats + 16 flag bits per
// triangle. Per frame, for each line i: f = (primary - k[i]*secondary) - b[i],
// kept side by flag; plus the hemisphere check on the axis coordinate.
// exact: three oriented edge normals and their tolerances: 12 floats.
// cone: the cap's axis and squared chord limit: 4 floats.
//
// Triangles the main form cannot decide (degenerate ones: the cone rule;
// those safe cannot decide in projection: exact) are routed at prepare time
// to a side table holding that form for just them, evaluated after the main
// pass. Hostile triangles (non-finite, zero) are encoded to accept always.
#pragma once

#include <cstdint>

namespace glint::prepared {

// Flag bits of a projected triangle.
inline constexpr std::uint16_t axis_y = 1u << 0;    // projection drops y
inline constexpr std::uint16_t axis_z = 1u << 1;    // projection drops z (neither: drops x)
inline constexpr std::uint16_t positive = 1u << 2;  // triangle on the axis's >= 0 side
inline constexpr std::uint16_t steep0 = 1u << 3;    // line i is x = k*y + b: steep0 << i
inline constexpr std::uint16_t keep0 = 1u << 6;     // line i keeps its >= 0 side: keep0 << i
inline constexpr std::uint16_t accept_all = 1u << 9;

// Where prepare sends a triangle.
enum Route : std::uint8_t { main_pass = 0, to_cone = 1, to_exact = 2 };

struct ProjectedLines {
  float* k[3];
  float* b[3];
  std::uint16_t* flags;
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
