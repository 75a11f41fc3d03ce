#include "lighting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "scene_defaults.hpp"

namespace glint::tools {
namespace {

float attenuation(double distance, double falloff) { return float(1.0 / (1.0 + (distance / falloff) * (distance / falloff))); }

// Fully saturated hue h in [0, 1) mixed with white: largest channel 1.
glm::vec3 pastel(double hue) {
  const double k[3] = {5.0, 3.0, 1.0};
  glm::vec3 c;
  for (int i = 0; i < 3; ++i) {
    const double x = std::fmod(k[i] + hue * 6.0, 6.0);
    c[i] = float(1.0 - std::max(0.0, std::min({x, 4.0 - x, 1.0})));  // HSV, s = 1, v = 1
  }
  return 0.65f * c + glm::vec3(0.35f);
}

}  // namespace

Lighting single_light(const glm::vec3& position, const glm::vec3& centre, float radius) {
  Lighting l;
  l.falloff = radius;
  l.lights.push_back({position, glm::vec3(1.0f), 1.0f / attenuation(glm::length(position - centre), radius)});
  return l;
}

Lighting default_lighting(int count, const glm::vec3& centre, float radius) {
  if (count == 1) return single_light(centre + default_light_offset() * radius, centre, radius);
  Lighting l;
  l.falloff = radius;
  // A frame about the default light direction.
  const glm::dvec3 axis = glm::normalize(glm::dvec3(default_light_direction()));
  const glm::dvec3 side = glm::normalize(glm::cross(axis, glm::dvec3(0, 1, 0)));
  const glm::dvec3 up = glm::cross(side, axis);
  const double cap = 70.0 * std::numbers::pi / 180.0, golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int j = 0; j < count; ++j) {
    // Fibonacci spiral over the cap: even spacing for any count.
    const double z = 1.0 - (1.0 - std::cos(cap)) * (j + 0.5) / count, r = std::sqrt(1.0 - z * z);
    const double phi = golden * j;
    const glm::dvec3 dir = z * axis + r * std::cos(phi) * side + r * std::sin(phi) * up;
    // Distances spread by the golden ratio's fractions: near and far mixed.
    const double distance = 1.3 + 3.7 * std::fmod(0.5 + j * 0.6180339887498949, 1.0);
    const glm::vec3 position = centre + glm::vec3(dir * distance) * radius;
    const float equal_irradiance = 2.0f / float(count) / attenuation(distance * radius, radius);
    l.lights.push_back({position, pastel(double(j) / count), equal_irradiance});
  }
  return l;
}

std::vector<LightBudget> light_budgets(const Lighting& lighting, const RayScene& scene, const glm::vec3& eye) {
  const BlinnPhong& m = lighting.material;
  const double u = std::ldexp(1.0, -24);
  const std::size_t count = lighting.lights.size();
  // docs/render.md §4: the coordinate magnitude that sets the renderer's position rounding.
  double R = scene.max_coordinate();
  const double eye_distance = scene.nearest_distance(eye);
  for (int k = 0; k < 3; ++k) R = std::max(R, double(std::fabs(eye[k])));
  for (const PointLight& l : lighting.lights)
    for (int k = 0; k < 3; ++k) R = std::max(R, double(std::fabs(l.position[k])));
  const double position_error = 20 * u * R;  // |computed d - exact d|, for the light and the eye alike
  constexpr double kConditioning = 64;        // assumed: |l + v| >= 1/64, sum b_i |N_i| <= 64 |sum b_i N_i|
  const double turn_of_normal = std::numbers::pi / 2 * kConditioning * 9 * u + 2 * u;
  const double turn_of_eye = eye_distance > 2 * position_error ? position_error / eye_distance : INFINITY;

  std::vector<LightBudget> out;
  for (const PointLight& light : lighting.lights) {
    LightBudget c{};
    c.nearest_distance = scene.nearest_distance(light.position);
    const double brightest = std::max({light.colour.r, light.colour.g, light.colour.b});
    const double near = std::max(0.0, c.nearest_distance - position_error) / double(lighting.falloff);
    c.weight = double(m.specular) * double(light.intensity) * brightest / (1.0 + near * near);
    c.share = kSkippedBudget / double(count);  // docs/render.md §3: equal shares
    const double turn_of_light =
        c.nearest_distance > 2 * position_error ? position_error / c.nearest_distance : INFINITY;
    c.rounding_turn = turn_of_normal + std::numbers::pi / 2 * kConditioning * (turn_of_light + turn_of_eye + 10 * u);
    out.push_back(c);
  }
  return out;
}

LightCutoff cutoff_for(const LightBudget& b, float shininess) {
  const double s = shininess, u = std::ldexp(1.0, -24);
  LightCutoff c{b, Spot{}, false};
  // docs/render.md §4: every computed term <= weight (1 + 2^-20) (cos(rho - turn) + 10u)^s <= share.
  const double x = std::pow(b.share / (b.weight * (1.0 + std::ldexp(1.0, -20))), 1.0 / s) - 10 * u;
  const double rho = (x >= 1.0 ? 0.0 : std::acos(std::max(x, -1.0))) + b.rounding_turn;
  const double cutoff = rho < std::numbers::pi / 2 ? std::pow(std::cos(rho), s) * (1.0 - std::ldexp(1.0, -30)) : 0.0;
  // The float Spot must be no narrower than the double one.
  float f = float(std::min(cutoff, 1.0));
  if (double(f) > cutoff) f = std::nextafter(f, 0.0f);
  f = std::min(f, std::nextafter(1.0f, 0.0f));
  // No valid Spot is this wide (the light or eye may touch the mesh, or a
  // non-finite input): the light's specular term is evaluated everywhere
  // (its bits forced to 1; glint::Mesh still gets a valid Spot).
  c.always_evaluated = !(f >= std::numeric_limits<float>::min());
  c.spot = Spot{shininess, c.always_evaluated ? std::numeric_limits<float>::min() : f};
  return c;
}

std::vector<LightCutoff> choose_cutoffs(const Lighting& lighting, const RayScene& scene, const glm::vec3& eye) {
  std::vector<LightCutoff> out;
  for (const LightBudget& b : light_budgets(lighting, scene, eye)) out.push_back(cutoff_for(b, lighting.material.shininess));
  return out;
}

}  // namespace glint::tools
