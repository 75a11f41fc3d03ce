// Tests of the test support itself: the double/exact oracle
// (tests/support/oracle.hpp) on hand-worked cases and against an independent
// solve, and the generators (tests/support/generators.hpp) against their
// stated guarantees. No main here: it comes from another translation unit.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <random>

#include "support/generators.hpp"
#include "support/mesh_oracle.hpp"
#include "support/oracle.hpp"
#include "support/small_run.hpp"

using glint::test::inside_double;
using glint::test::inside_exact;
using glint::test::Tri;
using V = glm::vec3;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::optional<bool> in(V a, V b, V c, V h) { return inside_double(a, b, c, h); }

// H = alpha·a + beta·b + gamma·c solved by Gaussian elimination with partial
// pivoting in long double: an algorithm independent of the oracle's
// determinant signs.
std::array<long double, 3> solve_coefficients(V a, V b, V c, V h) {
  long double m[3][4] = {{a.x, b.x, c.x, h.x}, {a.y, b.y, c.y, h.y}, {a.z, b.z, c.z, h.z}};
  for (int col = 0; col < 3; ++col) {
    int piv = col;
    for (int r = col + 1; r < 3; ++r)
      if (std::fabs(m[r][col]) > std::fabs(m[piv][col])) piv = r;
    for (int k = 0; k < 4; ++k) std::swap(m[col][k], m[piv][k]);
    for (int r = col + 1; r < 3; ++r) {
      const long double f = m[r][col] / m[col][col];
      for (int k = col; k < 4; ++k) m[r][k] -= f * m[col][k];
    }
  }
  std::array<long double, 3> x{};
  for (int r = 2; r >= 0; --r) {
    long double s = m[r][3];
    for (int k = r + 1; k < 3; ++k) s -= m[r][k] * x[k];
    x[r] = s / m[r][r];
  }
  return x;
}

double angle_to_great_circle(V p, V q, V h) {
  const glm::dvec3 n = glm::normalize(glm::cross(glint::test::detail::to_d(p),
                                                 glint::test::detail::to_d(q)));
  return std::asin(std::fabs(glm::dot(n, glm::normalize(glint::test::detail::to_d(h)))));
}

const double kRadiiDeg[] = {0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0};

}  // namespace

TEST_SUITE("oracle") {

TEST_CASE("octant triangle, hand-worked") {
  const V a(1, 0, 0), b(0, 1, 0), c(0, 0, 1);
  CHECK(in(a, b, c, V(1, 1, 1)) == true);
  CHECK(in(a, b, c, a) == true);
  CHECK(in(a, b, c, b) == true);
  CHECK(in(a, b, c, c) == true);
  CHECK(in(a, b, c, V(1, 1, 0)) == true);         // on edge ab
  CHECK(in(a, b, c, V(0, 2, 3)) == true);         // on edge bc
  CHECK(in(a, b, c, V(1, 1, -0.01f)) == false);   // just below edge ab
  CHECK(in(a, b, c, V(-1, -1, -1)) == false);     // antipode of the centre
  CHECK(in(a, b, c, V(-1, 0, 0)) == false);       // antipode of a corner
  CHECK(in(a, b, c, V(1, 2, 1e-30f)) == true);    // barely inside
  CHECK(in(a, b, c, V(1, 2, -1e-30f)) == false);  // barely outside
  CHECK(in(a, b, c, V(1, -1e-30f, 5)) == false);
}

TEST_CASE("a non-orthogonal triangle, hand-worked") {
  // H = alpha·a + beta·b + gamma·c with a = x, b = y, c = (1,1,1).
  const V a(1, 0, 0), b(0, 1, 0), c(1, 1, 1);
  CHECK(in(a, b, c, V(1, 1, 0.5f)) == true);     // (0.5, 0.5, 0.5)
  CHECK(in(a, b, c, V(1, 0.2f, 0.5f)) == false);  // beta = -0.3
  CHECK(in(a, b, c, V(1, 1, 1)) == true);        // = c
  CHECK(in(a, b, c, V(2, 1, 1)) == true);        // (1, 0, 1): on edge ca
  CHECK(in(a, b, c, V(0, 0, 1)) == false);       // (-1, -1, 1)
}

TEST_CASE("both orientations and every cyclic labelling agree") {
  const V a(1, 0, 0), b(0, 1, 0), c(0, 0, 1);
  const V hs[] = {V(1, 1, 1), a, b, c, V(1, 1, 0), V(1, 1, -0.01f), V(-1, -1, -1),
                  V(0.2f, 0.3f, 0.9f), V(0.5f, -0.1f, 0.5f)};
  for (const V& h : hs) {
    const auto r = in(a, b, c, h);
    REQUIRE(r.has_value());
    CHECK(in(a, c, b, h) == r);
    CHECK(in(b, c, a, h) == r);
    CHECK(in(c, a, b, h) == r);
    CHECK(in(c, b, a, h) == r);
  }
  std::mt19937_64 rng(11);
  for (int i = 0; i < 2000; ++i) {
    const Tri t = glint::test::random_triangle(rng, 10 * kDeg);
    const V h = i % 2 ? glint::test::adversarial_h(rng, t, i % glint::test::adversarial_kind_count())
                      : glint::test::random_in_cap(rng, glint::test::centre(t), 15 * kDeg);
    const auto r = in(t.a, t.b, t.c, h);
    REQUIRE(r.has_value());
    CHECK(in(t.a, t.c, t.b, h) == r);
    CHECK(in(t.b, t.c, t.a, h) == r);
    CHECK(in(t.c, t.b, t.a, h) == r);
  }
}

TEST_CASE("non-unit inputs give the same answers") {
  const V a(1, 0, 0), b(0, 1, 0), c(0, 0, 1);
  const V hs[] = {V(1, 1, 1), a, b, c, V(1, 1, 0), V(1, 1, -0.01f), V(-1, -1, -1)};
  const float scales[] = {1e-3f, 0.37f, 3.0f, 1e3f, 0x1p-60f, 0x1p60f};
  for (const V& h : hs) {
    const auto r = in(a, b, c, h);
    for (float sa : scales)
      for (float sh : scales) {
        CHECK(in(sa * a, 0.5f * b, 7.0f * c, sh * h) == r);
        CHECK(in(a, sa * b, c, h * sh) == r);
      }
  }
  // Extreme magnitudes: denormal and near-FLT_MAX normals.
  CHECK(in(1e-40f * a, 1e-40f * b, 1e-40f * c, V(1e-40f)) == true);
  CHECK(in(3e38f * a, 3e38f * b, 3e38f * c, V(1e-40f, 1e-40f, -1e-44f)) == false);
  CHECK(in(3e38f * a, 1e-40f * b, c, V(1, 1, 1)) == true);

  // Power-of-two scaling is exact in float, so answers must match bitwise
  // for generic triangles too, including H exactly at a corner.
  std::mt19937_64 rng(12);
  for (int i = 0; i < 2000; ++i) {
    const Tri t = glint::test::random_triangle(rng, 5 * kDeg);
    const V h = glint::test::adversarial_h(rng, t, i % glint::test::adversarial_kind_count());
    const auto r = in(t.a, t.b, t.c, h);
    CHECK(in(0x1p-30f * t.a, 0x1p20f * t.b, t.c, 0x1p-100f * h) == r);
  }
}

TEST_CASE("undecidable input gives nullopt") {
  const V a(1, 0, 0), b(0, 1, 0), c(0, 0, 1), h(1, 1, 1);
  // Three normals on one great circle (coplanar with the origin).
  CHECK_FALSE(in(a, b, V(1, 1, 0), h).has_value());
  CHECK_FALSE(in(a, b, V(-1, -3, 0), V(1, 1, 0)).has_value());
  CHECK_FALSE(in(V(1, 2, 3), V(2, 4, 6), V(0, 0, 1), h).has_value());  // parallel pair
  CHECK_FALSE(in(a, a, a, a).has_value());                             // identical normals
  CHECK_FALSE(in(a, a, c, h).has_value());
  CHECK_FALSE(in(a, -a, c, h).has_value());  // antipodal pair
  // Non-finite or zero input, in any position.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (float bad : {nan, inf, -inf}) {
    CHECK_FALSE(in(V(bad, 0, 0), b, c, h).has_value());
    CHECK_FALSE(in(a, V(0, bad, 0), c, h).has_value());
    CHECK_FALSE(in(a, b, V(0, 0, bad), h).has_value());
    CHECK_FALSE(in(a, b, c, V(1, bad, 1)).has_value());
  }
  CHECK_FALSE(in(a, b, c, V(0)).has_value());
  CHECK_FALSE(in(V(0), b, c, h).has_value());
  CHECK_FALSE(in(a, b, V(-0.0f, 0.0f, -0.0f), h).has_value());
  // Tiny but non-zero and not degenerate: decidable.
  CHECK(in(a, b, c, V(1e-45f, 1e-45f, 1e-45f)) == true);
}

TEST_CASE("exact on boundaries: H at a corner is inside, det(p, q, p) is exactly zero") {
  // Plain double gets det(a, b, a) wrong (nonzero, either sign) for many
  // generic float corners (measured: 1350 of these 3000 triangles, so a plain
  // double oracle would call ~1 in 4 exact corners "outside"); the oracle
  // must not.
  std::mt19937_64 rng(13);
  for (int i = 0; i < 3000; ++i) {
    const Tri t = glint::test::random_triangle(rng, (1 + i % 30) * kDeg, i % 2 == 1);
    CHECK(glint::test::det3_sign(t.a, t.b, t.a) == 0);
    CHECK(glint::test::det3_sign(t.b, t.a, t.b) == 0);
    CHECK(glint::test::det3_sign_exact(t.c, t.c, t.a) == 0);
    CHECK(in(t.a, t.b, t.c, t.a) == true);
    CHECK(in(t.a, t.b, t.c, t.b) == true);
    CHECK(in(t.a, t.b, t.c, t.c) == true);
    CHECK(in(t.a, t.b, t.c, -t.a) == false);
  }
}

TEST_CASE("double filter agrees with the pure expansion; double error bound holds") {
  std::mt19937_64 rng(14);
  int near_boundary = 0;
  for (int i = 0; i < 20000; ++i) {
    const double r = kRadiiDeg[i % 7] * kDeg;
    const Tri t = glint::test::random_triangle(rng, r, i % 3 == 0);
    const V h = i % 2 ? glint::test::adversarial_h(rng, t, (i / 2) % glint::test::adversarial_kind_count())
                      : glint::test::random_in_cap(rng, glint::test::centre(t), 1.5 * r);
    CHECK(inside_double(t.a, t.b, t.c, h) == inside_exact(t.a, t.b, t.c, h));
    const std::array<std::array<V, 3>, 4> dets = {{{t.a, t.b, t.c}, {t.a, t.b, h}, {t.b, t.c, h},
                                                   {t.c, t.a, h}}};
    for (const auto& d : dets) {
      const double approx = glint::test::det3(d[0], d[1], d[2]);
      const double bound = glint::test::det3_error_bound(d[0], d[1], d[2]);
      const long double exact = glint::test::det3_expansion(d[0], d[1], d[2]).estimate();
      CHECK(std::fabs(static_cast<long double>(approx) - exact) <= bound);
      CHECK(glint::test::det3_sign(d[0], d[1], d[2]) ==
            glint::test::det3_sign_exact(d[0], d[1], d[2]));
      if (std::fabs(approx) <= bound) ++near_boundary;
    }
  }
  CHECK(near_boundary > 100);  // the exact path was exercised (2858 measured)
}

TEST_CASE("agrees with an independent Gaussian-elimination solve") {
  std::mt19937_64 rng(15);
  int decided = 0, inside = 0;
  for (int i = 0; i < 20000; ++i) {
    const double r = kRadiiDeg[i % 7] * kDeg;
    const Tri t = glint::test::random_triangle(rng, r, i % 2 == 1);
    const V h = glint::test::random_in_cap(rng, glint::test::centre(t), r);
    const auto x = solve_coefficients(t.a, t.b, t.c, h);
    const long double mx = std::max({std::fabs(x[0]), std::fabs(x[1]), std::fabs(x[2])});
    const long double mn = std::min({x[0], x[1], x[2]});
    if (std::fabs(mn) < 1e-9L * mx) continue;  // too close to call for long double
    ++decided;
    const bool expect = mn > 0;
    inside += expect;
    CHECK(in(t.a, t.b, t.c, h) == expect);
  }
  CHECK(decided > 19000);
  CHECK(inside > 1000);
  CHECK(inside < decided - 1000);
}

}  // TEST_SUITE("oracle")

TEST_SUITE("generators") {

TEST_CASE("random_triangle: unit corners within the radius of centre()") {
  std::mt19937_64 rng(21);
  for (double deg : {0.01, 0.5, 1.0, 5.0, 10.0, 30.0, 60.0, 90.0}) {
    const double R = deg * kDeg;
    for (int i = 0; i < 2000; ++i) {
      const Tri t = glint::test::random_triangle(rng, R);
      for (const V& v : {t.a, t.b, t.c}) CHECK(std::fabs(glm::length(glm::dvec3(v)) - 1.0) <= 1e-6);
      const V m = glint::test::centre(t);
      CHECK(std::fabs(glm::length(glm::dvec3(m)) - 1.0) <= 1e-6);
      const double d = std::max({glint::test::angle_between(t.a, m), glint::test::angle_between(t.b, m),
                                 glint::test::angle_between(t.c, m)});
      CHECK(d <= R);
      CHECK(d >= 0.5 * R);
      CHECK(in(t.a, t.b, t.c, m) == true);
      const auto ang = glint::test::corner_angles(t);
      CHECK(std::min({ang[0], ang[1], ang[2]}) >= 1e-4);
    }
  }
}

TEST_CASE("random_triangle: shapes and orientations vary; non-unit scaling") {
  std::mt19937_64 rng(22);
  int thin = 0, obtuse = 0, fat = 0, positive = 0, n = 4000;
  for (int i = 0; i < n; ++i) {
    const Tri t = glint::test::random_triangle(rng, 10 * kDeg);
    const auto ang = glint::test::corner_angles(t);
    const double lo = std::min({ang[0], ang[1], ang[2]}), hi = std::max({ang[0], ang[1], ang[2]});
    thin += lo < 0.05;
    obtuse += hi > 100 * kDeg;
    fat += lo > 40 * kDeg;
    positive += glint::test::det3_sign(t.a, t.b, t.c) > 0;
  }
  CHECK(thin > n / 10);
  CHECK(obtuse > n / 4);
  CHECK(fat > n / 10);
  CHECK(positive > n * 2 / 5);
  CHECK(positive < n * 3 / 5);

  double lmin = 1e9, lmax = 0;
  for (int i = 0; i < 2000; ++i) {
    const Tri t = glint::test::random_triangle(rng, 5 * kDeg, true);
    for (const V& v : {t.a, t.b, t.c}) {
      const double l = glm::length(glm::dvec3(v));
      lmin = std::min(lmin, l);
      lmax = std::max(lmax, l);
      CHECK(l >= 1e-3 * (1 - 1e-6));
      CHECK(l <= 1e3 * (1 + 1e-6));
    }
    const V m = glint::test::centre(t);
    const double d = std::max({glint::test::angle_between(t.a, m), glint::test::angle_between(t.b, m),
                               glint::test::angle_between(t.c, m)});
    CHECK(d <= 5 * kDeg);
  }
  CHECK(lmin < 2e-3);
  CHECK(lmax > 5e2);
}

TEST_CASE("generators are deterministic for a seed") {
  std::mt19937_64 r1(23), r2(23), r3(24);
  bool differs = false;
  for (int i = 0; i < 200; ++i) {
    const Tri t1 = glint::test::random_triangle(r1, 3 * kDeg, i % 2 == 1);
    const Tri t2 = glint::test::random_triangle(r2, 3 * kDeg, i % 2 == 1);
    const Tri t3 = glint::test::random_triangle(r3, 3 * kDeg, i % 2 == 1);
    CHECK((t1.a == t2.a && t1.b == t2.b && t1.c == t2.c));
    differs = differs || !(t1.a == t3.a);
    const int k = i % glint::test::adversarial_kind_count();
    CHECK(glint::test::adversarial_h(r1, t1, k) == glint::test::adversarial_h(r2, t2, k));
    CHECK(glint::test::random_in_cap(r1, t1.a, 0.1) == glint::test::random_in_cap(r2, t2.a, 0.1));
  }
  CHECK(differs);
}

TEST_CASE("random_in_cap stays in its cap and is uniform by area") {
  std::mt19937_64 rng(25);
  for (double cap : {1e-5, 1e-3, 0.5 * kDeg, 5 * kDeg, 30 * kDeg, 90 * kDeg, 179 * kDeg, 180 * kDeg}) {
    int within_half = 0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      const V c = glint::test::detail::to_f(glint::test::random_unit_d(rng)) *
                  static_cast<float>(glint::test::log_uniform(rng, 1e-3, 1e3));
      const V h = glint::test::random_in_cap(rng, c, cap);
      CHECK(std::fabs(glm::length(glm::dvec3(h)) - 1.0) <= 1e-6);
      const double d = glint::test::angle_between(h, c);
      CHECK(d <= cap);
      within_half += d <= cap / 2;
    }
    // Area fraction of the half-angle cap: (1 - cos(cap/2)) / (1 - cos(cap)).
    const double expect = std::pow(std::sin(cap / 4), 2) / std::pow(std::sin(cap / 2), 2);
    CHECK(std::fabs(within_half / double(n) - expect) < 0.03);
  }
}

TEST_CASE("adversarial H: each kind lands where it says, 0.5 deg to 30 deg") {
  namespace adv = glint::test::adversarial;
  std::mt19937_64 rng(26);
  std::array<int, adv::count> cases{};
  int edge_inside = 0;
  for (double deg : kRadiiDeg) {
    for (int i = 0; i < 600; ++i) {
      const Tri t = glint::test::random_triangle(rng, deg * kDeg, i % 2 == 1);
      for (int k = 0; k < glint::test::adversarial_kind_count(); ++k) {
        const V h = glint::test::adversarial_h(rng, t, k);
        CAPTURE(glint::test::adversarial_kind_name(k));
        CAPTURE(deg);
        const auto r = in(t.a, t.b, t.c, h);
        REQUIRE(r.has_value());
        ++cases[k];
        if (const auto e = glint::test::adversarial_expected(k)) CHECK(*r == *e);
        if (k == adv::corner) CHECK((h == t.a || h == t.b || h == t.c));
        if (k == adv::edge) {
          edge_inside += *r;
          const double d = std::min({angle_to_great_circle(t.a, t.b, h),
                                     angle_to_great_circle(t.b, t.c, h),
                                     angle_to_great_circle(t.c, t.a, h)});
          CHECK(d <= 2e-7);
        }
        if (k == adv::inside_edge || k == adv::outside_edge) {
          // Within ~1e-3 rad (plus rounding) of some edge's great circle.
          const double d = std::min({angle_to_great_circle(t.a, t.b, h),
                                     angle_to_great_circle(t.b, t.c, h),
                                     angle_to_great_circle(t.c, t.a, h)});
          CHECK(d <= 1e-3 + 1e-7);
        }
        if (k != adv::corner) CHECK(std::fabs(glm::length(glm::dvec3(h)) - 1.0) <= 1e-6);
      }
    }
  }
  for (int k = 0; k < adv::count; ++k) CHECK(cases[k] == 7 * 600);
  // Rounding an on-edge point lands on both sides.
  CHECK(edge_inside > cases[adv::edge] / 5);
  CHECK(edge_inside < cases[adv::edge] * 4 / 5);
}

}  // TEST_SUITE("generators")

// ---------------------------------------------------------------------------
// tests/support/mesh_oracle.hpp: the angular distance from H to a spherical
// triangle, which glint::Mesh's checks (and its fuzz target) trust.
// ---------------------------------------------------------------------------

namespace {

using glm::dvec3;

// An independent answer: the distance to the positive hull of a, b, c by
// dense sampling of its barycentric simplex (an upper bound that converges),
// and 0 when the long-double solve finds non-negative coefficients.
double sampled_distance(dvec3 a, dvec3 b, dvec3 c, dvec3 h) {
  double best = 4.0;
  constexpr int n = 200;  // a step of at most pi/200 along an edge, where an outside H's nearest point is
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const dvec3 p = glm::normalize(double(n - i - j) * a + double(i) * b + double(j) * c);
      best = std::min(best, std::atan2(glm::length(glm::cross(p, h)), glm::dot(p, h)));
    }
  return best;
}

// The distance from h to the minor arc p..q by 2,000 points evenly spaced in
// angle along it (slerp): within pi/4000 above the truth.
double sampled_arc_distance(dvec3 p, dvec3 q, dvec3 h) {
  const double arc = std::atan2(glm::length(glm::cross(p, q)), glm::dot(p, q));
  const dvec3 towards = glm::normalize(q - glm::dot(p, q) * p);  // unit tangent at p
  double best = 4.0;
  for (int i = 0; i <= 2000; ++i) {
    const double t = arc * i / 2000;
    const dvec3 x = std::cos(t) * p + std::sin(t) * towards;
    best = std::min(best, std::atan2(glm::length(glm::cross(x, h)), glm::dot(x, h)));
  }
  return best;
}

// H = k0 a + k1 b + k2 c by Cramer's rule in long double.
std::array<long double, 3> solve_coefficients_d(dvec3 a, dvec3 b, dvec3 c, dvec3 h) {
  auto det = [](dvec3 p, dvec3 q, dvec3 r) {
    const long double px = p.x, py = p.y, pz = p.z, qx = q.x, qy = q.y, qz = q.z, rx = r.x, ry = r.y, rz = r.z;
    return px * (qy * rz - qz * ry) - py * (qx * rz - qz * rx) + pz * (qx * ry - qy * rx);
  };
  const long double d = det(a, b, c);
  return {det(h, b, c) / d, det(a, h, c) / d, det(a, b, h) / d};
}

double oracle_distance(V a, V b, V c, dvec3 h) {
  return glint::test::distance_to_spherical_triangle(glm::normalize(dvec3(a)), glm::normalize(dvec3(b)),
                                                     glm::normalize(dvec3(c)), glm::normalize(h));
}

}  // namespace

TEST_CASE("mesh oracle: a sliver of coplanar normals is not 'inside' for an H on its great circle") {
  // Found by fuzz_kernels (tests/fuzz/regressions/kernels/): three vertex
  // normals within rounding of the great circle y = z, and an H on that
  // circle 117° from one end. The three triple products round to 0; read as
  // "inside" they made a correct 0 bit of glint::Mesh look like a miss.
  auto hex = [](const char* s) { return static_cast<float>(std::strtod(s, nullptr)); };
  const V a(hex("0x1.b8b8b8p+57"), hex("0x1.b8b8b8p+57"), hex("0x1.b8b8b8p+57"));
  const V b(hex("0x1.b8b8bp+57"), hex("0x1.b8b8b8p+57"), hex("0x1.b8b8b8p+57"));
  const V c(hex("0x1.b8b8b8p+57"), hex("0x1.b8b8b8p-113"), hex("0x1.3fcp-131"));
  const dvec3 h(-0.45970084, 0.62796303, 0.62796303);
  const double d = oracle_distance(a, b, c, h);
  CHECK(d > 1.0);  // about 62.6°, to the end (1, 1, 1)/√3
  CHECK(d == doctest::Approx(std::acos(glm::dot(glm::normalize(dvec3(a)), glm::normalize(h)))).epsilon(1e-6));
  // The same sliver's own directions are inside (distance ~0), and so is a
  // blend of its ends.
  CHECK(oracle_distance(a, b, c, dvec3(c)) < 1e-12);
  CHECK(oracle_distance(a, b, c, dvec3(a) + dvec3(c)) < 1e-12);
  // A small but fat triangle (edges of 1e-6 rad, det ~ 4e-13) keeps its exact
  // inside test: H at its centre is at distance 0, not at its edges' 3e-7.
  const dvec3 centre = glm::normalize(dvec3(1, 2, 3)), e1 = glm::normalize(glm::cross(centre, dvec3(0, 0, 1))),
              e2 = glm::cross(centre, e1);
  const auto corner = [&](double angle) {
    return V(glm::normalize(centre + 1e-6 / std::sqrt(3.0) * (std::cos(angle) * e1 + std::sin(angle) * e2)));
  };
  CHECK(oracle_distance(corner(0), corner(2.0944), corner(4.18879), centre) == 0.0);
  CHECK(oracle_distance(corner(0), corner(2.0944), corner(4.18879), -centre) > 3.14);
  // Exactly coplanar, H on the far side: the arcs decide.
  CHECK(oracle_distance(V(1, 0, 0), V(0, 1, 0), V(1, 1, 0), dvec3(-1, -1, 0)) ==
        doctest::Approx(3.14159265358979323846 * 0.75));
}

TEST_CASE("mesh oracle: thin and ordinary triangles agree with an independent answer, H inside, outside, antipodal") {
  // Outside, the arc distances are checked against dense sampling of the
  // hull (an upper bound: sampling only overestimates, by about its step);
  // inside (distance 0), against the long-double solve: H is a non-negative
  // combination of the corners.
  std::mt19937 rng(20261215);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto random_unit = [&] {
    const double x = g(rng), y = g(rng), z = g(rng);  // in this order, whatever the compiler
    return glm::normalize(dvec3(x, y, z));
  };
  // GLINT_TEST_SMALL=1 (the emulated AArch64 run): a third of the triangles.
  const int trials = glint::test::small_run() ? 99 : 300;
  std::size_t inside_seen = 0, outside_seen = 0, slivers_below_threshold = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const dvec3 a = random_unit();
    dvec3 b = random_unit(), c = random_unit();
    // Every third triangle a sliver: c pulled towards the a-b arc, down to
    // widths near float's resolution.
    if (trial % 3 == 0) {
      const double t = u(rng), width = std::pow(10.0, -3.0 - 12.0 * u(rng));
      c = glm::normalize(glm::normalize((1 - t) * a + t * b) + width * glm::normalize(glm::cross(a, b)));
    }
    V fa(a), fb(b), fc(c);
    // Every third, from the next: the corners exactly on the great circle
    // y = z (det 0 in float and in double), as the fuzzer's were.
    if (trial % 3 == 1)
      for (V* p : {&fa, &fb, &fc}) p->z = p->y;
    // The float corners' own directions, as the oracle sees them.
    const dvec3 A = glm::normalize(dvec3(fa)), B = glm::normalize(dvec3(fb)), C = glm::normalize(dvec3(fc));
    const bool sliver = std::fabs(glm::dot(glm::cross(A, B), C)) <=
                        1e-12 * std::max({glm::length(glm::cross(A, B)), glm::length(glm::cross(B, C)),
                                          glm::length(glm::cross(C, A))});
    slivers_below_threshold += sliver;
    const dvec3 inside = u(rng) * A + u(rng) * B + u(rng) * C;
    CAPTURE(trial);
    CHECK(oracle_distance(fa, fb, fc, inside) < 1e-9);
    for (const dvec3& h : {-A, -B, -C, -inside, random_unit(), random_unit(), inside}) {
      const double got = oracle_distance(fa, fb, fc, h);
      if (got == 0.0) {
        ++inside_seen;
        if (!sliver) {
          const auto k = solve_coefficients_d(A, B, C, glm::normalize(h));
          CHECK(std::min({k[0], k[1], k[2]}) >= -1e-9L);
        } else {
          // On one of the arcs the hull has shrunk to, sampled evenly in angle.
          CHECK(std::min({sampled_arc_distance(A, B, h), sampled_arc_distance(B, C, h),
                          sampled_arc_distance(C, A, h)}) < 1e-3);
        }
      } else {
        ++outside_seen;
        const double want = sampled_distance(A, B, C, h);
        CHECK(got <= want + 1e-12);
        // Small triangles sample finely; a large one's hull is sparse where
        // its blends are short, but an outside H is nearest its edges.
        CHECK(got >= want - 0.02);
      }
    }
  }
  CHECK(inside_seen > std::size_t(trials));
  CHECK(outside_seen > std::size_t(3 * trials));
  CHECK(slivers_below_threshold >= std::size_t(trials / 3));
}
