// Visibility for the render demo: one primary ray per pixel centre, traced by
// Embree 3 (Debian's libembree-dev) in packets, into a visibility buffer
// (triangle id and barycentrics per pixel) that the reference and the glint
// shading passes both read. The scene is built in robust mode
// (RTC_SCENE_FLAG_ROBUST): watertight intersection, so a ray through the
// shared edge or vertex of two triangles always hits one of them
// (docs/render.md §2).
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "default_scene.hpp"

namespace glint::tools {

struct Camera {
  glm::vec3 eye, target, up{0.0f, 1.0f, 0.0f};
  float fov_y_degrees = 40.0f;
};

// The primary ray through the centre of pixel (x, y) of a width x height
// image (y down): origin `eye`, this direction (not normalized). The same
// function for Embree's rays and for any check of them.
struct RayDirections {
  // The direction through the image's top-left corner, and the steps of one
  // pixel to the right and one pixel down.
  glm::vec3 corner, right, down;
  RayDirections(const Camera&, int width, int height);
  glm::vec3 at(int x, int y) const { return corner + (float(x) + 0.5f) * right + (float(y) + 0.5f) * down; }
  // The pixel coordinates (x + 0.5, y + 0.5) whose ray passes through q, if
  // q is in front of the eye; false otherwise.
  bool pixel_of(const glm::vec3& q, float& px, float& py) const;

 private:
  glm::vec3 eye_, forward_, side_, up_;
  float tan_x_, tan_y_;
  int width_, height_;
};

// The camera looking at `target` from along `direction` (from the target
// towards the eye), as close as it can be with the box [lo, hi] wholly in
// front of it and inside the middle `fill` of the image's width and height.
Camera framing_camera(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& target, const glm::vec3& direction,
                      int width, int height, float fill = 0.9f);

inline constexpr std::uint32_t kNoTriangle = std::numeric_limits<std::uint32_t>::max();

// Per pixel, row-major: the nearest triangle on the pixel's primary ray and
// the hit's barycentrics of corners 1 and 2 (Embree's u, v; corner 0 has
// 1 - b1 - b2), so the hit point is b0 P0 + b1 P1 + b2 P2 in world space.
struct VisibilityBuffer {
  int width = 0, height = 0;
  std::vector<std::uint32_t> triangle;  // kNoTriangle where the ray hits nothing
  std::vector<float> b1, b2;
  void resize(int w, int h);
};

// An Embree device and a static scene of one triangle mesh, built once.
// Triangles Embree cannot intersect (non-finite or huge coordinates, zero
// area) are never hit. Throws std::runtime_error with Embree's message if
// Embree fails. trace() may be called from many threads at once.
class RayScene {
 public:
  explicit RayScene(const Mesh&);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // Fills `out` (resized to width x height): tiles of 16 x 16 pixels spread
  // over oneTBB's threads (the process's arena, so --threads limits it),
  // each tile traced as packets of 16, 8 or 4 coherent rays, the widest
  // Embree runs natively on this CPU. Packets wholly outside the screen
  // rectangle of the scene's bounding box are not traced: nothing there.
  void trace(const Camera&, int width, int height, VisibilityBuffer& out) const;

  int packet_width() const { return packet_width_; }
  double build_seconds() const { return build_seconds_; }

  // How near p comes to the mesh (docs/render.md §3): the distance to the
  // nearest triangle Embree can hit, found by Embree's closest-point query
  // over its BVH and measured exactly in double, lowered by a relative 1e-12
  // for that rounding; 0 for a non-finite p, infinity for a mesh Embree can
  // never hit. May be called from many threads at once.
  double nearest_distance(const glm::vec3& p) const;
  // The largest |coordinate| of any finite vertex (docs/render.md §4).
  double max_coordinate() const { return max_coordinate_; }

 private:
  struct Embree;
  std::unique_ptr<Embree> embree_;
  glm::vec3 lo_, hi_;  // the bounding box of the mesh's finite vertices (Embree never hits the others)
  int packet_width_ = 1;
  double build_seconds_ = 0, max_coordinate_ = 0;
};

}  // namespace glint::tools
