// Formulas (1)-(3) of the paper on cases worked by hand.
#include <doctest/doctest.h>

#include <cmath>

#include "kernels/reference/formulas.hpp"
#include "kernels/reference/reference.hpp"

using namespace glint::reference;

TEST_CASE("formula (1): slope of a chord through two points") {
  // (1,2) and (3,3): k = (3-2)/(3-1) = 0.5, b = 2 - 0.5*1 = 1.5.
  const Line l = chord_line({1.0f, 2.0f}, {3.0f, 3.0f});
  CHECK_FALSE(l.steep);
  CHECK(l.k == 0.5f);
  CHECK(l.b == 1.5f);
  // Direction does not matter: (yb - yc)/(xb - xc) is symmetric.
  const Line r = chord_line({3.0f, 3.0f}, {1.0f, 2.0f});
  CHECK(r.k == 0.5f);
  CHECK(r.b == 1.5f);
  // Equivalent form of formula (2): b = (xb*yc - xc*yb)/(xb - xc) = (1*3 - 3*2)/(1-3) = 1.5.
  CHECK((1.0f * 3.0f - 3.0f * 2.0f) / (1.0f - 3.0f) == l.b);
}

TEST_CASE("formula (1): a steep chord is stored as x = k*y + b") {
  // (0,0) to (1,4): |dx| < |dy|, so x = 0.25*y + 0.
  const Line l = chord_line({0.0f, 0.0f}, {1.0f, 4.0f});
  CHECK(l.steep);
  CHECK(l.k == 0.25f);
  CHECK(l.b == 0.0f);
  // A vertical chord x = 2: k = 0, b = 2, no infinity anywhere.
  const Line v = chord_line({2.0f, -1.0f}, {2.0f, 5.0f});
  CHECK(v.steep);
  CHECK(v.k == 0.0f);
  CHECK(v.b == 2.0f);
  // 45 degrees exactly is not steep (|dx| == |dy|): y = x.
  const Line d = chord_line({0.0f, 0.0f}, {1.0f, 1.0f});
  CHECK_FALSE(d.steep);
  CHECK(d.k == 1.0f);
  // Every line keeps |k| <= 1.
  CHECK(std::fabs(chord_line({0.0f, 0.0f}, {0.001f, 7.0f}).k) <= 1.0f);
  CHECK(std::fabs(chord_line({0.0f, 0.0f}, {7.0f, -0.001f}).k) <= 1.0f);
}

TEST_CASE("formula (1): coincident points give k = 0, not NaN") {
  const Line l = chord_line({0.3f, 0.4f}, {0.3f, 0.4f});
  CHECK(l.k == 0.0f);
  CHECK(l.b == 0.4f);
}

TEST_CASE("formula (2): the parallel through a point keeps k") {
  // Parallel to y = 0.5x + 1.5 through (2, 0): b = 0 - 0.5*2 = -1.
  const Line l = chord_line({1.0f, 2.0f}, {3.0f, 3.0f});
  CHECK(intercept_through({2.0f, 0.0f}, l.k, l.steep) == -1.0f);
  // Steep: parallel to x = 0.25y through (1, 2): b = 1 - 0.25*2 = 0.5.
  CHECK(intercept_through({1.0f, 2.0f}, 0.25f, true) == 0.5f);
  // Side values: above the line y = 0.5x + 1.5 is positive.
  CHECK(side_value({0.0f, 2.0f}, l) > 0.0f);
  CHECK(side_value({0.0f, 1.0f}, l) < 0.0f);
  CHECK(side_value({1.0f, 2.0f}, l) == 0.0f);
}

TEST_CASE("formula (3): the bisector N_1/2 = (Na + Nb) / (2 cos(phi/2))") {
  // Na = x, Nb = y: phi = 90°, 2cos(45°) = sqrt(2), N_1/2 = (1,1,0)/sqrt(2).
  const Unit m = bisector({1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f});
  CHECK(m.ok);
  CHECK(m.n.x == doctest::Approx(std::sqrt(0.5)).epsilon(1e-7));
  CHECK(m.n.y == doctest::Approx(std::sqrt(0.5)).epsilon(1e-7));
  CHECK(m.n.z == 0.0f);
  // phi = 60° in the xz plane: the bisector is at 30°.
  const float c = std::cos(1.0471975512f), s = std::sin(1.0471975512f);
  const Unit h = bisector({0.0f, 0.0f, 1.0f}, {s, 0.0f, c});
  const double expected = std::sin(0.5235987756);
  CHECK(h.n.x == doctest::Approx(expected).epsilon(1e-6));
  CHECK(h.n.z == doctest::Approx(std::cos(0.5235987756)).epsilon(1e-6));
  // Equal to the paper's explicit formula.
  const double two_cos_half = 2.0 * std::cos(0.5235987756);
  CHECK(h.n.x == doctest::Approx(s / two_cos_half).epsilon(1e-6));
  // Antipodal normals have no bisector.
  CHECK_FALSE(bisector({1.0f, 0.0f, 0.0f}, {-1.0f, 0.0f, 0.0f}).ok);
}

TEST_CASE("the paper's triangle abc for a triangle one can draw") {
  // Normals 20° around the z axis at azimuths 0°, 120°, 240°: an equilateral
  // projected triangle in XOY centred on the origin. The triangle lies on the
  // origin's side of every chord, so the arcs bulge outward (docs/method.md §4):
  // each line through M lies outside its chord, and abc contains a'b'c'.
  const float r = std::sin(0.349066f), z = std::cos(0.349066f);
  const vec3 na(r, 0.0f, z), nb(r * -0.5f, r * 0.8660254f, z), nc(r * -0.5f, r * -0.8660254f, z);
  const SphericalTriangle t = analyse(na, nb, nc);
  REQUIRE(t.valid);
  REQUIRE_FALSE(t.degenerate);
  const Projection p = dominant_projection(t);
  CHECK(p.axis == 2);
  CHECK(p.positive);
  const BoundingLines lines = paper_lines(t, p);
  // Line c, parallel to chord a'b': the chord has slope (r*0.866)/(r*-1.5) = -0.577.
  CHECK(lines.line[0].k == doctest::Approx(-0.5773503).epsilon(1e-5));
  CHECK_FALSE(lines.line[0].steep);
  // Line a, parallel to the vertical chord b'c': steep, k = 0, x = b.
  CHECK(lines.line[1].steep);
  CHECK(lines.line[1].k == 0.0f);
  // Its b is the x of M_bc = normalize(nb + nc): (-r, 0, 2z)/|.|.
  const double mx = -r / std::sqrt(double(r) * r + 4.0 * z * z);
  CHECK(lines.line[1].b == doctest::Approx(mx).epsilon(1e-6));
  CHECK(lines.line[1].b < r * -0.5f);  // outside the chord x = -r/2
  // The centre is inside; a point beyond line a is not.
  CHECK(inside_lines(lines, {0.0f, 0.0f}));
  CHECK_FALSE(inside_lines(lines, {float(mx) - 1e-3f, 0.0f}));
  CHECK(inside_lines(lines, {float(mx) + 1e-4f, 0.0f}));
  // safe's lines contain the paper's here.
  const BoundingLines safe = safe_lines(t, p);
  CHECK(safe.line[1].b <= lines.line[1].b);
}
