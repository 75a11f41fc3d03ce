// The culled scan's plan (src/scan_blocks.cpp, ScanBlocks::plan), on filing
// caps made by hand so that the blocks it makes can be checked directly:
// 1. every block's cap holds each member's cap (the triangle inequality the
//    query's exactness rests on: docs/index.md §1, "The scan's blocks"), and
//    the positions are every triangle once;
// 2. radius classes: a sparse octave joins its dense neighbour's class (left
//    on its own, its 64 caps spread over the sphere make one block as wide
//    as a hemisphere: the plan before the classes failed this), and two dense
//    octaves far apart in radius stay apart, never sharing a block (a plan
//    that merged every octave, or cut blocks across a class's end, fails it);
// 3. no block spans two cube faces: the Hilbert order jumps between faces
//    (+x to -x is across the sphere), and blocks across the jumps measured
//    1.1-1.3 rad here before the plan cut them (the first case fails then).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "glint/glint.hpp"
#include "kernels/prepared_layout.hpp"
#include "src/index_filing.hpp"
#include "src/scan_blocks.hpp"

namespace {

using glint::detail::Filings;
using glint::detail::ScanBlocks;
using glint::detail::StoredCap;

// Caps of the given radii, centred uniformly at random on the sphere, all
// of the main pass; the triangles' normals only need to be valid (no
// always-hit triangle).
struct HandFiled {
  Filings filings;
  glint::TriangleNormals tris;

  explicit HandFiled(const std::vector<float>& radii, std::uint64_t seed) {
    const std::size_t n = radii.size();
    filings.caps = glint::detail::AlignedArray<StoredCap>(n);
    filings.route = glint::detail::AlignedArray<std::uint8_t>(n);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g;
    for (std::size_t t = 0; t < n; ++t) {
      const glm::dvec3 c = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
      filings.caps[t] = StoredCap{{float(c.x), float(c.y), float(c.z)}, radii[t], true};
      filings.route[t] = glint::prepared::main_pass;
      tris.push_back(glm::vec3(0, 0, 1), glm::vec3(0, 1, 0), glm::vec3(1, 0, 0));
    }
  }
};

double block_radius(const ScanBlocks& s, std::size_t b) {  // the angle of its chord limit
  const double chord = std::sqrt(double(s.limit2[b]));
  return chord >= 2 ? 3.14159265358979323846 : 2 * std::asin(chord / 2);
}

// Check 1, and the largest block radius.
double check_blocks(const ScanBlocks& s, const HandFiled& h) {
  const std::size_t n = h.tris.size();
  REQUIRE(s.blocked == n);
  REQUIRE(s.order.size() == n);
  std::vector<int> seen(n, 0);
  for (const std::uint32_t t : s.order) ++seen[t];
  for (std::size_t t = 0; t < n; ++t) REQUIRE(seen[t] == 1);
  double widest = 0;
  for (std::size_t b = 0; b < s.blocks(); ++b) {
    const glm::dvec3 centre(s.x[b], s.y[b], s.z[b]);
    const double radius = block_radius(s, b);
    widest = std::max(widest, radius);
    for (std::uint32_t k = s.first[b]; k < s.first[b + 1]; ++k) {
      const glint::detail::Cap c = h.filings.caps[s.order[k]].widened();
      const glm::dvec3 member(c.centre[0], c.centre[1], c.centre[2]);
      const double apart = std::atan2(glm::length(glm::cross(centre, member)), glm::dot(centre, member));
      REQUIRE(apart + c.radius <= radius * (1 + 1e-9));
    }
  }
  return widest;
}

}  // namespace

TEST_CASE("scan blocks: a sparse octave joins its neighbour's class, its blocks stay narrow") {
  // 20,000 caps of 0.1 rad and 64 of 0.001 rad (six octaves apart).
  std::vector<float> radii(20000, 0.1f);
  radii.insert(radii.end(), 64, 0.001f);
  const HandFiled h(radii, 5);
  const ScanBlocks s = ScanBlocks::plan(glint::Method::safe, h.filings, h.tris.view());
  const double widest = check_blocks(s, h);
  CAPTURE(widest);
  // Blocks of 64 of 20K uniform centres span about 0.2 rad; the 64 narrow
  // caps on their own would make a block of about 2.5 rad or more.
  CHECK(widest < 0.6);
}

TEST_CASE("scan blocks: two dense octaves far apart in radius never share a block") {
  // 10,000 caps of 0.003 rad (triangles 0..9999) and 10,000 of 0.4 rad.
  std::vector<float> radii(10000, 0.003f);
  radii.insert(radii.end(), 10000, 0.4f);
  const HandFiled h(radii, 7);
  const ScanBlocks s = ScanBlocks::plan(glint::Method::safe, h.filings, h.tris.view());
  check_blocks(s, h);
  std::size_t narrow_blocks = 0;
  for (std::size_t b = 0; b < s.blocks(); ++b) {
    const bool narrow = s.order[s.first[b]] < 10000;
    for (std::uint32_t k = s.first[b]; k < s.first[b + 1]; ++k) REQUIRE((s.order[k] < 10000) == narrow);
    if (narrow) {
      ++narrow_blocks;
      // A narrow block is as narrow as 64 of 10K uniform centres allow,
      // not widened by the wide caps.
      CHECK(block_radius(s, b) < 0.4);
    }
  }
  // Blocks are cut short at the class's end and at each cube face's.
  CHECK(narrow_blocks >= 10000 / 64 + 1);
  CHECK(narrow_blocks <= 10000 / 64 + 6);
}
