// Rounding margins shared by the scalar reference and every SIMD kernel.
//
// u = 2^-24 is float's unit roundoff. Each constant below is an error bound
// derived in docs/margins.md, multiplied by a safety factor of at least 1.5.
// They are what lets `safe`, `exact` and `cone` promise "never rejects an H
// that truly lies in the spherical triangle of the float inputs".
//
// The bounds are all of the form (a few u) x (a length of the triangle), or
// (a few u) absolute where the quantity is a coordinate of a unit vector; none
// is an absolute epsilon on a determinant, which would dilate small triangles
// (a 0.1° triangle has det(Na,Nb,Nc) ~ 1e-6).
#pragma once

namespace glint::margins {

inline constexpr float u = 0x1p-24f;

// Normalizing a vector (pre-scale by the largest |component|, then divide by
// the length) moves it by at most 4.5u; we use delta = 5u below
// (docs/margins.md §1).

// exact: |computed s*det(A,B,H) - true s*det(A,B,H)| <=
//   exact_corner * (bound|H-A| + bound|H-B| + |B-A|) + exact_edge * |B-A|
// for every H inside the triangle. exact_corner covers the normalization of
// A, B and H (delta each, first order), exact_edge the cross and dot products
// (docs/margins.md §2).
inline constexpr float exact_corner = 7.5f * u;
inline constexpr float exact_edge = 12.0f * u;
// det(A,B,C) itself, for the orientation sign and the degeneracy test:
//   exact_corner * (|AB| + |BC| + |CA|) + degenerate_area * |AB| * |CA|.
inline constexpr float degenerate_area = 14.0f * u;
// A chord shorter than this is < 90° (chord sqrt 2), with room for rounding:
// below it, the farthest point of the triangle from a corner is a corner.
inline constexpr float convex_cap_chord = 1.4f;

// cone: accept iff |H - X|^2 <= lim^2, lim = dmax * (1 + cone_relative) + cone_absolute,
// X = normalize(Na+Nb+Nc), dmax = max |Ni - X|. lim^2 >= cone_hemisphere means
// the cap is no longer convex (half-angle ~90°): accept everything
// (docs/margins.md §3).
inline constexpr float cone_relative = 16.0f * u;
inline constexpr float cone_absolute = 16.0f * u;
inline constexpr float cone_hemisphere = 1.99f;

// safe: a triangle is decided in projection only if all three normals have
// a component of at least safe_min_axis on the projection axis's side
// (within ~75.5° of the axis); the others get the exact test (docs/safe.md §6).
inline constexpr float safe_min_axis = 0.25f;
// safe: each line's intercept is pushed out by
//   mu = safe_absolute + safe_per_bisector / min(|A+B|, |B+C|, |C+A|)
// in projected coordinates (the bisector normalize(A+B) loses accuracy as
// |A+B| shrinks; everything else is at the unit-vector floor; docs/margins.md §4).
inline constexpr float safe_absolute = 54.0f * u;
inline constexpr float safe_per_bisector = 43.0f * u;

}  // namespace glint::margins

namespace glint::margins {

// place(): the spot is the cap of angular radius rho around h. A corner or
// edge counts as reached by the spot when it is within rho plus rounding, so
// "outside" (no point of the spot on the triangle) is never claimed wrongly.
// Chord and sine limits are widened by spot_relative and spot_absolute;
// the great-circle distance test gets exact's tolerance with the actual
// distances |h - corner| plus sin(rho) * (spot_normal + spot_normal_per_length
// * |edge|) for the error of |edge normal| (~2 delta absolute: the corners'
// rounding turns a short chord's direction by up to 2 delta / |edge|);
// the "foot between the corners" test, (p x h).n >= 0, errs towards
// "between" by spot_between * (|n| + |h - p|): the plain cross product's
// rounding times |n|, plus the error of n times |p x h| <= |h - p|
// (docs/margins.md §5).
inline constexpr float spot_relative = 16.0f * u;
inline constexpr float spot_absolute = 16.0f * u;
inline constexpr float spot_normal = 16.0f * u;
inline constexpr float spot_normal_per_length = 10.0f * u;
inline constexpr float spot_between = 24.0f * u;

}  // namespace glint::margins
