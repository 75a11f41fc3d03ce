// The glTF scene of the scene-graph tests (tests/test_scene_import.cpp,
// tests/test_materials.cpp), written by the test itself, and the same scene
// flattened here independently: world matrices by recursion in double,
// normals by glm::inverse's inverse transpose; both written once per test
// process, and the tool (GLINT_TOOL) run as a user would. Test support only.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <nlohmann/json.hpp>

#include "tests/support/run_command.hpp"

namespace glint::test::scene_graph {

namespace fs = std::filesystem;

struct Part {
  std::vector<glm::vec3> positions, normals;
  std::vector<std::uint32_t> indices;
};

// The mesh: an octahedron subdivided twice (128 triangles), its vertices on
// the ellipsoid with radii kRadii around kCentre, each with the ellipsoid's
// normal there; split at z = 0 into two parts (two glTF primitives, two
// materials). Convex, so every vertex's tangent plane supports the whole part.
inline const glm::dvec3 kCentre(0.5, 1.0, 1.5), kRadii(1.0, 0.6, 0.8);
inline std::vector<Part> ellipsoid_halves() {
  std::vector<std::array<glm::dvec3, 3>> tris;
  const glm::dvec3 v[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const int f[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (auto& t : f) tris.push_back({v[t[0]], v[t[1]], v[t[2]]});
  for (int level = 0; level < 2; ++level) {
    std::vector<std::array<glm::dvec3, 3>> finer;
    for (auto& [a, b, c] : tris) {
      const glm::dvec3 ab = glm::normalize(a + b), bc = glm::normalize(b + c), ca = glm::normalize(c + a);
      finer.push_back({a, ab, ca}), finer.push_back({ab, b, bc});
      finer.push_back({ca, bc, c}), finer.push_back({ab, bc, ca});
    }
    tris = finer;
  }
  std::vector<Part> parts(2);
  for (auto& t : tris) {
    Part& part = parts[(t[0].z + t[1].z + t[2].z) > 0 ? 0 : 1];
    for (const glm::dvec3& u : t) {
      part.indices.push_back(std::uint32_t(part.positions.size()));
      part.positions.push_back(glm::vec3(kCentre + kRadii * u));
      part.normals.push_back(glm::vec3(glm::normalize(u / kRadii)));
    }
  }
  return parts;
}

inline std::string base64(const std::string& bytes) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t n = std::uint8_t(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= std::uint8_t(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) n |= std::uint8_t(bytes[i + 2]);
    out += abc[n >> 18], out += abc[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? abc[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? abc[n & 63] : '=';
  }
  return out;
}

// A node as written: a matrix (its floats exactly), or TRS.
struct Node {
  std::string name;
  glm::dmat4 local{1.0};  // as assimp reads it back (matrix nodes: exact; TRS: up to float rounding)
  bool trs = false;
  glm::vec3 t{0.0f}, s{1.0f};
  glm::quat r{1.0f, 0.0f, 0.0f, 0.0f};
  int mesh = -1;
  std::vector<int> children;
};

// Rounds every entry to float: the file holds floats.
inline glm::dmat4 as_floats(glm::dmat4 m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m[c][r] = double(float(m[c][r]));
  return m;
}
inline glm::dmat4 translate(glm::dvec3 t) {
  glm::dmat4 m(1.0);
  m[3] = glm::dvec4(t, 1.0);
  return m;
}
inline glm::dmat4 scale(glm::dvec3 s) { return glm::dmat4(glm::dmat3(s.x, 0, 0, 0, s.y, 0, 0, 0, s.z)); }
inline glm::dmat4 rotate(double degrees, glm::dvec3 axis) {
  return glm::dmat4(glm::mat3_cast(glm::angleAxis(glm::radians(degrees), glm::normalize(axis))));
}
inline Node matrix_node(std::string name, glm::dmat4 m, int mesh, std::vector<int> children = {}) {
  return {std::move(name), as_floats(m), false, {}, {1, 1, 1}, {1, 0, 0, 0}, mesh, std::move(children)};
}
inline Node trs_node(std::string name, glm::vec3 t, glm::quat r, glm::vec3 s, int mesh,
                     std::vector<int> children = {}) {
  const glm::dmat4 m = translate(glm::dvec3(t)) * glm::dmat4(glm::mat3_cast(glm::dquat(r))) * scale(glm::dvec3(s));
  return {std::move(name), m, true, t, s, r, mesh, std::move(children)};
}

// The scene's nodes; roots 0, 1, 2, 5, 6, 8 (index order = walk order of the roots).
inline std::vector<Node> scene_nodes() {
  std::vector<Node> n;
  n.push_back(matrix_node("plain", translate({4, 0, 0}), 0));
  n.push_back(matrix_node("turned", translate({0, 5, 0}) * rotate(30, {1, 2, 3}), 0));
  n.push_back(matrix_node("stretched", translate({0, 0, -6}) * scale({2, 0.5, 1.5}), 0, {3}));
  n.push_back(matrix_node("mirror", translate({1, 1, 1}) * rotate(90, {0, 0, 1}) * scale({-1, 1, 1}), 0, {4}));
  n.push_back(trs_node("nested", {0, 0, 3}, glm::angleAxis(glm::radians(45.0f), glm::vec3(0, 1, 0)), {1, 1.25f, 1}, 0));
  n.push_back(matrix_node("flat", scale({1, 0, 1}), 0));
  n.push_back(matrix_node("group", translate({-5, 0, 0}) * rotate(-70, {0, 1, 1}), -1, {7}));
  n.push_back(trs_node("deep", {1, 2, 0}, glm::angleAxis(glm::radians(20.0f), glm::vec3(1, 0, 0)), {0.5f, 1, 2}, 0));
  n.push_back(matrix_node("huge", scale({1e30, 1e30, 1e30}), -1, {9}));
  n.push_back(matrix_node("huger", scale({1e30, 1e30, 1e30}), 0));
  return n;
}
inline const std::vector<int> kRoots = {0, 1, 2, 5, 6, 8};
inline constexpr int kDrawn = 6, kDropped = 2;  // nodes drawing the mesh: placed, and dropped (flat, huger)

inline constexpr float kRoughness = 0.5f, kGlossiness = 0.8f;

// Writes the scene as glTF 2.0 with the buffer in a data: URI. Mesh 1 (one
// triangle) is drawn by no node (assimp's glTF reader does not even load it)
// and must not be imported; material 2 is used by nothing drawn.
inline void write_gltf(const fs::path& path, const std::vector<Part>& parts) {
  using nlohmann::json;
  std::string buffer;
  json accessors = json::array(), views = json::array(), primitives = json::array();
  auto add = [&](const void* data, std::size_t bytes, std::size_t count, const char* type, int component) {
    views.push_back({{"buffer", 0}, {"byteOffset", buffer.size()}, {"byteLength", bytes}});
    buffer.append(static_cast<const char*>(data), bytes);
    accessors.push_back(
        {{"bufferView", views.size() - 1}, {"componentType", component}, {"count", count}, {"type", type}});
    return accessors.size() - 1;
  };
  auto add_part = [&](const Part& p, int material) {
    const auto pos = add(p.positions.data(), p.positions.size() * 12, p.positions.size(), "VEC3", 5126);
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (auto& q : p.positions) lo = glm::min(lo, q), hi = glm::max(hi, q);
    accessors[pos]["min"] = {lo.x, lo.y, lo.z}, accessors[pos]["max"] = {hi.x, hi.y, hi.z};
    const auto nor = add(p.normals.data(), p.normals.size() * 12, p.normals.size(), "VEC3", 5126);
    const auto idx = add(p.indices.data(), p.indices.size() * 4, p.indices.size(), "SCALAR", 5125);
    return json{{"attributes", {{"POSITION", pos}, {"NORMAL", nor}}}, {"indices", idx}, {"material", material}};
  };
  json mesh0 = {{"name", "ellipsoid"}, {"primitives", {add_part(parts[0], 0), add_part(parts[1], 1)}}};
  Part lone;
  lone.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, lone.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  lone.indices = {0, 1, 2};
  json mesh1 = {{"name", "lone"}, {"primitives", {add_part(lone, 2)}}};
  json nodes = json::array();
  for (const Node& n : scene_nodes()) {
    json j = {{"name", n.name}};
    if (n.trs) {
      j["translation"] = {n.t.x, n.t.y, n.t.z}, j["scale"] = {n.s.x, n.s.y, n.s.z};
      j["rotation"] = {n.r.x, n.r.y, n.r.z, n.r.w};
    } else {
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) j["matrix"].push_back(n.local[c][r]);
    }
    if (n.mesh >= 0) j["mesh"] = n.mesh;
    if (!n.children.empty()) j["children"] = n.children;
    nodes.push_back(j);
  }
  json gltf = {
      {"asset", {{"version", "2.0"}}},
      {"extensionsUsed", {"KHR_materials_pbrSpecularGlossiness"}},
      {"scene", 0},
      {"scenes", {{{"nodes", kRoots}}}},
      {"nodes", nodes},
      {"meshes", {mesh0, mesh1}},
      {"materials",
       {{{"name", "rough"}, {"pbrMetallicRoughness", {{"roughnessFactor", kRoughness}, {"metallicFactor", 0.0}}}},
        {{"name", "glossy"},
         {"extensions", {{"KHR_materials_pbrSpecularGlossiness", {{"glossinessFactor", kGlossiness}}}}}},
        {{"name", "unused"}}}},
      {"accessors", accessors},
      {"bufferViews", views},
      {"buffers",
       {{{"byteLength", buffer.size()}, {"uri", "data:application/octet-stream;base64," + base64(buffer)}}}}};
  std::ofstream(path) << gltf.dump();
}

// docs/import.md §1, independently: a normal unit to float precision as
// rounded is kept, else normalized in double.
inline glm::vec3 float_unit(const glm::dvec3& v) {
  const glm::vec3 rounded(v);
  if (std::abs(glm::dot(glm::dvec3(rounded), glm::dvec3(rounded)) - 1.0) <= 0x1p-21) return rounded;
  return glm::vec3(glm::normalize(v));
}

// The scene flattened here: world matrices by recursion, normals by
// glm::inverse's inverse transpose, mirrored instances rewound; the same
// order as the import's walk (depth first, children in order, parts in order).
struct Flat {
  Part all;
  std::vector<glm::dvec3> centres;  // per instance: the ellipsoid's centre in world space
  std::vector<bool> mirrored;
};
inline void flatten(const std::vector<Node>& nodes, int k, const glm::dmat4& parent, const std::vector<Part>& parts,
                    Flat& out) {
  const glm::dmat4 world = parent * nodes[k].local;
  const glm::dmat3 a(world);
  const double det = glm::determinant(a);
  const bool usable = std::abs(det) > 1e-6 && glm::length(a[0]) < 1e38;  // flat: det 0; huger: scale 1e60
  if (nodes[k].mesh == 0 && usable) {
    const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(a));
    for (const Part& p : parts) {
      const std::uint32_t base = std::uint32_t(out.all.positions.size());
      for (std::size_t v = 0; v < p.positions.size(); ++v) {
        out.all.positions.push_back(glm::vec3(world * glm::dvec4(glm::dvec3(p.positions[v]), 1.0)));
        out.all.normals.push_back(float_unit(normal_matrix * glm::dvec3(p.normals[v])));
      }
      for (std::size_t t = 0; t < p.indices.size(); t += 3) {
        out.all.indices.push_back(base + p.indices[t]);
        out.all.indices.push_back(base + p.indices[t + (det < 0 ? 2 : 1)]);
        out.all.indices.push_back(base + p.indices[t + (det < 0 ? 1 : 2)]);
      }
      out.centres.push_back(glm::dvec3(world * glm::dvec4(kCentre, 1.0)));
      out.mirrored.push_back(det < 0);
    }
  }
  for (int c : nodes[k].children) flatten(nodes, c, world, parts, out);
}

// Binary little-endian PLY with normals: floats exactly as given.
inline void write_ply(const fs::path& path, const Part& m) {
  std::ofstream f(path, std::ios::binary);
  f << "ply\nformat binary_little_endian 1.0\nelement vertex " << m.positions.size()
    << "\nproperty float x\nproperty float y\nproperty float z\n"
       "property float nx\nproperty float ny\nproperty float nz\n"
       "element face " << m.indices.size() / 3 << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    f.write(reinterpret_cast<const char*>(&m.positions[v]), 12);
    f.write(reinterpret_cast<const char*>(&m.normals[v]), 12);
  }
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const char three = 3;
    f.write(&three, 1);
    for (int k = 0; k < 3; ++k) {
      const std::int32_t i = std::int32_t(m.indices[t + k]);
      f.write(reinterpret_cast<const char*>(&i), 4);
    }
  }
}

struct Scene {
  fs::path gltf, ply;
  std::vector<Part> parts;
  Flat flat;
};
// Writes the scene (scene.gltf) and its flattening (a binary PLY) into `dir`.
inline Scene write_scene(const fs::path& dir) {
  Scene s;
  s.parts = ellipsoid_halves();
  s.gltf = dir / "scene.gltf";
  s.ply = dir / "scene_flattened_by_hand.ply";
  write_gltf(s.gltf, s.parts);
  const auto nodes = scene_nodes();
  for (int r : kRoots) flatten(nodes, r, glm::dmat4(1.0), s.parts, s.flat);
  write_ply(s.ply, s.flat.all);
  return s;
}

// This test process's scratch folder, the tool run in it, the scene in it.
inline const fs::path& scratch() {
  static const fs::path dir = make_scratch("glint_scene_tests");
  return dir;
}
inline Run run(const std::string& args) { return run_command(scratch(), std::string(GLINT_TOOL) + " " + args); }
inline const Scene& scene() {
  static const Scene s = write_scene(scratch());
  return s;
}
inline std::vector<std::uint8_t> bytes_of(const fs::path& p) {
  const std::string s = slurp(p);
  return {s.begin(), s.end()};
}

}  // namespace glint::test::scene_graph
