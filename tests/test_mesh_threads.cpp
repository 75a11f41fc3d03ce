// glint::Mesh and threads (CTest label `threads`, run under ThreadSanitizer
// in CI): Threads::all writes exactly what the calling thread writes, and one
// Mesh serves many threads at once, also while force_isa() switches paths.
#include <doctest/doctest.h>

#include <atomic>
#include <thread>
#include <vector>

#include <cstdlib>

#include "glint/mesh.hpp"
#include "support/mesh_scenes.hpp"
#include "support/small_run.hpp"

using glint::Eye;
using glint::Light;
using glint::Mesh;
using glint::Placement;
using glint::Spot;

TEST_CASE("Threads::all writes exactly what the calling thread writes") {
  const auto m = glint::test::scene_default(glint::test::small_run() ? 2 : 4);
  const Mesh mesh = Mesh::build(m.positions, m.normals, m.indices);
  const auto all = glint::test::setups(m);
  std::vector<Light> lights;
  for (const auto& s : all) lights.push_back(s.light);
  std::vector<std::uint64_t> a(m.triangles()), b(m.triangles(), 7), ka(mesh.cluster_count()),
      kb(mesh.cluster_count(), 7);
  std::vector<Placement> pa(m.triangles()), pb(m.triangles(), Placement::covering);
  for (const auto& s : all) {
    CAPTURE(s.name);
    mesh.specular_masks(lights, s.eye, Spot{32.0f}, a, glint::Threads::calling);
    mesh.specular_masks(lights, s.eye, Spot{32.0f}, b, glint::Threads::all);
    CHECK(a == b);
    mesh.cluster_masks(lights, s.eye, Spot{32.0f}, ka, glint::Threads::calling);
    mesh.cluster_masks(lights, s.eye, Spot{32.0f}, kb, glint::Threads::all);
    CHECK(ka == kb);
    mesh.place(s.light, s.eye, Spot{32.0f}, pa, glint::Threads::calling);
    mesh.place(s.light, s.eye, Spot{32.0f}, pb, glint::Threads::all);
    CHECK(pa == pb);
  }
}

TEST_CASE("one Mesh, four threads at once, each with its own lights, while the ISA switches") {
  const auto m = glint::test::scene_default(glint::test::small_run() ? 2 : 3);
  const Mesh mesh = Mesh::build(m.positions, m.normals, m.indices);
  const auto all = glint::test::setups(m);
  // Expected results, one thread, before any switching.
  std::vector<std::vector<std::uint64_t>> expect(all.size(), std::vector<std::uint64_t>(m.triangles()));
  for (std::size_t i = 0; i < all.size(); ++i)
    mesh.specular_masks(std::span(&all[i].light, 1), all[i].eye, Spot{16.0f}, expect[i]);
  std::atomic<bool> stop{false};
  std::atomic<int> wrong{0};
  std::thread switcher([&] {
    const auto isas = glint::supported_isas();
    for (std::size_t k = 0; !stop.load(); ++k) glint::force_isa(isas[k % isas.size()]);
  });
  std::vector<std::thread> workers;
  for (int w = 0; w < 4; ++w)
    workers.emplace_back([&, w] {
      std::vector<std::uint64_t> got(m.triangles());
      for (int round = 0; round < 6; ++round) {
        const std::size_t i = std::size_t(w * 3 + round) % all.size();
        mesh.specular_masks(std::span(&all[i].light, 1), all[i].eye, Spot{16.0f}, got,
                            round % 2 ? glint::Threads::all : glint::Threads::calling);
        if (got != expect[i]) wrong.fetch_add(1);
      }
    });
  for (auto& t : workers) t.join();
  stop = true;
  switcher.join();
  glint::reset_isa();
  CHECK(wrong.load() == 0);
}
