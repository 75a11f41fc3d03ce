// The render demo's lights, material, and each light's spot cutoff: chosen so
// that the specular terms glint lets the renderer skip add up, at any pixel,
// to less than what rounds away in an 8-bit image (docs/render.md §3 and §4).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "default_scene.hpp"
#include "glint/glint.hpp"
#include "visibility.hpp"

namespace glint::tools {

// A coloured point light. Its radiance at distance d is
// intensity * colour * attenuation(d), attenuation(d) = 1 / (1 + (d / falloff)^2):
// inverse-square far away, bounded (<= 1) near the light.
struct PointLight {
  glm::vec3 position;
  glm::vec3 colour{1.0f};  // largest channel 1
  float intensity = 1.0f;
};

// The Blinn-Phong coefficients, one set for the whole mesh (docs/render.md §1).
// (Not the imported material of mesh_io.hpp, whose exponent it may take.)
struct BlinnPhong {
  float ambient = 0.06f, diffuse = 0.7f, specular = 0.6f;  // k_a, k_d, k_s
  glm::vec3 albedo{0.55f, 0.62f, 0.78f};
  float shininess = 128.0f;
};

struct Lighting {
  std::vector<PointLight> lights;
  float falloff = 1.0f;  // the distance at which attenuation is 1/2
  BlinnPhong material;
};

// `count` coloured lights (1..64) around a mesh of bounding sphere (centre,
// radius), on the eye's side: directions on a spiral over a 70-degree cap
// about the tool's default light direction, distances from 1.3 to 5 radii
// (the nearest a few tenths of a radius from the surface of a round mesh),
// hues around the colour wheel. One light: white, at the tool's default
// position. Intensities make every light give the same irradiance at the
// centre, the sum 1 (one light) or 2. The falloff distance is the radius.
Lighting default_lighting(int count, const glm::vec3& centre, float radius);
// One white light at `position`, its irradiance at `centre` 1.
Lighting single_light(const glm::vec3& position, const glm::vec3& centre, float radius);

// Light j's share of the error budget and what bounds its specular term,
// whatever the exponent (docs/render.md §3, §4).
struct LightBudget {
  double nearest_distance;  // lower bound of the light's distance to the mesh
  double weight;            // k_s * intensity * largest colour channel * attenuation at that distance
  double share;             // this light's skipped terms stay <= share at every pixel
  double rounding_turn;     // radians the renderer's float n and h may be off the exact ones (docs/render.md §4)
};

// The cutoff for one exponent that keeps every specular term skipped under
// the light's share (docs/render.md §4).
struct LightCutoff : LightBudget {
  Spot spot;              // shininess and cutoff handed to glint::Mesh
  bool always_evaluated;  // no cutoff is small enough (the light or eye may touch the mesh)
};

// The budget for all skipped specular terms of a pixel, per channel: 0.95 of
// one 8-bit step; the rest covers the float sums and the rounding to bytes
// (docs/render.md §3).
inline constexpr double kSkippedBudget = 0.95 / 255.0;

// Equal shares of kSkippedBudget (docs/render.md §3: the split that skips
// the most, for any exponent), one per light, from the lights' and the eye's
// distances to the mesh. `scene` measures how near they come to the mesh.
std::vector<LightBudget> light_budgets(const Lighting&, const RayScene& scene, const glm::vec3& eye);
// Light budget `b`'s cutoff for the exponent `shininess` (> 0, finite).
LightCutoff cutoff_for(const LightBudget& b, float shininess);
// Both, with the lighting's own exponent (lighting.material.shininess).
std::vector<LightCutoff> choose_cutoffs(const Lighting&, const RayScene& scene, const glm::vec3& eye);

}  // namespace glint::tools
