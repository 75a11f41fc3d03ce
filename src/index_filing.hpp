// The filing caps of the normal index: for each triangle, a cap proven to
// hold every direction its float kernel can accept (src/region_caps.hpp,
// docs/index.md §2), computed from the triangle's
// prepared forms as the kernels compute them.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "aligned_floats.hpp"
#include "cube_map.hpp"
#include "glint/glint.hpp"

namespace glint::detail {

// What a stored cap's centre may have moved: each component of a unit double
// centre rounded to float moves by at most 2^-24 of itself, so the vector by
// at most 2^-24 of its length and the direction by at most 2^-24 (6e-8) rad,
// which double normalization keeps to within 1e-15. 1.5e-7 is 2.5x that; a
// quarter of it fails tests/test_index_scan.cpp ("a stored cap's widening").
inline constexpr double kStoredCapWidening = 1.5e-7;

// A cap kept as floats during the build: the centre rounded (moving it by at
// most 6e-8 rad) and the radius rounded up, then widened by
// kStoredCapWidening in widened() to cover the centre's move.
struct StoredCap {
  float centre[3];
  float radius;       // angular radius in radians; < 0: no cap (the overflow list)
  bool holds_inside;  // the cap also holds place()'s "inside" region (else: query_spot's spot list)
  Cap widened() const {  // inline: the build widens a cap per triangle
    const glm::dvec3 c = glm::normalize(glm::dvec3(centre[0], centre[1], centre[2]));
    return {{c.x, c.y, c.z}, double(radius) + kStoredCapWidening};
  }
};

struct Filings {
  AlignedArray<StoredCap> caps;  // one per triangle (written once: no zero fill)
  // Second caps (exact's second piece near the antipode, docs/index.md §2), by
  // ascending triangle.
  std::vector<std::pair<std::uint32_t, StoredCap>> second;
  // prepare(method)'s route of each triangle (prepared::Route: main_pass,
  // to_cone, to_exact), one per triangle.
  AlignedArray<std::uint8_t> route;
  // How many triangles the scalar filing decided (all of them on the scalar
  // ISA; on the others, those the SIMD caps leave to it): a statistic, for
  // the tests.
  std::size_t scalar_filed = 0;
};

// The caps of every triangle of `tris` for Method::safe or Method::exact,
// with the active ISA's prepare kernels; Threads::all: chunks on oneTBB's
// workers (the same Filings).
Filings file_triangles(Method, const TriangleNormalsView& tris, Threads threads = Threads::calling);

}  // namespace glint::detail
