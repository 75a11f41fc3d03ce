// Teeth for safe's rounding margin from its proof (docs/margins.md §4 and §7,
// "Enclosures"). The worst-case corpus (test_margins.cpp, check safe_line)
// finds inputs whose rounding uses ~8u of a small triangle's 26.75u: the
// float operations of a real input rarely all round the worst way. Here the margin is checked against the model its
// proof counts: safe's construction (kernels/reference/projection.cpp,
// safe_hull and safe_lines, with normalize() of geometry.hpp) is re-evaluated
// in long double from the same float inputs with every rounding replaced by a
// chosen relative error of exactly +u or -u, and the signs are chosen, one
// operation at a time, to push the one comparison the proof is about
// (g(h') against the hull point that sets b) the wrong way. Unlike an
// interval enclosure this keeps the errors' correlations (a value used
// twice carries one error; normalize's scaling cancels in a bisector), which
// the proof relies on. The margin must cover the worst such error (else the
// count is wrong) and a quarter of it must not (so cutting it is caught).
// No main here: it comes from another translation unit.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "kernels/margins.hpp"
#include "kernels/reference/reference.hpp"
#include "support/generators.hpp"
#include "support/rounding_model.hpp"
#include "support/small_run.hpp"

namespace {

using namespace glint::test::rounding_model;
namespace ref = glint::reference;

struct R2 {
  real x, y;
};
R2 project(const R3& v, int axis) { return {v.v[(axis + 1) % 3], v.v[(axis + 2) % 3]}; }
// intercept_through(): primary - k secondary.
real intercept(const R2& p, const ref::Line& line, Rounding& r) {
  const real primary = line.steep ? p.x : p.y, secondary = line.steep ? p.y : p.x;
  return r(primary - r(real(line.k) * secondary));
}

// The nine hull points and h' under one rounding, then every intercept the
// three lines take of them (always the same operations in the same order).
struct Evaluation {
  real hull[3][9], h[3];  // [line][point]
  std::size_t operations;
};
Evaluation evaluate(const glm::vec3 corner_in[3], glm::vec3 h_in, const ref::Projection& p,
                    const ref::BoundingLines& lines, const std::vector<int>* signs) {
  Rounding r{signs};
  R3 corner[3];
  for (int i = 0; i < 3; ++i) corner[i] = normalized(of(corner_in[i]), r);
  R2 hull[9];
  for (int i = 0; i < 3; ++i) {
    const R3 &from = corner[i], &to = corner[(i + 1) % 3];
    R3 sum;
    for (int c = 0; c < 3; ++c) sum.v[c] = r(from.v[c] + to.v[c]);
    const R2 m = project(normalized(sum, r), p.axis);
    const R2 a = project(from, p.axis), b = project(to, p.axis);
    const R2 half{r(b.x - a.x) * real(0.5), r(b.y - a.y) * real(0.5)};
    hull[i] = a;
    hull[3 + 2 * i] = {r(m.x - half.x), r(m.y - half.y)};
    hull[4 + 2 * i] = {r(m.x + half.x), r(m.y + half.y)};
  }
  const R2 h = project(normalized(of(h_in), r), p.axis);
  Evaluation e;
  for (int l = 0; l < 3; ++l) {
    for (int j = 0; j < 9; ++j) e.hull[l][j] = intercept(hull[j], lines.line[l], r);
    e.h[l] = intercept(h, lines.line[l], r);
  }
  e.operations = r.next;
  return e;
}

// What line l's comparison needs of the margin under these signs: the error
// of the hull point J that is least exactly (only its computed intercept
// bounds b from above), minus that of g(h'), plus the rounding of b - mu.
real needed(const Evaluation& exact, const Evaluation& rounded, int l, int J, real s, real mu) {
  return s * (rounded.hull[l][J] - exact.hull[l][J]) - s * (rounded.h[l] - exact.h[l]) +
         kU * (std::fabs(exact.hull[l][J]) + mu);
}

struct Worst {
  real ratio = 0, needed = 0, mu = 0;
};

// The most rounding can need of the margin at one input: for each line, the
// worst signs (rounding_model.hpp's worst_signs).
Worst worst_at(const glm::vec3 corner[3], glm::vec3 h, std::mt19937_64& rng) {
  const ref::SphericalTriangle t = ref::analyse(corner[0], corner[1], corner[2]);
  const ref::Projection p = ref::dominant_projection(t);
  const ref::BoundingLines lines = ref::safe_lines(t, p);
  const real mu = ref::projected_construction(t, p).safe_margin;
  const Evaluation exact = evaluate(corner, h, p, lines, nullptr);
  Worst w;
  for (int l = 0; l < 3; ++l) {
    const real s = lines.keep_positive[l] ? 1 : -1;
    int J = 0;
    for (int j = 1; j < 9; ++j)
      if (s * exact.hull[l][j] < s * exact.hull[l][J]) J = j;
    const real best = worst_signs(
        exact.operations,
        [&](const std::vector<int>& signs) {
          return needed(exact, evaluate(corner, h, p, lines, &signs), l, J, s, mu);
        },
        rng);
    if (best / mu > w.ratio) w = {best / mu, best, mu};
  }
  return w;
}

}  // namespace

TEST_CASE("safe's margin covers the worst rounding its proof allows, and a quarter of it does not") {
  using namespace glint::test;
  // Under emulation (GLINT_TEST_SMALL, as test_margins.cpp) a fifth of the inputs.
  const int wanted = glint::test::small_run() ? 300 : 1500;
  std::mt19937_64 rng(20261216);
  Worst worst;
  int inputs = 0;
  for (int i = 0; inputs < wanted && i < 100000; ++i) {
    const Tri tri = random_triangle(rng, log_uniform(rng, 1e-4, 1.2), i % 3 == 0);
    const glm::vec3 corner[3] = {tri.a, tri.b, tri.c};
    const ref::SphericalTriangle t = ref::analyse(tri.a, tri.b, tri.c);
    if (!t.valid || t.degenerate || !ref::safe_decidable(t, ref::dominant_projection(t))) continue;
    // h anywhere in the triangle (the count holds for any h of it).
    const auto v = detail::corners_d(tri);
    const glm::dvec3 inside = uniform01(rng) * v[0] + uniform01(rng) * v[1] + uniform01(rng) * v[2];
    const glm::vec3 h = detail::to_f(glm::normalize(inside) * log_uniform(rng, 1e-3, 1e3));
    ++inputs;
    const Worst w = worst_at(corner, h, rng);
    if (w.ratio > worst.ratio) worst = w;
  }
  REQUIRE(inputs == wanted);
  MESSAGE("safe's margin at the worst input: " << double(worst.mu / kU) << "u; its rounding can need "
                                               << double(worst.needed / kU) << "u");
  CHECK(worst.ratio <= 1);
  CHECK(worst.ratio > 0.25);
}
