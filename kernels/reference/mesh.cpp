// glint::Mesh's tests in the scalar reference, read as they are derived: how
// far the halfway vector turns over a ball and the spot widened by that turn
// (docs/mesh.md §3; its rounding: docs/margins.md §6), and the cluster cone
// test (docs/mesh.md §5).
#include "mesh.hpp"

#include "../margins.hpp"

namespace glint::reference {

Sighting sight(const mesh::Source& s, const vec3& c, float r) {
  // A point source: s - c. A direction: s itself (c * 0 = 0 exactly for a
  // finite c; a hostile c makes everything NaN, which bounds nothing).
  const vec3 to = vec3(s.x, s.y, s.z) - c * s.w;
  // Pre-scaled by the largest |component| (as normalize(), so any finite
  // distance works), with two reciprocals in place of seven divisions; the
  // common rounding of 1/m cancels between the direction and the sine
  // (docs/margins.md §6).
  const float m = larger(larger(std::fabs(to.x), std::fabs(to.y)), std::fabs(to.z));
  const float inv_m = 1.0f / m;
  const vec3 scaled = to * inv_m;
  const float inv_length = 1.0f / std::sqrt(dot(scaled, scaled));
  const vec3 direction = scaled * inv_length;
  const bool ok = finite(to) && m > 0.0f && finite(inv_m);
  // r / m before the length: r * (1/|scaled|) first could go subnormal for a
  // tiny ball, and 1/m (up to 2^128) would then blow up its absolute error.
  return {{direction, ok}, ((r * s.w) * inv_m) * inv_length};
}

float chord_of_turn(float sine) {
  // 2 sin(a/2) = sine * sqrt(2 / (1 + cos a)) <= sine * sqrt(1 + sine^2)
  // <= sine * (1 + sine^2 / 2), for sine = sin a, a <= 90° (docs/mesh.md §3).
  // Above sight_sine_limit the true sine may exceed 1 (the source inside the
  // ball): no bound.
  return sine <= margins::sight_sine_limit ? sine + (sine * (sine * sine)) * 0.5f : INFINITY;
}

HalfwayOverBall halfway_over_ball(const Sighting& light, const Sighting& eye) {
  // Over the ball, l(p) stays within chord_of_turn(light.sine) of l(c), v(p)
  // likewise, so w(p) = l(p) + v(p) stays within their sum of w(c), and w(c)
  // within turn_absolute of the float w. A ball of radius D about w, |w| > D,
  // subtends asin(D / |w|) from the origin. |w| <= 2 needs no pre-scale: where
  // it is too small for its square, the turn is unbounded anyway.
  const vec3 w = light.direction.n + eye.direction.n;
  const float inv_length = 1.0f / std::sqrt(dot(w, w));
  const vec3 h = w * inv_length;
  const float reach = (chord_of_turn(light.sine) + chord_of_turn(eye.sine)) + margins::turn_absolute;
  const float turn = (reach * inv_length) * (1.0f + margins::turn_relative);
  return {{h, finite(h)}, turn, light.direction.ok && eye.direction.ok && finite(h)};
}

placement::SpotLimits widened_spot(const mesh::SpotShape& spot, float turn) {
  // |n - h| <= |n - h(p)| + |h(p) - h|: the chord limit grows by the chord of
  // the turn; sin(rho + a) <= sin(rho) + cos(rho) sin(a), which is >= 1
  // whenever rho + a >= 90° (docs/mesh.md §3).
  const float turn_chord = chord_of_turn(turn);
  const float widen = 1.0f + (margins::spot_relative + margins::limit_relative);
  placement::SpotLimits s;
  s.reach_chord = (spot.chord + turn_chord) * widen + margins::spot_absolute;
  s.reach_chord2 = s.reach_chord * s.reach_chord;
  s.reach_sine = (spot.sine + spot.cosine * turn) * widen;  // no absolute part (docs/margins.md §5)
  // Covering: every corner within the spot of every h(p).
  const float cover = spot.chord - turn_chord;
  s.cover_chord2 = cover > 0.0f ? cover * cover : -1.0f;
  return s;
}

bool beyond_reach(const CapBound& cap, const vec3& h, const placement::SpotLimits& s) {
  // |n - h| >= |h - X| - |n - X| > reach for every n of the cap (docs/margins.md §6).
  const vec3 to_h = h - cap.axis;
  const float limit = (cap.radius + s.reach_chord) * (1.0f + margins::beyond_relative) + margins::beyond_absolute;
  return dot(to_h, to_h) > limit * limit;
}

Placement place_over_ball(const SphericalTriangle& t, const CapBound& cap, const HalfwayOverBall& hb,
                          const mesh::SpotShape& spot) {
  if (!(hb.ok && hb.turn < 1.0f)) return Placement::outside_crossing;
  const placement::SpotLimits s = widened_spot(spot, hb.turn);
  // The cheap test first: most triangles of a cluster the spot reaches are
  // far from the spot's edge.
  if (beyond_reach(cap, hb.h.n, s)) return Placement::outside;
  return place_one(t, hb.h, s);
}

bool cluster_may_reach(const vec3& axis, float cos_theta, float sin_theta, const HalfwayOverBall& hb,
                       const mesh::SpotShape& spot) {
  if (!(hb.ok && hb.turn <= margins::cluster_max_turn)) return true;
  // Every shading normal is within theta of the axis, every lit one within
  // rho of some h(p), and h(p) within asin(turn) of h: a lit point needs
  // angle(axis, h) <= theta + rho + asin(turn) =: g. Its cosine and sine:
  const float cos_sum = cos_theta * spot.cosine - sin_theta * spot.sine;  // theta + rho
  const float sin_sum = sin_theta * spot.cosine + cos_theta * spot.sine;
  const float turn = hb.turn;
  const float cos_turn = std::sqrt(1.0f - turn * turn);
  const float cos_g = cos_sum * cos_turn - sin_sum * turn;
  const float sin_g = sin_sum * cos_turn + cos_sum * turn;
  // g >= 180°: every direction is that close to the axis.
  if (!(sin_g > 0.0f)) return true;
  return !(dot(axis, hb.h.n) < cos_g - margins::cluster_cosine);
}

void mesh_cluster_masks(const mesh::Clusters& k, std::size_t first, std::size_t count, const mesh::Frame& f,
                        std::uint64_t* out) {
  for (std::size_t i = first; i < first + count; ++i) {
    const vec3 centre(k.px[i], k.py[i], k.pz[i]), axis(k.ax[i], k.ay[i], k.az[i]);
    const Sighting eye = sight(f.eye, centre, k.radius[i]);
    std::uint64_t bits = 0;
    for (std::size_t j = 0; j < f.lights; ++j)
      if (cluster_may_reach(axis, k.cos_theta[i], k.sin_theta[i],
                            halfway_over_ball(sight(f.light[j], centre, k.radius[i]), eye), f.spot[j]))
        bits |= std::uint64_t(1) << j;
    out[i - first] = bits;
  }
}

namespace {

// The stored corners are normalize()'s results, NaN where it failed.
Unit stored_unit(const float* x, const float* y, const float* z, std::size_t i) {
  const vec3 n(x[i], y[i], z[i]);
  return {n, finite(n)};
}

SphericalTriangle triangle_at(const mesh::Triangles& t, std::size_t i) {
  return analyse_units(stored_unit(t.ax, t.ay, t.az, i), stored_unit(t.bx, t.by, t.bz, i),
                       stored_unit(t.cx, t.cy, t.cz, i));
}

CapBound cap_at(const mesh::Triangles& t, std::size_t i) { return {{t.qx[i], t.qy[i], t.qz[i]}, t.cap[i]}; }

}  // namespace

void mesh_place(const mesh::Triangles& t, std::size_t first, std::size_t count, const mesh::Frame& f,
                std::uint8_t* out) {
  for (std::size_t i = first; i < first + count; ++i) {
    const vec3 centre(t.px[i], t.py[i], t.pz[i]);
    const HalfwayOverBall hb =
        halfway_over_ball(sight(f.light[0], centre, t.radius[i]), sight(f.eye, centre, t.radius[i]));
    out[i - first] = static_cast<std::uint8_t>(place_over_ball(triangle_at(t, i), cap_at(t, i), hb, f.spot[0]));
  }
}

void mesh_masks(const mesh::Triangles& t, std::size_t first, std::size_t count, const mesh::Frame& f,
                std::uint64_t lights, std::uint64_t* out) {
  for (std::size_t i = first; i < first + count; ++i) {
    const SphericalTriangle tri = triangle_at(t, i);
    const CapBound cap = cap_at(t, i);
    const vec3 centre(t.px[i], t.py[i], t.pz[i]);
    const Sighting eye = sight(f.eye, centre, t.radius[i]);
    std::uint64_t bits = 0;
    for (std::size_t j = 0; j < f.lights; ++j)
      if ((lights >> j & 1u) &&
          place_over_ball(tri, cap, halfway_over_ball(sight(f.light[j], centre, t.radius[i]), eye), f.spot[j]) !=
              Placement::outside)
        bits |= std::uint64_t(1) << j;
    out[i - first] = bits;
  }
}

}  // namespace glint::reference
