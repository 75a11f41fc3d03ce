// One input of the worst-case search (margin_search.hpp) and corpus
// (tests/data/margins/): fourteen floats, read per check (margin_checks.hpp;
// the Mesh checks give a, b, c, h other meanings: mesh_margin_checks.hpp).
#pragma once

#include <glm/vec3.hpp>

namespace glint::test::margins {

struct Case {
  glm::vec3 a, b, c, h;
  float shininess = 64.0f, cutoff = 1.0f / 255.0f;  // the spot checks only
};

}  // namespace glint::test::margins
