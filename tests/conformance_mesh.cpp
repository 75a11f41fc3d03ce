// Per-ISA conformance of glint::Mesh (part of glint_conformance): its three
// kernels against the scalar reference byte for byte, first on raw padded
// layouts of random and hostile values (centroids, radii, cones, lights
// anywhere, including NaN and infinities), then through the public API on
// built meshes, with one and many lights, per-light spots, and threads.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "dispatch/kernels.hpp"
#include "kernels/reference/reference.hpp"
#include "glint/mesh.hpp"
#include "support/conformance.hpp"
#include "support/mesh_scenes.hpp"
#include "support/soa.hpp"

using glint::Eye;
using glint::Isa;
using glint::Light;
using glint::Mesh;
using glint::Placement;
using glint::Spot;
namespace mesh = glint::mesh;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// `count` floats per array, 64-byte aligned (the kernels load whole blocks).
struct Arrays {
  std::vector<std::vector<float>> storage;
  std::vector<float*> p;
  Arrays(int arrays, std::size_t count) : storage(arrays), p(arrays) {
    for (int i = 0; i < arrays; ++i) {
      storage[i].assign(count + 16, 0.0f);
      auto addr = reinterpret_cast<std::uintptr_t>(storage[i].data());
      p[i] = storage[i].data() + ((64 - addr % 64) % 64) / sizeof(float);
    }
  }
};

float pick_special(std::mt19937_64& rng, float usual) {
  static const float special[] = {0.0f, -0.0f, kInf, -kInf, kNaN, 1e-40f, 3e38f, -3e38f, 1e20f, 1e-20f};
  return rng() % 8 == 0 ? special[rng() % std::size(special)] : usual;
}

mesh::Frame random_frame(std::mt19937_64& rng, std::size_t lights) {
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  mesh::Frame f;
  const auto source = [&] {
    const float w = rng() % 3 == 0 ? 0.0f : 1.0f;
    return mesh::Source{pick_special(rng, u(rng)), pick_special(rng, u(rng)), pick_special(rng, u(rng)), w};
  };
  f.eye = source();
  f.lights = lights;
  for (std::size_t j = 0; j < lights; ++j) {
    f.light[j] = source();
    const double rho = std::uniform_real_distribution<double>(1e-4, 1.5)(rng);
    f.spot[j] = {float(2 * std::sin(rho / 2)), float(std::sin(rho)), float(std::cos(rho))};
  }
  return f;
}

void require_kernels_identical(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const glint::test::Soa normals = glint::test::random_corpus(rng, count);
  const glint::test::Soa hostile = glint::test::adversarial_corpus();
  Arrays t(17, count);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), radius(0.0f, 0.5f);
  for (std::size_t i = 0; i < count; ++i) {
    const glint::test::Soa& from = i % 5 == 0 ? hostile : normals;
    // The layout holds normalize()'s corners, NaN where it fails.
    for (int c = 0; c < 3; ++c) {
      const std::size_t at = (i * 7919) % from.size();
      const glint::reference::Unit n = glint::reference::normalize(
          {from.component(3 * c)[at], from.component(3 * c + 1)[at], from.component(3 * c + 2)[at]});
      for (int k = 0; k < 3; ++k) t.p[3 * c + k][i] = n.ok ? n.n[k] : kNaN;
    }
    for (int k = 9; k < 12; ++k) t.p[k][i] = pick_special(rng, u(rng));
    t.p[12][i] = pick_special(rng, i % 3 == 0 ? radius(rng) * 1e-3f : radius(rng));
    // The cone cap as the build stores it, or now and then anything at all.
    const auto unit = [&](int c) {
      const glm::vec3 n(t.p[3 * c][i], t.p[3 * c + 1][i], t.p[3 * c + 2][i]);
      return glint::reference::Unit{n, glint::reference::finite(n)};
    };
    const auto cap = glint::reference::cone_cap(glint::reference::analyse_units(unit(0), unit(1), unit(2)));
    for (int k = 0; k < 3; ++k) t.p[13 + k][i] = cap.axis[k];
    t.p[16][i] = i % 11 == 0 ? pick_special(rng, radius(rng)) : std::sqrt(cap.limit2);
  }
  const mesh::Triangles tris{t.p[0],  t.p[1],  t.p[2],  t.p[3],  t.p[4],  t.p[5],  t.p[6],  t.p[7], t.p[8],
                             t.p[9],  t.p[10], t.p[11], t.p[12], t.p[13], t.p[14], t.p[15], t.p[16]};
  Arrays k(9, count);
  for (std::size_t i = 0; i < count; ++i) {
    const glm::dvec3 axis = glint::test::random_unit_d(rng);
    const double theta = std::uniform_real_distribution<double>(0.0, 1.6)(rng);
    for (int c = 0; c < 3; ++c) k.p[c][i] = pick_special(rng, u(rng)), k.p[4 + c][i] = float(axis[c]);
    k.p[3][i] = pick_special(rng, radius(rng));
    k.p[7][i] = rng() % 10 == 0 ? -1.0f : float(std::cos(theta));
    k.p[8][i] = k.p[7][i] == -1.0f ? 0.0f : float(std::sin(theta));
  }
  const mesh::Clusters clusters{k.p[0], k.p[1], k.p[2], k.p[3], k.p[4], k.p[5], k.p[6], k.p[7], k.p[8]};

  const auto& ref = glint::dispatch::scalar_kernels();
  const auto& isa = glint::dispatch::kernels_for(glint::test::g_isa);
  REQUIRE(isa.isa == glint::test::g_isa);
  for (std::size_t lights : {1, 3, 17, 64}) {
    const mesh::Frame f = random_frame(rng, lights);
    const std::uint64_t all = lights == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << lights) - 1;
    const std::uint64_t some = all & 0x9249249249249249ull;
    std::vector<std::uint64_t> expect(count), got(count);
    ref.mesh_cluster_masks(clusters, 0, count, f, expect.data());
    isa.mesh_cluster_masks(clusters, 0, count, f, got.data());
    CAPTURE(lights);
    CHECK(expect == got);
    for (std::uint64_t subset : {all, some}) {
      ref.mesh_masks(tris, 0, count, f, subset, expect.data());
      isa.mesh_masks(tris, 0, count, f, subset, got.data());
      CHECK(expect == got);
    }
    std::vector<std::uint8_t> pe(count), pg(count);
    ref.mesh_place(tris, 0, count, f, pe.data());
    isa.mesh_place(tris, 0, count, f, pg.data());
    CHECK(pe == pg);
  }
}

struct Outputs {
  std::vector<Placement> place;
  std::vector<std::uint64_t> masks, masks_spots, clusters;
  bool operator==(const Outputs&) const = default;
};

Outputs run_all(const Mesh& m, const std::vector<Light>& lights, const Eye& eye, glint::Threads threads) {
  std::vector<Spot> spots;
  for (std::size_t j = 0; j < lights.size(); ++j) spots.push_back(Spot{float(2 << (j % 10)), j % 2 ? 1e-3f : 0.05f});
  Outputs o{std::vector<Placement>(m.size(), Placement(0xAB)), std::vector<std::uint64_t>(m.size(), 0xAB),
            std::vector<std::uint64_t>(m.size(), 0xAB), std::vector<std::uint64_t>(m.cluster_count(), 0xAB)};
  m.place(lights[0], eye, Spot{48.0f}, o.place, threads);
  m.specular_masks(lights, eye, Spot{48.0f}, o.masks, threads);
  m.specular_masks(lights, eye, spots, o.masks_spots, threads);
  m.cluster_masks(lights, eye, spots, o.clusters, threads);
  return o;
}

}  // namespace

TEST_CASE("mesh kernels on raw layouts: random, hostile and special values") {
  require_kernels_identical(glint::test::g_random_count / 10 / 16 * 16, 1612);
  require_kernels_identical(glint::test::g_random_count < 1000000 ? 1024 : 4096, 99);
}

TEST_CASE("Mesh on built meshes: every entry point, one and many lights, threads") {
  std::mt19937_64 rng(2026);
  // --small (emulated and sanitized runs): smaller meshes, every set-up still.
  const bool small = glint::test::g_random_count < 1000000;
  std::vector<glint::test::SceneMesh> meshes = {glint::test::scene_default(small ? 2 : 4),
                                                glint::test::scene_flat_cube(),
                                                glint::test::scene_soup(rng, small ? 300 : 3000)};
  // A mesh with hostile vertices: NaN, infinite and huge positions, zero and
  // NaN normals, a zero-area triangle.
  glint::test::SceneMesh hostile = glint::test::scene_soup(rng, small ? 60 : 200);
  hostile.positions[3] = glm::vec3(kNaN, 0, 0), hostile.positions[7] = glm::vec3(kInf, 1, 1);
  hostile.positions[11] = glm::vec3(1e30f, 0, 0), hostile.normals[20] = glm::vec3(0.0f);
  hostile.normals[31] = glm::vec3(kNaN), hostile.positions[40] = hostile.positions[41] = hostile.positions[42];
  meshes.push_back(hostile);
  for (const auto& scene : meshes) {
    glint::force_isa(Isa::scalar);
    const Mesh m = Mesh::build(scene.positions, scene.normals, scene.indices);
    const auto setups = glint::test::setups(scene);
    std::vector<Light> lights;
    for (const auto& s : setups) lights.push_back(s.light);
    while (lights.size() < 64) lights.push_back(setups[lights.size() % setups.size()].light);
    for (const auto& s : setups) {
      CAPTURE(scene.name);
      CAPTURE(s.name);
      for (std::size_t n : {std::size_t(1), std::size_t(8), std::size_t(64)}) {
        std::vector<Light> used(lights.begin(), lights.begin() + n);
        used[0] = s.light;
        glint::force_isa(Isa::scalar);
        const Outputs expect = run_all(m, used, s.eye, glint::Threads::calling);
        glint::force_isa(glint::test::g_isa);
        CHECK(run_all(m, used, s.eye, glint::Threads::calling) == expect);
        CHECK(run_all(m, used, s.eye, glint::Threads::all) == expect);
      }
    }
  }
}
