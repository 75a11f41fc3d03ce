// Each method on small cases whose answer is known by construction.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "glint/glint.hpp"

using glint::Method;
using glm::vec3;

namespace {

vec3 polar(double polar_deg, double azimuth_deg) {
  const double p = polar_deg * M_PI / 180.0, a = azimuth_deg * M_PI / 180.0;
  return vec3(float(std::sin(p) * std::cos(a)), float(std::sin(p) * std::sin(a)), float(std::cos(p)));
}

vec3 blend(vec3 a, vec3 b, vec3 c, double wa, double wb, double wc) {
  const double x = wa * a.x + wb * b.x + wc * c.x, y = wa * a.y + wb * b.y + wc * c.y,
               z = wa * a.z + wb * b.z + wc * c.z;
  const double l = std::sqrt(x * x + y * y + z * z);
  return vec3(float(x / l), float(y / l), float(z / l));
}

int run(Method m, vec3 a, vec3 b, vec3 c, vec3 h) {
  const float ax = a.x, ay = a.y, az = a.z, bx = b.x, by = b.y, bz = b.z, cx = c.x, cy = c.y, cz = c.z;
  const glint::TriangleNormalsView v{&ax, &ay, &az, &bx, &by, &bz, &cx, &cy, &cz, 1};
  std::uint8_t out = 7;
  glint::detect(m, v, h, std::span(&out, 1));
  REQUIRE((out == 0 || out == 1));
  return out;
}

// A 20°-radius triangle around the z axis: every chord has the triangle on
// the origin's side, so even the paper's construction contains it.
const vec3 A = polar(20, 0), B = polar(20, 120), C = polar(20, 240);

}  // namespace

TEST_CASE("every method accepts h at the centre, the vertices and on the edges") {
  for (Method m : glint::all_methods) {
    CAPTURE(glint::to_string(m));
    CHECK(run(m, A, B, C, vec3(0, 0, 1)) == 1);
    CHECK(run(m, A, B, C, A) == 1);
    CHECK(run(m, A, B, C, B) == 1);
    CHECK(run(m, A, B, C, C) == 1);
    CHECK(run(m, A, B, C, blend(A, B, C, 0.5, 0.5, 0)) == 1);
    CHECK(run(m, A, B, C, blend(A, B, C, 0, 0.3, 0.7)) == 1);
    // Orientation does not matter.
    CHECK(run(m, A, C, B, blend(A, B, C, 0.2, 0.3, 0.5)) == 1);
    // Non-unit normals and h are normalized.
    CHECK(run(m, A * 3.0f, B * 0.01f, C * 1e20f, vec3(0, 0, 1e-20f)) == 1);
  }
}

TEST_CASE("every method rejects h on the opposite hemisphere") {
  for (Method m : glint::all_methods) {
    CAPTURE(glint::to_string(m));
    CHECK(run(m, A, B, C, vec3(0, 0, -1)) == 0);
    CHECK(run(m, A, B, C, -A) == 0);
  }
}

TEST_CASE("just outside an edge") {
  // The edge AB's arc midpoint is at polar ~10.4°, azimuth 60°.
  const vec3 mid = blend(A, B, C, 0.5, 0.5, 0);
  const double mid_polar = std::acos(double(mid.z)) * 180.0 / M_PI;
  // 0.05° beyond the arc: exact rejects; the loose cone still accepts.
  const vec3 near_out = polar(mid_polar + 0.05, 60);
  CHECK(run(Method::exact, A, B, C, near_out) == 0);
  CHECK(run(Method::cone, A, B, C, near_out) == 1);
  // 0.05° inside: everyone accepts.
  const vec3 near_in = polar(mid_polar - 0.05, 60);
  for (Method m : glint::all_methods) CHECK(run(m, A, B, C, near_in) == 1);
  // 3° beyond: safe rejects too; beyond the circumscribed cap (20°) the cone rejects.
  CHECK(run(Method::safe, A, B, C, polar(mid_polar + 3, 60)) == 0);
  CHECK(run(Method::paper, A, B, C, polar(mid_polar + 3, 60)) == 0);
  CHECK(run(Method::cone, A, B, C, polar(21, 60)) == 0);
}

TEST_CASE("the paper's line through the bisector can cut into the triangle") {
  // Edge AB at polar 25°, C at 45°: the triangle lies on the far side of
  // chord a'b' from the projection origin, the projected arc dents inward,
  // and the paper's tangent at M_ab passes inside the region near A and B
  // (docs/method.md §4). h on the arc near A, nudged inside, is truly inside.
  const vec3 a = polar(25, -20), b = polar(25, 20), c = polar(45, 0);
  int paper_misses = 0, xoy_misses = 0;
  for (double t : {0.02, 0.05, 0.1, 0.15}) {
    const vec3 h = blend(a, b, c, 1 - t, t, 1e-4);
    CHECK(run(Method::safe, a, b, c, h) == 1);
    CHECK(run(Method::exact, a, b, c, h) == 1);
    CHECK(run(Method::cone, a, b, c, h) == 1);
    paper_misses += run(Method::paper, a, b, c, h) == 0;
    xoy_misses += run(Method::paper_xoy, a, b, c, h) == 0;
  }
  CHECK(paper_misses > 0);
  CHECK(xoy_misses > 0);
}

TEST_CASE("degenerate triangles are decided by the cone rule") {
  // Identical normals: a point. The cone accepts h at it and rejects h 1° away.
  const vec3 n = polar(30, 40);
  for (Method m : glint::all_methods) {
    CAPTURE(glint::to_string(m));
    CHECK(run(m, n, n, n, n) == 1);
    CHECK(run(m, n, n, n, polar(31, 40)) == 0);
    // Three normals on one great circle (an arc from polar 10° to 50°).
    const vec3 p = polar(10, 0), q = polar(30, 0), r = polar(50, 0);
    CHECK(run(m, p, q, r, polar(20, 0)) == 1);
    CHECK(run(m, p, q, r, polar(60, 0)) == 0);
  }
  // A tiny but proper triangle (0.01°) is not degenerate: exact tells its inside from outside.
  const vec3 a = polar(30, 40), b = polar(30.01, 40), c = polar(30, 40.02);
  CHECK(run(Method::exact, a, b, c, blend(a, b, c, 0.3, 0.3, 0.4)) == 1);
  CHECK(run(Method::exact, a, b, c, polar(30.005, 39.99)) == 0);
}

TEST_CASE("hostile input rules nothing out") {
  const float nan = std::nanf(""), inf = INFINITY;
  for (Method m : glint::all_methods) {
    CAPTURE(glint::to_string(m));
    CHECK(run(m, A, B, C, vec3(nan, 0, 1)) == 1);
    CHECK(run(m, A, B, C, vec3(0, 0, 0)) == 1);
    CHECK(run(m, A, B, C, vec3(inf, 0, 0)) == 1);
    CHECK(run(m, vec3(0, 0, 0), B, C, vec3(0, 0, -1)) == 1);
    CHECK(run(m, A, vec3(nan, nan, nan), C, vec3(0, 0, -1)) == 1);
    CHECK(run(m, A, B, vec3(-inf, 1, 0), vec3(0, 0, -1)) == 1);
    // Antipodal normals: degenerate, the cone's cap is a hemisphere or more.
    CHECK(run(m, A, -A, C, vec3(0, 0, -1)) == 1);
  }
}

TEST_CASE("denormal and huge magnitudes normalize exactly like unit vectors") {
  const vec3 h = blend(A, B, C, 0.2, 0.3, 0.5);
  for (Method m : glint::all_methods) {
    CAPTURE(glint::to_string(m));
    const int unit = run(m, A, B, C, h);
    CHECK(run(m, A * 1e-40f, B * 1e-38f, C * 1e30f, h * 3e38f) == unit);
    CHECK(run(m, A, B, C, h * 1e-42f) == unit);
  }
}
