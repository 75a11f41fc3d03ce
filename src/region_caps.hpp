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
#include "kernels/filing_layout.hpp"

namespace glint::detail {

// The rounding allowances these caps are proven with (filing::tau_relative,
// dot_rounding, line_rounding, cone_*, slack) are in kernels/filing_layout.hpp,
// shared with the SIMD caps of kernels/simd/filing.hpp.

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
// *scalar_only says when the SIMD filing leaves the triangle to this code:
// its pushed triangle reaches past the unit circle (rim_region bounds it:
// docs/index.md §2, "The rim"), or two of its lines are nearly parallel
// (relative determinant below 1e-4; lift_holds checks its vertices).
std::optional<Cap> projected_region(const float k[3], const float b[3], std::uint16_t flags,
                                    bool* scalar_only = nullptr);
// cone: |h - axis|^2 <= limit2.
std::optional<Cap> cone_region(const float axis[3], float limit2);

// A cap holding both (centred on a's centre).
Cap enclosing(const Cap& a, const Cap& b);

}  // namespace glint::detail
