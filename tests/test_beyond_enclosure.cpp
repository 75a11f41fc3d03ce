// Teeth for glint::Mesh's beyond_relative and beyond_absolute from their proof
// (docs/margins.md §6, "The triangle's cap before the placement test", and docs/margins.md §7,
// "Enclosures"), as test_cone_enclosure.cpp gives cone's: beyond_reach()
// (kernels/reference/mesh.cpp) with the h of halfway_over_ball() is
// re-evaluated in long double from the same float inputs (w, the stored axis
// X, the cap's radius R and the widened chord reach), every rounding an error
// of exactly +u or -u (support/rounding_model.hpp), the signs chosen one
// operation at a time to push dot(h - X, h - X) > limit^2 the wrong way for a
// w whose exact direction is at chord E <= S = R + reach from X's exact
// direction, which the kernel must keep. The need is the computed |h - X| less
// the computed limit with both constants zero; the margin the constants
// provide is limit - fl(R + reach) as the float code forms it. The margin
// must cover the worst need (else the count is wrong) and a quarter of both
// constants must not (so cutting them is caught).
// No main here: it comes from another translation unit.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "kernels/margins.hpp"
#include "kernels/reference/reference.hpp"
#include "support/generators.hpp"
#include "support/rounding_model.hpp"
#include "support/small_run.hpp"

namespace {

using namespace glint::test::rounding_model;
namespace ref = glint::reference;

struct Input {
  glm::vec3 w, axis;  // halfway_over_ball's w; the stored axis, a normalize() result
  float radius, reach;
};

// h = w * (1 / sqrt(dot(w, w))) as halfway_over_ball() forms it, then
// beyond_reach()'s dot(h - X, h - X) and, with both constants zero, its limit
// fl(R + reach) and that squared. need = sqrt of the first less sqrt of the
// second; `full` instead compares against the limit with the real constants
// (its roundings modelled too), for the count's own statement.
struct Evaluation {
  real need;
  std::size_t operations;
};
Evaluation evaluate(const Input& in, const std::vector<int>* signs, bool full = false) {
  Rounding r{signs};
  const R3 w = of(in.w), axis = of(in.axis);
  const real inv_length = r(1 / r(std::sqrt(dot(w, w, r))));
  R3 to_h;
  for (int c = 0; c < 3; ++c) to_h.v[c] = r(r(w.v[c] * inv_length) - axis.v[c]);
  const real to_h2 = dot(to_h, to_h, r);
  real limit = r(real(in.radius) + real(in.reach));
  if (full) {
    limit = r(limit * real(1.0f + glint::margins::beyond_relative));
    limit = r(limit + real(glint::margins::beyond_absolute));
  }
  const real limit2 = r(limit * limit);
  return {std::sqrt(to_h2) - std::sqrt(limit2), r.next};
}

real worst_need(const Input& in, std::mt19937_64& rng, bool full = false) {
  return worst_signs(evaluate(in, nullptr, full).operations,
                     [&](const std::vector<int>& signs) { return evaluate(in, &signs, full).need; }, rng);
}

// What the constants add to fl(R + reach), the float code's own operations.
real margin_of(float sum, float relative, float absolute) {
  const float one_plus = 1.0f + relative;  // 1 + 12u is a float; 1 + 3u rounds to 1 + 4u
  volatile float widened = sum * one_plus;
  volatile float limit = widened + absolute;
  return real(limit) - real(sum);
}

real length(const R3& a) { return std::sqrt(a.v[0] * a.v[0] + a.v[1] * a.v[1] + a.v[2] * a.v[2]); }
R3 direction(const R3& a) {
  const real l = length(a);
  return {{a.v[0] / l, a.v[1] / l, a.v[2] / l}};
}
real chord(const R3& a, const R3& b) {
  const R3 d{{a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2]}};
  return length(d);
}

// An input whose exact direction dir(w) is at chord E from dir(X), and floats
// R and reach (reach a fraction of E) with R + reach exactly >= E and barely:
// R the float just above E - reach, then reach the float just above E - R.
bool build(std::mt19937_64& rng, Input& in, real& E) {
  using glint::test::log_uniform;
  using glint::test::uniform;
  const glm::dvec3 v = glint::test::random_unit_d(rng) * log_uniform(rng, 1e-3, 1e3);
  const ref::Unit x = ref::normalize(glm::vec3(v));
  if (!x.ok) return false;
  in.axis = x.n;
  const R3 X = direction(of(in.axis));
  // A frame about dir(X); dir(w) at chord S there, w of length 0.05..2.
  const glm::dvec3 a(double(X.v[0]), double(X.v[1]), double(X.v[2]));
  const glm::dvec3 other = std::fabs(a.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 e1 = glm::normalize(glm::cross(a, other)), e2 = glm::cross(a, e1);
  // S from its floor in the proof, spot_absolute + cone_absolute (the least
  // reach plus the least cap radius), up to a wide cap.
  const double least = double(glint::margins::spot_absolute) + double(glint::margins::cone_absolute);
  const double S = log_uniform(rng, least, 1.5);
  const double theta = 2 * std::asin(S / 2), phi = uniform(rng, 0, 6.283185307179586);
  const glm::dvec3 dir = std::cos(theta) * a + std::sin(theta) * (std::cos(phi) * e1 + std::sin(phi) * e2);
  in.w = glm::vec3(dir * uniform(rng, 0.05, 2.0));
  E = chord(direction(of(in.w)), X);
  const float reach_target = float(E * real(log_uniform(rng, 1e-3, 0.5)));
  in.radius = float(E - real(reach_target));
  while (real(in.radius) + real(reach_target) < E) in.radius = std::nextafter(in.radius, INFINITY);
  in.reach = float(E - real(in.radius));
  while (real(in.radius) + real(in.reach) < E) in.reach = std::nextafter(in.reach, INFINITY);
  return in.radius > 0 && in.reach > 0;
}

}  // namespace

TEST_CASE("beyond's margins cover the worst rounding their proof allows (enclosure), and a quarter does not") {
  namespace m = glint::margins;
  // Under emulation (GLINT_TEST_SMALL, as test_margins.cpp) a fifth of the inputs.
  const int wanted = glint::test::small_run() ? 4000 : 20000;
  std::mt19937_64 rng(20261216);
  real worst = -INFINITY, worst_S = 0, worst_need_u = 0, worst_cut = -INFINITY, worst_cut_S = 0, worst_full = -INFINITY;
  int inputs = 0;
  for (int i = 0; inputs < wanted && i < 1000000; ++i) {
    Input in;
    real E;
    if (!build(rng, in, E)) continue;
    ++inputs;
    const real need = worst_need(in, rng);
    const float sum = in.radius + in.reach;
    const real ratio = need / margin_of(sum, m::beyond_relative, m::beyond_absolute);
    const real cut = need / margin_of(sum, m::beyond_relative / 4, m::beyond_absolute / 4);
    if (ratio > worst) worst = ratio, worst_S = E, worst_need_u = need / kU;
    if (cut > worst_cut) worst_cut = cut, worst_cut_S = E;
    const real full = worst_need(in, rng, true);
    if (full > worst_full) worst_full = full;
  }
  REQUIRE(inputs == wanted);
  MESSAGE("beyond's rounding needs at most " << double(worst) << " of the margin S * beyond_relative + "
                                             << "beyond_absolute (" << double(worst_need_u) << "u at S = "
                                             << double(worst_S) << "), " << double(worst_cut)
                                             << " of a quarter of it (at S = " << double(worst_cut_S) << "); the full comparison's worst excess "
                                             << double(worst_full / kU) << "u");
  CHECK(worst <= 1);
  CHECK(worst_full <= 0);  // every rounding modelled, the real constants: the triangle is kept
  CHECK(worst_cut > 1);
}
