// Where the tool puts the eye and the light when the user does not say:
// in front of the mesh, the light above, left and in front. detect/place use
// the same directions for their distant light and viewer.
#pragma once

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace glint::tools {

inline glm::vec3 default_view_offset() { return {0.0f, 0.35f, 3.0f}; }   // in units of the mesh's radius
inline glm::vec3 default_light_offset() { return {-2.0f, 2.5f, 3.0f}; }
inline glm::vec3 default_view_direction() { return glm::normalize(default_view_offset()); }
inline glm::vec3 default_light_direction() { return glm::normalize(default_light_offset()); }

}  // namespace glint::tools
