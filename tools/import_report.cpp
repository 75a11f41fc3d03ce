#include "import_report.hpp"

#include <cmath>
#include <cstdio>

#include <glm/common.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"

namespace glint::tools {
namespace {

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

double ShininessChoice::of(const Material& m) const {
  if (given) return *given;
  return m.source == ShininessSource::none ? fallback : double(m.shininess);
}

std::string ShininessChoice::source_of(const Material& m) const {
  if (given) return "--shininess";
  return m.source == ShininessSource::none ? "default" : to_string(m.source);
}

LoadedMesh load_for_tool(const std::string& path) {
  LoadedMesh loaded;
  try {
    loaded = load_mesh(path);
  } catch (const MeshError& e) {
    throw UsageError(e.what());
  }
  const std::string shown = printable(path);
  const char* p = shown.c_str();
  if (loaded.generated_normals == loaded.mesh.positions.size())
    std::fprintf(stderr, "glint: %s has no vertex normals: using area-weighted smooth normals\n", p);
  else if (loaded.generated_normals)
    std::fprintf(stderr,
                 "glint: %s: %zu of %zu vertices have no usable normal (none, zero or not finite): using "
                 "area-weighted smooth normals for them\n",
                 p, loaded.generated_normals, loaded.mesh.positions.size());
  for (const DroppedInstance& d : loaded.dropped)
    std::fprintf(stderr,
                 "glint: %s: node '%s' draws mesh '%s' (%s) with a matrix that cannot place them: %s; "
                 "not imported\n",
                 p, printable(d.node).c_str(), printable(d.mesh).c_str(),
                 plural(d.triangles, "triangle", "triangles").c_str(), d.reason.c_str());
  if (loaded.unreferenced_meshes)
    std::fprintf(stderr, "glint: %s: %s drawn by no node: not imported\n", p,
                 plural(loaded.unreferenced_meshes, "mesh with triangles is", "meshes with triangles are").c_str());
  return loaded;
}

std::string scene_summary(const LoadedMesh& m) {
  std::string s = plural(m.meshes, "mesh", "meshes") + ", " + plural(m.instances.size(), "instance", "instances") +
                  ", " + plural(m.materials.size(), "material", "materials");
  if (!m.dropped.empty()) s += " (" + plural(m.dropped.size(), "instance", "instances") + " dropped)";
  return s;
}

std::vector<std::size_t> triangles_per_material(const LoadedMesh& m) {
  std::vector<std::size_t> n(m.materials.size());
  for (std::uint32_t t : m.triangle_material) ++n[t];
  return n;
}

void add_scene_json(nlohmann::json& j, const LoadedMesh& m, const ShininessChoice& choice) {
  j["meshes"] = m.meshes;
  j["instances"] = m.instances.size();
  j["dropped_instances"] = m.dropped.size();
  j["unreferenced_meshes"] = m.unreferenced_meshes;
  const auto counts = triangles_per_material(m);
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t k = 0; k < m.materials.size(); ++k) {
    const Material& mat = m.materials[k];
    nlohmann::json e = {{"name", mat.name},
                        {"triangles", counts[k]},
                        {"shininess", choice.of(mat)},
                        {"shininess_source", choice.source_of(mat)}};
    if (mat.source != ShininessSource::none) e[std::string("file_") + to_string(mat.source)] = mat.parameter;
    list.push_back(std::move(e));
  }
  j["materials"] = std::move(list);
}

void print_scene(const std::string& path, const LoadedMesh& m, const ShininessChoice& choice) {
  std::printf("mesh       %s%s\n", path.c_str(), m.normals_generated ? " (normals generated)" : "");
  std::printf("triangles  %zu, %zu vertices\n", m.triangle_material.size(), m.mesh.positions.size());
  // A file's NaN or infinite vertex passes through the import as it is:
  // said here, not silently left out of the bounds.
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  std::size_t not_finite = 0;
  for (const glm::vec3& q : m.mesh.positions) {
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
      ++not_finite;
      continue;
    }
    lo = glm::min(lo, q), hi = glm::max(hi, q);
  }
  if (not_finite == m.mesh.positions.size()) {
    std::printf("bounds     none (no finite vertex)\n");
  } else {
    std::printf("bounds     (%g, %g, %g) to (%g, %g, %g), world space", lo.x, lo.y, lo.z, hi.x, hi.y, hi.z);
    if (not_finite) std::printf("; %zu %s not finite, left out", not_finite, not_finite == 1 ? "vertex" : "vertices");
    std::printf("\n");
  }
  std::printf("scene      %s", scene_summary(m).c_str());
  if (m.unreferenced_meshes) std::printf(", %u meshes drawn by no node", m.unreferenced_meshes);
  std::printf("\n");
  const auto counts = triangles_per_material(m);
  std::printf("materials  (shininess: the Blinn-Phong exponent used; docs/materials.md)\n");
  for (std::size_t k = 0; k < m.materials.size(); ++k) {
    const Material& mat = m.materials[k];
    char from[64];
    if (mat.source == ShininessSource::none || choice.given)
      std::snprintf(from, sizeof from, "%s", choice.source_of(mat).c_str());
    else
      std::snprintf(from, sizeof from, "%s %g", to_string(mat.source), double(mat.parameter));
    std::printf("  %3zu  %-28s shininess %-10.6g (%s)  %zu triangles\n", k, printable(mat.name).c_str(), choice.of(mat), from,
                counts[k]);
  }
  std::printf("instances  (node: mesh, material, triangles)\n");
  for (const Instance& i : m.instances)
    std::printf("  %-32s %s, material %u, %u triangles%s\n", printable(i.node).c_str(), printable(i.mesh).c_str(), i.material, i.triangles,
                i.mirrored ? ", mirrored" : "");
  for (const DroppedInstance& d : m.dropped)
    std::printf("  %-32s %s, %u triangles: DROPPED: %s\n", printable(d.node).c_str(), printable(d.mesh).c_str(), d.triangles,
                d.reason.c_str());
}

}  // namespace glint::tools
