// Float vector helpers of the scalar reference. Every operation is spelled
// out in the order the SIMD kernels (kernels/simd/) use, because the two must
// agree bit for bit; GLM supplies the vector type and component-wise
// arithmetic, whose per-component results do not depend on evaluation order.
#pragma once

#include <cfloat>
#include <cmath>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace glint::reference {

using glm::vec2;
using glm::vec3;

// (x*x' + y*y') + z*z', left to right.
inline float dot(const vec3& a, const vec3& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }

inline vec3 cross(const vec3& a, const vec3& b) {
  return vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

// min/max as the kernels compute them (select on a strict comparison), so a
// tie or a signed zero resolves the same way on every path.
inline float larger(float a, float b) { return a > b ? a : b; }
inline float smaller(float a, float b) { return a < b ? a : b; }

inline bool finite(float x) { return std::fabs(x) <= FLT_MAX; }  // false for NaN and ±Inf
inline bool finite(const vec3& v) { return finite(v.x) && finite(v.y) && finite(v.z); }

struct Unit {
  vec3 n;       // the unit vector (meaningless when !ok)
  bool ok;      // the input was finite and not zero
};

// v / |v|, computed as (v / m) / |v / m| with m the largest |component|: the
// pre-scale keeps the squared length in [1, 3], so vectors from denormals to
// FLT_MAX normalize without overflow or harmful underflow. Error: at most 4.5u per
// component of the result (margins.hpp).
inline Unit normalize(const vec3& v) {
  const float m = larger(larger(std::fabs(v.x), std::fabs(v.y)), std::fabs(v.z));
  const vec3 s = v / m;
  const float length = std::sqrt(dot(s, s));
  return {s / length, finite(v) && m > 0.0f};
}

}  // namespace glint::reference
