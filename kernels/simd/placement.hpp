// Spot placement, lane-parallel: kernels/reference/placement.cpp step for step.
#pragma once

#include <algorithm>

#include "../placement_limits.hpp"
#include "detect.hpp"

namespace glint::GLINT_ISA_NAMESPACE {

template <class Arch>
struct PlacementKernel {
  using K = Kernel<Arch>;
  using L = Lanes<Arch>;
  using F = typename L::F;
  using M = typename L::M;
  static constexpr std::size_t width = L::width;

  static M reaches_arc_interior(const V3<F>& p, const V3<F>& q, const V3<F>& normal, const F& length,
                                const F& d_p, const F& d_q, const V3<F>& h, const placement::SpotLimits& s) {
    const F normal_length = square_root(dot(normal, normal));
    const M between = (dot(cross(p, h), normal) >= -(F(margins::spot_between) * (normal_length + d_p))) &
                      (dot(cross(h, q), normal) >= -(F(margins::spot_between) * (normal_length + d_q)));
    const M near = smaller(d_p, d_q) <= (F(s.reach_chord) + length) + F(margins::spot_absolute);
    const F tolerance = ((d_p + d_q) + length) * F(margins::spot_corner) + length * F(margins::spot_edge) +
                        F(s.reach_sine) * (F(margins::spot_normal) + length * F(margins::spot_normal_per_length));
    return between & near & (xsimd::abs(dot(normal, h)) <= F(s.reach_sine) * normal_length + tolerance);
  }

  // Masks of the three deciding facts; the class is composed at the store.
  static void classify(const SphericalTriangle<F>& t, const V3<F>& h, const M& h_ok,
                       const placement::SpotLimits& s, std::uint8_t* out, std::size_t n) {
    const M hostile = !(t.valid & h_ok);
    const V3<F> to_a = h - t.a, to_b = h - t.b, to_c = h - t.c;
    const F a2 = dot(to_a, to_a), b2 = dot(to_b, to_b), c2 = dot(to_c, to_c);
    const F cover(s.cover_chord2), reach2(s.reach_chord2);
    const M covering = (a2 <= cover) & (b2 <= cover) & (c2 <= cover) & (!hostile);
    M inside = exact_accepts(t, h);
    if (xsimd::any(t.degenerate)) inside = (cone_accepts(t, h) & t.degenerate) | (inside & (!t.degenerate));
    const F da = square_root(a2), db = square_root(b2), dc = square_root(c2);
    const M crossing = (a2 <= reach2) | (b2 <= reach2) | (c2 <= reach2) |
                       reaches_arc_interior(t.a, t.b, t.normal_ab, t.length_ab, da, db, h, s) |
                       reaches_arc_interior(t.b, t.c, t.normal_bc, t.length_bc, db, dc, h, s) |
                       reaches_arc_interior(t.c, t.a, t.normal_ca, t.length_ca, dc, da, h, s);
    L::store_placements(out, covering, inside & (!hostile), crossing | hostile, n);
  }

  static void place_uniform(const TriangleNormalsView& v, const float unit_h[3], const placement::SpotLimits& s,
                            std::uint8_t* out) {
    const V3<F> h{F(unit_h[0]), F(unit_h[1]), F(unit_h[2])};
    const M all = F(0.0f) == F(0.0f);
    for (std::size_t i = 0; i < v.count; i += width) {
      const std::size_t n = std::min(width, v.count - i);
      classify(K::load_triangle(v, i, n), h, all, s, out + i, n);
    }
  }

  static void place_varying(const TriangleNormalsView& v, const VectorsView& hv, const placement::SpotLimits& s,
                            std::uint8_t* out) {
    for (std::size_t i = 0; i < v.count; i += width) {
      const std::size_t n = std::min(width, v.count - i);
      const Unit<F> h = normalize(K::load3(hv.x, hv.y, hv.z, i, n));
      classify(K::load_triangle(v, i, n), h.n, h.ok, s, out + i, n);
    }
  }
};

}  // namespace glint::GLINT_ISA_NAMESPACE
