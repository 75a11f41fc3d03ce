// glint::Mesh's tests, one triangle (or cluster) and one light at a time, as
// derived in docs/mesh.md: the scalar path and the oracle every SIMD path is
// checked against, byte for byte.
#pragma once

#include <cstdint>

#include "../mesh_layout.hpp"
#include "reference.hpp"

namespace glint::reference {

// A light or the eye seen from the centre c of a ball of radius r: the unit
// direction towards it, and the sine of the half-angle under which the ball
// appears from it, r / |source - c| (0 for a direction: from infinity a ball
// is a point). docs/mesh.md §3.
struct Sighting {
  Unit direction;
  float sine;  // > 1 (or NaN): the source is inside the ball
};
Sighting sight(const mesh::Source&, const vec3& centre, float radius);

// A unit vector that turns by at most asin(sine) (<= 90°) moves by a chord of
// at most sine * (1 + sine^2 / 2); +inf when sine > 1 or NaN (no bound).
float chord_of_turn(float sine);

// h at a ball's centre, normalize(l + v), and `turn`: the sine of the largest
// angle between h(p) and h for p in the ball, rounding included (docs/mesh.md §3,
// docs/margins.md §6). The bound exists only when ok and turn < 1.
struct HalfwayOverBall {
  Unit h;
  float turn;
  bool ok;  // both directions and h defined
};
HalfwayOverBall halfway_over_ball(const Sighting& light, const Sighting& eye);

// The placement limits of a spot widened by a turn (turn < 1): every normal
// within the spot of some h(p) is within the widened spot of h.
placement::SpotLimits widened_spot(const mesh::SpotShape&, float turn);

// A triangle's cone cap (cone_cap()): every normal of its spherical triangle
// is within `radius` (sqrt of the cap's limit2; +inf: bounds nothing) of axis.
struct CapBound {
  vec3 axis;
  float radius;
};
// No normal of the cap within the widened spot's chord reach of h.
bool beyond_reach(const CapBound&, const vec3& h, const placement::SpotLimits&);

// The class of a triangle whose points all lie in the ball: `outside`
// when its cone cap is beyond the widened spot's reach, else place_one()
// about h with the widened spot; `outside_crossing` (keep the specular
// term) when the turn is unbounded.
Placement place_over_ball(const SphericalTriangle&, const CapBound&, const HalfwayOverBall&, const mesh::SpotShape&);

// false only when no normal within the cone (axis, theta) is within the
// spot of h(p) for any p of the ball (docs/mesh.md §5).
bool cluster_may_reach(const vec3& axis, float cos_theta, float sin_theta, const HalfwayOverBall&,
                       const mesh::SpotShape&);

// Batch entry points of the scalar path. `first` and `count` are multiples of
// mesh::block; out receives `count` entries.
void mesh_cluster_masks(const mesh::Clusters&, std::size_t first, std::size_t count, const mesh::Frame&,
                        std::uint64_t* out);
// Light 0 of the frame, one Placement code per triangle.
void mesh_place(const mesh::Triangles&, std::size_t first, std::size_t count, const mesh::Frame&,
                std::uint8_t* out);
// Bit j for each light j in `lights` (a mask), 0 for the others.
void mesh_masks(const mesh::Triangles&, std::size_t first, std::size_t count, const mesh::Frame&,
                std::uint64_t lights, std::uint64_t* out);

}  // namespace glint::reference
