// Spot placement, lane-parallel: kernels/reference/placement.cpp step for step.
#pragma once

#include <algorithm>

#include "../placement_limits.hpp"
#include "detect.hpp"

namespace glint::GLINT_ISA_NAMESPACE {

// placement::SpotLimits with one value per lane: the same for every lane in
// place(), per triangle where the spot is widened by h's turn (kernels/simd/mesh.hpp).
template <class F>
struct LaneSpotLimits {
  F cover_chord2, reach_chord, reach_chord2, reach_sine;
  static LaneSpotLimits broadcast(const placement::SpotLimits& s) {
    return {F(s.cover_chord2), F(s.reach_chord), F(s.reach_chord2), F(s.reach_sine)};
  }
};

template <class Arch>
struct PlacementKernel {
  using K = Kernel<Arch>;
  using L = Lanes<Arch>;
  using F = typename L::F;
  using M = typename L::M;
  using Limits = LaneSpotLimits<F>;
  static constexpr std::size_t width = L::width;

  static M reaches_arc_interior(const V3<F>& p, const V3<F>& q, const V3<F>& normal, const F& length,
                                const F& d_p, const F& d_q, const V3<F>& h, const Limits& s) {
    const F normal_length = square_root(dot(normal, normal));
    const M between = (dot(cross(p, h), normal) >= negated(F(margins::spot_between) * (normal_length + d_p))) &
                      (dot(cross(h, q), normal) >= negated(F(margins::spot_between) * (normal_length + d_q)));
    const M near = smaller(d_p, d_q) <= (s.reach_chord + length) + F(margins::spot_absolute);
    const F tolerance = ((d_p + d_q) + length) * F(margins::spot_corner) + length * F(margins::spot_edge) +
                        s.reach_sine * (F(margins::spot_normal) + length * F(margins::spot_normal_per_length));
    return between & near & (xsimd::abs(dot(normal, h)) <= s.reach_sine * normal_length + tolerance);
  }

  // The three deciding facts, hostile lanes already folded in (covering and
  // inside cleared, crossing set: `outside_crossing`, as the reference).
  struct Facts {
    M covering, inside, crossing;
    M lit() const { return covering | inside | crossing; }  // not `outside`
  };

  static Facts facts(const SphericalTriangle<F>& t, const V3<F>& h, const M& h_ok, const Limits& s) {
    const M hostile = !(t.valid & h_ok);
    const V3<F> to_a = h - t.a, to_b = h - t.b, to_c = h - t.c;
    const F a2 = dot(to_a, to_a), b2 = dot(to_b, to_b), c2 = dot(to_c, to_c);
    const F& cover = s.cover_chord2;
    const F& reach2 = s.reach_chord2;
    const M covering = (a2 <= cover) & (b2 <= cover) & (c2 <= cover) & (!hostile);
    M inside = exact_accepts(t, h);
    if (xsimd::any(t.degenerate)) inside = (cone_accepts(t, h) & t.degenerate) | (inside & (!t.degenerate));
    const F da = square_root(a2), db = square_root(b2), dc = square_root(c2);
    const M crossing = (a2 <= reach2) | (b2 <= reach2) | (c2 <= reach2) |
                       reaches_arc_interior(t.a, t.b, t.normal_ab, t.length_ab, da, db, h, s) |
                       reaches_arc_interior(t.b, t.c, t.normal_bc, t.length_bc, db, dc, h, s) |
                       reaches_arc_interior(t.c, t.a, t.normal_ca, t.length_ca, dc, da, h, s);
    return {covering, inside & (!hostile), crossing | hostile};
  }

  static void classify(const SphericalTriangle<F>& t, const V3<F>& h, const M& h_ok, const Limits& s,
                       std::uint8_t* out, std::size_t n) {
    const Facts f = facts(t, h, h_ok, s);
    L::store_placements(out, f.covering, f.inside, f.crossing, n);
  }

  GLINT_FLATTEN static void place_uniform(const TriangleNormalsView& v, const float unit_h[3], const placement::SpotLimits& s,
                            std::uint8_t* out) {
    const V3<F> h{F(unit_h[0]), F(unit_h[1]), F(unit_h[2])};
    const M all = F(0.0f) == F(0.0f);
    const Limits limits = Limits::broadcast(s);
    for (std::size_t i = 0; i < v.count; i += width) {
      const std::size_t n = std::min(width, v.count - i);
      classify(K::load_triangle(v, i, n), h, all, limits, out + i, n);
    }
  }

  GLINT_FLATTEN static void place_varying(const TriangleNormalsView& v, const VectorsView& hv, const placement::SpotLimits& s,
                            std::uint8_t* out) {
    const Limits limits = Limits::broadcast(s);
    for (std::size_t i = 0; i < v.count; i += width) {
      const std::size_t n = std::min(width, v.count - i);
      const Unit<F> h = normalize(K::load3(hv.x, hv.y, hv.z, i, n));
      classify(K::load_triangle(v, i, n), h.n, h.ok, limits, out + i, n);
    }
  }
};

}  // namespace glint::GLINT_ISA_NAMESPACE
