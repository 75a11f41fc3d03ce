// The normal index's filing caps as the SIMD kernels compute them
// (kernels/simd/filing.hpp, for src/index_filing.cpp): the rounding
// allowances the caps are proven with, and the SoA arrays a chunk of
// triangles' caps are read from and written to.
#pragma once

#include <cstdint>

namespace glint::detail::filing {

// The rounding allowances the caps are built with (the proofs are in
// docs/index.md §2; each is its proven bound times 1.1 to 1.3), named so that
// the worst-case corpus (tests/test_margins.cpp) measures the kernels'
// rounding against them. u = 2^-24; h's length is within 3.5u of 1.
//
// exact: every accepted h has n_e . dir(h) >= -(tau_e (1 + tau_relative) + dot_rounding |n_e|_1).
// The comparison costs tau_e a factor 1/(1 - u), dividing by |h| 1/(1 - 3.5u):
// 4.5u (3e-7 = 5.03u, 1.12x); the dot product's products and inner sum 2u of
// sum |n_i h_i| (the outer sum's rounding is relative to the result, ~tau_e):
// 2u (1.35e-7 = 2.26u, 1.13x).
inline constexpr double tau_relative = 3e-7;
inline constexpr double dot_rounding = 1.35e-7;
// projected: every accepted dir(h)' lies within line_rounding (|k| + 4 |b|) of each kept side.
// The last subtraction keeps the sign (no cost), the one before costs u |b|,
// the product u |k| (|k| |secondary|), dividing by |h| 3.5u |b| (the tested
// value is b within those): u |k| + 4.5u |b| (7.5e-8 = 1.26u: 1.26x on |k|, 1.12x on |b|).
inline constexpr double line_rounding = 7.5e-8;
// cone: every accepted dir(h) lies within sqrt(limit2) (1 + cone_relative) + cone_absolute
// (chord) of dir(axis). The subtraction, squares and sums 2.5u on the
// distance, h's and the axis's lengths (3.5u each) half each (the chord meets
// them at half its angle): 6u (4e-7 = 6.71u, 1.12x); underflowed squares
// (2^-150 each) sqrt(3) 2^-75 (2^-74, 1.15x).
inline constexpr double cone_relative = 4e-7;
inline constexpr double cone_absolute = 0x1p-74;
// Every cap's radius is widened by slack (and slack relative) for the double arithmetic.
inline constexpr double slack = 1e-6;
// Half of it is the most a projected cap's lifted vertex may move (its error
// across plus along the axis, bounded per vertex by src/region_caps.cpp's
// lift_holds, else no cap); the other half pays the rest of the double
// arithmetic, whose rounding (~1e-16 relative) the conditioning limits
// amplify at most 1e9 (docs/index.md §2, "The lifts"). The SIMD filing lifts
// only vertices far inside the allowance (kernels/simd/filing.hpp).
inline constexpr double lift_allowance = 5e-7;
static_assert(lift_allowance <= slack / 2, "the caps' slack no longer pays a lifted vertex's allowance");
// Beyond this a cap is no use to the index (and the proofs want every
// corner within 90° of the centre): a corner's cosine to the centre at
// least 0.17 (~80°), i.e. its chord |c - p|^2 = 2 - 2 c.p at most 1.66.
inline constexpr double longest_chord2 = 2 * (1 - 0.17);

// One chunk's prepared forms (kernels/prepared_layout.hpp), as prepare()
// writes them: exact's planes always, the projected lines only for
// Method::safe.
struct Forms {
  const float* normal[9];     // exact: edge normal e is normal[3e .. 3e + 2]
  const float* tolerance[3];  // exact: tolerance of edge e
  const float* k[3];          // safe's lines (folded by their sigma)
  const float* b[3];
  const std::uint16_t* flags;       // safe's projected code
  const std::uint8_t* line_route;   // prepare(safe)'s route
  const std::uint8_t* plane_route;  // prepare(exact)'s route
};

// What a lane decided.
enum Verdict : std::uint8_t {
  no_cap = 0,   // no cap can be proven: the triangle overflows
  has_cap = 1,  // centre and radius hold the cap, which holds place()'s "inside" region too
  scalar = 2,   // left to src/index_filing.cpp's scalar filing (the cone route, exact's
                // second piece, an enclosing cap wider than the arc bound's series)
};

// Per triangle: the cap's centre and radius (with its slack), and the verdict.
struct Caps {
  double* centre[3];
  double* radius;
  std::uint8_t* verdict;
};

}  // namespace glint::detail::filing
