// The decision ladder and the batch loop of the fused SIMD kernels.
//
// Per block of F::size triangles: load nine SoA components, run the ladder of
// kernels/reference/detect.cpp as masks, store one byte per triangle. The
// ladder's rarer rungs (degenerate triangles -> cone, triangles safe cannot
// decide in projection -> exact) are evaluated only when some lane of the
// block needs them; which lanes take them is still a per-lane mask, so the
// bytes are the same as evaluating every rung everywhere.
#pragma once

#include <algorithm>
#include <cstdint>

#include "glint/glint.hpp"
#include "lanes.hpp"
#include "methods.hpp"

namespace glint::GLINT_ISA_NAMESPACE {

template <class Arch>
struct Kernel {
  using L = Lanes<Arch>;
  using F = typename L::F;
  using M = typename L::M;
  static constexpr std::size_t width = L::width;

  static M decide(Method method, const SphericalTriangle<F>& t, const V3<F>& h, const M& h_ok) {
    const M hostile = !(t.valid & h_ok);
    const M degenerate = t.degenerate;
    M accept;
    switch (method) {
      case Method::cone:
        return cone_accepts(t, h) | hostile;
      case Method::exact:
        accept = exact_accepts(t, h);
        break;
      case Method::paper_xoy: {
        const Projection<F> p = xoy_projection(t);
        accept = same_hemisphere(p, h) & inside_lines(paper_lines(t, p), project(h, p));
        break;
      }
      case Method::paper: {
        const Projection<F> p = dominant_projection(t);
        accept = same_hemisphere(p, h) & inside_lines(paper_lines(t, p), project(h, p));
        break;
      }
      case Method::safe: {
        const Projection<F> p = dominant_projection(t);
        accept = same_hemisphere(p, h) & inside_lines(safe_lines(t, p), project(h, p));
        const M undecidable = (!safe_decidable(t, p)) & (!degenerate);
        if (xsimd::any(undecidable))
          accept = (accept & (!undecidable)) | (exact_accepts(t, h) & undecidable);
        break;
      }
    }
    if (xsimd::any(degenerate)) accept = (accept & (!degenerate)) | (cone_accepts(t, h) & degenerate);
    return accept | hostile;
  }

  static V3<F> load3(const float* x, const float* y, const float* z, std::size_t i, std::size_t n) {
    return {L::load(x + i, n), L::load(y + i, n), L::load(z + i, n)};
  }

  static SphericalTriangle<F> load_triangle(const TriangleNormalsView& v, std::size_t i, std::size_t n) {
    return analyse(load3(v.ax, v.ay, v.az, i, n), load3(v.bx, v.by, v.bz, i, n),
                   load3(v.cx, v.cy, v.cz, i, n));
  }

  // h is unit length and valid (the caller handles a hostile uniform h).
  GLINT_FLATTEN static void detect_uniform(Method method, const TriangleNormalsView& v, const float unit_h[3],
                             std::uint8_t* out) {
    const V3<F> h{F(unit_h[0]), F(unit_h[1]), F(unit_h[2])};
    const M all = F(0.0f) == F(0.0f);
    for (std::size_t i = 0; i < v.count; i += width) {
      const std::size_t n = std::min(width, v.count - i);
      L::store_bytes(out + i, decide(method, load_triangle(v, i, n), h, all), n);
    }
  }

  GLINT_FLATTEN static void detect_varying(Method method, const TriangleNormalsView& v, const VectorsView& hv,
                             std::uint8_t* out) {
    for (std::size_t i = 0; i < v.count; i += width) {
      const std::size_t n = std::min(width, v.count - i);
      const Unit<F> h = normalize(load3(hv.x, hv.y, hv.z, i, n));
      L::store_bytes(out + i, decide(method, load_triangle(v, i, n), h.n, h.ok), n);
    }
  }
};

}  // namespace glint::GLINT_ISA_NAMESPACE
