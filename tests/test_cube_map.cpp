// The cube map's cell lookup (src/cube_map.hpp).
// 1. cell_of must be the cell of the direction's two face angles, for every
//    resolution the index uses: checked against an independent lookup in
//    long double (atan2 of the direction, the borders' angles), over random
//    directions and directions 1e-12 and 1e-9 (in tangent) either side of
//    every border. Within 1e-13 rad of a border or a face seam the two may
//    differ by rounding (boxes() pads by 1e-9): those directions are only
//    counted.
// 2. The step along a face exactly, against the same computed border
//    tangents, with no exclusion: on borders, on the bucket table's ends and
//    one ulp either side, where only the search's correcting loop is right.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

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

// The step itself, exactly: on face +x a direction (1, t, 0) has tangent t
// with no rounding, and its step must be the number of the borders
// tan(-pi/4 + i (pi/2) / R), i = 1..R-1, at or below t, computed here as the
// map computes them (the same expression, so the same doubles). No
// exclusion: t on a border, one ulp either side, on the ends of the lookup
// table's buckets (-1 + b / R) and one ulp either side, and at -1, -0, +0,
// +-1e-20 and 1 (where t + 1 rounds to a bucket end that is a border: only
// the search's correcting loop gets those right).
TEST_CASE("cube map: the step along a face is the count of borders at or below the tangent, exactly") {
  constexpr double kQuarter = 3.14159265358979323846 / 4;
  for (std::uint32_t r : {1u, 2u, 3u, 4u, 7u, 64u, 175u, 1000u, 4096u}) {
    CAPTURE(r);
    const CubeMap map(r);
    std::vector<double> border(r + 1);
    for (std::uint32_t i = 0; i <= r; ++i) border[i] = std::tan(-kQuarter + double(i) * (3.14159265358979323846 / 2) / double(r));
    border[0] = -1.0;
    border[r] = 1.0;
    std::vector<double> ts = {-1.0, -0.0, 0.0, 1e-20, -1e-20, 1.0, -1e-300, 1e-300};
    const auto around = [&](double t) {
      for (double x : {std::nextafter(t, -2.0), t, std::nextafter(t, 2.0)})
        if (x >= -1.0 && x <= 1.0) ts.push_back(x);
    };
    for (std::uint32_t i = 0; i <= r; ++i) around(border[i]);
    for (std::uint32_t b = 0; b <= 2 * r; ++b) around(-1.0 + double(b) / double(r));
    std::size_t wrong = 0;
    for (const double t : ts) {
      // The last i in [0, R-1] with border[i] <= t: count the borders 1..R-1 at or below t.
      std::uint32_t expected = 0;
      for (std::uint32_t i = 1; i < r; ++i) expected += border[i] <= t;
      const std::uint32_t got = map.cell_of(1.0, t, 0.0);
      const std::uint32_t want = map.cell(0, expected, map.cell_of(1.0, 0.0, 0.0) / r % r);
      if (got != want && ++wrong <= 5) {
        CAPTURE(t);
        CHECK(got == want);
      }
    }
    CHECK(wrong == 0);
  }
}
