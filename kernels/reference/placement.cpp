// Spot placement (docs/method.md §6), one triangle at a time. The spot is the cap
// of directions within rho of h. Distances are compared as chords and sines
// (no acos/asin: the limits come precomputed), and every comparison that
// could turn a lit triangle into `outside` is widened by its rounding bound.
#include "../margins.hpp"
#include "../placement_limits.hpp"
#include "reference.hpp"

namespace glint::reference {
namespace {

// Does the spot reach the arc from p to q? Its nearest point is a corner
// (the caller tests those) or the foot of h on the arc's great circle.
// d_p, d_q: chords |h - p|, |h - q|; normal: p x (q - p), length: |q - p|.
bool reaches_arc_interior(const vec3& p, const vec3& q, const vec3& normal, float length, float d_p,
                          float d_q, const vec3& h, const placement::SpotLimits& s) {
  // The foot of h on the arc's great circle, when it falls between p
  // and q: (p x h) . n >= 0 and (h x q) . n >= 0, erring towards "between".
  const float normal_length = std::sqrt(dot(normal, normal));
  const bool between = dot(cross(p, h), normal) >= -(margins::spot_between * (normal_length + d_p)) &&
                       dot(cross(h, q), normal) >= -(margins::spot_between * (normal_length + d_q));
  // A point of the arc is within |q - p| of a corner: a reach needs a corner
  // within rho + |q - p| (this keeps tiny edges, whose great circle is
  // ill-determined, from reaching everything).
  const bool near = smaller(d_p, d_q) <= (s.reach_chord + length) + margins::spot_absolute;
  // distance to the great circle <= rho  <=>  |det(p,q,h)| <= sin(rho) |p x q|.
  // The error of |normal| (from the corners' rounding) scales the sine side.
  const float tolerance = ((d_p + d_q) + length) * margins::spot_corner + length * margins::spot_edge +
                          s.reach_sine * (margins::spot_normal + length * margins::spot_normal_per_length);
  return between && near && std::fabs(dot(normal, h)) <= s.reach_sine * normal_length + tolerance;
}

}  // namespace

Placement place_one(const SphericalTriangle& t, const Unit& h, const placement::SpotLimits& s) {
  // Hostile input: a class that keeps the specular term.
  if (!t.valid || !h.ok) return Placement::outside_crossing;
  const vec3 to_a = h.n - t.a, to_b = h.n - t.b, to_c = h.n - t.c;
  const float a2 = dot(to_a, to_a), b2 = dot(to_b, to_b), c2 = dot(to_c, to_c);
  if (a2 <= s.cover_chord2 && b2 <= s.cover_chord2 && c2 <= s.cover_chord2) return Placement::covering;
  // "h in the triangle" is detect(exact)'s answer, the cone rule for a
  // degenerate triangle included.
  const bool inside = t.degenerate ? cone_accepts(t, h.n) : exact_accepts(t, h.n);
  const float da = std::sqrt(a2), db = std::sqrt(b2), dc = std::sqrt(c2);
  const bool crossing = a2 <= s.reach_chord2 || b2 <= s.reach_chord2 || c2 <= s.reach_chord2 ||
                        reaches_arc_interior(t.a, t.b, t.normal_ab, t.length_ab, da, db, h.n, s) ||
                        reaches_arc_interior(t.b, t.c, t.normal_bc, t.length_bc, db, dc, h.n, s) ||
                        reaches_arc_interior(t.c, t.a, t.normal_ca, t.length_ca, dc, da, h.n, s);
  if (inside) return crossing ? Placement::inside_crossing : Placement::inside;
  return crossing ? Placement::outside_crossing : Placement::outside;
}

void place(const TriangleNormalsView& v, const Unit& h, const placement::SpotLimits& s, Placement* out) {
  for (std::size_t i = 0; i < v.count; ++i)
    out[i] = place_one(analyse({v.ax[i], v.ay[i], v.az[i]}, {v.bx[i], v.by[i], v.bz[i]}, {v.cx[i], v.cy[i], v.cz[i]}),
                       h, s);
}

void place(const TriangleNormalsView& v, const VectorsView& h, const placement::SpotLimits& s, Placement* out) {
  for (std::size_t i = 0; i < v.count; ++i)
    out[i] = place_one(analyse({v.ax[i], v.ay[i], v.az[i]}, {v.bx[i], v.by[i], v.bz[i]}, {v.cx[i], v.cy[i], v.cz[i]}),
                       normalize({h.x[i], h.y[i], h.z[i]}), s);
}

}  // namespace glint::reference
