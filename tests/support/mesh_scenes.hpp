// Meshes and light/eye set-ups for the glint::Mesh tests: smooth (the default
// scene), scanned (the bunny), flat-shaded (a cube with face normals) and a
// soup of large random triangles with bent normals; lights and eyes far,
// near the surface, in a triangle's plane, at a vertex, behind, at infinity,
// at each other and opposite each other.
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "glint/mesh.hpp"
#include "mesh_oracle.hpp"
#include "obj_mesh.hpp"
#include "tools/default_scene.hpp"

namespace glint::test {

struct SceneMesh {
  std::string name;
  std::vector<glm::vec3> positions, normals;
  std::vector<std::uint32_t> indices;
  std::size_t triangles() const { return indices.size() / 3; }
  std::array<glm::vec3, 3> corner_positions(std::size_t t) const {
    return {positions[indices[3 * t]], positions[indices[3 * t + 1]], positions[indices[3 * t + 2]]};
  }
  std::array<glm::vec3, 3> corner_normals(std::size_t t) const {
    return {normals[indices[3 * t]], normals[indices[3 * t + 1]], normals[indices[3 * t + 2]]};
  }
  glm::dvec3 centroid(std::size_t t) const {
    const auto p = corner_positions(t);
    return (glm::dvec3(p[0]) + glm::dvec3(p[1]) + glm::dvec3(p[2])) / 3.0;
  }
  glm::dvec3 face_normal(std::size_t t) const {
    const auto p = corner_positions(t);
    return glm::normalize(glm::cross(glm::dvec3(p[1] - p[0]), glm::dvec3(p[2] - p[0])));
  }
};

inline SceneMesh scene_default(int level) {
  const tools::Mesh m = tools::default_scene(level);
  return {"default scene level " + std::to_string(level), m.positions, m.normals, m.indices};
}

inline SceneMesh scene_bunny() {
  const ObjMesh m = load_obj(GLINT_TEST_DATA "/bunny.obj");
  return {"bunny", m.positions, m.normals, m.indices};
}

// Each face its own four vertices and its face normal: every spherical
// triangle is a point (degenerate), as in CAD and flat-shaded meshes.
inline SceneMesh scene_flat_cube() {
  SceneMesh s{"flat-shaded cube", {}, {}, {}};
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {-1.0, 1.0}) {
      glm::vec3 n(0.0f), u(0.0f), v(0.0f);
      n[axis] = float(sign), u[(axis + 1) % 3] = 1.0f, v[(axis + 2) % 3] = float(sign);
      const auto base = std::uint32_t(s.positions.size());
      for (auto [a, b] : {std::pair{-1.0f, -1.0f}, {1.0f, -1.0f}, {1.0f, 1.0f}, {-1.0f, 1.0f}}) {
        s.positions.push_back(n + a * u + b * v);
        s.normals.push_back(n);
      }
      s.indices.insert(s.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  return s;
}

// Large and sliver triangles anywhere in [-1, 1]^3, vertex normals the face
// normal bent by up to 50°.
inline SceneMesh scene_soup(std::mt19937_64& rng, std::size_t n) {
  SceneMesh s{"random soup", {}, {}, {}};
  std::uniform_real_distribution<double> u(-1.0, 1.0), size(0.001, 0.6), bend(0.0, 50.0 * M_PI / 180.0);
  for (std::size_t t = 0; t < n; ++t) {
    const glm::dvec3 c(u(rng), u(rng), u(rng));
    const double r = size(rng);
    glm::dvec3 p[3];
    for (auto& q : p) q = c + r * glm::dvec3(u(rng), u(rng), u(rng));
    if (t % 7 == 0) p[2] = p[0] + (p[1] - p[0]) * 0.5 + 1e-4 * glm::dvec3(u(rng), u(rng), u(rng));  // sliver
    glm::dvec3 face = glm::cross(p[1] - p[0], p[2] - p[0]);
    if (!(glm::length(face) > 0)) face = glm::dvec3(0, 0, 1);
    face = glm::normalize(face);
    for (const auto& q : p) {
      const auto base = std::uint32_t(s.positions.size());
      s.positions.push_back(glm::vec3(q));
      const glm::dvec3 tilt = glm::normalize(glm::cross(face, glm::dvec3(u(rng), u(rng), u(rng)) + 1e-9));
      const double a = bend(rng);
      s.normals.push_back(glm::vec3(std::cos(a) * face + std::sin(a) * tilt));
      s.indices.push_back(base);
    }
  }
  return s;
}

struct Setup {
  std::string name;
  Light light;
  Eye eye;
};

inline SourceD source_d(const Light& l) { return {glm::dvec3(l.xyz), double(l.w)}; }
inline SourceD source_d(const Eye& e) { return {glm::dvec3(e.xyz), double(e.w)}; }

// Light and eye placements that stress the turn of h, relative to the mesh's
// bounding box.
inline std::vector<Setup> setups(const SceneMesh& m) {
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const auto& p : m.positions) lo = glm::min(lo, glm::dvec3(p)), hi = glm::max(hi, glm::dvec3(p));
  const glm::dvec3 c = (lo + hi) * 0.5;
  const double r = glm::length(hi - lo) * 0.5;
  const auto at = [&](glm::dvec3 offset) { return glm::vec3(c + offset * r); };
  const std::size_t n = m.triangles();
  const std::size_t t0 = n / 3, t1 = n / 2, t2 = (2 * n) / 3, t3 = n / 5;
  const auto above = [&](std::size_t t, double h) { return glm::vec3(m.centroid(t) + m.face_normal(t) * (h * r)); };
  const auto p1 = m.corner_positions(t1);
  const glm::vec3 in_plane(m.centroid(t1) + glm::normalize(glm::dvec3(p1[1] - p1[0])) * (0.7 * r));
  const Eye far_eye = Eye::at(at({0.2, 0.5, 3.0}));
  return {
      {"far point light, local eye", Light::point(at({2.0, 3.0, 1.0})), far_eye},
      {"light just above a triangle", Light::point(above(t0, 0.02)), far_eye},
      {"light in a triangle's plane", Light::point(in_plane), far_eye},
      {"light at a vertex", Light::point(m.corner_positions(t2)[0]), far_eye},
      {"light behind the mesh", Light::point(at({-2.0, -3.0, -1.0})), far_eye},
      {"directional light, distant eye", Light::directional({1.0f, 1.0f, 1.0f}), Eye::distant({0.0f, 0.3f, 1.0f})},
      {"directional light, local eye", Light::directional({-0.3f, 1.0f, 0.2f}), Eye::at(at({0.0, 0.0, 1.6}))},
      {"eye at the light", Light::point(at({1.0, 2.0, 2.0})), Eye::at(at({1.0, 2.0, 2.0}))},
      {"light opposite the eye", Light::point(at({0.0, 0.0, 3.0})), Eye::at(at({0.0, 0.0, -3.0}))},
      {"light and eye very far", Light::point(at({1e6, 3e5, 2e5})), Eye::at(at({-1e5, 2e5, 4e5}))},
      {"eye just above a triangle", Light::point(at({1.5, -2.0, 2.0})), Eye::at(above(t3, 0.05))},
      {"light inside the mesh's box", Light::point(at({0.05, -0.1, 0.02})), far_eye},
  };
}

}  // namespace glint::test
