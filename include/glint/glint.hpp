// glint: SIMD batch kernels that tell, for many triangles at once, whether the
// specular highlight centre can fall on each triangle.
//
// The highlight centre lies on a triangle exactly when the halfway vector H lies
// in the spherical triangle spanned by the triangle's three vertex normals
// (docs/method.md §1). glint answers that question for structure-of-arrays
// batches, 4/8/16 triangles per SIMD step, on the widest instruction set the CPU
// has, with every path producing exactly the bytes of the scalar reference.
//
// Conventions shared by every entry point below:
// - Normals and H need not be unit length: glint normalizes them (dividing
//   by the largest |component| first, so magnitudes from denormals to 3e38,
//   both ends tested, normalize like unit vectors).
// - 1 means "the highlight centre may be on this triangle", 0 means "it
//   cannot". Boundaries are inclusive.
// - A triangle or H with a non-finite component (NaN, ±Inf) or a zero-length
//   vector gives 1: it cannot be ruled out. This holds for every method.
// - A degenerate spherical triangle (its normals on one great circle within
//   float rounding, judged relative to the triangle's size; identical normals
//   included) is decided by the `cone` rule, for every method.
// - Only the first `count` entries of each input array are read and only the
//   first `count` bytes of `out` are written. Pointers of any alignment work.
//   `count == 0` is valid and writes nothing (pointers may then be null).
// - Contract violations (a null pointer with count > 0, `out` shorter than
//   count, a per-triangle H view whose count differs) throw
//   std::invalid_argument naming the problem, before anything is written.
// - Every entry point that runs a kernel (detect, place, prepare,
//   NormalIndex::build and its queries, glint::Mesh's queries on a
//   non-empty mesh) picks its ISA on first use: while the GLINT_ISA
//   environment variable names an ISA that is unknown or not supported here,
//   each throws std::runtime_error saying so (until force_isa() picks one).
//   Mesh::build runs no dispatched kernel and never throws for it;
//   supported_isas() never throws.
// - Results are bit-identical across instruction sets and independent of how
//   a batch is split. Denormal inputs are honoured unless the caller has set
//   the FTZ/DAZ bits of MXCSR, which changes every path the same way.
// - Every free function here (detect, place, prepare, halfway_at_centroids,
//   ...) and every const member function is safe to call from many threads
//   at once, on the same objects too; a function writing an output span
//   needs that span to itself.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "glint/version.hpp"  // GLINT_VERSION_*, glint::version()

namespace glint {

// ---------------------------------------------------------------------------
// Data: triangles as structure-of-arrays
// ---------------------------------------------------------------------------

// Non-owning view of `count` triangles' vertex normals: nine arrays of `count`
// floats (a.x of every triangle, then a.y, ...). Any alignment is accepted.
struct TriangleNormalsView {
  const float *ax, *ay, *az, *bx, *by, *bz, *cx, *cy, *cz;
  std::size_t count;
};

// Non-owning view of `count` vectors, one per triangle (per-triangle H).
struct VectorsView {
  const float *x, *y, *z;
  std::size_t count;
};

// Owning SoA storage of triangle normals. Each of the nine arrays is 64-byte
// aligned and its capacity is padded to a multiple of 16 floats; storage is
// zero-filled when allocated, and entries past size() after clear() keep
// their old values (the kernels never read past `count`).
class TriangleNormals {
 public:
  TriangleNormals() = default;

  void push_back(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);
  void reserve(std::size_t triangles);
  void clear() noexcept { size_ = 0; }
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  // The view stays valid until the next push_back/reserve or destruction.
  TriangleNormalsView view() const noexcept;

  // Triangles from an indexed mesh: triangle t has vertex normals
  // vertex_normals[indices[3t]], [3t+1], [3t+2].
  // Throws std::invalid_argument if indices.size() is not a multiple of 3 and
  // std::out_of_range if an index is >= vertex_normals.size().
  static TriangleNormals gather(std::span<const glm::vec3> vertex_normals,
                                std::span<const std::uint32_t> indices);

 private:
  struct AlignedFree { void operator()(float* p) const noexcept; };
  void grow(std::size_t min_capacity);
  float* lane(int component) const noexcept { return data_.get() + component * capacity_; }

  std::unique_ptr<float[], AlignedFree> data_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;  // per component array, multiple of 16
};

// ---------------------------------------------------------------------------
// Methods (docs/method.md §5; safe's construction and proof: docs/safe.md)
// ---------------------------------------------------------------------------

enum class Method : std::uint8_t {
  // The paper's construction literally, projected on the XOY plane, plus the
  // hemisphere check. A reproduction: it MISSES highlights (docs/method.md §4).
  paper_xoy,
  // The paper's construction on the plane of the dominant axis of Na+Nb+Nc,
  // plus the hemisphere check. A reproduction: fewer misses, still misses.
  paper,
  // The paper's slopes k with each line's intercept b pushed out to contain
  // the projected spherical triangle, widened by a rounding margin. Triangles
  // the projection cannot decide get the exact test. Never misses; tight.
  safe,
  // Signed triple products with a rounding bound τ that scales with the
  // triangle. Never misses; no false accepts beyond τ.
  exact,
  // Normal cone around normalize(Na+Nb+Nc) through the farthest corner.
  // Never misses; loose (what cluster-cone culling gives).
  cone,
};

inline constexpr Method all_methods[] = {Method::paper_xoy, Method::paper, Method::safe,
                                         Method::exact, Method::cone};

std::string_view to_string(Method);
// "paper_xoy", "paper", "safe", "exact", "cone"; anything else: nullopt.
std::optional<Method> parse_method(std::string_view);

// out[i] = 1 when the highlight centre (direction h) may lie on triangle i,
// 0 when it cannot. out.size() must be >= tris.count; only the first
// tris.count bytes are written.
void detect(Method, const TriangleNormalsView& tris, const glm::vec3& h,
            std::span<std::uint8_t> out);
// The same with one h per triangle: h.count must equal tris.count.
void detect(Method, const TriangleNormalsView& tris, const VectorsView& h,
            std::span<std::uint8_t> out);

// ---------------------------------------------------------------------------
// Prepared (two-phase) detection for static meshes (docs/method.md §8)
// ---------------------------------------------------------------------------

// Everything a method computes before it looks at h, stored per triangle in
// aligned SoA arrays, so that each frame's detect() does only the h-dependent
// half. For paper_xoy, paper and safe: three lines as (k, b) plus 16 bits of
// flags (26 bytes); exact: three inward edge normals and their tolerances
// (48 bytes); cone: axis and squared chord limit (16 bytes). Triangles the
// main form cannot decide (degenerate ones, and those safe cannot decide in
// projection) carry their cone or exact data in a side table that a second,
// short pass evaluates.
//
// detect(prepare(m, tris), h, out) writes exactly the bytes that
// detect(m, tris, h, out) writes, on every ISA, for either form of h.
// A Prepared does not refer to the view it was made from. Moving leaves the
// source empty (size() == 0). Copies are explicit: clone().
// const member functions and detect() are safe to call from many threads.
namespace detail {
struct PreparedFrames;  // internal: the frame over a range (src/prepared_frames.hpp)
}  // namespace detail

class Prepared {
 public:
  Prepared() noexcept;
  Prepared(Prepared&&) noexcept;
  Prepared& operator=(Prepared&&) noexcept;
  Prepared(const Prepared&) = delete;
  Prepared& operator=(const Prepared&) = delete;
  ~Prepared();

  Prepared clone() const;
  Method method() const noexcept { return method_; }
  std::size_t size() const noexcept;
  bool empty() const noexcept { return size() == 0; }
  // All bytes this object holds for its triangles (side tables and their
  // indices included), divided by size() and rounded up; 0 when empty.
  std::size_t bytes_per_triangle() const noexcept;
  std::size_t memory_bytes() const noexcept;
  // How many triangles the side tables hold (decided by cone / exact).
  std::size_t cone_side_count() const noexcept;
  std::size_t exact_side_count() const noexcept;

  struct Data;  // internal

 private:
  friend Prepared prepare(Method, const TriangleNormalsView&);
  friend void detect(const Prepared&, const glm::vec3&, std::span<std::uint8_t>);
  friend void detect(const Prepared&, const VectorsView&, std::span<std::uint8_t>);
  friend struct detail::PreparedFrames;
  Method method_ = Method::safe;
  std::unique_ptr<Data> data_;
};

// Throws std::invalid_argument for a null array with count > 0 or an unknown
// method, std::length_error for more than 2^32 - 1 triangles.
Prepared prepare(Method, const TriangleNormalsView&);
// As the fused detect(): out.size() must be >= p.size(); h.count == p.size().
void detect(const Prepared& p, const glm::vec3& h, std::span<std::uint8_t> out);
void detect(const Prepared& p, const VectorsView& h, std::span<std::uint8_t> out);

// ---------------------------------------------------------------------------
// Spot placement (docs/method.md §6)
// ---------------------------------------------------------------------------

// Where the light spot sits relative to a triangle. The spot is the cap of
// directions N with (N.h)^shininess >= cutoff: angular radius
// rho = acos(cutoff^(1/shininess)) around h.
enum class Placement : std::uint8_t {
  outside = 0,           // h outside, the spot reaches no edge: no highlight on the triangle at all
  outside_crossing = 1,  // h outside, the spot crosses an edge into the triangle
  inside = 2,            // h inside, the spot reaches no edge
  inside_crossing = 3,   // h inside, the spot reaches an edge
  covering = 4,          // all three corners within the spot: the whole triangle is lit
};
std::string_view to_string(Placement);

struct Spot {
  float shininess;                  // Blinn-Phong exponent n, finite and > 0
  float cutoff = 1.0f / 255.0f;     // visibility threshold, in (0, 1)
};
// rho in radians; throws std::invalid_argument for an invalid Spot.
double spot_radius(Spot);

// out[i] = the placement of the spot around h on triangle i. Guarantees:
// - `outside` only when no point of the spot lies on the triangle (exact for
//   the float inputs: every comparison that could say otherwise is widened
//   by its rounding bound), so skipping the specular term there changes no
//   pixel by more than cutoff * I_l * k_s.
// - `inside`/`inside_crossing` only where detect(Method::exact) gives 1 (a
//   degenerate triangle: the cone rule); `covering` is tested first.
// - Hostile normals or h (non-finite, zero) give `outside_crossing`, which
//   keeps the specular term.
// Contract as detect(); an invalid Spot throws std::invalid_argument, before
// anything is written.
void place(const TriangleNormalsView&, const glm::vec3& h, Spot, std::span<Placement> out);
void place(const TriangleNormalsView&, const VectorsView& h, Spot, std::span<Placement> out);

// ---------------------------------------------------------------------------
// Halfway vectors
// ---------------------------------------------------------------------------

// normalize(normalize(to_light) + normalize(to_eye)), i.e. normalize(L + V)
// for unit L and V. When it is undefined (either input zero or non-finite,
// or the light exactly opposite the eye) the result is (0,0,0), which
// detect() treats as "cannot rule out" (1).
glm::vec3 halfway(const glm::vec3& to_light, const glm::vec3& to_eye);

// One h per triangle, at each triangle's centroid, for a point light and a
// local eye: h[t] = halfway(light - centroid, eye - centroid). Triangle t has
// corners positions[indices[3t..3t+2]]; x, y, z receive indices.size()/3
// floats each. Throws std::invalid_argument when indices.size() is not a
// multiple of 3 or an output pointer is null (with triangles to write), and
// std::out_of_range for an index >= positions.size(); nothing is written then.
void halfway_at_centroids(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                          const glm::vec3& light_position, const glm::vec3& eye_position, float* x,
                          float* y, float* z);

// ---------------------------------------------------------------------------
// Instruction sets and run-time dispatch
// ---------------------------------------------------------------------------

// sse4_1, avx2 and avx512 exist in x86-64 builds only, neon (AArch64 Advanced
// SIMD, 4 lanes) in AArch64 builds only: an ISA absent from the build is never
// in supported_isas(), and force_isa() and GLINT_ISA refuse it.
enum class Isa : std::uint8_t { scalar, sse4_1, avx2, avx512, neon };

// The path detect() uses now (resolving the automatic choice on first use).
// Throws std::runtime_error if GLINT_ISA names an unknown or unsupported ISA.
Isa active_isa();
// The ISAs this build and CPU (with the OS's register state) support, best
// first; always ends with Isa::scalar.
std::vector<Isa> supported_isas();
// Force a path for every later call in the process. Throws
// std::invalid_argument if this build or CPU lacks it. Thread-safe.
void force_isa(Isa);
// Back to the automatic choice (GLINT_ISA is not re-read).
void reset_isa();
std::string_view to_string(Isa);
// "scalar", "sse4_1", "avx2", "avx512", "neon" (in any build); anything else:
// nullopt.
std::optional<Isa> parse_isa(std::string_view);

}  // namespace glint

// The normal-space index for static meshes: queries in time proportional to
// their answer.
#include "glint/index.hpp"
// Static meshes under point and directional lights: which triangles each
// light's highlight can reach, clustered and many lights at once.
#include "glint/mesh.hpp"
