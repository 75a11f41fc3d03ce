// The render demo's explanatory pictures, next to reference.png and glint.png:
// classes.png (each triangle coloured by where one light's spot sits on it)
// and lights.png (per pixel, how many lights' specular terms the glint image
// evaluated: a heat map with a legend).
#pragma once

#include <cstdint>
#include <string>

#include <glm/vec3.hpp>

#include "default_scene.hpp"
#include "png.hpp"
#include "visibility.hpp"

namespace glint::tools {

// classes: one glint::Placement code (0..4) per triangle, for the light at
// `light`; the mesh lightly shaded by that light for shape; `caption` under
// the legend (which light, which spot).
Image classes_image(const VisibilityBuffer&, const Mesh&, const glm::vec3& light, const std::uint8_t* classes,
                    const std::string& caption);

// evaluated: per pixel, 0..lights (Shader::shade's count for the glint pass).
// `reference_mean`, `glint_mean`: the means over covered pixels, for the legend.
Image lights_image(const VisibilityBuffer&, const std::uint8_t* evaluated, int lights, double glint_mean,
                   double reference_mean);

}  // namespace glint::tools
