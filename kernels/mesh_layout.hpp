// The data glint::Mesh's kernels read (docs/mesh.md §2), shared by the scalar
// reference, the SIMD kernels and src/mesh*.cpp. Everything per triangle or
// per cluster is SoA, each array padded so that a cluster's triangles (and
// the clusters themselves) come in whole blocks of `block` lanes: no kernel
// ever loads a partial block, and the padding lanes are computed and thrown
// away.
#pragma once

#include <cstddef>
#include <cstdint>

namespace glint::mesh {

// Lanes per padded block: the widest ISA's (AVX-512, 16 floats), so the layout
// is the same for every ISA.
inline constexpr std::size_t block = 16;
// Triangles per cluster at most (meshopt_buildMeshlets' max_triangles): four
// AVX-512 blocks, small enough that a cone stays narrow on a curved surface.
inline constexpr std::size_t max_cluster_triangles = 64;
inline constexpr std::size_t max_lights = 64;

// A light or the eye, as in homogeneous coordinates: w = 1 a point at xyz,
// w = 0 a direction towards it. Anything else is hostile.
struct Source {
  float x, y, z, w;
};

// A light's spot (angular radius rho) as the kernels use it: the chord
// 2 sin(rho/2), sin(rho) and cos(rho), each rounded up from double.
struct SpotShape {
  float chord, sine, cosine;
};

// Everything of one call that is not per triangle.
struct Frame {
  Source eye;
  std::size_t lights;  // <= max_lights
  Source light[max_lights];
  SpotShape spot[max_lights];
};

// Per triangle, in cluster order with each cluster padded to whole blocks:
// the vertex normals as normalize() (kernels/reference/geometry.hpp) makes
// them, NaN where it fails (so analyse_units() gives what analyse() gives on
// the caller's normals), the centroid `p` and `radius`, an upper bound of the
// distance from p to each corner (so the ball holds the triangle), and the
// triangle's cone cap as cone_cap() computes it from those corners (axis
// qx qy qz, and `cap` = sqrt of its limit2: +inf when it bounds nothing).
// Padding lanes have zero normals (hostile: thrown away).
struct Triangles {
  const float *ax, *ay, *az, *bx, *by, *bz, *cx, *cy, *cz;
  const float *px, *py, *pz, *radius;
  const float *qx, *qy, *qz, *cap;
};

// Per cluster, padded to whole blocks: a ball (centre, radius) holding every
// point of its triangles, and a cone (unit axis, cos and sin of its half-angle
// theta) holding the exact direction of every vertex normal of the cluster.
// A cluster whose normals no cone under 90° holds has cos = -1, sin = 0 (theta
// = 180°: never decided at this level); padding clusters too.
struct Clusters {
  const float *px, *py, *pz, *radius;
  const float *ax, *ay, *az, *cos_theta, *sin_theta;
};

}  // namespace glint::mesh
