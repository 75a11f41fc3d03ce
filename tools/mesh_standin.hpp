// TEMPORARY stand-in for glint::Mesh (include/glint/mesh.hpp on branch
// `mesh`, not yet on main): the same declarations, so the render demo runs end
// to end today. It is built on the tool's old one-light pipeline
// (tools/culling.cpp: glint::place with h at each centroid and the spot
// widened per triangle), one light after another; its clusters are runs of 64
// triangles in the caller's order. Directional lights and a distant eye are
// answered conservatively (every bit 1, class outside_crossing).
// Deleted, with tools/culling.*, when the library's Mesh lands.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include <glm/vec3.hpp>

#include "glint/glint.hpp"

namespace glint {

struct Light {
  glm::vec3 xyz{0.0f};
  float w = 1.0f;
  static constexpr Light point(const glm::vec3& position) { return {position, 1.0f}; }
  static constexpr Light directional(const glm::vec3& towards_light) { return {towards_light, 0.0f}; }
};

struct Eye {
  glm::vec3 xyz{0.0f};
  float w = 1.0f;
  static constexpr Eye at(const glm::vec3& position) { return {position, 1.0f}; }
  static constexpr Eye distant(const glm::vec3& towards_eye) { return {towards_eye, 0.0f}; }
};

enum class Threads : std::uint8_t { calling, all };

inline constexpr std::size_t max_lights = 64;

// The contract is glint::Mesh's (include/glint/mesh.hpp on branch `mesh`).
class Mesh {
 public:
  Mesh() noexcept;
  Mesh(Mesh&&) noexcept;
  Mesh& operator=(Mesh&&) noexcept;
  Mesh(const Mesh&) = delete;
  Mesh& operator=(const Mesh&) = delete;
  ~Mesh();

  static Mesh build(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                    std::span<const std::uint32_t> indices);

  std::size_t size() const noexcept;
  bool empty() const noexcept { return size() == 0; }
  std::size_t memory_bytes() const noexcept;

  struct Cluster {
    std::uint32_t first, count;
  };
  std::size_t cluster_count() const noexcept;
  std::span<const Cluster> clusters() const noexcept;
  std::span<const std::uint32_t> cluster_order() const noexcept;

  void place(const Light& light, const Eye& eye, Spot spot, std::span<Placement> out,
             Threads threads = Threads::calling) const;

  void specular_masks(std::span<const Light> lights, const Eye& eye, Spot spot, std::span<std::uint64_t> out,
                      Threads threads = Threads::calling) const;
  void specular_masks(std::span<const Light> lights, const Eye& eye, std::span<const Spot> spots,
                      std::span<std::uint64_t> out, Threads threads = Threads::calling) const;

  void cluster_masks(std::span<const Light> lights, const Eye& eye, Spot spot, std::span<std::uint64_t> out,
                     Threads threads = Threads::calling) const;
  void cluster_masks(std::span<const Light> lights, const Eye& eye, std::span<const Spot> spots,
                     std::span<std::uint64_t> out, Threads threads = Threads::calling) const;

  struct Data;

 private:
  std::unique_ptr<Data> data_;
};

}  // namespace glint
