// Mesh::build's clusters (src/mesh_clusters.hpp): the pieces split the good
// triangles into spatial halves of at most the limit, each ascending, the
// same with Threads::all; each piece's clusters are exactly what
// meshoptimizer makes of that piece with the mesh's own vertex numbers
// (called here directly, with the parameters docs/mesh.md §2 states); and
// Threads::all builds exactly the Mesh the calling thread builds.
#include <doctest/doctest.h>

#include <meshoptimizer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <random>
#include <vector>

#include <glm/common.hpp>

#include "glint/mesh.hpp"
#include "src/mesh_clusters.hpp"
#include "src/mesh_data.hpp"
#include "support/mesh_scenes.hpp"

using glint::Mesh;
using glint::Threads;
using glint::detail::cluster_pieces;
using glint::detail::cluster_triangles;
using glint::detail::MeshClusters;
using glint::test::SceneMesh;

namespace {

bool small_run() {
  const char* e = std::getenv("GLINT_TEST_SMALL");
  return e && *e && *e != '0';
}

std::vector<std::uint32_t> every_triangle(const SceneMesh& m) {
  std::vector<std::uint32_t> all(m.triangles());
  for (std::uint32_t t = 0; t < all.size(); ++t) all[t] = t;
  return all;
}

// The welded bunny, a soup far to its side (one vertex per corner: its
// pieces need more local vertices than the mesh's average), and the bunny
// again with every triangle twice (meshopt names a triangle by its
// vertices; the duplicate must still be found once each).
SceneMesh mixed_mesh() {
  SceneMesh m = glint::test::scene_bunny();
  std::mt19937_64 rng(19);
  SceneMesh soup = glint::test::scene_soup(rng, 3000);
  const auto base = std::uint32_t(m.positions.size());
  for (auto& p : soup.positions) m.positions.push_back(p + glm::vec3(5.0f, 0.0f, 0.0f));
  m.normals.insert(m.normals.end(), soup.normals.begin(), soup.normals.end());
  for (std::uint32_t i : soup.indices) m.indices.push_back(base + i);
  const SceneMesh bunny = glint::test::scene_bunny();
  const auto again = std::uint32_t(m.positions.size());
  for (auto& p : bunny.positions) m.positions.push_back(p + glm::vec3(0.0f, 5.0f, 0.0f));
  m.normals.insert(m.normals.end(), bunny.normals.begin(), bunny.normals.end());
  for (int twice = 0; twice < 2; ++twice)
    for (std::uint32_t i : bunny.indices) m.indices.push_back(again + i);
  m.name = "bunny, soup and doubled bunny";
  return m;
}

// meshopt_buildMeshlets on `tris` (ascending) with the mesh's vertices as
// they are, each emitted triangle found as the first not yet taken of
// `tris` with those corners in that order.
MeshClusters meshopt_clusters(const SceneMesh& m, const std::vector<std::uint32_t>& tris) {
  std::vector<unsigned> idx;
  for (std::uint32_t t : tris) idx.insert(idx.end(), m.indices.begin() + 3 * t, m.indices.begin() + 3 * t + 3);
  const std::size_t bound = meshopt_buildMeshletsBound(idx.size(), 192, 64);
  std::vector<meshopt_Meshlet> lets(bound);
  std::vector<unsigned> let_vertices(bound * 192);
  std::vector<unsigned char> let_triangles(bound * 64 * 3);
  lets.resize(meshopt_buildMeshlets(lets.data(), let_vertices.data(), let_triangles.data(), idx.data(), idx.size(),
                                    &m.positions[0].x, m.positions.size(), sizeof(glm::vec3), 192, 64, 0.5f));
  // Each corner triple's triangles, ascending: taken from the front.
  std::map<std::array<unsigned, 3>, std::deque<std::uint32_t>> by_corners;
  for (std::uint32_t t : tris) by_corners[{m.indices[3 * t], m.indices[3 * t + 1], m.indices[3 * t + 2]}].push_back(t);
  MeshClusters out;
  out.first.push_back(0);
  for (const auto& let : lets) {
    for (std::size_t i = 0; i < let.triangle_count; ++i) {
      std::array<unsigned, 3> v;
      for (int c = 0; c < 3; ++c) v[c] = let_vertices[let.vertex_offset + let_triangles[let.triangle_offset + 3 * i + c]];
      auto& same = by_corners[v];
      REQUIRE(!same.empty());
      out.order.push_back(same.front());
      same.pop_front();
    }
    out.first.push_back(std::uint32_t(out.order.size()));
  }
  return out;
}

// The box of the pieces' triangles' centroids (as three times the centroid,
// as the cut compares them).
struct Box {
  glm::vec3 lo{INFINITY}, hi{-INFINITY};
  double volume() const { return double(hi.x - lo.x) * double(hi.y - lo.y) * double(hi.z - lo.z); }
};
Box centroid_box(const SceneMesh& m, const std::vector<std::uint32_t>& tris) {
  Box b;
  for (std::uint32_t t : tris) {
    const glm::vec3 c = m.positions[m.indices[3 * t]] + m.positions[m.indices[3 * t + 1]] + m.positions[m.indices[3 * t + 2]];
    b.lo = glm::min(b.lo, c), b.hi = glm::max(b.hi, c);
  }
  return b;
}

}  // namespace

TEST_CASE("mesh clusters: pieces are spatial halves of at most the limit, every good triangle once") {
  const SceneMesh m = glint::test::scene_default(small_run() ? 3 : 4);
  // The good triangles: every other one, so that a piece's triangles are not
  // simply a run of the mesh.
  std::vector<std::uint32_t> good;
  for (std::uint32_t t = 0; t < m.triangles(); t += 2) good.push_back(t);
  for (std::size_t limit : {std::size_t{1}, std::size_t{7}, std::size_t{500}, good.size() / 3, good.size() - 1,
                            good.size(), good.size() + 1}) {
    CAPTURE(limit);
    const auto pieces = cluster_pieces(m.positions, m.indices, good, Threads::calling, limit);
    CHECK(pieces == cluster_pieces(m.positions, m.indices, good, Threads::all, limit));
    std::vector<std::uint32_t> seen;
    double volumes = 0;
    for (const auto& p : pieces) {
      REQUIRE(!p.empty());
      CHECK(p.size() <= limit);
      if (good.size() > limit) CHECK(2 * p.size() >= limit);  // halves of halves: none below half the limit
      CHECK(std::is_sorted(p.begin(), p.end()));
      seen.insert(seen.end(), p.begin(), p.end());
      volumes += centroid_box(m, p).volume();
    }
    std::sort(seen.begin(), seen.end());
    CHECK(seen == good);
    // Median cuts leave boxes with disjoint insides, so their volumes add up
    // to at most the whole box's; pieces cut in mesh order (the mesh is three
    // spheres, each a subdivided icosahedron) overlap far more than that.
    if (limit >= 500) CHECK(volumes <= centroid_box(m, good).volume() * (1 + 1e-6));
    if (good.size() <= limit) CHECK(pieces.size() == 1);
  }
}

TEST_CASE("mesh clusters: each piece's clusters are meshoptimizer's of that piece") {
  const SceneMesh m = mixed_mesh();
  const std::vector<std::uint32_t> good = every_triangle(m);
  // One piece (the Mesh of a mesh up to 2^17 triangles: meshopt's clusters of
  // the whole mesh), pieces that split the three parts, and small pieces.
  for (std::size_t limit : {good.size(), std::size_t{4000}, std::size_t{700}}) {
    CAPTURE(limit);
    const auto pieces = cluster_pieces(m.positions, m.indices, good, Threads::calling, limit);
    MeshClusters expected;
    expected.first.push_back(0);
    for (const auto& p : pieces) {
      const MeshClusters part = meshopt_clusters(m, p);
      const auto base = std::uint32_t(expected.order.size());
      expected.order.insert(expected.order.end(), part.order.begin(), part.order.end());
      for (std::size_t k = 1; k < part.first.size(); ++k) expected.first.push_back(base + part.first[k]);
    }
    REQUIRE(expected.order.size() == good.size());  // meshopt emits every triangle, each found
    for (Threads threads : {Threads::calling, Threads::all}) {
      const MeshClusters got = cluster_triangles(m.positions, m.indices, good, threads, limit);
      CHECK(got.order == expected.order);
      CHECK(got.first == expected.first);
    }
  }
}

TEST_CASE("mesh clusters: Threads::all builds exactly the Mesh the calling thread builds") {
  // Two pieces on a full run (the default scene at 245,760 triangles), one
  // on a small one; hostile triangles (a NaN normal, a coordinate past
  // 2^60) in clusters of their own; clusters enough for the bounds' pass to
  // run in ranges on oneTBB's workers.
  SceneMesh m = glint::test::scene_default(small_run() ? 4 : 6);
  for (std::size_t t = 5; t < m.triangles(); t += 997) {
    const auto v = std::uint32_t(m.positions.size());
    m.positions.push_back(m.positions[m.indices[3 * t]]);
    m.normals.push_back(t % 2 ? glm::vec3(NAN, 0.0f, 1.0f) : m.normals[m.indices[3 * t]]);
    if (t % 2 == 0) m.positions.back().x = 0x1p61f;
    m.indices[3 * t] = v;
  }
  const Mesh a = Mesh::build(m.positions, m.normals, m.indices, Threads::calling);
  const Mesh b = Mesh::build(m.positions, m.normals, m.indices, Threads::all);
  const auto* da = glint::detail::MeshAccess::data(a);
  const auto* db = glint::detail::MeshAccess::data(b);
  REQUIRE(a.cluster_count() == b.cluster_count());
  CHECK(a.cluster_count() >= 128);
  CHECK(da->order == db->order);
  CHECK(da->slot == db->slot);
  CHECK(std::equal(a.clusters().begin(), a.clusters().end(), b.clusters().begin(),
                   [](const auto& x, const auto& y) { return x.first == y.first && x.count == y.count; }));
  REQUIRE(da->triangle.bytes() == db->triangle.bytes());
  REQUIRE(da->cluster.bytes() == db->cluster.bytes());
  CHECK(std::memcmp(da->triangle[0], db->triangle[0], da->triangle.bytes()) == 0);
  CHECK(std::memcmp(da->cluster[0], db->cluster[0], da->cluster.bytes()) == 0);
}

TEST_CASE("mesh clusters: padding lanes and hostile triangles' centroids are zero, on memory used before") {
  // The triangle arrays are not zero-filled when allocated: the bounds pass
  // writes every entry. Memory that held other bytes (freed just before, so
  // that the allocator hands it out again) must not show through.
  SceneMesh m = glint::test::scene_bunny();
  for (std::size_t t = 3; t < m.triangles(); t += 101) {
    const auto v = std::uint32_t(m.positions.size());
    m.positions.push_back(m.positions[m.indices[3 * t]]);
    m.normals.push_back(glm::vec3(0.0f));  // a zero normal: hostile
    m.indices[3 * t] = v;
  }
  const Mesh first = Mesh::build(m.positions, m.normals, m.indices);
  const std::size_t bytes = glint::detail::MeshAccess::data(first)->triangle.bytes();
  for (Threads threads : {Threads::calling, Threads::all}) {
    {
      void* junk = std::aligned_alloc(64, bytes);
      REQUIRE(junk);
      std::memset(junk, 0xFF, bytes);  // NaN in every float
      std::free(junk);
    }
    const Mesh mesh = Mesh::build(m.positions, m.normals, m.indices, threads);
    const auto* d = glint::detail::MeshAccess::data(mesh);
    REQUIRE(d->triangle.bytes() == bytes);
    std::vector<bool> used(d->triangle.stride(), false), hostile(d->triangle.stride(), false);
    for (std::size_t k = 0; k < mesh.cluster_count(); ++k)
      for (std::uint32_t i = 0; i < d->ranges[k].count; ++i) {
        used[d->slot[k] + i] = true;
        const std::uint32_t t = d->order[d->ranges[k].first + i];
        for (int c = 0; c < 3; ++c) hostile[d->slot[k] + i] = hostile[d->slot[k] + i] || m.normals[m.indices[3 * t + c]] == glm::vec3(0.0f);
      }
    std::size_t pads = 0, hostiles = 0;
    for (std::size_t s = 0; s < used.size(); ++s) {
      if (!used[s]) {
        ++pads;
        for (std::size_t a = 0; a < Mesh::Data::kTriangleArrays; ++a) CHECK(d->triangle[a][s] == 0.0f);
      } else if (hostile[s]) {
        ++hostiles;
        for (int e = 0; e < 3; ++e) CHECK(d->triangle[Mesh::Data::kCentroid + e][s] == 0.0f);
      }
    }
    CHECK(pads > 0);
    CHECK(hostiles > 0);
    CHECK(std::memcmp(d->triangle[0], glint::detail::MeshAccess::data(first)->triangle[0], bytes) == 0);
  }
}
