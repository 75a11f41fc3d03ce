// glint/index.hpp: a normal-space index for static meshes, so that a query
// costs time proportional to its answer instead of a scan of every triangle.
// Included by glint/glint.hpp; may also be included on its own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "glint/glint.hpp"

namespace glint {

// ---------------------------------------------------------------------------
// NormalIndex (docs/index.md)
// ---------------------------------------------------------------------------
//
// In the paper's setting (distant light, distant viewer) one h serves the
// whole mesh, and only a handful of triangles can hold the highlight centre.
// The index files every triangle under the cells of a cube map over the
// sphere of directions (6 x R x R cells, equal-angle) that the region where
// detect() can answer 1 may touch: its normals are stored once, in the cell
// holding the region's centre, and the other cells it touches refer to them.
// A query finds the one cell holding h and runs the same kernels over that
// cell and a short overflow list (triangles whose region cannot be bounded
// by a small cap, e.g. hostile normals, or that touch more than 128 cells).
//
// Exactness: the filing region of each triangle is a cap proven to contain
// every direction for which the float kernels can accept it (the rounding of
// the kernels' own arithmetic included; docs/index.md gives the proof), so
//   query(h)          == { i : detect(method, tris, h)[i] == 1 }
//   query_spot(h, s)  == { i : place(tris, h, s)[i] != Placement::outside }
// for every h, on every ISA, byte for byte the same decisions as the scans.
//
// The index copies what it needs: the view may be destroyed after build().
// const members are safe to call from many threads at once.

struct IndexOptions {
  // Cells per cube-face side, R in [1, 4096]; 0: chosen from the triangle
  // count and the triangles' angular size (about 2.2 cells per triangle, at
  // least ~4 triangles at home per cell). Each of the 6 R^2 cells costs 8
  // bytes of offsets (and the build 8 more while it runs): R = 4096 is 800 MB.
  std::uint32_t resolution = 0;
};

class NormalIndex {
 public:
  NormalIndex() noexcept;  // empty: every query returns 0
  NormalIndex(NormalIndex&&) noexcept;
  NormalIndex& operator=(NormalIndex&&) noexcept;
  NormalIndex(const NormalIndex&) = delete;
  NormalIndex& operator=(const NormalIndex&) = delete;
  ~NormalIndex();

  // Method::safe or Method::exact; any other method throws
  // std::invalid_argument, as do a null array with count > 0 and a
  // resolution above 4096; more than 2^32 - 1 triangles: std::length_error.
  static NormalIndex build(Method, const TriangleNormalsView&, IndexOptions = {});

  // hits = the ascending indices i with detect(method, tris, h)[i] == 1
  // (replacing its contents); returns hits.size(). A hostile h (zero,
  // non-finite) rules nothing out: every index.
  std::size_t query(const glm::vec3& h, std::vector<std::uint32_t>& hits) const;
  // lit = the ascending indices i with place(tris, h, spot)[i] !=
  // Placement::outside; returns lit.size(). An invalid Spot throws
  // std::invalid_argument (before lit is touched), as place() does.
  std::size_t query_spot(const glm::vec3& h, Spot spot, std::vector<std::uint32_t>& lit) const;

  // All bytes the index holds (cell copies, indices, offsets, overflow).
  std::size_t memory_bytes() const noexcept;
  Method method() const noexcept;
  std::size_t size() const noexcept;              // triangles indexed
  std::uint32_t resolution() const noexcept;      // R (0 when empty)
  std::size_t filed_entries() const noexcept;     // sum over cells of their triangle counts
  std::size_t overflow_count() const noexcept;    // triangles every query scans
  std::size_t largest_cell() const noexcept;      // most triangles in one cell

  struct Data;  // internal

 private:
  std::unique_ptr<Data> data_;
};

}  // namespace glint
