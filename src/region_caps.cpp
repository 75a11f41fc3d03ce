// Proven filing caps of the normal index (src/region_caps.hpp). All in
// double from the kernels' own floats. Notation: h is the float unit vector
// the kernels use (reference::normalize: each component within 4.5u of the
// true direction, |h| = 1 +- 3.5u), dir(h) = h / |h| what the index's cell
// lookup sees, u = 2^-24.
//
// kernels/simd/filing.hpp repeats exact_region, projected_region,
// cap_through and enclosing lane by lane, operation by operation: a change
// here must be made there too (tests/conformance_filing.cpp compares the two
// bit for bit on every ISA). projected_region's rim_region it leaves to this
// code, and the lift checks of nearly parallel lines (the lanes it marks
// scalar_only).
#include "region_caps.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "kernels/prepared_layout.hpp"

namespace glint::detail {
namespace {

using glm::dvec2;
using glm::dvec3;

bool finite(double x) { return std::isfinite(x); }

// An upper bound of the arc 2 asin(chord / 2) of a chord in [0, 1.5]
// (beyond, the exact arc), without trigonometry. asin y = sum_k a_k
// y^(2k+1) with a_0 = 1, a_1 = 1/6, a_2 = 3/40 and a_k decreasing, so for
// 0 <= y < 1: asin y <= y + y^3/6 + (3/40) y^5 / (1 - y^2). At y = 0.64 (the
// 80° caps) that is 0.4% above asin, 3e-8 at 0.1 (11°), 3e-16 at 0.005; the double
// rounding here (a few 1e-16 relative) is far inside the caps' slack.
// docs/index.md §2.
double arc_bound(double chord) {
  const double y = chord / 2;
  if (!(y <= 0.75)) return 2 * std::asin(std::min(1.0, y));
  const double y2 = y * y;
  return 2 * (y + y * y2 * (1.0 / 6.0 + (3.0 / 40.0) * y2 / (1 - y2)));
}

// Rounding of the double arithmetic below (relative ~1e-16, amplified at
// most 1e9 by the conditioning limits) and of storing nothing else: 1e-6 rad
// is four orders above it and below a cell (~1.4° at R = 64) by four more.
Cap with_slack(Cap c) {
  c.radius = c.radius * (1 + filing::slack) + filing::slack;
  return c;
}

// The cap centred on normalize(sum of the points) through the farthest one.
// For unit points p with c.p >= m >= 0, every unit x = sum l_i p_i / |...|
// (l >= 0) has c.x >= m sum l_i / |sum l_i p_i| >= m: the cap holds the
// points' whole positive hull on the sphere. The farthest point is the one
// of longest chord |c - p| (c.p = 1 - |c - p|^2 / 2), and the radius is an
// upper bound of that chord's arc (arc_bound), with no acos. The callers'
// points are unit up to their double rounding; rather than normalizing
// each, the chord to p/|p| is bounded by |c - p| + ||p| - 1| and
// ||p| - 1| <= ||p|^2 - 1|.
std::optional<Cap> cap_through(const dvec3* p, int n) {
  dvec3 sum(0.0);
  for (int i = 0; i < n; ++i) sum += p[i];
  const double length = glm::length(sum);
  if (!(length > 0)) return std::nullopt;
  const dvec3 c = sum * (1 / length);
  double longest2 = 0.0, off_unit = 0.0;
  for (int i = 0; i < n; ++i) {
    const dvec3 d = c - p[i];
    longest2 = std::max(longest2, glm::dot(d, d));
    off_unit = std::max(off_unit, std::fabs(glm::dot(p[i], p[i]) - 1));
  }
  const double longest = std::sqrt(longest2) + off_unit;
  if (!(longest * longest <= filing::longest_chord2)) return std::nullopt;  // also NaN
  return with_slack({{c.x, c.y, c.z}, arc_bound(longest)});
}

// The accepted set of the exact test as a translated cone (below): the
// three edge planes pushed out by their rounding bounds delta_e, the cone's
// edge vectors w_e, its determinant and its apex x0. nullopt for non-finite
// planes or an ill-conditioned corner, which would make the double
// arithmetic too coarse for the 1e-6 slack (such triangles overflow).
struct PushedCone {
  dvec3 w[3];
  double delta[3];
  double det, sign;
  dvec3 x0;
};

std::optional<PushedCone> pushed_cone(const float normal[9], const float tolerance[3]) {
  PushedCone c;
  dvec3 n[3];
  for (int e = 0; e < 3; ++e) {
    n[e] = dvec3(normal[3 * e], normal[3 * e + 1], normal[3 * e + 2]);
    const double tau = tolerance[e];
    if (!finite(tau) || !finite(n[e].x) || !finite(n[e].y) || !finite(n[e].z)) return std::nullopt;
    c.delta[e] = tau * (1 + filing::tau_relative) +
                 filing::dot_rounding * (std::fabs(n[e].x) + std::fabs(n[e].y) + std::fabs(n[e].z));
  }
  c.w[0] = glm::cross(n[1], n[2]);
  c.w[1] = glm::cross(n[2], n[0]);
  c.w[2] = glm::cross(n[0], n[1]);
  c.det = glm::dot(n[0], c.w[0]);
  const double scale = glm::length(n[0]) * glm::length(n[1]) * glm::length(n[2]);
  if (!(scale > 0) || !(std::fabs(c.det) >= 1e-9 * scale)) return std::nullopt;
  c.sign = c.det > 0 ? 1.0 : -1.0;
  c.x0 = -(c.delta[0] * c.w[0] + c.delta[1] * c.w[1] + c.delta[2] * c.w[2]) / c.det;
  return c;
}

}  // namespace

// The kernel accepts when fl(n.h) >= -tau. The dot product's last rounding
// is relative to its result (near -tau), the others cost 2u sum |n_i h_i|,
// and dividing by |h| scales by at most 1 + 3.5u, so every accepted h has
//   n_e . dir(h) >= -delta_e,  delta_e = tau_e (1 + tau_relative) + dot_rounding |n_e|_1
// (src/region_caps.hpp, docs/index.md §2).
// That set is (x0 + K) on the sphere: K = {x : n_e.x >= 0} the simplicial
// cone spanned by w_e = n_f x n_g (cyclic, signed by det), and x0 the
// apex with n_e.x0 = -delta_e. Its corners p_e = x0 + t_e w_e/|w_e| (t_e > 0,
// |p_e| = 1) span it: write -x0 = sum eps_e w_e/|w_e| (eps_e = delta_e |w_e|
// / |det| >= 0); if S = sum eps_e / t_e < 1, -x0 is a non-negative mix of
// the p_e, and any unit x = x0 + sum mu_e w_e/|w_e| is sum (mu_e/t_e) p_e +
// (1 - W) x0 with W = sum mu_e/t_e >= 1 (else |x| < 1): a non-negative mix
// of the p_e. So the cap through the three corners holds every accepted h.
std::optional<Cap> exact_region(const float normal[9], const float tolerance[3]) {
  const auto cone = pushed_cone(normal, tolerance);
  if (!cone) return std::nullopt;
  const auto& [w, delta, det, sign, x0] = *cone;
  const double x0_2 = glm::dot(x0, x0);
  if (!(x0_2 < 0.81)) return std::nullopt;  // the argument needs |x0| < 1
  dvec3 corner[3];
  double s = 0;
  const double inverse_det = 1 / std::fabs(det);
  for (int e = 0; e < 3; ++e) {
    const double wl = glm::length(w[e]);
    const dvec3 unit = w[e] * (sign / wl);
    const double b = glm::dot(x0, unit);
    const double t = -b + std::sqrt(b * b - x0_2 + 1);
    corner[e] = x0 + t * unit;
    s += delta[e] * wl * inverse_det / t;
  }
  if (!(s < 0.9)) return std::nullopt;  // ... and S < 1
  return cap_through(corner, 3);
}

// The same set (x0 + K) on the sphere, bounded without assuming |x0| < 1.
// With a = the unit sum of the cone's edge directions u_e and m = min a.u_e
// > 0, every v = sum mu_e u_e in K has a.v >= m sum mu_e >= m |v|: K lies
// in the circular cone of half-angle theta = acos(m) around a. Write
// x0 = -s a + q (q perpendicular to a) and x = x0 + t a + r w (w
// perpendicular to a, 0 <= r <= t tan(theta)): on the unit sphere the
// a-component t - s is in [-1, 1], so t <= s + 1 and the distance of x from
// the axis line through the origin is at most P = |q| + (s + 1) tan(theta).
// Every accepted h is within asin(P) of a or of -a.
std::optional<CapPair> exact_region_pieces(const float normal[9], const float tolerance[3]) {
  const auto cone = pushed_cone(normal, tolerance);
  if (!cone) return std::nullopt;
  const auto& [w, delta, det, sign, x0] = *cone;
  dvec3 u[3], sum(0.0);
  for (int e = 0; e < 3; ++e) sum += u[e] = w[e] * (sign / glm::length(w[e]));
  if (!(glm::length(sum) > 0)) return std::nullopt;
  const dvec3 a = glm::normalize(sum);
  const double m = std::min({glm::dot(a, u[0]), glm::dot(a, u[1]), glm::dot(a, u[2])});
  if (!(m > 0.5)) return std::nullopt;  // theta < 60°
  const double tan_theta = std::sqrt(1 - m * m) / m;
  const double s = -glm::dot(x0, a);
  const double q = glm::length(x0 + s * a);
  const double p = q + (std::fabs(s) + 1) * tan_theta;
  if (!(p < 0.9)) return std::nullopt;
  const double radius = std::asin(p);
  return CapPair{with_slack({{a.x, a.y, a.z}, radius}), with_slack({{-a.x, -a.y, -a.z}, radius})};
}

// The kernel accepts when h is on the triangle's side of the projection
// plane and, for each line, f = fl(fl(primary - fl(k*secondary)) - b) is on
// the kept side. The last subtraction keeps the sign, the one before costs
// u |b|, the product u |k|, and dividing h by |h| scales primary -
// k*secondary (within those of b) by 1 +- 3.5u: every accepted h has its
// projection dir(h)' within delta = line_rounding (|k| + 4 |b|) of each kept
// side (docs/index.md §2).
// Those three pushed half-planes meet in a triangle Q (checked: each vertex
// strictly inside the third) that must lie inside the unit disc; the
// accepted directions are then lifts L(x') = (x', side*sqrt(1 - |x'|^2)) of
// points of Q. For a centre c on the triangle's side, c.L(x') is concave in
// x' (linear plus a non-negative multiple of sqrt(1 - |x'|^2)), so its
// minimum over Q is at a vertex: the cap through the three lifted vertices
// holds every accepted h.
namespace {

// x' = (x[axis + 1], x[axis + 2]) of the projection plane, lifted to the
// sphere with x[axis] = up.
dvec3 lift(const dvec2& p, int axis, double up) {
  double x[3];
  x[(axis + 1) % 3] = p.x;
  x[(axis + 2) % 3] = p.y;
  x[axis] = up;
  return dvec3(x[0], x[1], x[2]);
}

// How far the computed vertex q[l] (where lines l + 1 and l + 2 meet) may
// lie from the true one: the rounding of its two numerators and of the
// determinant, over the determinant, and of the division, four times over
// (the lines' c carry a rounding of their own). docs/index.md §2, "The
// lifts".
double vertex_error(const dvec2 g[3], const double c[3], const double g_length[3], const dvec2 q[3], int l) {
  constexpr double eps = 0x1p-53;
  const int i = (l + 1) % 3, j = (l + 2) % 3;
  const double det = std::fabs(g[i].x * g[j].y - g[i].y * g[j].x);
  const double q_length = glm::length(q[l]);
  return 4 * (2 * eps * (std::fabs(c[i]) * g_length[j] + std::fabs(c[j]) * g_length[i] + q_length * g_length[i] * g_length[j]) *
                  std::sqrt(2.0) / det +
              eps * q_length);
}

// A vertex inside the disc (|q|^2 = q2 <= 1) computed within `error`: its
// lift moves by the error across and along the axis by |sqrt(w*) - sqrt(w)|
// <= min(sqrt(t), t / sqrt(w)), w = 1 - |q|^2, t = 2 |q| e + e^2 >= |w* -
// w| (the rounding of w adds a few eps). Together they must stay within
// filing::lift_allowance, half of the caps' 1e-6 slack. A well-conditioned
// vertex is far inside that (e ~ 1e-15); at the rim it needs e below
// ~1.2e-13, which two nearly parallel lines may not give: no cap then.
bool lift_holds(double q2, double error) {
  constexpr double eps = 0x1p-53;
  const double w = 1 - q2, t = 2 * std::sqrt(q2) * error + error * error + 4 * eps;
  const double along_axis = w > 0 ? std::min(std::sqrt(t), t / std::sqrt(w)) : std::sqrt(t);
  return error + along_axis <= filing::lift_allowance;
}

// projected_region when the pushed triangle Q reaches past the unit circle:
// the accepted directions are the lifts of Q n D (D the closed unit disc),
// some of them on the hemisphere's rim. Over Q n D, x' -> c.L(x') is
// concave for a centre c on the triangle's side (as below), so its minimum
// is at an extreme point of Q n D: a vertex of Q inside D, a point where an
// edge of Q crosses the circle, or a point of an arc of the circle inside Q.
// The cap through the lifts of the first two kinds (the crossings lift to
// the rim) holds the third kind too when the rim point b = -c'/|c'|
// farthest from c lies outside Q: the cap meets the rim in one arc C (its
// radius is below pi/2), every arc of the circle inside Q has its two
// crossings in C, and one that left C would hold all the rest of the
// circle, b with it. docs/index.md §2, "The rim".
std::optional<Cap> rim_region(const dvec2 g[3], const double c[3], const double g_length[3], const dvec2 q[3],
                              int axis, double side) {
  double error[3];
  for (int l = 0; l < 3; ++l) {
    error[l] = vertex_error(g, c, g_length, q, l);
    if (!std::isfinite(error[l])) return std::nullopt;
  }
  dvec3 points[9];
  int n = 0;
  for (int l = 0; l < 3; ++l) {
    const double q2 = glm::dot(q[l], q[l]);
    if (q2 > 1) {
      // Computed outside, but the true vertex may be inside by its error
      // (two lines nearly tangent there, so their crossings may not stand in
      // for it): the rim point q/|q| is within e' = e + |q| - 1 of it, and
      // its lift within e' across and sqrt(2 e') along the axis.
      const double length = std::sqrt(q2);
      if (length - error[l] > 1) continue;
      if (!lift_holds(1.0, error[l] + (length - 1))) return std::nullopt;
      points[n++] = lift(q[l] / length, axis, 0.0);
      continue;
    }
    if (!lift_holds(q2, error[l])) return std::nullopt;
    points[n++] = lift(q[l], axis, side * std::sqrt(1 - q2));
  }
  // Edge l lies on line l, g.x' = c, between the vertices q[l + 1] and q[l
  // + 2]. With n its unit normal and r = c / |g| its distance from the
  // origin, it meets the circle at r n +- sqrt((1 - r)(1 + r)) n_perp: taken
  // from the line itself, the crossings err by about sqrt(eps) ~ 1.5e-8 at
  // tangency, however far away the vertices are (a quadratic in the edge's
  // parameter, from a vertex at 1e5, erred by sqrt(eps) |vertex|). A
  // crossing is kept when its place along the line is within 1e-9 of the
  // edge's, and a line that rounding leaves a hair short of the circle gives
  // its tangent point: points near the region only widen the cap.
  for (int l = 0; l < 3; ++l) {
    const dvec2 normal = g[l] / g_length[l], along(-normal.y, normal.x);
    const double r = c[l] / g_length[l], squared = (1 - r) * (1 + r);
    if (!(squared >= -1e-12)) continue;  // the line misses the circle (or NaN)
    const double half = std::sqrt(std::max(squared, 0.0));
    // (The edge's ends as far as their vertices' errors reach.)
    const int a = (l + 1) % 3, b = (l + 2) % 3;
    const double sa = glm::dot(q[a], along), sb = glm::dot(q[b], along);
    const double lo = std::min(sa - error[a], sb - error[b]) - 1e-9, hi = std::max(sa + error[a], sb + error[b]) + 1e-9;
    for (const double s : {-half, half}) {
      if (!(s >= lo && s <= hi)) continue;
      const dvec2 p = r * normal + s * along;
      const double length = glm::length(p);
      if (!(length > 0.5)) return std::nullopt;
      points[n++] = lift(p / length, axis, 0.0);
    }
  }
  if (n == 0) return std::nullopt;  // Q n D empty, or all of D: no use either way
  const std::optional<Cap> cap = cap_through(points, n);
  if (!cap) return std::nullopt;
  // b = -c'/|c'|, and a line that keeps it out of Q with room for the
  // rounding of b and of the lines' values (~1e-16).
  const dvec3 centre(cap->centre[0], cap->centre[1], cap->centre[2]);
  const dvec2 across(centre[(axis + 1) % 3], centre[(axis + 2) % 3]);
  const double across_length = glm::length(across);
  if (!(across_length > 1e-6)) return std::nullopt;
  const dvec2 farthest = -across / across_length;
  for (int l = 0; l < 3; ++l)
    if (glm::dot(g[l], farthest) - c[l] < -1e-12 * (g_length[l] + std::fabs(c[l]))) return cap;
  return std::nullopt;
}

}  // namespace

std::optional<Cap> projected_region(const float k[3], const float b[3], std::uint16_t flags, bool* scalar_only) {
  if (scalar_only) *scalar_only = false;
  if (flags & prepared::accept_all) return std::nullopt;
  const int axis = prepared::axis_of(flags);
  if (axis > 2) return std::nullopt;
  const double side = (flags & prepared::hemisphere_negative) ? -1.0 : 1.0;
  // Line l as g.x' >= c in the plane's (x, y) = (dir[axis+1], dir[axis+2]).
  // The stored k, b are folded by the kept side's sign sigma
  // (kernels/prepared_layout.hpp): the test is sigma*p - k'*s - b' >= 0.
  dvec2 g[3];
  double c[3];
  for (int l = 0; l < 3; ++l) {
    const double kl = k[l], bl = b[l];
    if (!finite(kl) || !finite(bl)) return std::nullopt;
    const double delta = filing::line_rounding * (std::fabs(kl) + 4 * std::fabs(bl));
    const bool steep = !(flags & prepared::line_not_steep(l));
    const double sigma = (flags & prepared::line_negative(l)) ? -1.0 : 1.0;
    // f = sigma*primary - k'*secondary - b', primary = y (x when steep).
    g[l] = steep ? dvec2(sigma, -kl) : dvec2(-kl, sigma);
    c[l] = bl - delta;
  }
  dvec2 q[3];
  const double g_length[3] = {glm::length(g[0]), glm::length(g[1]), glm::length(g[2])};
  bool past_rim = false, conditioned = true;
  for (int l = 0; l < 3; ++l) {
    const int i = (l + 1) % 3, j = (l + 2) % 3;  // q[l]: where lines i and j meet
    const double det = g[i].x * g[j].y - g[i].y * g[j].x;
    if (!(std::fabs(det) >= 1e-9 * g_length[i] * g_length[j])) return std::nullopt;
    conditioned = conditioned && std::fabs(det) >= 1e-4 * g_length[i] * g_length[j];
    const double inverse = 1 / det;
    q[l] = dvec2((c[i] * g[j].y - c[j] * g[i].y) * inverse, (g[i].x * c[j] - g[j].x * c[i]) * inverse);
    const double q2 = glm::dot(q[l], q[l]);
    const double inside = glm::dot(g[l], q[l]) - c[l];
    if (!(inside > 1e-12 * (g_length[l] * std::sqrt(q2) + std::fabs(c[l])))) return std::nullopt;
    past_rim = past_rim || !(q2 <= (1 - 1e-6) * (1 - 1e-6));
  }
  if (scalar_only) *scalar_only = past_rim || !conditioned;
  if (past_rim) return rim_region(g, c, g_length, q, axis, side);
  // (The SIMD filing leaves a lane to this code when two of its lines are
  // nearly parallel, relative determinant below 1e-4: above it, a vertex
  // inside the circle has |c| <= |g| (|q| + e) on both its lines (exactly,
  // for the exact vertex), so its error is below 4e-11 and lift_holds()
  // holds, 5.3e-8 <= 5e-7.)
  dvec3 lifted[3];
  for (int l = 0; l < 3; ++l) {
    const double q2 = glm::dot(q[l], q[l]);
    if (!lift_holds(q2, vertex_error(g, c, g_length, q, l))) return std::nullopt;
    lifted[l] = lift(q[l], axis, side * std::sqrt(1 - q2));
  }
  return cap_through(lifted, 3);
}

// The kernel accepts when fl(|h - axis|^2) <= limit2: then |h - axis| <=
// sqrt(limit2) (1 + 2.5u) (+ 2^-75 sqrt(3) for underflowed squares), and the
// chord between dir(h) and dir(axis) is at most |h - axis| / (1 - 3.5u): their
// lengths (3.5u each, axis is a normalize() result too) meet it at half its
// angle (docs/index.md §2).
std::optional<Cap> cone_region(const float axis[3], float limit2) {
  const dvec3 a(axis[0], axis[1], axis[2]);
  if (!finite(limit2) || !finite(a.x) || !finite(a.y) || !finite(a.z)) return std::nullopt;
  const double length = glm::length(a);
  if (!(length > 0.5)) return std::nullopt;
  const double chord = std::sqrt(double(limit2)) * (1 + filing::cone_relative) + filing::cone_absolute;
  if (!(chord < 1.28)) return std::nullopt;  // ~80°
  const dvec3 c = a / length;
  return with_slack({{c.x, c.y, c.z}, arc_bound(chord)});
}

Cap enclosing(const Cap& a, const Cap& b) {
  const dvec3 ca(a.centre[0], a.centre[1], a.centre[2]), cb(b.centre[0], b.centre[1], b.centre[2]);
  const double between = arc_bound(glm::length(ca - cb));  // an upper bound of their angle
  return with_slack({{ca.x, ca.y, ca.z}, std::max(a.radius, between + b.radius)});
}

}  // namespace glint::detail
