// glint_py_reference, glint::Mesh part: builds the mesh of DIR's mesh_*
// inputs with the public C++ API and writes every query's bytes (or the C++
// exception) for test_agreement.py's Mesh tests.
//
// Inputs (raw native-endian; the mesh part runs when mesh_positions.f32 exists,
// empty or not):
//   mesh_positions.f32, mesh_normals.f32 (v x 3), mesh_indices.u32 (3t)
//   mesh_lights.f32       k x 4   (x, y, z, w), handed over as glint::Light{xyz, w}
//   mesh_eyes.f32         e x 4   likewise glint::Eye
//   mesh_spots.f32        s x 2   (shininess, cutoff): one Spot for all lights
//   mesh_light_spots.f32  k x 2   per-light spots
//   mesh_counts.u32       c x 2   (L, P): the first L lights, with the first P per-light spots
// Outputs (T: calling, all):
//   mesh.txt              size memory_bytes cluster_count
//   mesh.clusters.u32     cluster_count x 2 (first, count)    mesh.order.u32   cluster_order()
//   mesh.place.lJ.eE.sS.T.u8          Mesh::place, light J (the first 8 and the last), eye E, spot S
//   mesh.masks.cC.eE.sS.T.u64         specular_masks, counts row C, eye E, one spot S
//   mesh.masks.cC.eE.per.T.u64        specular_masks, counts row C, per-light spots
//   mesh.cmasks.cC.eE.sS.T.u64, mesh.cmasks.cC.eE.per.T.u64   cluster_masks, likewise
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "glint/mesh.hpp"
#include "reference.hpp"

namespace glint::py_reference {

namespace {

template <class Source>
std::vector<Source> sources(const std::vector<float>& f) {
  std::vector<Source> v;
  for (std::size_t i = 0; i + 3 < f.size(); i += 4) v.push_back(Source{{f[i], f[i + 1], f[i + 2]}, f[i + 3]});
  return v;
}

std::vector<Spot> spots_of(const std::vector<float>& f) {
  std::vector<Spot> v;
  for (std::size_t i = 0; i + 1 < f.size(); i += 2) v.push_back({f[i], f[i + 1]});
  return v;
}

constexpr Threads both_threads[] = {Threads::calling, Threads::all};
const char* name(Threads t) { return t == Threads::calling ? "calling" : "all"; }

// Every (eye, spot form, Threads) call of specular_masks or cluster_masks on
// the lights and per-light spots of each counts row.
template <class Query>
void masks(const fs::path& out, const std::string& kind, std::size_t entries, const std::vector<Light>& lights,
           const std::vector<Eye>& eyes, const std::vector<Spot>& spots, const std::vector<Spot>& light_spots,
           const std::vector<std::uint32_t>& counts, Query query) {
  std::vector<std::uint64_t> bits(entries);
  for (std::size_t c = 0; c + 1 < counts.size(); c += 2) {
    const std::span<const Light> ls(lights.data(), std::min<std::size_t>(counts[c], lights.size()));
    const std::span<const Spot> per(light_spots.data(), std::min<std::size_t>(counts[c + 1], light_spots.size()));
    for (std::size_t e = 0; e < eyes.size(); ++e)
      for (Threads t : both_threads) {
        const std::string base = "mesh." + kind + ".c" + std::to_string(c / 2) + ".e" + std::to_string(e) + ".";
        const std::string tail = std::string(".") + name(t) + ".u64";
        for (std::size_t s = 0; s <= spots.size(); ++s) {
          const bool per_light = s == spots.size();
          const fs::path file = out / (base + (per_light ? std::string("per") : "s" + std::to_string(s)) + tail);
          record(file, [&] {
            query(ls, eyes[e], per_light ? per : std::span<const Spot>(&spots[s], 1), bits, t);
            write(file, bits);
          });
        }
      }
  }
}

}  // namespace

void run_mesh(const fs::path& dir, const fs::path& out) {
  if (!fs::exists(dir / "mesh_positions.f32")) return;
  const std::vector<glm::vec3> positions = vec3s(read<float>(dir / "mesh_positions.f32"));
  const std::vector<glm::vec3> normals = vec3s(read<float>(dir / "mesh_normals.f32"));
  const std::vector<std::uint32_t> indices = read<std::uint32_t>(dir / "mesh_indices.u32");
  const std::vector<Light> lights = sources<Light>(read<float>(dir / "mesh_lights.f32"));
  const std::vector<Eye> eyes = sources<Eye>(read<float>(dir / "mesh_eyes.f32"));
  const std::vector<Spot> spots = spots_of(read<float>(dir / "mesh_spots.f32"));
  const std::vector<Spot> light_spots = spots_of(read<float>(dir / "mesh_light_spots.f32"));
  const std::vector<std::uint32_t> counts = read<std::uint32_t>(dir / "mesh_counts.u32");

  Mesh mesh;
  bool built = false;
  record(out / "mesh.txt", [&] {
    mesh = Mesh::build(positions, normals, indices);
    built = true;
    std::ofstream(out / "mesh.txt") << mesh.size() << ' ' << mesh.memory_bytes() << ' ' << mesh.cluster_count();
  });
  if (!built) return;
  std::vector<std::uint32_t> ranges, order(mesh.cluster_order().begin(), mesh.cluster_order().end());
  for (const Mesh::Cluster& c : mesh.clusters()) ranges.insert(ranges.end(), {c.first, c.count});
  write(out / "mesh.clusters.u32", ranges);
  write(out / "mesh.order.u32", order);

  std::vector<Placement> classes(mesh.size());
  std::vector<std::uint8_t> bytes(mesh.size());
  for (std::size_t j = 0; j < lights.size(); ++j) {
    if (j >= 8 && j + 1 != lights.size()) continue;
    for (std::size_t e = 0; e < eyes.size(); ++e)
      for (std::size_t s = 0; s < spots.size(); ++s)
        for (Threads t : both_threads) {
          const fs::path file = out / ("mesh.place.l" + std::to_string(j) + ".e" + std::to_string(e) + ".s" +
                                       std::to_string(s) + "." + name(t) + ".u8");
          record(file, [&] {
            mesh.place(lights[j], eyes[e], spots[s], classes, t);
            std::transform(classes.begin(), classes.end(), bytes.begin(), [](Placement p) { return std::uint8_t(p); });
            write(file, bytes);
          });
        }
  }
  masks(out, "masks", mesh.size(), lights, eyes, spots, light_spots, counts,
        [&](std::span<const Light> ls, const Eye& eye, std::span<const Spot> sp, std::span<std::uint64_t> bits,
            Threads t) { mesh.specular_masks(ls, eye, sp, bits, t); });
  masks(out, "cmasks", mesh.cluster_count(), lights, eyes, spots, light_spots, counts,
        [&](std::span<const Light> ls, const Eye& eye, std::span<const Spot> sp, std::span<std::uint64_t> bits,
            Threads t) { mesh.cluster_masks(ls, eye, sp, bits, t); });
}

}  // namespace glint::py_reference
