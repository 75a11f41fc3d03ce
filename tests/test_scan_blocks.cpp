// The culled scan's plan (src/scan_blocks.cpp, ScanBlocks::plan), on filing
// caps made by hand so that the blocks it makes can be checked directly:
// 1. every block's cap holds each member's cap (the triangle inequality the
//    query's exactness rests on: docs/index.md §1, "The scan's blocks"), and
//    the positions are every triangle once;
// 2. radius classes: a sparse octave joins its dense neighbour's class (left
//    on its own, its 64 caps spread over the sphere made one block of radius
//    2.5 rad: the plan before the classes failed this), and two dense
//    octaves far apart in radius stay apart, never sharing a block (a plan
//    that merged every octave, or cut blocks across a class's end, fails it);
// 3. no block spans two cube faces (each block's members' centres share the
//    face curve_key files them on): the Hilbert order jumps between faces
//    (+x to -x is across the sphere), and blocks across the jumps measured
//    1.1-1.3 rad here before the plan cut them.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "glint/glint.hpp"
#include "kernels/prepared_layout.hpp"
#include "src/index_filing.hpp"
#include "src/scan_blocks.hpp"
#include "support/small_run.hpp"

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
      const glm::dvec3 c = glm::normalize(glm::dvec3{g(rng), g(rng), g(rng)});  // (braces: in order)
      filings.caps[t] = StoredCap{{float(c.x), float(c.y), float(c.z)}, radii[t], true};
      filings.route[t] = glint::prepared::main_pass;
      tris.push_back(glm::vec3(0, 0, 1), glm::vec3(0, 1, 0), glm::vec3(1, 0, 0));
    }
  }
};

// The cube face a cap's centre lies on, as the scan order files it: the
// axis of its largest component, and that component's sign.
int face_of(const StoredCap& cap) {
  const glint::detail::Cap c = cap.widened();
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (std::fabs(c.centre[a]) > std::fabs(c.centre[axis])) axis = a;
  return 2 * axis + (c.centre[axis] < 0 ? 1 : 0);
}

double block_radius(const ScanBlocks& s, std::size_t b) {  // the angle of its chord limit
  const double chord = std::sqrt(double(s.limit2[b]));
  return chord >= 2 ? 3.14159265358979323846 : 2 * std::asin(chord / 2);
}

// Checks 1 and 3, and the largest block radius.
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
    REQUIRE(s.first[b + 1] > s.first[b]);
    REQUIRE(s.first[b + 1] - s.first[b] <= glint::detail::kScanBlockSize);
    const int face = face_of(h.filings.caps[s.order[s.first[b]]]);
    for (std::uint32_t k = s.first[b]; k < s.first[b + 1]; ++k) REQUIRE(face_of(h.filings.caps[s.order[k]]) == face);
    if (std::isinf(s.limit2[b])) continue;  // (passes every h)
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
  // caps on their own made one block of 2.5 rad, and six of 0.7-0.95 rad
  // with blocks cut at faces.
  CHECK(widest < 0.6);
  // They share blocks with the wide caps: one class.
  std::size_t mixed = 0;
  for (std::size_t b = 0; b < s.blocks(); ++b) {
    bool sparse = false, dense = false;
    for (std::uint32_t k = s.first[b]; k < s.first[b + 1]; ++k) (s.order[k] >= 20000 ? sparse : dense) = true;
    mixed += sparse && dense;
  }
  CHECK(mixed > 0);
}

TEST_CASE("scan blocks: two dense octaves far apart in radius never share a block") {
  // 10,000 caps of 0.003 rad (triangles 0..9999) and 10,000 of 0.4 rad.
  std::vector<float> radii(10000, 0.003f);
  radii.insert(radii.end(), 10000, 0.4f);
  const HandFiled h(radii, 7);
  const ScanBlocks s = ScanBlocks::plan(glint::Method::safe, h.filings, h.tris.view());
  check_blocks(s, h);
  std::size_t narrow_blocks = 0;
  double widest_narrow = 0;
  for (std::size_t b = 0; b < s.blocks(); ++b) {
    const bool narrow = s.order[s.first[b]] < 10000;
    for (std::uint32_t k = s.first[b]; k < s.first[b + 1]; ++k) REQUIRE((s.order[k] < 10000) == narrow);
    if (narrow) ++narrow_blocks, widest_narrow = std::max(widest_narrow, block_radius(s, b));
  }
  CAPTURE(widest_narrow);
  CHECK(widest_narrow < 0.6);  // 64 of 10K uniform centres, on one face
  // The narrow class's blocks: full ones along each face's walk, each
  // face's last one cut short.
  std::size_t on_face[6] = {};
  for (std::uint32_t t = 0; t < 10000; ++t) ++on_face[face_of(h.filings.caps[t])];
  std::size_t expected = 0;
  for (const std::size_t count : on_face) expected += (count + 63) / 64;
  CHECK(narrow_blocks == expected);
}

// ScanBlocks::plan with Threads::all sorts in pieces on oneTBB's workers and
// measures the blocks' caps there: the same plan as the calling thread's,
// position for position and bit for bit (600K caps: eight pieces, merged in
// three rounds; small: 200K, two pieces).
TEST_CASE("scan blocks: Threads::all plans the calling thread's blocks") {
  const std::size_t n = glint::test::small_run() ? 200000 : 600000;
  std::vector<float> radii(n);
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<float> u(-9.0f, -1.0f);  // radii 2^-9 .. 2^-1 rad, every octave between
  for (float& r : radii) r = std::exp2(u(rng));
  const HandFiled h(radii, 23);
  const ScanBlocks a = ScanBlocks::plan(glint::Method::safe, h.filings, h.tris.view());
  const ScanBlocks b = ScanBlocks::plan(glint::Method::safe, h.filings, h.tris.view(), glint::Threads::all);
  check_blocks(a, h);
  CHECK(a.blocked == b.blocked);
  CHECK(a.positions == b.positions);
  CHECK(a.order == b.order);
  CHECK(a.first == b.first);
  const auto bits = [](const std::vector<float>& v) {
    std::vector<std::uint32_t> out(v.size());
    std::memcpy(out.data(), v.data(), v.size() * sizeof(float));
    return out;
  };
  CHECK(bits(a.x) == bits(b.x));
  CHECK(bits(a.y) == bits(b.y));
  CHECK(bits(a.z) == bits(b.z));
  CHECK(bits(a.limit2) == bits(b.limit2));
  REQUIRE(a.groups.size() == b.groups.size());
  for (std::size_t g = 0; g < a.groups.size(); ++g) {
    CHECK(a.groups[g].route == b.groups[g].route);
    CHECK(a.groups[g].first_block == b.groups[g].first_block);
    CHECK(a.groups[g].end_block == b.groups[g].end_block);
  }
  // The sort itself: the order ascends by (route, class, curve key), which
  // a merge that dropped or repeated a piece would break (check_blocks:
  // each triangle once) or misorder (the blocks' faces).
  check_blocks(b, h);
}
