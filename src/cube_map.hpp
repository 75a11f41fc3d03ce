// The cell grid of the normal index: an equal-angle cube map of 6 x R x R
// cells over the sphere of directions.
//
// A direction x belongs to the face of its largest |component| (ties: the
// lower axis), f = 2 * axis + (x[axis] < 0), and on that face to the cell of
// the two angles
//   alpha = atan2(x[u], |x[axis]|),  beta = atan2(x[v], |x[axis]|),
// u = (axis + 1) % 3, v = (axis + 2) % 3, both in [-pi/4, pi/4], cut into R
// equal steps. Equal angles (rather than equal tangents) keep the cells of a
// face within a factor ~1.4 of each other in size, so one R suits the whole
// sphere.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace glint::detail {

struct Cap {
  double centre[3];  // unit
  double radius;     // angular radius in radians, in [0, pi]
};

// A direction seen from the face that holds it, for boxes_near().
struct FaceView {
  double centre[3];      // the direction, unit
  std::uint32_t face;    // as cell_of() chooses it
  double alpha, beta;    // its two angles on that face
  double reach_alpha, reach_beta;  // hypot(x_u, x_axis), hypot(x_v, x_axis): its distance from the v and u axes
};

// A rectangle of cells on one face: i in [i0, i1] along alpha, j in [j0, j1].
struct CellBox {
  std::uint32_t face, i0, i1, j0, j1;
  std::uint32_t cells() const { return (i1 - i0 + 1) * (j1 - j0 + 1); }
};

class CubeMap {
 public:
  explicit CubeMap(std::uint32_t resolution);
  std::uint32_t resolution() const { return r_; }
  std::uint32_t cell_count() const { return 6 * r_ * r_; }
  std::uint32_t cell(std::uint32_t face, std::uint32_t i, std::uint32_t j) const { return (face * r_ + j) * r_ + i; }
  std::size_t table_bytes() const {  // cell_of's tables
    return border_tangent_.size() * sizeof(double) + first_step_.size() * sizeof(std::uint32_t);
  }

  // The cell holding direction x (finite, not zero; any length). Found by
  // comparing the tangents x[u] / |x[axis]| with the cell borders' (no
  // atan2): the same cell as the angles', except within the double
  // rounding (~1e-16 rad) of a border, which boxes() pads by 1e-9.
  std::uint32_t cell_of(double x, double y, double z) const;

  // Boxes (at most one per face) whose union holds every cell that meets the
  // closed cap, i.e. every cell that cell_of() can return for a direction in
  // the cap; returns how many were written to out[0..5]. Conservative: it
  // may include cells the cap misses, never the other way round.
  int boxes(const Cap& cap, CellBox out[6]) const;

  static FaceView view_of(const double unit[3]);
  // boxes() of the cap around v.centre of angular radius `radius` (sine
  // `sine`), found without trigonometry when the cap stays inside v's face
  // (the usual case for small caps), else by boxes().
  int boxes_near(const FaceView& v, double radius, double sine, CellBox out[6]) const;

 private:
  std::uint32_t step_of_tangent(double t) const;

  std::uint32_t r_;
  std::vector<double> border_tangent_;  // tan(-pi/4 + i (pi/2) / R), i = 0..R
  // The step of each tangent -1 + b / R, b = 0..2R-1: a bucket of width 1/R
  // in tangent, narrower than every step ((pi/2) / R or more, tan' >= 1), so
  // at most one border falls inside it.
  std::vector<std::uint32_t> first_step_;
};

// step_of(atan(t), R) for t in [-1, 1]: the last border at or below t. tan
// is increasing on [-pi/4, pi/4], so t >= tan(border) is angle >= border;
// both sides carry ~1e-16 of rounding, within boxes()' 1e-9 pad. The guess
// is the step at the start of t's bucket, which is t's step or the one below
// (a bucket holds at most one border); the border tangents then decide, so
// the answer is the last border at or below t whatever the guess (the
// bucket's own rounding at its ends included). This replaced an atan
// polynomial guess whose dependent chain of ten operations was 14% of an
// index build.
inline std::uint32_t CubeMap::step_of_tangent(double t) const {
  const double bucket = (t + 1.0) * double(r_);  // >= 0 for t >= -1, where truncation is floor
  std::uint32_t i = first_step_[!(bucket > 0.0) ? 0 : std::min(std::size_t(bucket), first_step_.size() - 1)];
  // The one border the bucket may hold, without a branch (it is passed about
  // as often as not, so a branch would mispredict); border_tangent_[R] = 1
  // exists, and is not a border to step past.
  i += std::uint32_t(t >= border_tangent_[i + 1]) & std::uint32_t(i + 1 < r_);
  while (i + 1 < r_ && t >= border_tangent_[i + 1]) ++i;  // rounding at the bucket's ends only
  while (i > 0 && t < border_tangent_[i]) --i;
  return i;
}

inline std::uint32_t CubeMap::cell_of(double x, double y, double z) const {
  const double c[3] = {x, y, z};
  const double m[3] = {std::fabs(x), std::fabs(y), std::fabs(z)};
  int axis = 0;  // ties go to the lower axis
  if (m[1] > m[0]) axis = 1;
  if (m[2] > m[axis]) axis = 2;
  const std::uint32_t face = 2 * axis + (c[axis] < 0 ? 1 : 0);
  const double w = m[axis];  // >= |c[u]|, |c[v]|: the tangents are in [-1, 1]
  const std::uint32_t i = step_of_tangent(c[(axis + 1) % 3] / w);
  const std::uint32_t j = step_of_tangent(c[(axis + 2) % 3] / w);
  return cell(face, i, j);
}

}  // namespace glint::detail
