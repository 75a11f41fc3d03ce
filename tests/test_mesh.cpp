// glint::Mesh never drops a lit triangle: every entry point against the
// independent double-precision sampling of tests/support/mesh_oracle.hpp,
// over smooth, scanned, flat-shaded and random meshes and light/eye set-ups
// that make h turn hard; with the tightness that costs (how many of the
// triangles kept are lit somewhere the sampling finds).
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "glint/mesh.hpp"
#include "support/mesh_oracle.hpp"
#include "support/mesh_scenes.hpp"
#include "support/small_run.hpp"

using glint::Eye;
using glint::Light;
using glint::Mesh;
using glint::Placement;
using glint::Spot;
using namespace glint::test;

namespace {

double radius_of(Spot s) { return std::acos(std::pow(double(s.cutoff), 1.0 / double(s.shininess))); }

// Per triangle: the closest sampled approach of h(p) to its normals (4 = none
// close; -1 = h undefined somewhere, which must keep the specular term).
std::vector<double> approaches(const SceneMesh& m, const SourceD& light, const SourceD& eye, int grid) {
  const auto weights = sample_weights(grid);
  std::vector<double> out(m.triangles());
  for (std::size_t t = 0; t < m.triangles(); ++t)
    out[t] = closest_approach(m.corner_positions(t), m.corner_normals(t), light, eye, weights).value_or(-1.0);
  return out;
}

struct Tally {
  std::size_t kept = 0, lit = 0, missed = 0;
  void add(bool kept_it, double approach, double rho) {
    const bool must = approach <= rho;  // includes -1: undefined h
    kept += kept_it;
    lit += kept_it && must && approach >= 0.0;
    missed += must && !kept_it;
  }
};

const std::vector<SceneMesh>& meshes() {
  static const std::vector<SceneMesh> all = [] {
    std::mt19937_64 rng(16);
    std::vector<SceneMesh> v{scene_default(small_run() ? 2 : 3), scene_bunny(), scene_flat_cube(),
                             scene_soup(rng, small_run() ? 300 : 1500)};
    return v;
  }();
  return all;
}

const Spot kSpots[] = {Spot{8.0f}, Spot{64.0f}, Spot{512.0f, 1e-3f}};

}  // namespace

TEST_CASE("Mesh::place and specular_masks with one light keep every triangle the sampling finds lit") {
  const int grid = small_run() ? 4 : 8;
  for (const SceneMesh& m : meshes()) {
    const Mesh mesh = Mesh::build(m.positions, m.normals, m.indices);
    REQUIRE(mesh.size() == m.triangles());
    std::vector<Placement> classes(m.triangles());
    std::vector<std::uint64_t> bits(m.triangles());
    for (const Setup& s : setups(m)) {
      const auto approach = approaches(m, source_d(s.light), source_d(s.eye), grid);
      for (Spot spot : kSpots) {
        mesh.place(s.light, s.eye, spot, classes);
        mesh.specular_masks(std::span(&s.light, 1), s.eye, spot, bits);
        Tally tally;
        for (std::size_t t = 0; t < m.triangles(); ++t) {
          tally.add(classes[t] != Placement::outside, approach[t], radius_of(spot));
          // The two entry points run the same test.
          REQUIRE((bits[t] == 1) == (classes[t] != Placement::outside));
        }
        CAPTURE(m.name);
        CAPTURE(s.name);
        CAPTURE(spot.shininess);
        CHECK(tally.missed == 0);
        if (spot.shininess == 64.0f)
          std::printf("%-22s %-32s n=64: kept %6zu of %6zu, sampled lit %6zu (%.2f)\n", m.name.c_str(), s.name.c_str(),
                      tally.kept, m.triangles(), tally.lit, tally.kept ? double(tally.lit) / double(tally.kept) : 1.0);
      }
    }
  }
}

TEST_CASE("specular_masks with many lights and per-light spots: each bit is that light's own answer") {
  const int grid = small_run() ? 3 : 6;
  for (const SceneMesh& m : meshes()) {
    const Mesh mesh = Mesh::build(m.positions, m.normals, m.indices);
    const auto all = setups(m);
    std::vector<Light> lights;
    std::vector<Spot> spots;
    for (std::size_t j = 0; j < all.size(); ++j) {
      lights.push_back(all[j].light);
      spots.push_back(Spot{float(4 << (j % 8)), j % 3 == 0 ? 1e-3f : 1.0f / 255.0f});
    }
    const Eye eye = all[0].eye;
    std::vector<std::uint64_t> bits(m.triangles()), one(m.triangles());
    mesh.specular_masks(lights, eye, spots, bits);
    std::vector<std::uint64_t> clusters(mesh.cluster_count());
    mesh.cluster_masks(lights, eye, spots, clusters);
    std::size_t missed = 0;
    for (std::size_t j = 0; j < lights.size(); ++j) {
      CAPTURE(m.name);
      CAPTURE(j);
      mesh.specular_masks(std::span(&lights[j], 1), eye, spots[j], one);
      const auto approach = approaches(m, source_d(lights[j]), source_d(eye), grid);
      for (std::size_t t = 0; t < m.triangles(); ++t) {
        REQUIRE(((bits[t] >> j) & 1) == one[t]);
        missed += approach[t] <= radius_of(spots[j]) && !(bits[t] >> j & 1);
      }
    }
    CHECK(missed == 0);
    // No bits beyond the lights; the cluster level holds every triangle's bits.
    const auto order = mesh.cluster_order();
    const auto ranges = mesh.clusters();
    for (std::size_t k = 0; k < ranges.size(); ++k)
      for (std::uint32_t i = ranges[k].first; i < ranges[k].first + ranges[k].count; ++i) {
        REQUIRE((bits[order[i]] & ~clusters[k]) == 0);
        REQUIRE((bits[order[i]] >> lights.size()) == 0);
      }
  }
}
