// Teeth for place()'s corner-reach margins from their proof
// (docs/margins.md §5 and docs/margins.md §7, "Enclosures"), as test_cone_enclosure.cpp gives cone's: the
// corner test of kernels/reference/placement.cpp, dot(h - n, h - n) <=
// reach_chord2 with h and the corner n normalized by the kernel (normalize()
// of geometry.hpp), is re-evaluated in long double from the same float
// inputs, every rounding an error of exactly +u or -u
// (support/rounding_model.hpp), the signs chosen one operation at a time to
// push the comparison the wrong way for a corner truly within rho of h.
// reach_chord2 is src/spot_limits.hpp's own, computed in double and rounded
// to float as place() gets it (those roundings are real ones). What that uses
// of spot_absolute is need = computed |h - n| - (sqrt(reach_chord2) -
// spot_absolute): the computed chord less the limit's share that is not the
// absolute margin, chord(rho) (1 + spot_relative) up to the limit's own
// roundings; the test accepts the corner exactly when need <= spot_absolute.
// docs/margins.md §5's crossing term, the lengths of h and n disagreeing across the chord,
// is the whole chord for a spot narrower than a few u, so the domain is the
// margin search's spot_corner start (1e-8..1 rad, the rim just beyond the
// exact chord). The margin must cover the worst need (else the count is
// wrong) and a quarter of it must not (so cutting it is caught).
// No main here: it comes from another translation unit.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "kernels/margins.hpp"
#include "src/spot_limits.hpp"
#include "support/rounding_model.hpp"
#include "support/rounding_starts.hpp"

namespace {

using namespace glint::test::rounding_model;

// place_one's corner chord: to = h.n - n, dot(to, to), h and n each
// normalize()d; need as above against the float limit. The same operations
// in the same order under every choice of signs.
struct Evaluation {
  real need;
  std::size_t operations;
};
Evaluation evaluate(glm::vec3 corner_in, glm::vec3 h_in, real limit_share, const std::vector<int>* signs) {
  Rounding r{signs};
  const R3 h = normalized(of(h_in), r), n = normalized(of(corner_in), r);
  R3 to;
  for (int c = 0; c < 3; ++c) to.v[c] = r(h.v[c] - n.v[c]);
  return {std::sqrt(dot(to, to, r)) - limit_share, r.next};
}

// The exact direction of a float vector, in long double.
R3 direction(glm::vec3 v) {
  const R3 x = of(v);
  const real length = std::sqrt(x.v[0] * x.v[0] + x.v[1] * x.v[1] + x.v[2] * x.v[2]);
  return {{x.v[0] / length, x.v[1] / length, x.v[2] / length}};
}
real distance(const R3& a, const R3& b) {
  real s = 0;
  for (int c = 0; c < 3; ++c) s += (a.v[c] - b.v[c]) * (a.v[c] - b.v[c]);
  return std::sqrt(s);
}

}  // namespace

TEST_CASE("place's corner-reach margins cover the worst rounding their proof allows (enclosure), and a quarter of spot_absolute does not") {
  using namespace glint::test;
  // Under emulation (GLINT_TEST_SMALL, as test_margins.cpp) a fifth of the inputs.
  const char* small = std::getenv("GLINT_TEST_SMALL");
  const int wanted = small && *small && std::string(small) != "0" ? 120 : 600;
  const real absolute = real(glint::margins::spot_absolute);
  std::mt19937_64 rng(20261216);
  real worst = -INFINITY, worst_chord = 0;
  int inputs = 0;
  for (int i = 0; inputs < wanted && i < 100000; ++i) {
    const margins::Case k = margins::rounding::spot_corner(rng);
    const glint::Spot spot{k.shininess, k.cutoff};
    if (!(k.shininess > 0) || !std::isfinite(k.shininess)) continue;
    const double rho = glint::spot_radius(spot);
    // Truly within rho: the exact chord of the float inputs' directions at
    // most the exact chord(rho) of the double rho place() uses.
    const real D = distance(direction(k.h), direction(k.a));
    const real chord = 2 * std::sin(real(rho) / 2);
    if (!(D > 0) || D > chord) continue;
    ++inputs;
    const real limit = std::sqrt(real(glint::detail::spot_limits(spot).reach_chord2));
    const real share = limit - absolute;
    const auto need = [&](const std::vector<int>* signs) { return evaluate(k.a, k.h, share, signs); };
    const std::size_t operations = need(nullptr).operations;
    // Two greedy searches from random starts: the worse of them.
    for (int start = 0; start < 2; ++start) {
      const real w = worst_signs(operations, [&](const std::vector<int>& s) { return need(&s).need; }, rng);
      if (w > worst) worst = w, worst_chord = chord;
    }
  }
  REQUIRE(inputs == wanted);
  MESSAGE("place's corner test needs at most " << double(worst / kU) << "u of spot_absolute's "
                                               << double(absolute / kU) << "u (at a spot of chord "
                                               << double(worst_chord / kU) << "u)");
  CHECK(worst <= absolute);
  CHECK(worst > absolute / 4);
}
