// The flat classification pipeline glint::Mesh replaced (it was the render
// tool's tools/culling.cpp): h at every centroid (halfway_at_centroids), a
// double-precision bound of h's turn per triangle in scalar code, the
// triangles regrouped into a ladder of 21 spot widths and one place() call
// per group. Kept, unchanged, as the baseline Mesh::place is measured against.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "glint/glint.hpp"
#include "tools/default_scene.hpp"

namespace glint::bench {

// Work buffers, kept between calls as a renderer would.
struct FlatCulling {
  std::vector<Placement> classes;  // per triangle
  std::vector<float> h[3], sorted[12];
  std::vector<std::uint8_t> group;
  std::vector<std::uint32_t> order;
  std::vector<Placement> grouped;
};

void flat_classify(const tools::Mesh&, const TriangleNormals&, const glm::vec3& light, const glm::vec3& eye, Spot,
                   FlatCulling& out);

}  // namespace glint::bench
