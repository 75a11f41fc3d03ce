// docs/method.md §5.3 `cone`: the normal cone a cluster-culling renderer would use.
// Its cap is tested in chord form, |h - axis| <= max |corner - axis|, which
// equals the cosine form in exact arithmetic and keeps its precision for tiny
// triangles, where 1 - cos(half-angle) is below float's resolution near 1.
#include "../margins.hpp"
#include "reference.hpp"

namespace glint::reference {

ConeCap cone_cap(const SphericalTriangle& t) {
  const Unit axis = normalize((t.a + t.b) + t.c);
  const vec3 to_a = t.a - axis.n, to_b = t.b - axis.n, to_c = t.c - axis.n;
  const float farthest2 = larger(larger(dot(to_a, to_a), dot(to_b, to_b)), dot(to_c, to_c));
  const float farthest = std::sqrt(farthest2);
  const float limit = (farthest + farthest * margins::cone_relative) + margins::cone_absolute;
  const float limit2 = limit * limit;
  // A cap of half-angle 90° or more is not convex: it bounds nothing, and
  // neither does the cap of a hostile triangle. Such a cap becomes "any h
  // within +inf of the origin", which every finite unit h passes.
  const bool bounds_nothing = !t.valid || !axis.ok || limit2 >= margins::cone_hemisphere;
  if (bounds_nothing) return {vec3(0.0f), INFINITY};
  return {axis.n, limit2};
}

bool cone_test(const ConeCap& cap, const vec3& h) {
  const vec3 to_h = h - cap.axis;
  return dot(to_h, to_h) <= cap.limit2;
}

bool cone_accepts(const SphericalTriangle& t, const vec3& h) { return cone_test(cone_cap(t), h); }

}  // namespace glint::reference
