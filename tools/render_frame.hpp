// One view of a mesh as `glint render` draws it, split into the four stages
// of a frame it times (docs/render.md §5): visibility (Embree), classification
// (glint::Mesh), reference shading, glint shading. Everything built once per
// mesh (glint::Mesh, the Embree scene, the shader's vertex data) is built by
// the constructor; each stage reuses its buffers, as a renderer's frame loop.
#pragma once

#include <cstdint>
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
Mesh in_locality_order(const Mesh&);

class RenderFrame {
 public:
  // Renders `mesh` as given (in_locality_order is the caller's choice).
  // Throws std::invalid_argument for no or more than 64 lights,
  // std::runtime_error if Embree fails.
  RenderFrame(Mesh mesh, const Lighting& lighting, const Camera& camera, int width, int height);

  void visibility();      // fills visibility_buffer()
  void classification();  // fills cutoffs(), masks(), always_evaluated()
  void reference_shading(Image& out, std::uint8_t* evaluated = nullptr) const;
  void glint_shading(Image& out, std::uint8_t* evaluated = nullptr) const;  // after classification()
  // Not part of either frame: the glint pass with every bit 0 (no specular
  // term at all), the least shading that skipping specular terms can leave.
  void no_specular_shading(Image& out) const;

  const Mesh& mesh() const { return mesh_; }
  const VisibilityBuffer& visibility_buffer() const { return vb_; }
  const std::vector<LightCutoff>& cutoffs() const { return cutoffs_; }
  const std::vector<std::uint64_t>& masks() const { return masks_; }  // per triangle, bit j: light j
  std::uint64_t always_evaluated() const { return always_; }          // lights whose bits are forced to 1
  const glint::Mesh& classifier() const { return classifier_; }
  const std::vector<glint::Light>& lights() const { return lights_; }
  glint::Eye eye() const { return glint::Eye::at(camera_.eye); }
  const RayScene& ray_scene() const { return rays_; }
  double mesh_build_seconds() const { return mesh_build_seconds_; }

 private:
  Mesh mesh_;
  Lighting lighting_;
  Camera camera_;
  int width_, height_;
  double mesh_build_seconds_ = 0;
  glint::Mesh classifier_;
  RayScene rays_;
  Shader shader_;
  std::vector<glint::Light> lights_;
  VisibilityBuffer vb_;
  std::vector<LightCutoff> cutoffs_;
  std::vector<Spot> spots_;
  std::vector<std::uint64_t> masks_, no_masks_;
  std::uint64_t always_ = 0;
};

}  // namespace glint::tools
