// glint::Mesh's bound of how far h turns, at its limit: constructed cases
// where the spot reaches the triangle at exactly one point, at a corner or
// inside an edge, after h has turned by the most the triangle allows (a
// corner at the tangent point of the triangle's ball seen from the light).
// The kernels must keep the triangle when it is lit by 1e-5 rad, and must
// drop it once it is dark by a little more than the slack the derivation
// predicts (docs/mesh.md §3): a bound cut short misses, a bound grown loose
// keeps what it should drop, and either fails here.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "glint/mesh.hpp"
#include "support/generators.hpp"
#include "support/mesh_oracle.hpp"

using glint::Eye;
using glint::Light;
using glint::Mesh;
using glint::Spot;
using glm::dvec3;

namespace {

double chord(double angle) { return 2.0 * std::sin(angle / 2.0); }

dvec3 rotate_towards(const dvec3& from, const dvec3& towards_unit_tangent, double angle) {
  return std::cos(angle) * from + std::sin(angle) * towards_unit_tangent;
}

struct Case {
  std::vector<glm::vec3> positions, normals;
  Light light;
  Eye eye;
  double slack;  // the derivation's widening beyond the true reach, in angle
};

// A triangle inscribed in its ball B(c, r) with corner 0 at the ball's
// tangent point seen from the light (so h turns the most there), normals
// placed so that the nearest approach of h(p) to them is `rho - lit_by`,
// at corner 0's h. `edge`: the nearest normal is inside an edge arc (else
// all three normals are equal: a corner). `eye_at_light`: eye and light at
// one point (h = l), else a distant eye along the light's direction.
Case make_case(std::mt19937_64& rng, double x, double rho, double lit_by, bool edge, bool eye_at_light) {
  const dvec3 c = 3.0 * glint::test::random_unit_d(rng);
  const double r = 0.5, d = r / x;
  const dvec3 u = glint::test::random_unit_d(rng);
  dvec3 e = glm::normalize(glm::cross(u, glint::test::random_unit_d(rng)));
  const dvec3 light = c + d * u;
  const dvec3 a = x * u + std::sqrt(1 - x * x) * e;  // c + r a: the tangent point
  const dvec3 f = glm::normalize(glm::cross(a, glint::test::random_unit_d(rng)));
  Case k;
  for (int i = 0; i < 3; ++i) {
    const double t = 2.0 * M_PI * i / 3.0;
    k.positions.push_back(glm::vec3(c + r * (std::cos(t) * a + std::sin(t) * f)));
  }
  // h at the centre and at corner 0, and the turn between them.
  const dvec3 p0 = c + r * a;
  const dvec3 l0 = glm::normalize(light - p0);
  const dvec3 b = u, g = eye_at_light ? l0 : glm::normalize(l0 + u);
  const double turn = std::atan2(glm::length(glm::cross(b, g)), glm::dot(b, g));
  const dvec3 away = glm::normalize(g - glm::dot(g, b) * b);
  const dvec3 m = rotate_towards(b, away, turn + rho - lit_by);  // nearest normal
  dvec3 na = m, nb = m, nc = m;
  constexpr double half_edge = 0.2;
  if (edge) {
    // na, nb on the great circle through m perpendicular to b-g-m, so m is
    // the arc's point nearest to every h(p); nc beyond the arc.
    const dvec3 along = glm::normalize(glm::cross(b, away));
    na = rotate_towards(m, along, half_edge), nb = rotate_towards(m, -along, half_edge);
    nc = glm::normalize(m + 0.1 * glm::normalize(m - g));
  }
  k.normals = {glm::vec3(na), glm::vec3(nb), glm::vec3(nc)};
  k.light = Light::point(glm::vec3(light));
  k.eye = eye_at_light ? Eye::at(glm::vec3(light)) : Eye::distant(glm::vec3(u));
  // The derivation's bound: sigma = (chord_L + chord_V) / |l + v|, chord_X
  // = x (1 + x^2/2); the reach grows by chord(sigma) in chord (a corner) or
  // the sine by cos(rho) sigma (an edge).
  const double kx = x * (1 + x * x / 2);
  const double sigma = (eye_at_light ? 2 * kx : kx) / 2.0;
  // The kernel keeps a corner within the chord reach, an edge within the
  // sine reach of h at the centre; the slack is how much darker than "just
  // reached" the construction may be and still be kept.
  const double true_reach = rho + turn;
  const double by_chord = 2 * std::asin(std::min(1.0, (chord(rho) + sigma * (1 + sigma * sigma / 2)) / 2));
  if (edge) {
    const double by_sine = std::asin(std::min(1.0, std::sin(rho) + std::cos(rho) * sigma));
    // A corner is at acos(cos(m's distance) cos(half_edge)) (a right angle at m).
    const double by_corner = std::acos(std::min(1.0, std::cos(by_chord) / std::cos(half_edge)));
    k.slack = std::max(by_sine, by_corner) - true_reach;
  } else {
    k.slack = by_chord - true_reach;
  }
  return k;
}

bool kept(const Case& k, double rho) {
  const std::vector<std::uint32_t> indices = {0, 1, 2};
  const Mesh m = Mesh::build(k.positions, k.normals, indices);
  std::uint64_t bit = 0;
  const Spot spot{float(std::log(1.0 / 255.0) / std::log(std::cos(rho)))};
  m.specular_masks(std::span(&k.light, 1), k.eye, spot, std::span(&bit, 1));
  return bit != 0;
}

// rho of the Spot kept() builds (its shininess is a float).
double spot_rho(double rho) {
  const float n = float(std::log(1.0 / 255.0) / std::log(std::cos(rho)));
  return std::acos(std::pow(1.0 / 255.0, 1.0 / double(n)));
}

}  // namespace

TEST_CASE("lit by 1e-5 rad at the limit of h's turn: kept; dark beyond the predicted slack: dropped") {
  std::mt19937_64 rng(17);
  int cases = 0;
  for (double x : {0.05, 0.2, 0.4, 0.7}) {
    for (double rho_wanted : {0.02, 0.15, 0.5}) {
      const double rho = spot_rho(rho_wanted);
      for (bool edge : {false, true}) {
        for (bool eye_at_light : {true, false}) {
          for (int trial = 0; trial < 4; ++trial, ++cases) {
            const std::uint64_t seed = rng();
            std::mt19937_64 a(seed), b(seed);
            const Case lit = make_case(a, x, rho, 1e-5, edge, eye_at_light);
            // The oracle (float inputs, double geometry) agrees it is lit.
            const auto approach = glint::test::closest_approach(
                {lit.positions[0], lit.positions[1], lit.positions[2]},
                {lit.normals[0], lit.normals[1], lit.normals[2]}, {glm::dvec3(lit.light.xyz), 1.0},
                eye_at_light ? glint::test::SourceD{glm::dvec3(lit.eye.xyz), 1.0}
                             : glint::test::SourceD{glm::dvec3(lit.eye.xyz), 0.0},
                glint::test::sample_weights(1));
            CAPTURE(x);
            CAPTURE(rho);
            CAPTURE(edge);
            CAPTURE(eye_at_light);
            REQUIRE(approach);
            REQUIRE(*approach <= rho);
            CHECK(kept(lit, rho));
            // Dark by the predicted slack (plus the margins, a few 1e-6):
            // the bound is no looser than derived.
            const double dark_by = lit.slack * 1.05 + 1e-5;
            const Case dark = make_case(b, x, rho, -dark_by, edge, eye_at_light);
            CHECK(!kept(dark, rho));
          }
        }
      }
    }
  }
  std::printf("turn bound at its limit: %d constructed cases\n", cases);
}

TEST_CASE("a light a few ulps inside the triangle's ball, next to a corner: the turn is unbounded, the triangle kept") {
  // A case where the float sine of the light's sight of the ball rounds to
  // exactly 1 while the light is inside the ball (docs/margins.md §6, "The
  // quotient"): a bound of 48.7° would have been taken for h's turn, which is
  // 84.8° at corner 1. The normals all point along the true h at corner 1, so
  // the spot's centre falls on the triangle there, on every ISA.
  const std::vector<glm::vec3> positions = {{0x1.01edb6p-3f, 0x1.fc7012p-3f, 0x1.889658p-2f},
                                            {-0x1.176e56p-3f, -0x1.47c3b4p-1f, 0x1.df7054p-3f},
                                            {-0x1.3b8776p-3f, 0x1.0f6d22p-2f, 0x1.9dd26p-1f}};
  const glm::vec3 light(-0x1.176e56p-3f, -0x1.47c3b2p-1f, 0x1.df7056p-3f);
  const glm::vec3 eye(-0x1.0ff3fcp+11f, -0x1.1b9994p+13f, -0x1.cfcd64p+11f);
  const dvec3 corner(positions[1]);
  const dvec3 h = glm::normalize(glm::normalize(dvec3(light) - corner) + glm::normalize(dvec3(eye) - corner));
  const std::vector<glm::vec3> normals(3, glm::vec3(h));
  const std::vector<std::uint32_t> indices = {0, 1, 2};
  const Mesh mesh = Mesh::build(positions, normals, indices);
  const Light l = Light::point(light);
  for (const glint::Isa isa : glint::supported_isas()) {
    CAPTURE(glint::to_string(isa));
    glint::force_isa(isa);
    for (const float n : {8.0f, 64.0f, 1024.0f}) {
      CAPTURE(n);
      glint::Placement p = glint::Placement::outside;
      mesh.place(l, Eye::at(eye), Spot{n}, std::span(&p, 1));
      CHECK(p != glint::Placement::outside);
      std::uint64_t bit = 0;
      mesh.specular_masks(std::span(&l, 1), Eye::at(eye), Spot{n}, std::span(&bit, 1));
      CHECK(bit == 1);
    }
  }
  glint::reset_isa();
}
