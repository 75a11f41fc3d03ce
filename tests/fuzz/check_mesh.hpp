// The glint::Mesh part of fuzz_kernels.cpp (included there, after its Case,
// Reader and fail()): the fuzzed triangles, each with its own three corner
// positions read after the per-triangle data (9 floats a triangle), become a
// Mesh; lights and an eye come from the uniform h, the per-triangle h and
// four more floats. Checks:
// - every ISA, and Threads::all, writes the bytes Isa::scalar writes, for
//   place, specular_masks (one Spot, and one per light) and cluster_masks;
// - a triangle with a non-finite or zero normal, or a non-finite position,
//   keeps every light's bit; place() says `outside` exactly where the bit is 0;
// - every cluster's bits hold its triangles' bits;
// - no 0 bit where a sample of the triangle (corners, centroid) is lit, by
//   the double-precision oracle of tests/support/mesh_oracle.hpp.
#pragma once

#include "glint/mesh.hpp"
#include "support/mesh_oracle.hpp"

namespace {

struct MeshCase {
  std::vector<glm::vec3> positions, normals;
  std::vector<std::uint32_t> indices;
  std::vector<glint::Light> lights;
  glint::Eye eye;
};

struct MeshResults {
  std::vector<Placement> place;
  std::vector<std::uint64_t> masks, masks_spots, clusters;
  bool operator==(const MeshResults&) const = default;
};

MeshResults run_mesh(const glint::Mesh& m, const MeshCase& mc, glint::Spot spot, glint::Threads threads) {
  std::vector<glint::Spot> spots;
  for (std::size_t j = 0; j < mc.lights.size(); ++j)
    spots.push_back({spot.shininess * float(j + 1), j % 2 ? spot.cutoff : 0.5f});
  MeshResults r{std::vector<Placement>(m.size()), std::vector<std::uint64_t>(m.size()),
                std::vector<std::uint64_t>(m.size()), std::vector<std::uint64_t>(m.cluster_count())};
  m.place(mc.lights[0], mc.eye, spot, r.place, threads);
  m.specular_masks(mc.lights, mc.eye, spot, r.masks, threads);
  m.specular_masks(mc.lights, mc.eye, spots, r.masks_spots, threads);
  m.cluster_masks(mc.lights, mc.eye, spots, r.clusters, threads);
  return r;
}

void check_mesh(const Case& c, Reader& in, double rho) {
  MeshCase mc;
  for (std::size_t i = 0; i < c.count; ++i)
    for (int k = 0; k < 3; ++k) {
      mc.normals.push_back(c.corner(i, k));
      mc.positions.push_back({in.f32(), in.f32(), in.f32()});
      mc.indices.push_back(std::uint32_t(mc.indices.size()));
    }
  const vec3 eye_xyz{in.f32(), in.f32(), in.f32()};
  const std::uint8_t kinds = in.byte();
  mc.eye = kinds & 1 ? glint::Eye::distant(eye_xyz) : glint::Eye::at(eye_xyz);
  mc.lights.push_back(kinds & 2 ? glint::Light::directional(c.h_uniform) : glint::Light::point(c.h_uniform));
  for (std::size_t i = 0; i < std::min<std::size_t>(c.count, 5); ++i)
    mc.lights.push_back(i % 2 ? glint::Light::directional(c.h_of(i)) : glint::Light::point(c.h_of(i)));

  glint::Mesh m;
  try {
    m = glint::Mesh::build(mc.positions, mc.normals, mc.indices);
  } catch (const std::exception& e) {
    fail(c, std::string("Mesh::build threw on valid arguments: ") + e.what());
  }
  if (m.size() != c.count) fail(c, "Mesh::build: wrong size()");
  glint::force_isa(Isa::scalar);
  MeshResults expect;
  try {
    expect = run_mesh(m, mc, c.spot, glint::Threads::calling);
  } catch (const std::exception& e) {
    fail(c, std::string("Mesh queries threw on valid arguments: ") + e.what());
  }
  for (Isa isa : glint::supported_isas()) {
    glint::force_isa(isa);
    if (!(run_mesh(m, mc, c.spot, glint::Threads::calling) == expect))
      fail(c, "Mesh on " + std::string(glint::to_string(isa)) + " differs from scalar");
    if (!(run_mesh(m, mc, c.spot, glint::Threads::all) == expect))
      fail(c, "Mesh with Threads::all on " + std::string(glint::to_string(isa)) + " differs from scalar");
  }
  glint::reset_isa();

  const auto order = m.cluster_order();
  const auto ranges = m.clusters();
  for (std::size_t k = 0; k < ranges.size(); ++k)
    for (std::uint32_t i = ranges[k].first; i < ranges[k].first + ranges[k].count; ++i)
      if (expect.masks_spots[order[i]] & ~expect.clusters[k]) fail(c, "Mesh: a triangle's bit outside its cluster's", order[i]);
  const auto weights = glint::test::sample_weights(1);
  const glint::test::SourceD eye{glm::dvec3(mc.eye.xyz), double(mc.eye.w)};
  const std::uint64_t all = (std::uint64_t(1) << mc.lights.size()) - 1;
  for (std::size_t i = 0; i < c.count; ++i) {
    if ((expect.place[i] != Placement::outside) != ((expect.masks[i] & 1) != 0))
      fail(c, "Mesh::place and specular_masks disagree on light 0", i);
    bool bad = false;
    for (int k = 0; k < 3; ++k) {
      const vec3 n = mc.normals[3 * i + k], p = mc.positions[3 * i + k];
      bad = bad || hostile(n) || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z);
    }
    if (bad && expect.masks[i] != all) fail(c, "Mesh: a hostile triangle lost a bit", i);
    if (bad) continue;
    for (std::size_t j = 0; j < mc.lights.size(); ++j) {
      if (expect.masks[i] >> j & 1) continue;
      const auto approach = glint::test::closest_approach(
          {mc.positions[3 * i], mc.positions[3 * i + 1], mc.positions[3 * i + 2]},
          {mc.normals[3 * i], mc.normals[3 * i + 1], mc.normals[3 * i + 2]},
          {glm::dvec3(mc.lights[j].xyz), double(mc.lights[j].w)}, eye, weights);
      if (!approach || *approach <= rho * (1 - 1e-9))
        fail(c, "Mesh drops light " + std::to_string(j) + " where the oracle finds a lit sample", i);
    }
  }
}

}  // namespace
