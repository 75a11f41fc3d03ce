// One view of a mesh as `glint render` draws it, split into the four stages
// of a frame it times (docs/render.md §5): visibility (Embree), classification
// (glint::Mesh), reference shading, glint shading. Everything built once per
// mesh (glint::Mesh, the Embree scene, the shader's vertex data) is built by
// the constructor; each stage reuses its buffers, as a renderer's frame loop.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "default_scene.hpp"
#include "lighting.hpp"
#include "glint/mesh.hpp"
#include "png.hpp"
#include "render.hpp"
#include "visibility.hpp"

namespace glint::tools {

// The mesh as a renderer prepares a static one: triangles sorted along a
// space-filling curve, vertices in the order the triangles first use them
// (meshoptimizer), so neighbouring pixels read neighbouring memory. The same
// triangles; a mesh with a non-finite position keeps its triangle order.
// With a `group` key per triangle (its exponent, say) the triangles are
// sorted by key first, as a renderer sorts by material, and along the curve
// within a key. source_triangle[t] is the input triangle at position t.
struct LocalityOrder {
  Mesh mesh;
  std::vector<std::uint32_t> source_triangle;
};
LocalityOrder locality_order(const Mesh&, std::span<const float> group = {});
inline Mesh in_locality_order(const Mesh& mesh) { return locality_order(mesh).mesh; }

// The triangles [first, first + count) of the frame's mesh, all of one
// Blinn-Phong exponent, with their own glint::Mesh and, each frame, their own
// per-light spots (docs/render.md §3, §7: a light's share is the same for every
// exponent; its cutoff is not).
struct ShininessGroup {
  float shininess;
  std::uint32_t first, count;
  glint::Mesh classifier;  // of the group's triangles alone, in order (its triangle k is first + k)
  double build_seconds = 0;
  std::vector<LightCutoff> cutoffs;  // per light, for this exponent
  std::vector<Spot> spots;
  std::uint64_t always = 0;  // lights always evaluated on these triangles
};

class RenderFrame {
 public:
  // Renders `mesh` as given (in_locality_order is the caller's choice),
  // every triangle with lighting.material.shininess, or triangle t with
  // triangle_shininess[t] (each > 0 and finite; one glint::Mesh per run of
  // equal exponents, so sort by exponent first: locality_order's `group`).
  // Throws std::invalid_argument for no or more than 64 lights, or a
  // triangle_shininess neither empty nor one per triangle, or an exponent
  // that is not > 0 and finite; std::runtime_error if Embree fails.
  RenderFrame(Mesh mesh, const Lighting& lighting, const Camera& camera, int width, int height,
              std::vector<float> triangle_shininess = {});

  void visibility();      // fills visibility_buffer()
  void classification();  // fills budgets(), every group's cutoffs, masks()
  void reference_shading(Image& out, std::uint8_t* evaluated = nullptr) const;
  void glint_shading(Image& out, std::uint8_t* evaluated = nullptr) const;  // after classification()
  // Not part of either frame: the glint pass with every bit 0 (no specular
  // term at all), the least shading that skipping specular terms can leave.
  void no_specular_shading(Image& out) const;

  const Mesh& mesh() const { return mesh_; }
  const VisibilityBuffer& visibility_buffer() const { return vb_; }
  const std::vector<LightBudget>& budgets() const { return budgets_; }  // per light
  // Per triangle, bit j: light j (the always-evaluated lights' bits are 1).
  const std::vector<std::uint64_t>& masks() const { return masks_; }
  const std::vector<ShininessGroup>& groups() const { return groups_; }
  const std::vector<float>& triangle_shininess() const { return shininess_; }
  std::size_t group_of(std::uint32_t triangle) const;  // index into groups()
  std::size_t cluster_count() const;  // over all groups' glint::Mesh
  const std::vector<glint::Light>& lights() const { return lights_; }
  glint::Eye eye() const { return glint::Eye::at(camera_.eye); }
  const RayScene& ray_scene() const { return rays_; }
  double mesh_build_seconds() const { return mesh_build_seconds_; }  // all groups'

 private:
  Mesh mesh_;
  Lighting lighting_;
  Camera camera_;
  int width_, height_;
  std::vector<float> shininess_;
  double mesh_build_seconds_ = 0;
  std::vector<ShininessGroup> groups_;
  RayScene rays_;
  Shader shader_;
  std::vector<glint::Light> lights_;
  VisibilityBuffer vb_;
  std::vector<LightBudget> budgets_;
  std::vector<std::uint64_t> masks_, no_masks_;
};

}  // namespace glint::tools
