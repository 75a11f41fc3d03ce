// The distance from a point to a mesh, for the render demo's cutoffs
// (docs/render.md §3): how near a light (or the eye) comes to any surface
// point bounds its brightness there and the renderer's rounding. Groups of
// triangles (glint::Mesh's clusters) are ruled out by their bounding
// spheres; the triangles of the groups that remain are measured exactly.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "default_scene.hpp"

namespace glint::tools {

class MeshDistance {
 public:
  // Groups: triangles order[first .. first + count). `mesh` must outlive this.
  MeshDistance(const Mesh& mesh, std::span<const std::uint32_t> order,
               std::span<const std::pair<std::uint32_t, std::uint32_t>> groups);

  // <= the distance from p to every triangle whose corners are finite (a
  // triangle with a non-finite corner is never drawn), lowered by a
  // relative 1e-12 for the double rounding; 0 for a non-finite p.
  double to(const glm::dvec3& p) const;

  // The largest |coordinate| of any finite vertex.
  double max_coordinate() const { return max_coordinate_; }

 private:
  struct Group {
    glm::dvec3 centre;
    double radius;
    std::uint32_t first, count;
  };
  const Mesh& mesh_;
  std::vector<std::uint32_t> order_;
  std::vector<Group> groups_;
  double max_coordinate_ = 0;
};

}  // namespace glint::tools
