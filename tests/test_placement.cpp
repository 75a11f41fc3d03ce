// Spot placement (docs/method.md §6) against an independent double-precision
// model of the spot and the triangle.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "glint/glint.hpp"
#include "support/generators.hpp"
#include "support/soa.hpp"
#include "support/spot_oracle.hpp"
#include "tools/default_scene.hpp"

using glint::Placement;
using glint::Spot;
using glm::vec3;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

vec3 polar(double polar_deg, double azimuth_deg) {
  const double p = polar_deg * kDeg, a = azimuth_deg * kDeg;
  return vec3(float(std::sin(p) * std::cos(a)), float(std::sin(p) * std::sin(a)), float(std::cos(p)));
}

Placement place1(vec3 a, vec3 b, vec3 c, vec3 h, Spot s) {
  glint::TriangleNormals t;
  t.push_back(a, b, c);
  Placement out = Placement(9);
  glint::place(t.view(), h, s, std::span(&out, 1));
  return out;
}

// The shininess whose spot has angular radius rho (cutoff 1/255).
Spot spot_of_radius(double rho) { return {float(std::log(1.0 / 255.0) / std::log(std::cos(rho)))}; }

const vec3 A = polar(10, 0), B = polar(10, 120), C = polar(10, 240);  // a 10° triangle around z

}  // namespace

TEST_CASE("spot radius: rho = acos(cutoff^(1/n))") {
  CHECK(glint::spot_radius({32}) / kDeg == doctest::Approx(32.8).epsilon(0.003));
  CHECK(glint::spot_radius({128}) / kDeg == doctest::Approx(16.7).epsilon(0.003));
  CHECK(glint::spot_radius({1000}) / kDeg == doctest::Approx(6.0).epsilon(0.01));
  CHECK(glint::spot_radius(spot_of_radius(0.1)) == doctest::Approx(0.1).epsilon(1e-5));
}

TEST_CASE("each class by construction") {
  const Spot narrow = spot_of_radius(1.0 * kDeg);
  // h at the centre, a 1° spot far from every edge (inradius ~5°).
  CHECK(place1(A, B, C, vec3(0, 0, 1), narrow) == Placement::inside);
  // h inside near an edge: the edge AB's arc midpoint is ~5.0° from the pole at azimuth 60°.
  CHECK(place1(A, B, C, polar(4.5, 60), narrow) == Placement::inside_crossing);
  // h outside, the spot crosses the edge.
  CHECK(place1(A, B, C, polar(5.6, 60), narrow) == Placement::outside_crossing);
  // h outside, far away.
  CHECK(place1(A, B, C, polar(30, 60), narrow) == Placement::outside);
  CHECK(place1(A, B, C, vec3(0, 0, -1), narrow) == Placement::outside);
  // A tiny triangle inside a wide spot.
  const vec3 a = polar(20, 30), b = polar(20.1, 30), c = polar(20, 30.1);
  CHECK(place1(a, b, c, polar(22, 31), Spot{32}) == Placement::covering);
  CHECK(place1(A, B, C, vec3(0, 0, 1), Spot{32}) == Placement::covering);  // 10° triangle, 32.8° spot
}

TEST_CASE("a spot tangent to an edge, and one touching only a corner") {
  // Edge AB's arc: its midpoint direction M. h beyond M by d along the
  // outward normal; a spot of radius d -/+ 1e-4 rad just misses / just touches.
  const glm::dvec3 a(A), b(B), c(C);
  const glm::dvec3 m = glm::normalize(a + b);
  const glm::dvec3 out = glm::normalize(glm::cross(b, a));  // outward: away from c
  REQUIRE(glm::dot(out, c) < 0);
  const double d = 3.0 * kDeg;
  const vec3 h(std::cos(d) * m + std::sin(d) * out);
  CHECK(place1(A, B, C, h, spot_of_radius(d + 1e-4)) == Placement::outside_crossing);
  CHECK(place1(A, B, C, h, spot_of_radius(d - 1e-4)) == Placement::outside);
  // Beyond corner A, along the reversed direction to the centre: only A is near.
  const glm::dvec3 away = glm::normalize(a - glm::dvec3(0, 0, 1) * glm::dot(a, glm::dvec3(0, 0, 1)));
  const vec3 hc(std::cos(d) * a + std::sin(d) * glm::normalize(glm::cross(glm::cross(a, away), a)));
  const double to_a = glint::test::angle_d(glm::dvec3(hc), a);
  CHECK(place1(A, B, C, hc, spot_of_radius(to_a + 1e-4)) == Placement::outside_crossing);
  CHECK(place1(A, B, C, hc, spot_of_radius(to_a - 1e-4)) == Placement::outside);
}

TEST_CASE("hostile input keeps the specular term; a bad Spot throws") {
  CHECK(place1(A, B, C, vec3(NAN, 0, 1), Spot{32}) == Placement::outside_crossing);
  CHECK(place1(vec3(0), B, C, vec3(0, 0, 1), Spot{32}) == Placement::outside_crossing);
  CHECK(place1(A, B, vec3(INFINITY, 0, 0), vec3(0, 0, 1), Spot{32}) == Placement::outside_crossing);
  glint::TriangleNormals t;
  t.push_back(A, B, C);
  Placement out = Placement(9);
  for (Spot bad : {Spot{0}, Spot{-1}, Spot{NAN}, Spot{INFINITY}, Spot{32, 0}, Spot{32, 1}, Spot{32, -0.5f},
                   Spot{32, NAN}}) {
    CHECK_THROWS_AS(glint::place(t.view(), vec3(0, 0, 1), bad, std::span(&out, 1)), std::invalid_argument);
    CHECK(out == Placement(9));
  }
  CHECK(glint::to_string(Placement::inside_crossing) == "inside_crossing");
  CHECK(glint::to_string(Placement::covering) == "covering");
}

TEST_CASE("Monte Carlo against the double model: never `outside` where the spot touches") {
  std::mt19937_64 rng(77);
  glint::test::Soa s;
  std::vector<Spot> spots;
  const int n = 150000;
  for (int i = 0; i < n; ++i) {
    const double radius = glint::test::log_uniform(rng, 0.1 * kDeg, 45.0 * kDeg);
    const auto t = glint::test::random_triangle(rng, radius, i % 7 == 0);
    // Half the spots of shininess 1 to 2000, half sized like the triangle.
    const Spot spot = i % 2 ? Spot{float(glint::test::log_uniform(rng, 1.0, 2000.0))}
                            : spot_of_radius(radius * glint::test::uniform(rng, 0.05, 2.0));
    const double rho = glint::spot_radius(spot);
    // h around the triangle, out to beyond the spot's reach.
    const vec3 h = i % 4 == 0 ? glint::test::adversarial_h(rng, t, glint::test::uniform_int(rng, glint::test::adversarial_kind_count()))
                              : glint::test::random_in_cap(rng, glint::test::centre(t), std::min(3.0, 1.2 * (radius + rho)));
    s.push(t.a, t.b, t.c, h);
    spots.push_back(spot);
  }
  long counts[5] = {}, wrong_outside = 0, wrong_inside = 0, inside_not_exact = 0, loose_outside = 0, clear_away = 0;
  std::vector<std::uint8_t> exact(s.size());
  glint::detect(glint::Method::exact, s.view(), s.h_view(), exact);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const vec3 a = s.corner(i, 0), b = s.corner(i, 1), c = s.corner(i, 2), h = s.h(i);
    const Placement p = place1(a, b, c, h, spots[i]);
    counts[int(p)]++;
    const auto g = glint::test::spot_geometry(a, b, c, h);
    const double rho = glint::spot_radius(spots[i]);
    if (g.to_triangle <= rho && p == Placement::outside) {
      ++wrong_outside;
      if (wrong_outside < 5) MESSAGE("outside but touching: " << s.describe(i) << " rho " << rho);
    }
    if (g.h_inside && !(p == Placement::inside || p == Placement::inside_crossing || p == Placement::covering))
      ++wrong_inside;
    if ((p == Placement::inside || p == Placement::inside_crossing) && !exact[i]) ++inside_not_exact;
    // Tightness: clearly away (by 1e-4 rad) and not covering -> outside.
    if (!g.h_inside && g.to_triangle > rho + 1e-4 && g.to_far_corner > rho) {
      ++clear_away;
      loose_outside += p != Placement::outside;
      if (p != Placement::outside && loose_outside < 6)
        MESSAGE("clearly away but " << glint::to_string(p) << ": " << s.describe(i) << " rho " << rho
                                    << " distance " << g.to_triangle);
    }
  }
  std::printf("placement over %d cases:", n);
  for (int k = 0; k < 5; ++k) std::printf(" %s %ld", std::string(glint::to_string(Placement(k))).c_str(), counts[k]);
  std::printf("\n  clearly away %ld, of which not `outside` %ld\n", clear_away, loose_outside);
  CHECK(wrong_outside == 0);
  CHECK(wrong_inside == 0);
  CHECK(inside_not_exact == 0);
  for (long k : counts) CHECK(k > 100);
  CHECK(double(loose_outside) <= 0.0005 * double(clear_away));
}

TEST_CASE("class shares on a sphere tessellated into ~1° triangles, shininess 32 and 512") {
  // An icosphere subdivided 6 times: 81,920 triangles, edges ~1°, normals = positions.
  glint::tools::Mesh m = glint::tools::bumpy_sphere(6);
  for (auto& n : m.normals) n = glm::normalize(glm::vec3(n.x, n.y, n.z));
  const auto tris = glint::TriangleNormals::gather(m.normals, m.indices);
  const vec3 h = glm::normalize(vec3(0.3f, 0.5f, 0.8f));
  std::vector<Placement> out(tris.size());
  for (float shininess : {32.0f, 512.0f}) {
    glint::place(tris.view(), h, Spot{shininess}, out);
    long counts[5] = {};
    for (Placement p : out) counts[int(p)]++;
    std::printf("%zu triangles of ~1°, shininess %g (rho %.2f°):", tris.size(), shininess,
                glint::spot_radius({shininess}) / kDeg);
    for (int k = 0; k < 5; ++k)
      std::printf(" %s %.3f%%", std::string(glint::to_string(Placement(k))).c_str(),
                  100.0 * double(counts[k]) / double(tris.size()));
    std::printf("\n");
    CHECK(counts[int(Placement::outside)] > 0);
    CHECK(counts[int(Placement::covering)] > 0);
    // The triangles holding h are lit, never `outside`.
    const auto v = tris.view();
    for (std::size_t i = 0; i < tris.size(); ++i)
      if (glint::test::inside_double({v.ax[i], v.ay[i], v.az[i]}, {v.bx[i], v.by[i], v.bz[i]},
                                     {v.cx[i], v.cy[i], v.cz[i]}, h).value_or(false))
        CHECK(out[i] == Placement::covering);
  }
}
