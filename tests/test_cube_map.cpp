// The cube map's cell lookup (src/cube_map.hpp): cell_of must be the cell of
// the direction's two face angles, found from the border tangents, for every
// resolution the index uses. Checked against an independent lookup in long
// double (atan2 of the direction, binary search of the borders' angles),
// over random directions and directions placed on cell borders and a few
// ulps either side of them, where a wrong guess from the bucket table would
// show. Within ~1e-15 rad of a border the two may differ by rounding (boxes()
// pads by 1e-9); those directions are told apart and only counted.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "src/cube_map.hpp"

namespace {

using glint::detail::CubeMap;

constexpr long double kPiL = 3.141592653589793238462643383279502884L;

// The step of angle a on a face of resolution r, and how far a lies from its
// nearest border (radians), in long double.
struct Step {
  std::uint32_t step;
  long double border_distance;
};

Step step_of_angle(long double a, std::uint32_t r) {
  const long double width = (kPiL / 2) / r;
  const long double s = (a + kPiL / 4) / width;
  long double f = std::floor(s);
  if (f < 0) f = 0;
  if (f > r - 1) f = r - 1;
  const long double nearest = std::round(s);
  return {std::uint32_t(f), std::fabs(s - nearest) * width};
}

// The independent cell: face by the largest |component| (ties to the lower
// axis), then the two angles' steps. Returns false when the direction is
// within 1e-13 rad of a cell border (there rounding may pick either side).
bool reference_cell(const CubeMap& map, double x, double y, double z, std::uint32_t& cell) {
  const long double c[3] = {x, y, z};
  const long double m[3] = {std::fabs(c[0]), std::fabs(c[1]), std::fabs(c[2])};
  int axis = 0;
  if (m[1] > m[0]) axis = 1;
  if (m[2] > m[axis]) axis = 2;
  const std::uint32_t face = 2 * axis + (c[axis] < 0 ? 1 : 0);
  const Step i = step_of_angle(std::atan2(c[(axis + 1) % 3], m[axis]), map.resolution());
  const Step j = step_of_angle(std::atan2(c[(axis + 2) % 3], m[axis]), map.resolution());
  cell = map.cell(face, i.step, j.step);
  // Near a face seam the face itself is a rounding call; near a border, the step.
  const long double seam = std::min(std::fabs(m[axis] - m[(axis + 1) % 3]), std::fabs(m[axis] - m[(axis + 2) % 3]));
  return i.border_distance > 1e-13L && j.border_distance > 1e-13L && seam > 1e-13L;
}

}  // namespace

TEST_CASE("cube map: cell_of is the cell of the direction's face angles") {
  std::mt19937_64 rng(20261217);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::uint32_t r : {1u, 2u, 3u, 7u, 64u, 175u, 1000u, 4096u}) {
    CAPTURE(r);
    const CubeMap map(r);
    std::size_t checked = 0, near_border = 0, wrong = 0;
    const auto check = [&](double x, double y, double z) {
      std::uint32_t expected;
      if (!reference_cell(map, x, y, z, expected)) {
        ++near_border;
        return;
      }
      ++checked;
      if (map.cell_of(x, y, z) != expected) {
        ++wrong;
        if (wrong <= 5) {
          CAPTURE(x);
          CAPTURE(y);
          CAPTURE(z);
          CHECK(map.cell_of(x, y, z) == expected);
        }
      }
    };
    for (int k = 0; k < 200000; ++k) check(gauss(rng), gauss(rng), gauss(rng));
    // On and around the borders of one face's steps: tangent tan(border
    // angle) nudged by a few ulps and by 1e-12, in both coordinates, at
    // random positions along the other one, on every face.
    for (std::uint32_t b = 0; b <= r; ++b) {
      const double angle = -double(kPiL) / 4 + double(b) * (double(kPiL) / 2) / double(r);
      const double t = std::tan(angle);
      for (double nudge : {-1e-12, -4e-16, 0.0, 4e-16, 1e-12, 1e-9, -1e-9}) {
        const double u = std::clamp(t + nudge, -1.0, 1.0);
        const double v = 2 * unit(rng) - 1;
        for (int face = 0; face < 6; ++face) {
          const double w = face % 2 ? -1.0 : 1.0;
          const int axis = face / 2;
          double d[3];
          d[axis] = w;
          d[(axis + 1) % 3] = u;
          d[(axis + 2) % 3] = v;
          check(d[0], d[1], d[2]);
          d[(axis + 1) % 3] = v;
          d[(axis + 2) % 3] = u;
          check(d[0] * 3.5, d[1] * 3.5, d[2] * 3.5);  // any length
        }
      }
    }
    CHECK(wrong == 0);
    CHECK(checked > 200000);
    MESSAGE("r = ", r, ": ", checked, " checked, ", near_border, " within 1e-13 rad of a border");
  }
}
