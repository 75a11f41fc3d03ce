// Mesh::build's clusters (src/mesh_clusters.hpp): the pieces split the good
// triangles into spatial halves of at most the limit, each ascending, the
// same with Threads::all; each piece's clusters are exactly what
// meshoptimizer makes of that piece with the mesh's own vertex numbers
// (called here directly, with the parameters docs/mesh.md §2 states); and
// Threads::all builds exactly the Mesh the calling thread builds.
#include <doctest/doctest.h>

#include <meshoptimizer.h>

#include <malloc.h>

#include <algorithm>
#include <array>
#include <bit>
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
#include "support/small_run.hpp"

using glint::Mesh;
using glint::Threads;
using glint::detail::cluster_pieces;
using glint::detail::cluster_triangles;
using glint::detail::MeshClusters;
using glint::test::SceneMesh;

namespace {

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
      for (int c = 0; c < 3; ++c)
        v[c] = let_vertices[let.vertex_offset + let_triangles[let.triangle_offset + 3 * i + c]];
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
    const glm::vec3 c =
        m.positions[m.indices[3 * t]] + m.positions[m.indices[3 * t + 1]] + m.positions[m.indices[3 * t + 2]];
    b.lo = glm::min(b.lo, c), b.hi = glm::max(b.hi, c);
  }
  return b;
}

}  // namespace

TEST_CASE("mesh clusters: pieces are spatial halves of at most the limit, every good triangle once") {
  const SceneMesh m = glint::test::scene_default(glint::test::small_run() ? 3 : 4);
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

TEST_CASE("mesh clusters: pieces of triangles with one centroid are runs in triangle order") {
  // Every centroid the same: the cuts fall back on the triangles' order
  // alone, on every standard library.
  SceneMesh m{"one centroid", {}, {}, {}};
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  const std::uint32_t rotations[3][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}};
  for (std::uint32_t t = 0; t < 3001; ++t) m.indices.insert(m.indices.end(), rotations[t % 3], rotations[t % 3] + 3);
  const std::vector<std::uint32_t> good = every_triangle(m);
  for (std::size_t limit : {std::size_t{1}, std::size_t{7}, std::size_t{1000}}) {
    CAPTURE(limit);
    const auto pieces = cluster_pieces(m.positions, m.indices, good, Threads::all, limit);
    std::uint32_t next = 0;
    for (const auto& p : pieces) {
      REQUIRE(!p.empty());
      CHECK(p.front() == next);
      CHECK(p.back() == next + p.size() - 1);
      next += std::uint32_t(p.size());
    }
    CHECK(next == good.size());
  }
}

TEST_CASE("mesh clusters: vertex numbers spread over a large vertex array, and crafted ones") {
  // A soup whose corners use vertex numbers (1) a random sample of a vertex
  // array 40 times larger, the largest number in use, and (2) numbers that
  // all land in an 8,192-slot window of the first version's hash table
  // (multiplicative, linear probing: one probe run, quadratic; 2.6 s for
  // this soup, against 0.08 s for sequential numbers).
  const std::size_t m = glint::test::small_run() ? 4096 : 32768, corners = 3 * m;
  std::mt19937_64 rng(23);
  for (int kind = 0; kind < 2; ++kind) {
    CAPTURE(kind);
    std::vector<std::uint32_t> ids;
    if (kind == 0) {
      std::uniform_int_distribution<std::uint32_t> pick(0, std::uint32_t(40 * corners - 1));
      std::vector<bool> used(40 * corners, false);
      used.back() = true, ids.push_back(std::uint32_t(40 * corners - 1));
      while (ids.size() < corners) {
        const std::uint32_t v = pick(rng);
        if (!used[v]) used[v] = true, ids.push_back(v);
      }
    } else {
      // (Its slots for this soup: 2.5 per corner, to a power of two.)
      const int slot_bits = std::bit_width(std::size_t(2.5 * double(corners)) - 1);
      for (std::uint64_t v = 0; ids.size() < corners; ++v)
        if (((v * 0x9E3779B97F4A7C15ull) >> (64 - slot_bits)) < 8192) ids.push_back(std::uint32_t(v));
    }
    std::shuffle(ids.begin(), ids.end(), rng);
    const std::uint32_t largest = *std::max_element(ids.begin(), ids.end());
    SceneMesh s{"spread vertex numbers", std::vector<glm::vec3>(largest + 1, glm::vec3(0.0f)),
                std::vector<glm::vec3>(largest + 1, glm::vec3(0.0f, 0.0f, 1.0f)), ids};
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (std::size_t t = 0; t < m; ++t) {
      const glm::vec3 c(u(rng), u(rng), u(rng));
      for (int k = 0; k < 3; ++k) s.positions[ids[3 * t + k]] = c + 0.001f * glm::vec3(k == 0, k == 1, k == 2);
    }
    const std::vector<std::uint32_t> good = every_triangle(s);
    const MeshClusters expected = meshopt_clusters(s, good);
    const MeshClusters got = cluster_triangles(s.positions, s.indices, good, Threads::calling);
    CHECK(got.order == expected.order);
    CHECK(got.first == expected.first);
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
  SceneMesh m = glint::test::scene_default(glint::test::small_run() ? 4 : 6);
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

  // No triangle, and hostile triangles only (16 and 17: a whole block and one more).
  for (std::size_t count : {0, 16, 17, 200}) {
    CAPTURE(count);
    std::vector<glm::vec3> p(3 * count + 1, glm::vec3(1.0f)), nv(3 * count + 1, glm::vec3(0.0f, 0.0f, NAN));
    std::vector<std::uint32_t> idx(3 * count);
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = std::uint32_t(i);
    const Mesh x = Mesh::build(p, nv, idx, Threads::calling), y = Mesh::build(p, nv, idx, Threads::all);
    const auto* dx = glint::detail::MeshAccess::data(x);
    const auto* dy = glint::detail::MeshAccess::data(y);
    REQUIRE(x.size() == count);
    CHECK(dx->order == dy->order);
    REQUIRE(dx->triangle.bytes() == dy->triangle.bytes());
    if (dx->triangle.bytes()) CHECK(std::memcmp(dx->triangle[0], dy->triangle[0], dx->triangle.bytes()) == 0);
    if (dx->cluster.bytes()) CHECK(std::memcmp(dx->cluster[0], dy->cluster[0], dx->cluster.bytes()) == 0);
  }
}

TEST_CASE("mesh clusters: padding lanes and hostile triangles' centroids are zero, on memory used before") {
  // The triangle arrays are not zero-filled when allocated: the bounds pass
  // writes every entry. Whatever bytes the allocator hands out must not show
  // through.
  SceneMesh m = glint::test::scene_bunny();
  for (std::size_t t = 3; t < m.triangles(); t += 101) {
    const auto v = std::uint32_t(m.positions.size());
    m.positions.push_back(m.positions[m.indices[3 * t]]);
    m.normals.push_back(glm::vec3(0.0f));  // a zero normal: hostile
    m.indices[3 * t] = v;
  }
  const Mesh first = Mesh::build(m.positions, m.normals, m.indices);
  const std::size_t bytes = glint::detail::MeshAccess::data(first)->triangle.bytes();
  // glibc fills every block it hands out with the complement of M_PERTURB's
  // byte (0xA5 bytes: a nonzero float) once the mmap threshold keeps blocks
  // this size on the heap (fresh mapped pages would be zero). Other
  // allocators (ASan's) ignore it; the test then still checks the values.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_PERTURB, 0x5A);
  struct Restore {
    ~Restore() { mallopt(M_PERTURB, 0), mallopt(M_MMAP_THRESHOLD, 128 << 10); }
  } restore;
  for (Threads threads : {Threads::calling, Threads::all}) {
    const Mesh mesh = Mesh::build(m.positions, m.normals, m.indices, threads);
    const auto* d = glint::detail::MeshAccess::data(mesh);
    REQUIRE(d->triangle.bytes() == bytes);
    std::vector<bool> used(d->triangle.stride(), false), hostile(d->triangle.stride(), false);
    for (std::size_t k = 0; k < mesh.cluster_count(); ++k)
      for (std::uint32_t i = 0; i < d->ranges[k].count; ++i) {
        used[d->slot[k] + i] = true;
        const std::uint32_t t = d->order[d->ranges[k].first + i];
        for (int c = 0; c < 3; ++c)
          if (m.normals[m.indices[3 * t + c]] == glm::vec3(0.0f)) hostile[d->slot[k] + i] = true;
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

TEST_CASE("mesh clusters: a vertex of more than 64 corners in a piece gets a new local number every 64") {
  // meshopt scans every triangle around each of a cluster's vertices at
  // every step: one vertex of a high valence made the build quadratic (a fan
  // of 100K triangles around one vertex took 42 s, the same triangle 100K
  // times 152 s). Expected: meshopt on the mesh whose vertices are copied
  // that way (the k-th corner of a vertex, in triangle order, on copy k / 64).
  SceneMesh s{"a fan and one triangle many times", {}, {}, {}};
  const std::uint32_t fan = glint::test::small_run() ? 700 : 3000, repeats = 300;
  s.positions.push_back(glm::vec3(0.0f));
  for (std::uint32_t k = 0; k <= fan; ++k) {
    const float a = 6.0f * float(k) / float(fan);
    s.positions.push_back(glm::vec3(std::cos(a), std::sin(a), 0.1f * std::sin(7.0f * a)));
  }
  for (std::uint32_t k = 0; k < fan; ++k) s.indices.insert(s.indices.end(), {0u, k + 1, k + 2});
  const auto base = std::uint32_t(s.positions.size());
  s.positions.insert(s.positions.end(), {glm::vec3(3, 0, 0), glm::vec3(4, 0, 0), glm::vec3(3, 1, 0)});
  for (std::uint32_t r = 0; r < repeats; ++r) s.indices.insert(s.indices.end(), {base, base + 1, base + 2});
  s.normals.assign(s.positions.size(), glm::vec3(0.0f, 0.0f, 1.0f));
  const std::vector<std::uint32_t> good = every_triangle(s);
  REQUIRE(good.size() == fan + repeats);

  SceneMesh split{"split", {}, {}, std::vector<std::uint32_t>(s.indices.size())};
  std::vector<std::uint32_t> uses(s.positions.size(), 0);
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> copy;  // (vertex, use / 64) -> new vertex
  for (std::size_t i = 0; i < s.indices.size(); ++i) {
    const std::uint32_t v = s.indices[i];
    const auto [at, fresh] = copy.try_emplace({v, uses[v]++ / 64}, std::uint32_t(split.positions.size()));
    if (fresh) split.positions.push_back(s.positions[v]), split.normals.push_back(s.normals[v]);
    split.indices[i] = at->second;
  }
  CHECK(split.positions.size() > s.positions.size() + fan / 64);
  const MeshClusters expected = meshopt_clusters(split, good);
  const MeshClusters got = cluster_triangles(s.positions, s.indices, good, Threads::calling);
  CHECK(got.order == expected.order);
  CHECK(got.first == expected.first);
  // Unsplit, meshopt clusters otherwise (so this compares the split).
  const MeshClusters unsplit = meshopt_clusters(s, good);
  CHECK((unsplit.order != got.order || unsplit.first != got.first));
}
