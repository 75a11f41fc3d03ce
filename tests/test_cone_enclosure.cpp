// Teeth for cone's rounding margin from its proof (docs/margins.md §3 and §7,
// "Enclosures"), as test_safe_enclosure.cpp gives safe's: cone's construction
// (kernels/reference/cone.cpp: cone_cap and cone_test, with normalize() of
// geometry.hpp) is re-evaluated in long double from the same float inputs,
// every rounding an error of exactly +u or -u (support/rounding_model.hpp),
// the signs chosen one operation at a time to push the comparison
// |h - X|^2 <= lim^2 the wrong way for an h truly inside. What that uses of
// the absolute margin is need = |h - X| - dmax (1 + cone_relative), both as
// computed (the roundings of lim and lim^2 are relative, counted in
// cone_relative). docs/margins.md §3's crossing term, the lengths of h and X disagreeing
// across the chord, matters on caps of a few u, so the domain is chiefly the
// nearly degenerate caps the margin search builds (1e-8..1e-4 rad), with
// ordinary triangles too. The margin must cover the worst need (else the
// count is wrong) and a quarter of it must not (so cutting it is caught).
// No main here: it comes from another translation unit.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "kernels/margins.hpp"
#include "kernels/reference/reference.hpp"
#include "support/generators.hpp"
#include "support/rounding_model.hpp"
#include "support/rounding_starts.hpp"
#include "support/small_run.hpp"

namespace {

using namespace glint::test::rounding_model;
namespace ref = glint::reference;

// cone_cap's X = normalize((a + b) + c) of the normalized corners, dmax the
// square root of the largest dot(N_i - X, N_i - X), and cone_test's
// dot(h - X, h - X) of the normalized h; need as above. The same operations
// in the same order under every choice of signs.
struct Evaluation {
  real need;
  std::size_t operations;
};
Evaluation evaluate(const glm::vec3 corner_in[3], glm::vec3 h_in, const std::vector<int>* signs) {
  Rounding r{signs};
  R3 corner[3];
  for (int i = 0; i < 3; ++i) corner[i] = normalized(of(corner_in[i]), r);
  R3 sum;
  for (int c = 0; c < 3; ++c) sum.v[c] = r(r(corner[0].v[c] + corner[1].v[c]) + corner[2].v[c]);
  const R3 axis = normalized(sum, r);
  const auto chord2 = [&](const R3& n) {
    R3 to;
    for (int c = 0; c < 3; ++c) to.v[c] = r(n.v[c] - axis.v[c]);
    return dot(to, to, r);
  };
  real farthest2 = 0;
  for (const R3& n : corner) farthest2 = std::max(farthest2, chord2(n));
  const real farthest = r(std::sqrt(farthest2));
  const real to_h2 = chord2(normalized(of(h_in), r));
  return {std::sqrt(to_h2) - farthest * (1 + real(glint::margins::cone_relative)), r.next};
}

// The most the rounding can need at one input.
real worst_need(const glm::vec3 corner[3], glm::vec3 h, std::mt19937_64& rng) {
  return worst_signs(evaluate(corner, h, nullptr).operations,
                     [&](const std::vector<int>& signs) { return evaluate(corner, h, &signs).need; }, rng);
}

// h exactly in a corner's direction (so truly inside), its float input a
// different vector: 3 times the corner's where that is exact, else twice.
glm::vec3 along(glm::vec3 v) {
  const glm::vec3 three = 3.0f * v;
  const bool exact = double(three.x) == 3.0 * v.x && double(three.y) == 3.0 * v.y &&
                     double(three.z) == 3.0 * v.z;
  return exact ? three : 2.0f * v;
}

}  // namespace

TEST_CASE("cone's margin covers the worst rounding its proof allows, and a quarter of it does not") {
  using namespace glint::test;
  // Under emulation (GLINT_TEST_SMALL, as test_margins.cpp) a fifth of the inputs.
  const int wanted = glint::test::small_run() ? 120 : 600;
  std::mt19937_64 rng(20261217);
  real worst = -INFINITY, worst_dmax = 0;
  int inputs = 0;
  for (int i = 0; inputs < wanted && i < 100000; ++i) {
    // Three in four a nearly degenerate cap as the margin search builds it,
    // else an ordinary triangle (1e-4 to 1.2 rad, corners of any length).
    Tri tri;
    if (i % 4 != 3) {
      const margins::Case k = margins::rounding::cone(rng);
      tri = {k.a, k.b, k.c};
    } else {
      tri = random_triangle(rng, log_uniform(rng, 1e-4, 1.2), i % 8 == 3);
    }
    const glm::vec3 corner[3] = {tri.a, tri.b, tri.c};
    const ref::SphericalTriangle t = ref::analyse(tri.a, tri.b, tri.c);
    if (!t.valid || !std::isfinite(ref::cone_cap(t).limit2)) continue;  // a cap that bounds nothing
    ++inputs;
    for (const glm::vec3& n : corner) {
      const real need = worst_need(corner, along(n), rng);
      if (need > worst) {
        const real lim = std::sqrt(real(ref::cone_cap(t).limit2));
        worst = need;
        worst_dmax = (lim - real(glint::margins::cone_absolute)) / (1 + real(glint::margins::cone_relative));
      }
    }
  }
  REQUIRE(inputs == wanted);
  MESSAGE("cone's rounding needs at most " << double(worst / kU) << "u of cone_absolute's "
                                           << double(glint::margins::cone_absolute / kU)
                                           << "u (at a cap of dmax " << double(worst_dmax / kU) << "u)");
  CHECK(worst <= real(glint::margins::cone_absolute));
  CHECK(worst > real(glint::margins::cone_absolute) / 4);
}
