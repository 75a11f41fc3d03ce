// libFuzzer target: mesh import (assimp through tools/mesh_io) and the glint
// calls a tool makes on an imported mesh.
//
// Input: byte 0 picks the format ('o' or byte % 5 == 0: obj, 'p' or 1: ply,
// 's' or 2: stl, 'g' or 3: glTF 2.0 JSON (buffers as data: URIs), 'd' or 4:
// Collada; the letters keep seed files readable), the rest is the file.
// The environment variable GLINT_FUZZ_MESH_FORMATS (e.g. "obj,stl") limits
// the fuzzer to some formats (inputs picking another are skipped), so that a
// known open issue in one does not stop the search in the others; the replay
// build ignores it and always runs every input.
//
// Expected outcomes: a glint::tools::MeshError (unparsable, no triangles, ...)
// or a mesh. For a mesh, its documented shape is checked (one normal per
// position, whole triangles, indices in range, normals unit or (0,0,0), a
// material per triangle, instances tiling the triangles, every material's
// exponent usable for a Spot), then TriangleNormals::gather,
// halfway_at_centroids, detect(Method::safe) with a uniform and a per-triangle
// h, and place() run on it; their outputs must be valid and within count (guard
// bytes), and safe must not miss where the exact oracle puts h inside. With
// valid arguments none of these may throw. Anything else (an abort below, an
// unexpected exception, a crash, a sanitizer report) is a finding.
//
// Built with -DGLINT_FUZZ_REPLAY the entry point is named
// glint_fuzz_mesh_one_input instead (tests/fuzz/replay_main.cpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <span>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "glint/glint.hpp"
#include "support/oracle.hpp"
#include "tools/gltf_check.hpp"
#include "tools/mesh_io.hpp"
#include "tools/ply_check.hpp"

#ifdef GLINT_FUZZ_REPLAY
#define GLINT_FUZZ_MESH_ENTRY glint_fuzz_mesh_one_input
#else
#define GLINT_FUZZ_MESH_ENTRY LLVMFuzzerTestOneInput
#endif

extern "C" int GLINT_FUZZ_MESH_ENTRY(const std::uint8_t* data, std::size_t size);

namespace {

constexpr std::size_t kGuard = 32;
constexpr std::uint8_t kGuardByte = 0xA5;
constexpr std::uint8_t kUnwritten = 0x5A;

[[noreturn]] void fail(const std::string& ext, const std::string& what) {
  std::fprintf(stderr, "glint fuzz_mesh (.%s): FAILED: %s\n", ext.c_str(), what.c_str());
  std::fflush(stderr);
  std::abort();
}

const char* extension_for(std::uint8_t b) {
  switch (b) {
    case 'o': return "obj";
    case 'p': return "ply";
    case 's': return "stl";
    case 'g': return "gltf";
    case 'd': return "dae";
    default: break;
  }
  static const char* const kExt[] = {"obj", "ply", "stl", "gltf", "dae"};
  return kExt[b % 5];
}

bool format_enabled(const std::string& ext) {
#ifdef GLINT_FUZZ_REPLAY
  (void)ext;
  return true;
#else
  static const std::string formats = [] {
    const char* v = std::getenv("GLINT_FUZZ_MESH_FORMATS");
    return std::string(v ? v : "");
  }();
  return formats.empty() || formats.find(ext) != std::string::npos;
#endif
}

template <class Out>
std::vector<std::uint8_t> checked_output(const std::string& ext, const std::string& what, std::size_t count,
                                         unsigned max_value, const std::vector<Out>& buf) {
  for (std::size_t i = count; i < buf.size(); ++i)
    if (static_cast<std::uint8_t>(buf[i]) != kGuardByte) fail(ext, what + ": wrote past count");
  std::vector<std::uint8_t> bytes(count);
  for (std::size_t i = 0; i < count; ++i) {
    bytes[i] = static_cast<std::uint8_t>(buf[i]);
    if (bytes[i] > max_value)
      fail(ext, what + ": output " + std::to_string(i) + " is " + std::to_string(bytes[i]) + " (unwritten or invalid)");
  }
  return bytes;
}

template <class Out>
std::vector<Out> fresh(std::size_t count) {
  std::vector<Out> buf(count + kGuard, Out(kGuardByte));
  std::fill_n(buf.begin(), count, Out(kUnwritten));
  return buf;
}

void exercise(const std::string& ext, const glint::tools::LoadedMesh& loaded) {
  const glint::tools::Mesh& mesh = loaded.mesh;
  if (mesh.normals.size() != mesh.positions.size())
    fail(ext, std::to_string(mesh.normals.size()) + " normals for " + std::to_string(mesh.positions.size()) +
                  " positions");
  if (mesh.indices.empty() || mesh.indices.size() % 3 != 0)
    fail(ext, "a returned mesh has " + std::to_string(mesh.indices.size()) + " indices");
  for (std::uint32_t i : mesh.indices)
    if (i >= mesh.positions.size()) fail(ext, "index " + std::to_string(i) + " out of range");

  const std::size_t n = mesh.indices.size() / 3;
  for (const glm::vec3& v : mesh.normals) {
    const float len = glm::length(v);
    if (!(v == glm::vec3(0.0f) || std::abs(len - 1.0f) < 1e-5f))
      fail(ext, "a normal of length " + std::to_string(len) + " (want 1, or a zero vector)");
  }
  // The scene's records: a material per triangle, instances tiling the triangles.
  if (loaded.triangle_material.size() != n) fail(ext, "triangle_material does not have one entry per triangle");
  if (loaded.materials.empty()) fail(ext, "no material");
  for (std::uint32_t m : loaded.triangle_material)
    if (m >= loaded.materials.size()) fail(ext, "a triangle's material is out of range");
  for (const glint::tools::Material& m : loaded.materials)
    if (m.source != glint::tools::ShininessSource::none)
      glint::spot_radius(glint::Spot{m.shininess});  // throws (a finding) if unusable
  std::size_t next = 0;
  for (const glint::tools::Instance& i : loaded.instances) {
    if (i.first_triangle != next || i.triangles > n - next) fail(ext, "instances do not tile the triangles");
    for (std::size_t t = i.first_triangle; t < i.first_triangle + i.triangles; ++t)
      if (loaded.triangle_material[t] != i.material) fail(ext, "a triangle's material is not its instance's");
    next += i.triangles;
  }
  if (next != n) fail(ext, "instances cover " + std::to_string(next) + " of " + std::to_string(n) + " triangles");
  if (loaded.meshes == 0 || loaded.meshes > loaded.instances.size()) fail(ext, "more meshes than instances, or none");

  const glint::TriangleNormals tris = glint::TriangleNormals::gather(mesh.normals, mesh.indices);
  if (tris.size() != n) fail(ext, "gather() gives " + std::to_string(tris.size()) + " triangles, not " + std::to_string(n));
  const glint::TriangleNormalsView view = tris.view();

  // Uniform h: a fixed direction; per-triangle h: a point light and eye.
  const glm::vec3 h(0.267f, 0.535f, 0.802f);
  std::vector<float> hx(n), hy(n), hz(n);
  glint::halfway_at_centroids(mesh.positions, mesh.indices, glm::vec3(3.0f, 4.0f, 5.0f), glm::vec3(-2.0f, 1.0f, 6.0f),
                              hx.data(), hy.data(), hz.data());
  const glint::VectorsView hv{hx.data(), hy.data(), hz.data(), n};

  auto d0 = fresh<std::uint8_t>(n);
  glint::detect(glint::Method::safe, view, h, std::span(d0.data(), n));
  const auto r0 = checked_output(ext, "detect(safe, uniform h)", n, 1, d0);
  auto d1 = fresh<std::uint8_t>(n);
  glint::detect(glint::Method::safe, view, hv, std::span(d1.data(), n));
  const auto r1 = checked_output(ext, "detect(safe, per-triangle h)", n, 1, d1);

  auto p0 = fresh<glint::Placement>(n);
  glint::place(view, h, glint::Spot{32.0f}, std::span(p0.data(), n));
  checked_output(ext, "place(uniform h)", n, 4, p0);
  auto p1 = fresh<glint::Placement>(n);
  glint::place(view, hv, glint::Spot{32.0f}, std::span(p1.data(), n));
  checked_output(ext, "place(per-triangle h)", n, 4, p1);

  for (std::size_t t = 0; t < n; ++t) {
    const glm::vec3 a = mesh.normals[mesh.indices[3 * t]], b = mesh.normals[mesh.indices[3 * t + 1]],
                    c = mesh.normals[mesh.indices[3 * t + 2]];
    if (glint::test::inside_double(a, b, c, h).value_or(false) && r0[t] != 1)
      fail(ext, "detect(safe, uniform h) misses triangle " + std::to_string(t));
    if (glint::test::inside_double(a, b, c, glm::vec3(hx[t], hy[t], hz[t])).value_or(false) && r1[t] != 1)
      fail(ext, "detect(safe, per-triangle h) misses triangle " + std::to_string(t));
  }
}

}  // namespace

extern "C" int GLINT_FUZZ_MESH_ENTRY(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string ext = extension_for(data[0]);
  if (!format_enabled(ext)) return 0;
  const std::span<const std::uint8_t> file(data + 1, size - 1);
  // The checks load_mesh runs in the importer's child (tools/gltf_check.hpp,
  // tools/ply_check.hpp) run here in-process too: in the child a sanitizer
  // report is only "the importer crashed", which is no finding.
  try {
    glint::tools::check_gltf_memory(file, ext, "fuzz");
    glint::tools::check_ply_body(file, "fuzz");
  } catch (const glint::tools::MeshError&) {
  }
  glint::tools::LoadedMesh loaded;
  try {
    loaded = glint::tools::load_mesh_from_memory(file, ext);
  } catch (const glint::tools::MeshError& e) {
#ifdef GLINT_FUZZ_REPLAY
    std::fprintf(stderr, "  MeshError: %s\n", e.what());
#endif
    return 0;  // the documented failure
  } catch (const std::exception& e) {
    fail(ext, std::string("load_mesh_from_memory threw something other than MeshError: ") + e.what());
  }
#ifdef GLINT_FUZZ_REPLAY
  std::fprintf(stderr, "  %zu vertices, %zu triangles, %zu instances (%zu dropped), %zu materials%s\n",
               loaded.mesh.positions.size(), loaded.mesh.indices.size() / 3, loaded.instances.size(),
               loaded.dropped.size(), loaded.materials.size(), loaded.normals_generated ? ", normals generated" : "");
#endif
  try {
    exercise(ext, loaded);
  } catch (const std::exception& e) {
    fail(ext, std::string("a glint call threw on valid arguments: ") + e.what());
  }
  return 0;
}
