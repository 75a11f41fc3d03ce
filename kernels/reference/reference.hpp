// The scalar reference: one triangle at a time, in float, exactly as the SIMD
// kernels compute it. It is glint's `scalar` path and the oracle that every
// SIMD path is tested against, byte for byte.
#pragma once

#include <cstdint>

#include "../placement_limits.hpp"
#include "../prepared_layout.hpp"
#include "formulas.hpp"
#include "geometry.hpp"
#include "glint/glint.hpp"

namespace glint::reference {

// What every method needs to know about a triangle's normals.
struct SphericalTriangle {
  vec3 a, b, c;                  // unit corners Na, Nb, Nc
  vec3 ab, bc, ca;               // edge vectors b-a, c-b, a-c
  vec3 normal_ab, normal_bc, normal_ca;  // a x (b-a), b x (c-b), c x (a-c): plane normals of the
                                         // edge great circles, accurate for nearly parallel corners
  float length_ab, length_bc, length_ca;  // chord lengths |b-a|, |c-b|, |a-c|
  float det;                     // det(a, b, c) = (a x (b-a)) . (c-a)
  bool valid;                    // all three inputs finite and non-zero
  bool degenerate;               // |det| within its rounding bound: no reliable orientation
};

SphericalTriangle analyse(const vec3& na, const vec3& nb, const vec3& nc);
// The same from corners already normalized (normalize()'s results, as
// glint::Mesh stores them): analyse(a, b, c) == analyse_units(normalize(a), ...).
SphericalTriangle analyse_units(const Unit& a, const Unit& b, const Unit& c);

// docs/method.md §5.3 `cone`: the cap around normalize(a+b+c) through the farthest
// corner, as |h - axis|^2 <= limit2 (the prepared form: 4 floats).
struct ConeCap {
  vec3 axis;
  float limit2;  // +inf when the cap bounds nothing (then axis = 0)
};
ConeCap cone_cap(const SphericalTriangle&);
bool cone_test(const ConeCap&, const vec3& h);
bool cone_accepts(const SphericalTriangle&, const vec3& h);

// docs/method.md §5.2 `exact` (t must not be degenerate): s*det(.,.,h) >= -tau on
// all three edges, as dot(normal[i], h) >= -tolerance[i] with the normals
// oriented inward (the prepared form: 12 floats).
struct EdgePlanes {
  vec3 normal[3];      // ab, bc, ca
  float tolerance[3];  // +inf (normals 0) for a hostile triangle
};
EdgePlanes exact_planes(const SphericalTriangle&);
bool exact_test(const EdgePlanes&, const vec3& h);
bool exact_accepts(const SphericalTriangle&, const vec3& h);

// The projection plane of a triangle: `axis` is the coordinate dropped
// (0 = x, 1 = y, 2 = z); a point projects to its two other coordinates in
// cyclic order (axis+1)%3, (axis+2)%3. `positive`: the triangle lies on the
// side where that coordinate is >= 0 (sign of (a+b+c)[axis]).
struct Projection {
  int axis;
  bool positive;
};
Projection dominant_projection(const SphericalTriangle&);
inline Projection xoy_projection(const SphericalTriangle& t) {
  return {2, (t.a.z + t.b.z) + t.c.z >= 0.0f};
}
vec2 project(const vec3& v, int axis);
float along_axis(const vec3& v, int axis);
// The hemisphere check: h on the triangle's side of the projection plane.
bool same_hemisphere(const Projection&, const vec3& h);

// Three lines bounding the projected triangle: [0] parallel to chord a'b'
// (the paper's line c), [1] to b'c' (line a), [2] to c'a' (line b), each
// with the side that keeps the opposite vertex.
struct BoundingLines {
  Line line[3];
  bool keep_positive[3];
};
// The paper's construction: each line through the projected arc bisector.
BoundingLines paper_lines(const SphericalTriangle&, const Projection&);
// safe: each line pushed out to contain the projected spherical triangle.
BoundingLines safe_lines(const SphericalTriangle&, const Projection&);
// safe decides in projection only when every corner is well inside the
// projection's hemisphere (margins::safe_min_axis).
bool safe_decidable(const SphericalTriangle&, const Projection&);
bool inside_lines(const BoundingLines&, const vec2& h_projected);

// What the projection methods build their lines from, exposed for drawing
// and inspection (the `glint figure` command); computing it changes nothing.
// In BoundingLines' edge order (a'b', b'c', c'a'):
struct ProjectedConstruction {
  vec2 corner[3];    // a', b', c'
  vec2 bisector[3];  // M_ab, M_bc, M_ca: projected arc bisectors, formula (3) (paper's and safe's)
  vec2 hull[9];      // safe's nine points: the corners, then M -/+ half chord per edge
  float safe_margin; // the rounding margin safe_lines() adds beyond the nine points
};
ProjectedConstruction projected_construction(const SphericalTriangle&, const Projection&);

// 1 when the highlight centre may be on the triangle, 0 when it cannot.
// h is normalized first; the overload taking a Unit uses it as given (the
// uniform-h entry points normalize h once per call).
std::uint8_t detect_one(Method, const vec3& na, const vec3& nb, const vec3& nc, const vec3& h);
std::uint8_t detect_one(Method, const vec3& na, const vec3& nb, const vec3& nc, const Unit& h);

// Batch entry points of the scalar path (arguments already validated).
void detect(Method, const TriangleNormalsView&, const Unit& h, std::uint8_t* out);
void detect(Method, const TriangleNormalsView&, const VectorsView& h, std::uint8_t* out);

// Spot placement (kernels/reference/placement.cpp).
Placement place_one(const SphericalTriangle&, const Unit& h, const placement::SpotLimits&);
void place(const TriangleNormalsView&, const Unit& h, const placement::SpotLimits&, Placement* out);
void place(const TriangleNormalsView&, const VectorsView& h, const placement::SpotLimits&, Placement* out);

// Prepared mode of the scalar path (kernels/reference/prepared.cpp).
void prepare_projected(Method, const TriangleNormalsView&, const prepared::ProjectedLines&, std::uint8_t* route);
void prepare_exact(const TriangleNormalsView&, const prepared::ExactPlanes&, std::uint8_t* route);
void prepare_cone(const TriangleNormalsView&, const prepared::ConeCaps&);
void projected_uniform(const prepared::ProjectedLines&, std::size_t, const float unit_h[3], std::uint8_t*);
void projected_varying(const prepared::ProjectedLines&, std::size_t, const VectorsView&, std::uint8_t*);
void exact_uniform(const prepared::ExactPlanes&, std::size_t, const float unit_h[3], std::uint8_t*);
void exact_varying(const prepared::ExactPlanes&, std::size_t, const VectorsView&, std::uint8_t*);
void cone_uniform(const prepared::ConeCaps&, std::size_t, const float unit_h[3], std::uint8_t*);
void cone_varying(const prepared::ConeCaps&, std::size_t, const VectorsView&, std::uint8_t*);
// The uniform frames' bytes packed, bit i % 64 of words[i / 64] for triangle
// i, bits past n zero (the index's scans read them as bits).
void projected_uniform_bits(const prepared::ProjectedLines&, std::size_t, const float unit_h[3], std::uint64_t*);
void exact_uniform_bits(const prepared::ExactPlanes&, std::size_t, const float unit_h[3], std::uint64_t*);
void cone_uniform_bits(const prepared::ConeCaps&, std::size_t, const float unit_h[3], std::uint64_t*);
// The accepting triangles of a frame's bytes: first + i for every i < n with
// bytes[i] != 0, ascending, into out (room for n); returns how many.
std::size_t nonzero_indices(const std::uint8_t* bytes, std::size_t n, std::uint32_t first, std::uint32_t* out);
void chord_tests(const float* x, const float* y, const float* z, const float* limit2, std::size_t n,
                 const float h[3], std::uint64_t* bits);

}  // namespace glint::reference
