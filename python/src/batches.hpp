// run_batched: a fused kernel over normals and h that may be strided
// (arrays.hpp, Use::batches), without copying them whole.
#pragma once

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "arrays.hpp"

namespace glint::python {

// Calls kernel(view, per_triangle_h, first) so that the views cover every
// triangle once, in order: `view` is triangles [first, first + view.count),
// per_triangle_h their h (nullptr when h is uniform). In glint's layout the
// whole batch goes at once; when the normals or h are strided, 4096
// triangles at a time (192 KiB of rows, which stay in L2), transposed
// into a buffer: one pass over the caller's array instead of a whole copy's
// 36 bytes per triangle of fresh memory, page faults and cache misses. The
// C++ results do not depend on how a batch is split (glint.hpp), so the
// bytes are those of one call. When per-triangle h and the normals disagree
// in count, the C++ contract's error (`cpp_who`: the C++ function's name)
// is thrown here, before anything is read (it was one call on whole copies,
// so that C++ said it: 18 GiB gathered from 36 bytes of broadcast normals,
// 75 s, for a ValueError). Call it with the GIL released.
namespace detail {

inline TriangleNormalsView normals_rows(const Normals& tris, std::size_t first, std::size_t m, float* rows,
                                        std::size_t row_stride) {
  if (tris.strided.components == 0) {
    const TriangleNormalsView& w = tris.view;
    return {w.ax + first, w.ay + first, w.az + first, w.bx + first, w.by + first, w.bz + first,
            w.cx + first, w.cy + first, w.cz + first, m};
  }
  tris.strided.gather(first, m, rows, row_stride);
  const float* r = rows;
  const std::size_t s = row_stride;
  return {r, r + s, r + 2 * s, r + 3 * s, r + 4 * s, r + 5 * s, r + 6 * s, r + 7 * s, r + 8 * s, m};
}

inline VectorsView h_rows(const Halfway& h, std::size_t first, std::size_t m, float* rows, std::size_t row_stride) {
  if (h.strided.components == 0) {
    const VectorsView& w = h.per_triangle;
    return {w.x + first, w.y + first, w.z + first, m};
  }
  h.strided.gather(first, m, rows, row_stride);
  return {rows, rows + row_stride, rows + 2 * row_stride, m};
}

}  // namespace detail

template <class Kernel>
void run_batched(const Normals& tris, const Halfway& h, const char* cpp_who, Kernel&& kernel) {
  const std::size_t n = tris.view.count;
  if (tris.strided.components == 0 && (h.uniform || h.strided.components == 0)) {
    kernel(tris.view, h.uniform ? nullptr : &h.per_triangle, std::size_t{0});
    return;
  }
  if (!h.uniform && h.per_triangle.count != n)  // the C++ contract's error, in its words (src/checks.hpp)
    throw std::invalid_argument(std::string(cpp_who) + ": " + std::to_string(h.per_triangle.count) +
                                " h vectors for " + std::to_string(n) + " triangles");
  // No larger than the triangles: a small call allocates (and faults in) little.
  const std::size_t batch = std::min<std::size_t>(4096, n);
  std::vector<float> t(tris.strided.components ? 9 * batch : 0), r(h.strided.components ? 3 * batch : 0);
  for (std::size_t first = 0; first < n; first += batch) {
    const std::size_t m = std::min(batch, n - first);
    const TriangleNormalsView v = detail::normals_rows(tris, first, m, t.data(), batch);
    if (h.uniform) {
      kernel(v, nullptr, first);
    } else {
      const VectorsView hv = detail::h_rows(h, first, m, r.data(), batch);
      kernel(v, &hv, first);
    }
  }
}

}  // namespace glint::python
