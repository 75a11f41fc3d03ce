// glint::Mesh's tests, lane-parallel: kernels/reference/mesh.cpp step for
// step (docs/mesh.md). Lanes are triangles (or clusters) of one padded block;
// lights are a loop, so a block's normals are analysed once for all of them.
#pragma once

#include <bit>
#include <cstring>

#include "../mesh_layout.hpp"
#include "placement.hpp"

namespace glint::GLINT_ISA_NAMESPACE {

template <class Arch>
struct MeshKernel {
  using L = Lanes<Arch>;
  using F = typename L::F;
  using M = typename L::M;
  using Place = PlacementKernel<Arch>;
  using Limits = LaneSpotLimits<F>;
  static constexpr std::size_t width = L::width;
  static_assert(mesh::block % width == 0, "a padded block is whole vectors on every ISA");

  static F load(const float* p, std::size_t i) { return xsimd::load_aligned<Arch>(p + i); }
  static V3<F> load3(const float* x, const float* y, const float* z, std::size_t i) {
    return {load(x, i), load(y, i), load(z, i)};
  }

  struct Sighting {
    Unit<F> direction;
    F sine;
  };

  static Sighting sight(const mesh::Source& s, const V3<F>& c, const F& r) {
    const F w(s.w);
    const V3<F> to{F(s.x) - c.x * w, F(s.y) - c.y * w, F(s.z) - c.z * w};
    const F m = larger(larger(xsimd::abs(to.x), xsimd::abs(to.y)), xsimd::abs(to.z));
    const F inv_m = divide(F(1.0f), m);
    const V3<F> scaled = to * inv_m;
    const F inv_length = divide(F(1.0f), square_root(dot(scaled, scaled)));
    const V3<F> direction = scaled * inv_length;
    const M ok = finite(to) & (m > F(0.0f)) & finite(inv_m);
    return {{direction, ok}, ((r * w) * inv_m) * inv_length};  // as the reference: r / m first
  }

  static F chord_of_turn(const F& sine) {
    return xsimd::select(sine <= F(margins::sight_sine_limit), sine + (sine * (sine * sine)) * F(0.5f), F(INFINITY));
  }

  struct HalfwayOverBall {
    Unit<F> h;
    F turn;
    M ok;
  };

  static HalfwayOverBall halfway_over_ball(const Sighting& light, const Sighting& eye) {
    const V3<F> w = light.direction.n + eye.direction.n;
    const F inv_length = divide(F(1.0f), square_root(dot(w, w)));
    const V3<F> h = w * inv_length;
    const F reach = (chord_of_turn(light.sine) + chord_of_turn(eye.sine)) + F(margins::turn_absolute);
    const F turn = (reach * inv_length) * F(1.0f + margins::turn_relative);
    const M h_ok = finite(h);
    return {{h, h_ok}, turn, light.direction.ok & eye.direction.ok & h_ok};
  }

  static Limits widened_spot(const mesh::SpotShape& spot, const F& turn) {
    const F turn_chord = chord_of_turn(turn);
    const F widen(1.0f + (margins::spot_relative + margins::limit_relative));
    Limits s;
    s.reach_chord = (F(spot.chord) + turn_chord) * widen + F(margins::spot_absolute);
    s.reach_chord2 = s.reach_chord * s.reach_chord;
    s.reach_sine = (F(spot.sine) + F(spot.cosine) * turn) * widen;
    const F cover = F(spot.chord) - turn_chord;
    s.cover_chord2 = xsimd::select(cover > F(0.0f), cover * cover, F(-1.0f));
    return s;
  }

  // The triangle's cone cap, stored (kernels/mesh_layout.hpp).
  struct CapBound {
    V3<F> axis;
    F radius;
  };
  static M beyond_reach(const CapBound& cap, const V3<F>& h, const Limits& s) {
    const V3<F> to_h = h - cap.axis;
    const F limit = (cap.radius + s.reach_chord) * F(1.0f + margins::beyond_relative) + F(margins::beyond_absolute);
    return dot(to_h, to_h) > limit * limit;
  }

  // One light's spot over a block, before the placement test: lanes beyond
  // reach are `outside`; lanes with a corner within the reach are lit (the
  // placement test finds that corner the same way). The placement test runs
  // only when some lane is neither.
  struct Spotted {
    M bounded, beyond, corner_lit;
    Limits limits;
    M decided() const { return beyond | corner_lit; }
  };
  static Spotted spot_over_block(const V3<F> (&corner)[3], const CapBound& cap, const HalfwayOverBall& hb,
                                 const mesh::SpotShape& spot) {
    Spotted r;
    r.bounded = hb.ok & (hb.turn < F(1.0f));
    r.limits = widened_spot(spot, hb.turn);
    r.beyond = r.bounded & beyond_reach(cap, hb.h.n, r.limits);
    const V3<F> to_a = hb.h.n - corner[0], to_b = hb.h.n - corner[1], to_c = hb.h.n - corner[2];
    const F& reach2 = r.limits.reach_chord2;
    r.corner_lit = (dot(to_a, to_a) <= reach2) | (dot(to_b, to_b) <= reach2) | (dot(to_c, to_c) <= reach2);
    return r;
  }

  static M cluster_may_reach(const V3<F>& axis, const F& cos_theta, const F& sin_theta, const HalfwayOverBall& hb,
                             const mesh::SpotShape& spot) {
    const M bounded = hb.ok & (hb.turn <= F(margins::cluster_max_turn));
    const F cos_sum = cos_theta * F(spot.cosine) - sin_theta * F(spot.sine);
    const F sin_sum = sin_theta * F(spot.cosine) + cos_theta * F(spot.sine);
    const F cos_turn = square_root(F(1.0f) - hb.turn * hb.turn);
    const F cos_g = cos_sum * cos_turn - sin_sum * hb.turn;
    const F sin_g = sin_sum * cos_turn + cos_sum * hb.turn;
    const M decided = bounded & (sin_g > F(0.0f)) & (dot(axis, hb.h.n) < cos_g - F(margins::cluster_cosine));
    return !decided;
  }

  // Bit j of each lane's 64-bit mask, as two float registers of bit patterns
  // (lights 0-31, 32-63): a select and an OR per light, no lane loop.
  struct LightBits {
    F low = F(0.0f), high = F(0.0f);
    void set(std::size_t j, const M& m) {
      const F bit(std::bit_cast<float>(std::uint32_t(1) << (j & 31)));
      if (j < 32)
        low = low | xsimd::select(m, bit, F(0.0f));
      else
        high = high | xsimd::select(m, bit, F(0.0f));
    }
    void store(std::uint64_t* out) const {
      alignas(64) float lo[width], hi[width];
      low.store_aligned(lo);
      high.store_aligned(hi);
      for (std::size_t i = 0; i < width; ++i) {
        std::uint32_t a, b;
        std::memcpy(&a, lo + i, 4);
        std::memcpy(&b, hi + i, 4);
        out[i] = std::uint64_t(a) | std::uint64_t(b) << 32;
      }
    }
  };

  GLINT_FLATTEN static void cluster_masks(const mesh::Clusters& k, std::size_t first, std::size_t count, const mesh::Frame& f,
                            std::uint64_t* out) {
    for (std::size_t i = first; i < first + count; i += width) {
      const V3<F> centre = load3(k.px, k.py, k.pz, i), axis = load3(k.ax, k.ay, k.az, i);
      const F radius = load(k.radius, i), cos_theta = load(k.cos_theta, i), sin_theta = load(k.sin_theta, i);
      const Sighting eye = sight(f.eye, centre, radius);
      LightBits bits;
      for (std::size_t j = 0; j < f.lights; ++j)
        bits.set(j, cluster_may_reach(axis, cos_theta, sin_theta,
                                      halfway_over_ball(sight(f.light[j], centre, radius), eye), f.spot[j]));
      bits.store(out + (i - first));
    }
  }

  // A block of triangles as stored: corners (normalize()'s, NaN where it
  // failed), ball and cone cap; the full analysis only when a light needs it.
  struct Block {
    V3<F> corner[3];
    V3<F> centre;
    F radius;
    CapBound cap;
    Block(const mesh::Triangles& t, std::size_t i)
        : corner{load3(t.ax, t.ay, t.az, i), load3(t.bx, t.by, t.bz, i), load3(t.cx, t.cy, t.cz, i)},
          centre(load3(t.px, t.py, t.pz, i)),
          radius(load(t.radius, i)),
          cap{load3(t.qx, t.qy, t.qz, i), load(t.cap, i)} {}
    SphericalTriangle<F> analysed() const {
      return analyse_units(Unit<F>{corner[0], finite(corner[0])}, Unit<F>{corner[1], finite(corner[1])},
                           Unit<F>{corner[2], finite(corner[2])});
    }
  };

  GLINT_FLATTEN static void place(const mesh::Triangles& t, std::size_t first, std::size_t count, const mesh::Frame& f,
                    std::uint8_t* out) {
    for (std::size_t i = first; i < first + count; i += width) {
      const Block b(t, i);
      const HalfwayOverBall hb = halfway_over_ball(sight(f.light[0], b.centre, b.radius), sight(f.eye, b.centre, b.radius));
      const Spotted s = spot_over_block(b.corner, b.cap, hb, f.spot[0]);
      const M keep = !s.beyond;
      if (xsimd::none(keep)) {
        L::store_placements(out + (i - first), s.beyond & keep, s.beyond & keep, s.beyond & keep, width);
        continue;
      }
      const typename Place::Facts facts = Place::facts(b.analysed(), hb.h.n, s.bounded, s.limits);
      L::store_placements(out + (i - first), facts.covering & keep, facts.inside & keep, facts.crossing & keep, width);
    }
  }

  GLINT_FLATTEN static void masks(const mesh::Triangles& t, std::size_t first, std::size_t count, const mesh::Frame& f,
                    std::uint64_t lights, std::uint64_t* out) {
    for (std::size_t i = first; i < first + count; i += width) {
      const Block b(t, i);
      const Sighting eye = sight(f.eye, b.centre, b.radius);
      // Analysed on first need (not std::optional: GCC zero-fills its
      // 1.5 KB payload on every block).
      SphericalTriangle<F> tri;
      bool analysed = false;
      LightBits bits;
      for (std::uint64_t rest = lights; rest != 0; rest &= rest - 1) {
        const std::size_t j = std::size_t(std::countr_zero(rest));
        const HalfwayOverBall hb = halfway_over_ball(sight(f.light[j], b.centre, b.radius), eye);
        const Spotted s = spot_over_block(b.corner, b.cap, hb, f.spot[j]);
        M lit = s.corner_lit;
        if (!xsimd::all(s.decided())) {
          if (!analysed) tri = b.analysed(), analysed = true;
          lit = Place::facts(tri, hb.h.n, s.bounded, s.limits).lit();
        }
        bits.set(j, lit & (!s.beyond));
      }
      bits.store(out + (i - first));
    }
  }
};

}  // namespace glint::GLINT_ISA_NAMESPACE
