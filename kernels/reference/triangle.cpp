// analyse(): the shared first step of every method. Corners normalized, edge
// vectors and the great-circle normals formed from differences (so a 0.1°
// triangle keeps full relative precision), the orientation det(a,b,c), and
// whether that orientation is reliable at all.
#include "../margins.hpp"
#include "reference.hpp"

namespace glint::reference {

SphericalTriangle analyse(const vec3& na, const vec3& nb, const vec3& nc) {
  return analyse_units(normalize(na), normalize(nb), normalize(nc));
}

SphericalTriangle analyse_units(const Unit& ua, const Unit& ub, const Unit& uc) {
  SphericalTriangle t;
  t.a = ua.n;
  t.b = ub.n;
  t.c = uc.n;
  t.valid = ua.ok && ub.ok && uc.ok;

  t.ab = t.b - t.a;
  t.bc = t.c - t.b;
  t.ca = t.a - t.c;
  // det(a, b, h) = det(a, b - a, h) = (a x (b - a)) . h: the cross product of
  // a unit vector and a short difference is accurate to a few u of its own
  // size, where a x b would lose everything to cancellation.
  t.normal_ab = cross(t.a, t.ab);
  t.normal_bc = cross(t.b, t.bc);
  t.normal_ca = cross(t.c, t.ca);
  t.length_ab = std::sqrt(dot(t.ab, t.ab));
  t.length_bc = std::sqrt(dot(t.bc, t.bc));
  t.length_ca = std::sqrt(dot(t.ca, t.ca));

  // det(a,b,c) = (a x (b-a)) . (c-a), and c - a = -(a - c) exactly.
  t.det = -dot(t.normal_ab, t.ca);
  const float perimeter = (t.length_ab + t.length_bc) + t.length_ca;
  const float det_error = (perimeter + 3.0f * margins::exact_length_slack) * (2.0f * margins::exact_corner) +
                          (t.length_ab * t.length_ca) * margins::degenerate_area;
  // Written so that a NaN det (invalid input) also counts as degenerate.
  t.degenerate = !(std::fabs(t.det) > det_error);
  return t;
}

}  // namespace glint::reference
