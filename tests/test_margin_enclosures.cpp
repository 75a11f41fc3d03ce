// Teeth for margins whose worst case no search constructs (docs/margins.md §7,
// "Enclosures"). The worst-case corpus (test_margins.cpp) measures how much of
// a margin real inputs use up; for cluster_cosine (44u before the recount of
// docs/margins.md §6 to 18u) the best input found used 5.7u, so a margin cut
// to a quarter (11u) still passed it. Here the margin is checked against its
// proof, whatever the search reaches: the kernel's float formula is
// re-evaluated in interval arithmetic, every operation's result widened by
// the rounding the proof allows (|x| u, u = 2^-24), from the same
// float inputs, over many inputs of the check's domain; the interval's
// distance from the exact value is then an upper bound of the error that
// rounding can make at that input, whatever way each operation rounds. The
// margin must cover the largest such bound (else the proof's count is
// wrong), and a quarter of it must not (so cutting it is caught). No main
// here: it comes from another translation unit.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "glint/glint.hpp"
#include "kernels/margins.hpp"
#include "kernels/mesh_layout.hpp"
#include "src/mesh_data.hpp"
#include "support/margin_truth.hpp"

namespace {

using real = long double;
namespace truth = glint::test::truth;
constexpr real kU = 0x1p-24L;

// [lo, hi] holding every value a float evaluation can take.
struct Interval {
  real lo, hi;
};

// Every operation's exact result on the operands' intervals, then its
// rounding: |x| u either side (a float result is x (1 + d), |d| <= u, in the
// normal range the domains below keep to), plus long double's own rounding.
Interval rounded(real lo, real hi) {
  constexpr real slop = 0x1p-60L;
  return {lo - std::fabs(lo) * (kU + slop), hi + std::fabs(hi) * (kU + slop)};
}
Interval exact(float x) { return {x, x}; }
Interval operator+(Interval a, Interval b) { return rounded(a.lo + b.lo, a.hi + b.hi); }
Interval operator-(Interval a, Interval b) { return rounded(a.lo - b.hi, a.hi - b.lo); }
Interval operator*(Interval a, Interval b) {
  const real p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return rounded(*std::min_element(p, p + 4), *std::max_element(p, p + 4));
}
Interval square_root(Interval a) { return rounded(std::sqrt(std::max(a.lo, real(0))), std::sqrt(a.hi)); }
Interval reciprocal(Interval a) { return rounded(1 / a.hi, 1 / a.lo); }  // a > 0

struct IntervalVector {
  Interval x, y, z;
};
Interval dot(IntervalVector a, IntervalVector b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
IntervalVector exact(glm::vec3 v) { return {exact(v.x), exact(v.y), exact(v.z)}; }
IntervalVector scaled(IntervalVector v, Interval s) { return {v.x * s, v.y * s, v.z * s}; }

// What the cluster test (kernels/reference/mesh.cpp, cluster_may_reach)
// needs of cluster_cosine at one input: with E1 the most its float cos g can
// exceed the exact cos(theta + rho + asin sigma), E2 the most its float
// axis . h_f can fall below the exact cosine of the angle between the axis's
// and w's directions, and the rounding of cos_g - cluster_cosine itself,
// cluster_cosine >= E1 + E2 + u (|cos g| + cluster_cosine) keeps every
// reachable cluster.
struct ClusterInput {
  float cos_theta, sin_theta;  // stored: round_down(cos theta), round_up(sin theta)
  glint::mesh::SpotShape spot;
  double rho;
  float turn;
  glm::vec3 axis, w;
};

real cluster_cosine_needed(const ClusterInput& in) {
  const Interval ct = exact(in.cos_theta), st = exact(in.sin_theta), cr = exact(in.spot.cosine),
                 sr = exact(in.spot.sine), t = exact(in.turn);
  const Interval cos_sum = ct * cr - st * sr, sin_sum = st * cr + ct * sr;
  const Interval cos_turn = square_root(exact(1.0f) - t * t);
  const Interval cos_g = cos_sum * cos_turn - sin_sum * t;
  // theta: the widest angle the stored pair certifies (src/mesh_build.cpp
  // rounds outwards), as tests/support/mesh_margin_checks.hpp takes it.
  const real theta = std::min(std::acos(real(in.cos_theta)), std::asin(real(in.sin_theta)));
  const real g = theta + real(in.rho) + std::asin(real(in.turn));
  const real e1 = std::max(real(0), cos_g.hi - std::cos(g));
  // h_f = w * (1 / sqrt(dot(w, w))), then dot(axis, h_f).
  const IntervalVector w = exact(in.w);
  const IntervalVector h = scaled(w, reciprocal(square_root(dot(w, w))));
  const Interval d = dot(exact(in.axis), h);
  const real cos_angle = truth::dot(truth::unit(truth::of(in.axis)), truth::direction(in.w));
  const real e2 = std::max(real(0), cos_angle - d.lo);
  const real m = glint::margins::cluster_cosine;
  return e1 + e2 + kU * (std::fabs(std::cos(g)) + m);
}

}  // namespace

TEST_CASE("cluster_cosine covers an interval enclosure of the cluster test's rounding, and a quarter of it does not") {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal;
  real worst = 0;
  ClusterInput worst_input{};
  for (int i = 0; i < 200000; ++i) {
    ClusterInput in;
    const double theta = (i % 4 == 0 ? 1e-4 : 1.0) * unit(rng) * 1.55;  // the cone's half-angle, < 90°
    in.cos_theta = glint::detail::round_down(std::cos(theta));
    in.sin_theta = glint::detail::round_up(std::sin(theta));
    const glint::Spot spot{float(std::exp(unit(rng) * std::log(20000.0))), i % 3 ? 1.0f / 255 : float(unit(rng))};
    if (!(spot.cutoff > 0.0f && spot.cutoff < 1.0f)) continue;
    in.rho = glint::spot_radius(spot);
    in.spot = {glint::detail::round_up(2.0 * std::sin(in.rho / 2.0)), glint::detail::round_up(std::sin(in.rho)),
               glint::detail::round_up(std::cos(in.rho))};
    in.turn = i % 5 == 0 ? 0.0f : float(std::exp(std::log(1e-7) * unit(rng)) * glint::margins::cluster_max_turn);
    if (!(in.turn <= glint::margins::cluster_max_turn)) continue;
    // The stored axis: a double unit vector rounded to float, as Mesh::build
    // stores it; w of any length 0.05..2 (two unit vectors' sum) at about the
    // angle g from it, where the comparison decides.
    const glm::dvec3 axis = glm::normalize(glm::dvec3(normal(rng), normal(rng), normal(rng)));
    in.axis = glm::vec3(axis);
    const double g = std::acos(double(in.cos_theta)) + in.rho + std::asin(double(in.turn));
    if (!(g < 3.1)) continue;
    const glm::dvec3 side = glm::normalize(glm::cross(axis, glm::dvec3(normal(rng), normal(rng), normal(rng))));
    const double angle = g * (1 - 1e-3 * unit(rng));
    in.w = glm::vec3((std::cos(angle) * axis + std::sin(angle) * side) * (0.05 + 1.95 * unit(rng)));
    const real needed = cluster_cosine_needed(in);
    if (needed > worst) worst = needed, worst_input = in;
  }
  CAPTURE(double(worst / kU));
  CAPTURE(worst_input.turn);
  CAPTURE(worst_input.cos_theta);
  CAPTURE(worst_input.rho);
  MESSAGE("cluster_cosine = " << double(glint::margins::cluster_cosine / kU) << "u; the enclosure needs up to "
                              << double(worst / kU) << "u");
  CHECK(worst <= real(glint::margins::cluster_cosine));
  CHECK(worst > real(glint::margins::cluster_cosine) / 4);
}
