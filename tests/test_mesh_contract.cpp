// glint::Mesh's contract: what build() and the queries refuse (before
// writing anything), what hostile input gets (the conservative answer), and
// what the clusters and the stored bounds promise.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include <glm/geometric.hpp>

#include "glint/mesh.hpp"
#include "kernels/reference/geometry.hpp"
#include "src/mesh_data.hpp"
#include "support/mesh_scenes.hpp"

using glint::Eye;
using glint::Light;
using glint::Mesh;
using glint::Placement;
using glint::Spot;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

const glint::test::SceneMesh& small_scene() {
  static const auto s = glint::test::scene_default(2);
  return s;
}

}  // namespace

TEST_CASE("Mesh::build refuses inconsistent input") {
  const auto& s = small_scene();
  std::vector<glm::vec3> fewer_normals(s.normals.begin(), s.normals.end() - 1);
  CHECK_THROWS_AS(Mesh::build(s.positions, fewer_normals, s.indices), std::invalid_argument);
  std::vector<std::uint32_t> ragged(s.indices.begin(), s.indices.end() - 1);
  CHECK_THROWS_AS(Mesh::build(s.positions, s.normals, ragged), std::invalid_argument);
  std::vector<std::uint32_t> out_of_range = s.indices;
  out_of_range[5] = std::uint32_t(s.positions.size());
  CHECK_THROWS_AS(Mesh::build(s.positions, s.normals, out_of_range), std::out_of_range);
  out_of_range[5] = 0xFFFFFFFFu;
  CHECK_THROWS_AS(Mesh::build(s.positions, s.normals, out_of_range), std::out_of_range);
  const Mesh empty = Mesh::build({}, {}, {});
  CHECK(empty.size() == 0);
  CHECK(empty.cluster_count() == 0);
  std::vector<Placement> none;
  empty.place(Light::point({1, 2, 3}), Eye::at({0, 0, 5}), Spot{8.0f}, none);
  const Mesh moved_from_default;
  CHECK(moved_from_default.empty());
  CHECK(moved_from_default.memory_bytes() == 0);
}

TEST_CASE("Mesh queries refuse bad arguments before writing anything") {
  const auto& s = small_scene();
  const Mesh m = Mesh::build(s.positions, s.normals, s.indices);
  const Eye eye = Eye::at({0, 0, 5});
  std::vector<Light> lights(65, Light::point({1, 2, 3}));
  std::vector<std::uint64_t> out(m.size(), 0x5A5A), clusters(m.cluster_count(), 0x5A5A);
  std::vector<Placement> classes(m.size(), Placement::covering);
  const auto untouched = [&] {
    for (auto v : out) REQUIRE(v == 0x5A5A);
    for (auto v : clusters) REQUIRE(v == 0x5A5A);
    for (auto c : classes) REQUIRE(c == Placement::covering);
  };
  CHECK_THROWS_AS(m.specular_masks(lights, eye, Spot{8.0f}, out), std::invalid_argument);
  CHECK_THROWS_AS(m.cluster_masks(lights, eye, Spot{8.0f}, clusters), std::invalid_argument);
  lights.resize(4);
  const std::vector<Spot> three(3, Spot{8.0f});
  CHECK_THROWS_AS(m.specular_masks(lights, eye, three, out), std::invalid_argument);
  std::vector<Spot> bad(4, Spot{8.0f});
  bad[3] = Spot{8.0f, 1.5f};
  CHECK_THROWS_AS(m.specular_masks(lights, eye, bad, out), std::invalid_argument);
  CHECK_THROWS_AS(m.specular_masks({}, eye, Spot{-1.0f}, out), std::invalid_argument);
  CHECK_THROWS_AS(m.place(lights[0], eye, Spot{kNaN}, classes), std::invalid_argument);
  CHECK_THROWS_AS(m.place(lights[0], eye, Spot{8.0f, 0.0f}, classes), std::invalid_argument);
  std::vector<std::uint64_t> short_out(m.size() - 1);
  CHECK_THROWS_AS(m.specular_masks(lights, eye, Spot{8.0f}, short_out), std::invalid_argument);
  std::vector<std::uint64_t> short_clusters(m.cluster_count() - 1);
  CHECK_THROWS_AS(m.cluster_masks(lights, eye, Spot{8.0f}, short_clusters), std::invalid_argument);
  std::vector<Placement> short_classes(m.size() - 1);
  CHECK_THROWS_AS(m.place(lights[0], eye, Spot{8.0f}, short_classes), std::invalid_argument);
  CHECK_THROWS_AS(m.place(Light{{1, 2, 3}, 0.5f}, eye, Spot{8.0f}, classes), std::invalid_argument);
  CHECK_THROWS_AS(m.specular_masks(lights, Eye{{0, 0, 5}, 2.0f}, Spot{8.0f}, out), std::invalid_argument);
  untouched();
  // No lights: every bit 0.
  m.specular_masks({}, eye, Spot{8.0f}, out);
  for (auto v : out) CHECK(v == 0);
}

TEST_CASE("clusters: a partition of the triangles, in meshlets of at most 64") {
  std::mt19937_64 rng(3);
  for (const auto& s : {small_scene(), glint::test::scene_bunny(), glint::test::scene_soup(rng, 777)}) {
    const Mesh m = Mesh::build(s.positions, s.normals, s.indices);
    CAPTURE(s.name);
    REQUIRE(m.size() == s.triangles());
    std::vector<std::uint32_t> sorted(m.cluster_order().begin(), m.cluster_order().end());
    std::sort(sorted.begin(), sorted.end());
    std::vector<std::uint32_t> expect(m.size());
    std::iota(expect.begin(), expect.end(), 0u);
    CHECK(sorted == expect);
    std::uint32_t next = 0;
    for (const auto& c : m.clusters()) {
      CHECK(c.first == next);
      CHECK(c.count >= 1);
      CHECK(c.count <= 64);
      next += c.count;
    }
    CHECK(next == m.size());
    // Clusters are meshlets: far fewer than triangles on a connected mesh.
    if (s.name != "random soup") CHECK(m.cluster_count() * 40 <= m.size());
    CHECK(m.memory_bytes() >= m.size() * 56);
    CHECK(m.memory_bytes() <= m.size() * 80);
  }
}

TEST_CASE("the stored balls hold their triangles and the cones their normals, exactly") {
  // Checked in double against the float data the kernels read: a bound
  // rounded the wrong way by a single ulp fails here.
  std::mt19937_64 rng(11);
  for (const auto& s : {small_scene(), glint::test::scene_bunny(), glint::test::scene_soup(rng, 500)}) {
    const Mesh m = Mesh::build(s.positions, s.normals, s.indices);
    const auto* d = glint::detail::MeshAccess::data(m);
    REQUIRE(d);
    const auto& t = d->triangle;
    const auto& k = d->cluster;
    using D = Mesh::Data;
    std::size_t tight = 0;
    for (std::size_t c = 0; c < m.cluster_count(); ++c) {
      const auto range = m.clusters()[c];
      const glm::dvec3 centre(k[D::kCentre][c], k[D::kCentre + 1][c], k[D::kCentre + 2][c]);
      const glm::dvec3 axis = glm::normalize(glm::dvec3(k[D::kAxis][c], k[D::kAxis + 1][c], k[D::kAxis + 2][c]));
      const double cos_theta = k[D::kCos][c];
      for (std::uint32_t i = 0; i < range.count; ++i) {
        const std::uint32_t tri = m.cluster_order()[range.first + i];
        const std::size_t slot = d->slot[c] + i;
        const glm::dvec3 p(t[D::kCentroid][slot], t[D::kCentroid + 1][slot], t[D::kCentroid + 2][slot]);
        double farthest = 0;
        for (int corner = 0; corner < 3; ++corner) {
          const glm::dvec3 q(s.positions[s.indices[3 * tri + corner]]);
          farthest = std::max(farthest, glm::length(q - p));
          REQUIRE(glm::length(q - centre) <= double(k[D::kBallRadius][c]));
          const double cos_n = glm::dot(axis, glm::normalize(glm::dvec3(s.normals[s.indices[3 * tri + corner]])));
          REQUIRE(cos_n >= cos_theta);
          // The stored normals are normalize()'s of the caller's.
          const auto unit = glint::reference::normalize(s.normals[s.indices[3 * tri + corner]]);
          REQUIRE(unit.ok);
          REQUIRE(t[D::kNormals + 3 * corner][slot] == unit.n.x);
          REQUIRE(t[D::kNormals + 3 * corner + 2][slot] == unit.n.z);
        }
        REQUIRE(farthest <= double(t[D::kRadius][slot]));
        tight += double(t[D::kRadius][slot]) <= farthest * (1 + 1e-6);
      }
    }
    // ... and they are tight: rounded up, not padded.
    CHECK(tight == m.size());
  }
}

// A cluster's normal cone bounds the blends of its normals only while it is
// convex, under 90 degrees: past that the shorter arc between two normals
// inside it can leave it. Here one cluster's normals average to +z, but one
// triangle has corners a = (1, 0, -0.3) and b = (-1, 0, -0.3) (about 107
// degrees from the axis): halfway along its edge ab the normal is -z, so
// h = -z truly reaches that triangle, 180 degrees from the axis. Such a
// cluster must be decided per triangle only.
TEST_CASE("a cluster whose normals spread past 90 degrees still keeps a triangle lit by a blend outside its cone") {
  std::vector<glm::vec3> positions, normals;
  std::vector<std::uint32_t> indices;
  const auto vertex = [&](glm::vec3 p, glm::vec3 n) {
    positions.push_back(p);
    normals.push_back(glm::normalize(n));
    return std::uint32_t(positions.size() - 1);
  };
  // A strip of 40 flat triangles facing +z, then the wide one.
  for (int i = 0; i < 40; ++i) {
    const float x = 0.1f * float(i);
    indices.insert(indices.end(), {vertex({x, 0, 0}, {0, 0, 1}), vertex({x + 0.1f, 0, 0}, {0, 0, 1}),
                                   vertex({x, 0.1f, 0}, {0, 0, 1})});
  }
  const std::size_t wide = indices.size() / 3;
  indices.insert(indices.end(), {vertex({0, -0.1f, 0}, {1, 0, -0.3f}), vertex({0.1f, -0.1f, 0}, {-1, 0, -0.3f}),
                                 vertex({0, -0.2f, 0}, {0, 0, 1})});
  const Mesh m = Mesh::build(positions, normals, indices);
  REQUIRE(m.cluster_count() == 1);
  std::vector<std::uint64_t> bits(m.size());
  std::vector<Placement> classes(m.size());
  // Light and eye both along -z, far away: h = -z for every triangle.
  const Light light = Light::directional({0, 0, -1});
  const Eye eye = Eye::distant({0, 0, -1});
  for (float shininess : {64.0f, 1000.0f}) {
    CAPTURE(shininess);
    m.specular_masks(std::span(&light, 1), eye, Spot{shininess}, bits);
    CHECK(bits[wide] == 1);
    m.place(light, eye, Spot{shininess}, classes);
    CHECK(classes[wide] != Placement::outside);
  }
}

TEST_CASE("hostile input gets the conservative answer, never a crash") {
  auto s = small_scene();
  const std::size_t n = s.triangles();
  // Triangle 0: NaN position; 1: infinite normal; 2: zero normal; 3: huge
  // coordinate; 4: zero area (all corners equal); 5: NaN normal.
  auto corner = [&](std::size_t t, int k) -> std::uint32_t& { return s.indices[3 * t + k]; };
  const auto fresh = [&](glm::vec3 p, glm::vec3 nrm) {
    s.positions.push_back(p);
    s.normals.push_back(nrm);
    return std::uint32_t(s.positions.size() - 1);
  };
  corner(0, 0) = fresh({kNaN, 0, 0}, {0, 0, 1});
  corner(1, 1) = fresh(s.positions[corner(1, 1)], {kInf, 0, 0});
  corner(2, 2) = fresh(s.positions[corner(2, 2)], {0, 0, 0});
  corner(3, 0) = fresh({0x1p61f, 0, 0}, {0, 0, 1});
  corner(4, 1) = corner(4, 0), corner(4, 2) = corner(4, 0);
  corner(5, 0) = fresh(s.positions[corner(5, 0)], {kNaN, kNaN, kNaN});
  const Mesh m = Mesh::build(s.positions, s.normals, s.indices);
  std::vector<std::uint64_t> bits(n);
  std::vector<Placement> classes(n);
  const Light far = Light::point({10, 20, 30});
  const Eye eye = Eye::at({0, 0, 10});
  m.specular_masks(std::span(&far, 1), eye, Spot{1000.0f}, bits);
  m.place(far, eye, Spot{1000.0f}, classes);
  for (std::size_t t : {0, 1, 2, 3, 5}) {
    CAPTURE(t);
    CHECK(bits[t] == 1);
    CHECK(classes[t] == Placement::outside_crossing);
  }
  // Most of the rest is decided: hostile triangles do not poison their neighbours.
  std::size_t kept = 0;
  for (std::size_t t = 6; t < n; ++t) kept += bits[t];
  CHECK(kept < n / 4);

  // Hostile lights and eyes: everything kept.
  const auto everything_kept = [&](const Light& l, const Eye& e) {
    m.specular_masks(std::span(&l, 1), e, Spot{64.0f}, bits);
    for (std::size_t t = 0; t < n; ++t) REQUIRE(bits[t] == 1);
    m.place(l, e, Spot{64.0f}, classes);
    for (std::size_t t = 0; t < n; ++t) REQUIRE(classes[t] != Placement::outside);
  };
  everything_kept(Light::point({kNaN, 0, 0}), eye);
  everything_kept(Light::directional({0, 0, 0}), eye);
  everything_kept(far, Eye::at({kInf, 0, 0}));
  everything_kept(far, Eye::distant({kNaN, 1, 0}));
  // The light exactly opposite a distant eye: h undefined everywhere.
  everything_kept(Light::directional({0, 0, 1}), Eye::distant({0, 0, -1}));
  // A light at a vertex keeps every triangle that touches the vertex.
  const glm::vec3 vertex = s.positions[s.indices[3 * 100]];
  const Light at_vertex = Light::point(vertex);
  m.specular_masks(std::span(&at_vertex, 1), eye, Spot{1000.0f}, bits);
  for (std::size_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k)
      if (s.positions[s.indices[3 * t + k]] == vertex) CHECK(bits[t] == 1);
}

TEST_CASE("far point lights and a distant eye agree with the directional forms") {
  // A point light and an eye far away are nearly directional: the two give
  // the same bits but for a few triangles at the spot's edge.
  const auto& s = small_scene();
  const Mesh m = Mesh::build(s.positions, s.normals, s.indices);
  const glm::vec3 dir = glm::normalize(glm::vec3(1, 2, 2));
  std::vector<std::uint64_t> directional(m.size()), point(m.size());
  const Light d = Light::directional(dir), p = Light::point(dir * 1e7f);
  m.specular_masks(std::span(&d, 1), Eye::distant({0, 0, 1}), Spot{64.0f}, directional);
  m.specular_masks(std::span(&p, 1), Eye::at({0, 0, 1e7f}), Spot{64.0f}, point);
  std::size_t differ = 0, kept = 0;
  for (std::size_t t = 0; t < m.size(); ++t) {
    differ += point[t] != directional[t];
    kept += directional[t];
  }
  CHECK(kept > 20);
  CHECK(differ * 50 <= kept);
}
