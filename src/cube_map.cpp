// Cell lookup and the cells a cap may meet (src/cube_map.hpp).
#include "cube_map.hpp"

#include <algorithm>
#include <cmath>

namespace glint::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kQuarter = kPi / 4;

// alpha -> cell step, clamped: an angle a hair outside the face (rounding at
// a seam) still lands on the face's border cell.
std::uint32_t step_of(double angle, std::uint32_t r) {
  const double t = std::floor((angle + kQuarter) * (double(r) / (kPi / 2)));
  return t <= 0.0 ? 0u : t >= double(r - 1) ? r - 1 : std::uint32_t(t);
}

struct Range {
  double lo, hi;
  bool empty;
};

// The range of atan2(x_s, x_w) over the points x of the cap, as seen on one
// face (s = the face's u or v coordinate, w = its axis coordinate times the
// face's sign), intersected with the face's [-pi/4, pi/4].
//
// The directions with atan2(x_s, x_w) = phi form a half great circle through
// the poles +-e_t of the third axis. Unless the cap holds a pole, phi is
// continuous on it and its extremes are the two half circles tangent to the
// cap: with c the cap's centre, r = |(c_s, c_w)| = sin(angle(c, e_t)), they
// are at phi_c +- asin(sin(radius) / r), phi_c = atan2(c_s, c_w). When the
// cap holds a pole (sin(radius) >= r) every phi occurs.
Range face_range(double cs, double cw, double radius) {
  // A cap of a hemisphere or more can reach every angle of the face (the
  // asin below would fold its range back to less than a half-turn around the
  // centre and drop the far side: a query_spot with a spot of ~90° then
  // missed a lit triangle). Within 1e-6 of a hemisphere too, where asin's
  // slope would magnify the rounding of r past the 1e-9 pad of boxes().
  if (radius >= kPi / 2 - 1e-6) return {-kQuarter, kQuarter, false};
  const double r = std::hypot(cs, cw);
  const double sin_radius = std::sin(radius);
  if (sin_radius >= r) return {-kQuarter, kQuarter, false};
  const double centre = std::atan2(cs, cw);
  const double half = std::asin(sin_radius / r);  // < pi/2
  // The interval [centre - half, centre + half] lives on a circle: try it at
  // its three 2*pi shifts that can meet [-pi/4, pi/4]; only one can (it is
  // shorter than pi and the face range is pi/2 wide).
  for (int k = -1; k <= 1; ++k) {
    const double lo = centre - half + 2 * kPi * k, hi = centre + half + 2 * kPi * k;
    if (hi >= -kQuarter - 1e-12 && lo <= kQuarter + 1e-12)
      return {std::max(lo, -kQuarter), std::min(hi, kQuarter), false};
  }
  return {0, 0, true};
}

}  // namespace

CubeMap::CubeMap(std::uint32_t resolution)
    : r_(resolution), border_tangent_(std::size_t(resolution) + 1), first_step_(2 * std::size_t(resolution)) {
  for (std::uint32_t i = 0; i <= r_; ++i) border_tangent_[i] = std::tan(-kQuarter + double(i) * (kPi / 2) / double(r_));
  border_tangent_[0] = -1.0;
  border_tangent_[r_] = 1.0;
  for (std::uint32_t b = 0, i = 0; b < 2 * r_; ++b) {
    const double t = -1.0 + double(b) / double(r_);
    while (i + 1 < r_ && t >= border_tangent_[i + 1]) ++i;
    first_step_[b] = i;
  }
}

// step_of_tangent and cell_of are in the header, inline: the build looks
// up a cell per triangle (src/normal_index.cpp).

int CubeMap::boxes(const Cap& cap, CellBox out[6]) const {
  const double* c = cap.centre;
  // A cap meets face (axis, sign) only if some x in it has
  // sign*x[axis] >= |x[u]| and >= |x[v]|: each of the linear functionals
  // g = sign*e_axis -+ e_u (and e_v) must be >= 0 somewhere on the cap, and
  // max over the cap of g.x >= 0 needs g.c >= -|g| sin(radius), |g| = sqrt 2.
  const double reach = cap.radius >= kPi / 2 ? 2.0 : std::sqrt(2.0) * std::sin(cap.radius) + 1e-12;
  int n = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int negative = 0; negative < 2; ++negative) {
      const double w = negative ? -c[axis] : c[axis];
      if (w - std::fabs(c[u]) < -reach || w - std::fabs(c[v]) < -reach) continue;
      const Range a = face_range(c[u], w, cap.radius), b = face_range(c[v], w, cap.radius);
      if (a.empty || b.empty) continue;
      // The lookup computes its angles to ~1e-16; the caps carry a 1e-6 slack,
      // and a further 1e-9 here keeps an angle on a cell border on both sides.
      out[n++] = {std::uint32_t(2 * axis + negative), step_of(a.lo - 1e-9, r_), step_of(a.hi + 1e-9, r_),
                  step_of(b.lo - 1e-9, r_), step_of(b.hi + 1e-9, r_)};
    }
  }
  return n;
}

FaceView CubeMap::view_of(const double unit[3]) {
  FaceView v;
  const double m[3] = {std::fabs(unit[0]), std::fabs(unit[1]), std::fabs(unit[2])};
  int axis = 0;  // as cell_of()
  if (m[1] > m[0]) axis = 1;
  if (m[2] > m[axis]) axis = 2;
  for (int i = 0; i < 3; ++i) v.centre[i] = unit[i];
  v.face = std::uint32_t(2 * axis + (unit[axis] < 0 ? 1 : 0));
  const double w = m[axis], cu = unit[(axis + 1) % 3], cv = unit[(axis + 2) % 3];
  v.alpha = std::atan2(cu, w);
  v.beta = std::atan2(cv, w);
  v.reach_alpha = std::hypot(cu, w);
  v.reach_beta = std::hypot(cv, w);
  return v;
}

// As face_range: on the face, the cap's alpha range is alpha_c +-
// asin(sin(radius) / r) unless the cap holds a pole (sin(radius) >= r);
// asin(z) <= z / sqrt(1 - z^2) bounds it without trigonometry. When both
// ranges lie strictly inside (-pi/4, pi/4), every point x of the cap has
// |x_u| < x_axis and |x_v| < x_axis: the cap lies inside this face, and one
// box holds its cells. Otherwise boxes() decides.
int CubeMap::boxes_near(const FaceView& v, double radius, double sine, CellBox out[6]) const {
  const double s = radius >= kPi / 2 ? 1.0 : sine;
  const double ra2 = v.reach_alpha * v.reach_alpha - s * s, rb2 = v.reach_beta * v.reach_beta - s * s;
  if (ra2 > 1e-6 && rb2 > 1e-6) {
    const double half_a = s / std::sqrt(ra2) * (1 + 1e-12) + 1e-9;
    const double half_b = s / std::sqrt(rb2) * (1 + 1e-12) + 1e-9;
    const double a0 = v.alpha - half_a, a1 = v.alpha + half_a, b0 = v.beta - half_b, b1 = v.beta + half_b;
    if (a0 > -kQuarter && a1 < kQuarter && b0 > -kQuarter && b1 < kQuarter) {
      out[0] = {v.face, step_of(a0, r_), step_of(a1, r_), step_of(b0, r_), step_of(b1, r_)};
      return 1;
    }
  }
  return boxes(Cap{{v.centre[0], v.centre[1], v.centre[2]}, radius}, out);
}

}  // namespace glint::detail
