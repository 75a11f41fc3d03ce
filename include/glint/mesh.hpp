// glint/mesh.hpp: which triangles of a static mesh each light's specular
// highlight can reach, for point or directional lights and a local or distant
// eye, many lights at once. Included by glint/glint.hpp; may also be included
// on its own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include <glm/vec3.hpp>

#include "glint/glint.hpp"

namespace glint {

namespace detail {
struct MeshAccess;  // the tests' view of the internals
}

// ---------------------------------------------------------------------------
// Lights and the eye (docs/mesh.md §1)
// ---------------------------------------------------------------------------

// A point light at a position, or a directional light: `xyz` is then the
// direction from the scene towards the light (any length). As in homogeneous
// coordinates, w = 1 for a point and w = 0 for a direction; any other w
// makes the Mesh calls that take it throw std::invalid_argument (a w of 0.5
// is not a light half-way to infinity).
struct Light {
  glm::vec3 xyz{0.0f};
  float w = 1.0f;
  static constexpr Light point(const glm::vec3& position) { return {position, 1.0f}; }
  static constexpr Light directional(const glm::vec3& towards_light) { return {towards_light, 0.0f}; }
};

// The eye at a position (perspective view), or a direction from the scene
// towards a distant eye (orthographic view); w as for Light.
struct Eye {
  glm::vec3 xyz{0.0f};
  float w = 1.0f;
  static constexpr Eye at(const glm::vec3& position) { return {position, 1.0f}; }
  static constexpr Eye distant(const glm::vec3& towards_eye) { return {towards_eye, 0.0f}; }
};

// Who runs a call's work. The library never starts a thread unless asked.
enum class Threads : std::uint8_t {
  calling,  // the calling thread only
  all,      // the calling thread and oneTBB's worker threads (all cores of the process's arena)
};

// At most this many lights per specular_masks() / cluster_masks() call: one
// bit of a std::uint64_t each.
inline constexpr std::size_t max_lights = 64;

// ---------------------------------------------------------------------------
// Mesh (docs/mesh.md)
// ---------------------------------------------------------------------------
//
// Built once from a static mesh (positions, one vertex normal per position,
// triangle indices). The shading normal N(p) at a point p of a triangle is
// any positive combination of its three vertex normals (the renderer's
// barycentric blend, normalized), and the halfway vector at p is
// h(p) = normalize(normalize(light - p) + normalize(eye - p)): it turns across
// the triangle when the light or the eye is near. A light's spot (Spot) lights
// p when (N(p) . h(p))^shininess >= cutoff.
//
// The triangles are clustered into meshlets (meshoptimizer's
// meshopt_buildMeshlets). Each cluster keeps a bounding sphere of its
// positions and a cone holding every vertex normal; each triangle its normals,
// centroid and the radius of its corners about it, in cluster order. A query
// first decides every (cluster, light) pair from the cone and a bound of how
// far h turns over the sphere; only clusters that survive run the
// per-triangle test, for the lights that survive. Both levels are float SIMD
// on the active ISA with proven rounding margins (docs/margins.md §6), and
// every ISA writes exactly the scalar reference's bytes.
//
// Guarantee, for every entry point below: a light's bit is 0 (or the class
// is `outside`) only when no point p of the triangle (of any triangle of the
// cluster) and no shading normal N(p) has (N(p) . h(p))^shininess >= cutoff,
// exactly, for the float inputs given. So a renderer that skips the
// specular term where the bit is 0 changes no pixel by more than
// cutoff * (that light's intensity) * k_s.
//
// Conservative answers (the bit is 1, the class `outside_crossing`): a
// triangle with a non-finite or zero vertex normal, a non-finite position or
// a coordinate beyond ±2^60; a light or eye inside a triangle's (cluster's)
// bounding sphere (at a vertex, on the surface); a light exactly opposite the
// eye, or so nearly that h is ill-defined; a non-finite light or eye.
//
// Moving leaves the source empty. const members are safe to call from many
// threads at once.
class Mesh {
 public:
  Mesh() noexcept;  // empty: size() == 0
  Mesh(Mesh&&) noexcept;
  Mesh& operator=(Mesh&&) noexcept;
  Mesh(const Mesh&) = delete;
  Mesh& operator=(const Mesh&) = delete;
  ~Mesh();

  // Triangle t has corners positions[indices[3t..3t+2]] and vertex normals
  // normals[indices[3t..3t+2]] (need not be unit length). Throws
  // std::invalid_argument when normals.size() != positions.size() or
  // indices.size() is not a multiple of 3, std::out_of_range for an index >=
  // positions.size(), std::length_error for 2^32 - 1 or more triangles or
  // vertices (at most 2^32 - 2 of each). Copies what it needs: the spans may be released afterwards.
  // Threads::all clusters the mesh's pieces (of at most 2^17 triangles:
  // docs/mesh.md §2) and bounds its clusters on oneTBB's workers; the mesh
  // is exactly the one Threads::calling builds.
  static Mesh build(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                    std::span<const std::uint32_t> indices, Threads threads = Threads::calling);

  std::size_t size() const noexcept;  // triangles
  bool empty() const noexcept { return size() == 0; }
  // All bytes the mesh holds (per-triangle and per-cluster data, order).
  std::size_t memory_bytes() const noexcept;

  // Clusters, for renderers that draw by meshlet: cluster k holds the
  // triangles cluster_order()[first .. first + count), where cluster_order()
  // lists every caller triangle index once (a permutation of 0 .. size()-1).
  struct Cluster {
    std::uint32_t first, count;
  };
  // The spans view the mesh's own storage: valid until the Mesh is
  // destroyed, moved from or assigned to.
  std::size_t cluster_count() const noexcept;
  std::span<const Cluster> clusters() const noexcept;
  std::span<const std::uint32_t> cluster_order() const noexcept;

  // out[t] = where the spot of `light` sits on triangle t, in the caller's
  // triangle order, with the classes of glint::place() taken about h at the
  // triangle's centroid, and the spot widened by how far h turns across the
  // triangle: `outside` with the guarantee above; `covering`: every corner
  // is within the spot for every h(p) (the whole triangle is lit);
  // `inside`/`inside_crossing`: h at the centroid is in the spherical
  // triangle. out.size() must be >= size(); an invalid Spot throws
  // std::invalid_argument, as do a short `out` and a light or eye whose w
  // is neither 0 nor 1, before anything is written.
  void place(const Light& light, const Eye& eye, Spot spot, std::span<Placement> out,
             Threads threads = Threads::calling) const;

  // out[t] bit j = 0 only when light j's spot reaches no point of triangle t
  // (the guarantee above), 1 otherwise; bits at and above lights.size() are
  // 0. One Spot for all lights, or one per light (spots.size() ==
  // lights.size()): a dimmer or farther light may use a larger cutoff and so
  // skip more. Throws std::invalid_argument (before writing) for more than
  // max_lights lights, a spots.size() that is neither 1 nor lights.size(),
  // an invalid Spot, a light or eye whose w is neither 0 nor 1, or
  // out.size() < size().
  void specular_masks(std::span<const Light> lights, const Eye& eye, Spot spot, std::span<std::uint64_t> out,
                      Threads threads = Threads::calling) const;
  void specular_masks(std::span<const Light> lights, const Eye& eye, std::span<const Spot> spots,
                      std::span<std::uint64_t> out, Threads threads = Threads::calling) const;

  // The cluster level alone: out[k] bit j = 0 only when light j's spot
  // reaches no point of any triangle of cluster k (decided from the
  // cluster's cone and sphere, without looking at its triangles; a superset
  // of the OR of its triangles' specular_masks bits). out.size() must be >=
  // cluster_count(); otherwise as specular_masks().
  void cluster_masks(std::span<const Light> lights, const Eye& eye, Spot spot, std::span<std::uint64_t> out,
                     Threads threads = Threads::calling) const;
  void cluster_masks(std::span<const Light> lights, const Eye& eye, std::span<const Spot> spots,
                     std::span<std::uint64_t> out, Threads threads = Threads::calling) const;

  struct Data;  // internal

 private:
  friend struct detail::MeshAccess;
  std::unique_ptr<Data> data_;
};

}  // namespace glint
