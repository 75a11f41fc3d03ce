// docs/method.md §5.2 `exact`: h is in the spherical triangle iff it is on the inner
// side of all three edge great circles, s*det(a,b,h) >= 0 and its two cyclic
// shifts, with s the orientation sign det(a,b,c). Each product is allowed to
// fall short of 0 by tau, its rounding bound for any h inside the triangle
// (docs/margins.md §2), so no inside h is rejected and nothing farther than tau
// is accepted.
#include "../margins.hpp"
#include "reference.hpp"

namespace glint::reference {
namespace {

// An upper bound of |h - corner| for any h inside the triangle, given the two
// chords from that corner: while both are under 90° the cap around the corner
// through the farther one is convex and holds the whole triangle.
float reach_from_corner(float chord1, float chord2) {
  const float farther = larger(chord1, chord2);
  return farther < margins::convex_cap_chord ? farther : 2.0f;
}

// tau of the edge from corner `from` to `to` (docs/margins.md §2): the
// near form for an edge whose corners see the whole triangle within 90°
// (the corners' rounding is then paid by h's own distance from the edge), the
// far form (every distance bounded by the reaches) when that is smaller or
// the near form does not hold.
float edge_tolerance(float reach_from, float reach_to, float chord) {
  const float widened = chord + margins::exact_length_slack;
  const float far = (((reach_from + reach_to) + widened) + 2.0f * margins::exact_length_slack) * margins::exact_corner +
                    widened * margins::exact_edge;
  const float reach = larger(reach_from, reach_to);
  if (!(reach < margins::convex_cap_chord)) return far;
  const float g = 1.0f / (1.0f - 0.5f * (reach * reach));
  const float near = ((1.0f + g) * margins::exact_corner + margins::exact_edge) * widened;
  return smaller(near, far);
}

}  // namespace

EdgePlanes exact_planes(const SphericalTriangle& t) {
  // A hostile triangle gets planes every h passes: 0 >= -inf.
  if (!t.valid) return {{vec3(0.0f), vec3(0.0f), vec3(0.0f)}, {INFINITY, INFINITY, INFINITY}};
  const bool positive = t.det > 0.0f;
  EdgePlanes e;
  e.normal[0] = positive ? t.normal_ab : -t.normal_ab;
  e.normal[1] = positive ? t.normal_bc : -t.normal_bc;
  e.normal[2] = positive ? t.normal_ca : -t.normal_ca;

  const float reach_a = reach_from_corner(t.length_ab, t.length_ca);
  const float reach_b = reach_from_corner(t.length_ab, t.length_bc);
  const float reach_c = reach_from_corner(t.length_bc, t.length_ca);
  e.tolerance[0] = edge_tolerance(reach_a, reach_b, t.length_ab);
  e.tolerance[1] = edge_tolerance(reach_b, reach_c, t.length_bc);
  e.tolerance[2] = edge_tolerance(reach_c, reach_a, t.length_ca);
  return e;
}

bool exact_test(const EdgePlanes& e, const vec3& h) {
  return dot(e.normal[0], h) >= -e.tolerance[0] && dot(e.normal[1], h) >= -e.tolerance[1] &&
         dot(e.normal[2], h) >= -e.tolerance[2];
}

bool exact_accepts(const SphericalTriangle& t, const vec3& h) { return exact_test(exact_planes(t), h); }

}  // namespace glint::reference
