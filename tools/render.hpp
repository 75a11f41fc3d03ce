// The render demo's shading: per-pixel Blinn-Phong summed over N point lights
// (docs/render.md §1), over a visibility buffer. One function shades both
// images; the glint image differs from the reference only in that light j's
// specular term is evaluated just where the pixel's triangle has bit j set.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "default_scene.hpp"
#include "lighting.hpp"
#include "png.hpp"
#include "visibility.hpp"

namespace glint::tools {

inline constexpr unsigned char kBackground[3] = {18, 18, 24};

// A vertex as the shading pass reads it: position and normal side by side
// (one cache line for both, where separate arrays would cost two).
struct ShadingVertex {
  glm::vec3 position, normal;
};

// The hit point of a covered pixel, b0 P0 + b1 P1 + b2 P2 with b0 = 1 - b1 - b2,
// and its shading normal: the vertex normals blended alike (a positive
// combination, which glint's guarantee is about), normalized. (The shading
// pass computes the same, 4 or 8 pixels at a time.)
struct SurfacePoint {
  glm::vec3 position, normal;
};
inline SurfacePoint surface_at(const VisibilityBuffer& vb, const Mesh& mesh, std::size_t pixel) {
  const std::uint32_t* v = mesh.indices.data() + 3 * std::size_t(vb.triangle[pixel]);
  const float b1 = vb.b1[pixel], b2 = vb.b2[pixel], b0 = 1.0f - b1 - b2;
  const auto blend = [&](const std::vector<glm::vec3>& a) { return b0 * a[v[0]] + b1 * a[v[1]] + b2 * a[v[2]]; };
  return {blend(mesh.positions), glm::normalize(blend(mesh.normals))};
}

class Shader {
 public:
  // At most 64 lights (one mask bit each); throws std::invalid_argument.
  // Triangle t is shaded with the exponent triangle_shininess[t] (its
  // material's); empty: lighting.material.shininess for every triangle.
  // Otherwise one per triangle, or std::invalid_argument.
  Shader(const Mesh&, const Lighting&, const glm::vec3& eye, std::span<const float> triangle_shininess = {});

  // Shades every pixel of `vb` into `out` (resized), tiles of 16 x 16 pixels
  // spread over oneTBB's threads. Per pixel (docs/render.md §1): the hit
  // point, normal, view direction and the diffuse sum over every light are
  // computed for a SIMD batch of neighbouring pixels at once; then each
  // pixel's specular terms one by one, light by light, for the lights whose
  // bit is set. masks == nullptr: the reference, every light's
  // specular term wherever the light is in front of the shading normal.
  // Otherwise one word per triangle: light j's specular term only where bit j
  // of masks[t] is set. `evaluated`, if not null, gets per pixel the number
  // of lights whose specular term was evaluated.
  void shade(const VisibilityBuffer& vb, const std::uint64_t* masks, Image& out, std::uint8_t* evaluated = nullptr) const;

  std::size_t light_count() const { return position_.size(); }

 private:
  std::vector<ShadingVertex> vertices_;
  std::vector<std::uint32_t> indices_;
  std::vector<float> shininess_;  // per triangle
  glm::vec3 eye_;
  BlinnPhong material_;
  float inv_falloff2_;
  // Per light: position, k_d I c, k_s I c.
  std::vector<glm::vec3> position_, diffuse_, specular_;
};

// Largest per-channel difference between two images (255 if their sizes differ).
int max_channel_difference(const Image&, const Image&);

}  // namespace glint::tools
