// Caps that provably hold every direction a float kernel can accept: the
// filing regions of the normal index (docs/index.md §2).
//
// Each function takes one triangle's prepared form (kernels/prepared_layout.hpp),
// exactly the floats the kernels compare against, and returns a cap (centre,
// angular radius) holding dir(h) for every float unit h that the kernel's
// test accepts, with the test's own rounding and the rounding of h's
// normalization accounted for. nullopt: no cap below ~80° could be proven
// (hostile or wide triangles); the index scans those on every query.
#pragma once

#include <cstdint>
#include <optional>

#include "cube_map.hpp"

namespace glint::detail {

// The rounding allowances the caps below are built with (the proofs are in
// docs/index.md §2; each is its proven bound times 1.1 to 1.3), named so that
// the worst-case corpus (tests/test_margins.cpp) measures the kernels'
// rounding against them. u = 2^-24; h's length is within 3.5u of 1.
namespace filing {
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
}  // namespace filing

// exact: dot(normal[e], h) >= -tolerance[e] for e = ab, bc, ca.
std::optional<Cap> exact_region(const float normal[9], const float tolerance[3]);
// The same region when exact_region() cannot bound it by one cap (thin
// slivers: the tolerances then admit a second piece around the antipode):
// two antipodal caps whose union holds it.
struct CapPair {
  Cap front, back;
};
std::optional<CapPair> exact_region_pieces(const float normal[9], const float tolerance[3]);
// paper, paper_xoy, safe: the hemisphere test and three half-planes
// (primary - k*secondary) - b >= 0 (or <= 0) in the projection plane.
std::optional<Cap> projected_region(const float k[3], const float b[3], std::uint16_t flags);
// cone: |h - axis|^2 <= limit2.
std::optional<Cap> cone_region(const float axis[3], float limit2);

// A cap holding both (centred on a's centre).
Cap enclosing(const Cap& a, const Cap& b);

}  // namespace glint::detail
