// The rounding margins of kernels/margins.hpp and the index's filing
// allowances (src/region_caps.hpp), tried at the rounding scale:
// - the worst-case corpus tests/data/margins/ (written by glint_margin_search,
//   tests/margin_search.cpp): on every case the kernel's rounding stays within
//   its margin (closeness <= 1: no miss), and per check the worst case uses at
//   least a quarter of it (closeness >= 0.25: no margin is more than 4x looser
//   than a constructible case, so cutting it to a quarter fails here);
// - the same cases through the public API on every ISA, fused and prepared,
//   uniform and per-triangle h, and through the index: no miss;
// - a short fresh search of every check finds no miss either;
// - h just inside an edge or a corner by 1e-10 to 1e-6 rad (below and around
//   float resolution), judged by the exact oracle: no miss on any ISA.
// GLINT_TEST_SMALL=1 (the emulated AArch64 run) shortens the fresh search and
// the near-boundary corpus.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "glint/glint.hpp"
#include "support/generators.hpp"
#include "support/margin_corpus.hpp"
#include "support/margin_search.hpp"
#include "support/small_run.hpp"
#include "support/soa.hpp"

using namespace glint::test;
using namespace glint::test::margins;
using glint::Method;

namespace {

std::vector<Found> committed(Check check) {
  return corpus::read(std::string(GLINT_TEST_DATA) + "/margins/" + std::string(name(check)) + ".txt");
}

Soa soa_of(const std::vector<Found>& cases) {
  Soa s;
  for (const Found& f : cases) s.push(f.input.a, f.input.b, f.input.c, f.input.h);
  return s;
}

// Every way the public API can answer detect(m) for these cases, on `isa`.
// Uniform h is tried on each case alone, for the first `uniform_cases` cases.
std::vector<std::vector<std::uint8_t>> every_detect(glint::Isa isa, Method m, const Soa& s, std::size_t uniform_cases) {
  glint::force_isa(isa);
  std::vector<std::vector<std::uint8_t>> outs;
  std::vector<std::uint8_t> out(s.size());
  glint::detect(m, s.view(), s.h_view(), out);
  outs.push_back(out);
  const glint::Prepared p = glint::prepare(m, s.view());
  glint::detect(p, s.h_view(), out);
  outs.push_back(out);
  // Uniform h: each case alone, fused and prepared.
  std::vector<std::uint8_t> fused(s.size(), 1), prepared(s.size(), 1);
  for (std::size_t i = 0; i < std::min(s.size(), uniform_cases); ++i) {
    Soa one;
    one.push(s.corner(i, 0), s.corner(i, 1), s.corner(i, 2), s.h(i));
    std::uint8_t byte = 0xAB;
    glint::detect(m, one.view(), s.h(i), std::span(&byte, 1));
    fused[i] = byte;
    glint::detect(glint::prepare(m, one.view()), s.h(i), std::span(&byte, 1));
    prepared[i] = byte;
  }
  outs.push_back(fused);
  outs.push_back(prepared);
  return outs;
}

constexpr const char* kWays[] = {"fused, per-triangle h", "prepared, per-triangle h", "fused, uniform h",
                                 "prepared, uniform h"};

void require_accepted(Method m, const Soa& s, const char* what, std::size_t uniform_cases = SIZE_MAX) {
  for (glint::Isa isa : glint::supported_isas()) {
    const auto outs = every_detect(isa, m, s, uniform_cases);
    for (std::size_t w = 0; w < outs.size(); ++w)
      for (std::size_t i = 0; i < s.size(); ++i) {
        if (outs[w][i] == 1) continue;
        FAIL_CHECK(what << ": " << glint::to_string(m) << " misses on " << glint::to_string(isa) << " ("
                        << kWays[w] << "): " << s.describe(i));
      }
  }
  glint::reset_isa();
}

// The least worst-case closeness each check's corpus must show. The goal is
// 0.25 for every margin (none more than 4x looser than a case the search can
// construct, so that cutting it to a quarter fails here): met by exact's
// margins (exact_corner, exact_edge, degenerate_area, exact_length_slack),
// place's corner margins (spot_relative, spot_absolute), glint::Mesh's
// turn_absolute, turn_relative, limit_relative, beyond_* and cluster_cosine,
// and the index's filing allowances (src/region_caps.hpp), and the
// great-circle test's spot_corner, spot_edge since spot_corner's recount
// (docs/margins.md §5), and safe's since its recount (docs/margins.md §4:
// 25u + 3.5u/S, was 34u + 6u/S). safe's closeness is the share of mu that
// the hull point's, b's and h's roundings use, (e_J + r_b - e_h) / mu; real
// roundings reach about 7.8u of a small triangle's 26.75u (0.291). A
// quarter of safe's margin is also caught by its proof
// (test_safe_enclosure.cpp).
double required(Check check) {
  switch (check) {
    case Check::exact_edge:
    case Check::exact_det:
    case Check::mesh_turn_absolute:
    case Check::mesh_turn_relative:
    case Check::mesh_limit:
    case Check::cap_exact:
    case Check::cap_projected:
    case Check::cap_cone: return 0.25;
    case Check::mesh_cluster: return 0.25;  // cluster_cosine 18u (docs/margins.md §6)
    case Check::mesh_beyond: return 0.25;
    // cone_absolute 8.5u (docs/margins.md §3): the search reaches 0.279, on
    // caps below a u where h's and the axis's lengths cross the chord. Those
    // cases' h reads at most 1.6u beyond the farthest corner's own reading,
    // less than the 2.1u a quarter of the margin leaves, so that cut is caught
    // by the proof's enclosure (test_cone_enclosure.cpp), not here.
    case Check::cone: return 0.25;
    case Check::safe_line: return 0.25;
    // spot_corner: spot_relative 8u, spot_absolute 9u (docs/margins.md §5),
    // the search reaches 0.276. spot_between 11u: 0.253 from its built
    // starts (h on the exact boundary at p's end, p's turn along the arc, h's
    // against it; docs/margins.md §7). spot_arc, spot_corner 4u: 0.264 from
    // its built starts (the spot tuned to h's sine, every rounding pushing
    // |n . h| one way).
    case Check::spot_corner: return 0.25;
    case Check::spot_between: return 0.25;
    case Check::spot_arc: return 0.25;
    default: return 0.25;
  }
}

}  // namespace

TEST_CASE("worst-case corpus: no case exceeds its margin, and every margin is within 4x of its worst case") {
  std::printf("%-19s %6s %12s %12s\n", "check", "cases", "worst", "as written");
  for (Check check : all_checks) {
    CAPTURE(name(check));
    const auto cases = committed(check);
    REQUIRE(!cases.empty());
    double worst = -1e300, written = -1e300;
    for (const Found& f : cases) {
      const auto c = closeness(check, f.input);
      REQUIRE(c.has_value());  // still a case of its check
      CHECK(*c <= 1.0);
      worst = std::max(worst, *c);
      written = std::max(written, f.closeness);
    }
    std::printf("%-19s %6zu %12.4f %12.4f\n", std::string(name(check)).c_str(), cases.size(), worst, written);
    CHECK(worst >= required(check));
  }
}

TEST_CASE("worst-case corpus through the public API: every ISA, fused and prepared, and the index") {
  // h truly inside: accepted by the methods whose margins the case tries.
  require_accepted(Method::exact, soa_of(committed(Check::exact_edge)), "exact_edge");
  require_accepted(Method::safe, soa_of(committed(Check::exact_edge)), "exact_edge");
  require_accepted(Method::cone, soa_of(committed(Check::cone)), "cone");
  require_accepted(Method::safe, soa_of(committed(Check::safe_line)), "safe_line");
  // The spot truly reaches a corner or an arc: never `outside`.
  for (Check check : {Check::spot_corner, Check::spot_arc, Check::spot_between}) {
    for (const Found& f : committed(check)) {
      Soa one;
      one.push(f.input.a, f.input.b, f.input.c, f.input.h);
      const glint::Spot spot{f.input.shininess, f.input.cutoff};
      for (glint::Isa isa : glint::supported_isas()) {
        glint::force_isa(isa);
        glint::Placement uniform{}, varying{};
        glint::place(one.view(), f.input.h, spot, std::span(&uniform, 1));
        glint::place(one.view(), one.h_view(), spot, std::span(&varying, 1));
        CAPTURE(name(check));
        CAPTURE(glint::to_string(isa));
        CAPTURE(one.describe(0));
        CHECK(uniform != glint::Placement::outside);
        CHECK(varying != glint::Placement::outside);
      }
    }
  }
  glint::reset_isa();
  // The caps' cases: the index reads every triangle the scan accepts.
  for (auto [check, method] : {std::pair{Check::cap_exact, Method::exact}, std::pair{Check::cap_projected, Method::safe},
                               std::pair{Check::cap_cone, Method::exact}}) {
    const Soa s = soa_of(committed(check));
    const glint::NormalIndex index = glint::NormalIndex::build(method, s.view());
    for (std::size_t i = 0; i < s.size(); ++i) {
      std::vector<std::uint8_t> scan(s.size());
      glint::detect(method, s.view(), s.h(i), scan);
      std::vector<std::uint32_t> hits;
      index.query(s.h(i), hits);
      CAPTURE(name(check));
      CAPTURE(s.describe(i));
      for (std::size_t j = 0; j < s.size(); ++j)
        if (scan[j]) CHECK(std::find(hits.begin(), hits.end(), std::uint32_t(j)) != hits.end());
    }
  }
}

TEST_CASE("a fresh worst-case search finds no case beyond its margin") {
  const int starts = small_run() ? 4 : 40, steps = small_run() ? 300 : 1500;
  for (Check check : all_checks) {
    const auto found = search::run(check, 7, starts, steps);
    CAPTURE(name(check));
    REQUIRE(!found.empty());
    std::printf("%-19s fresh search (%d x %d steps): worst %.4f\n", std::string(name(check)).c_str(), starts, steps,
                found.front().closeness);
    CHECK(found.front().closeness <= 1.0);
  }
}

TEST_CASE("h just inside an edge or a corner by 1e-10 to 1e-6 rad: no miss on any ISA, fused and prepared") {
  std::mt19937_64 rng(1010);
  const std::size_t n = small_run() ? 4000 : 60000;
  Soa s;
  long truly_inside = 0;
  for (std::size_t i = 0; s.size() < n && i < 20 * n; ++i) {
    const Tri t = random_triangle(rng, log_uniform(rng, 1e-4, 1.0), i % 4 == 0);
    const auto v = glint::test::detail::corners_d(t);
    const int e = uniform_int(rng, 3);
    const glm::dvec3 P = v[e], Q = v[(e + 1) % 3], R = v[(e + 2) % 3];
    const glm::dvec3 n_pq = glint::test::detail::inward_normal(P, Q, R);
    const double delta = log_uniform(rng, 1e-10, 1e-6);
    glm::dvec3 h;
    if (i % 2) {  // inside an edge, at a random point along it
      const double along = uniform01(rng), L = glint::test::detail::angle_d(P, Q);
      const glm::dvec3 F = std::cos(along * L) * P + std::sin(along * L) * glint::test::detail::tangent_towards(P, Q);
      h = std::cos(delta) * F + std::sin(delta) * n_pq;
    } else {  // inside the corner P, along its bisector
      double alpha;
      glm::dvec3 bisector;
      glint::test::detail::corner_wedge(P, Q, R, alpha, bisector);
      h = std::cos(delta) * P + std::sin(delta) * bisector;
    }
    const glm::vec3 hf = glint::test::detail::to_f(glm::normalize(h));
    // Only the h that the exact oracle puts inside (float rounding moves h
    // by up to 6e-8 rad, so many of the smaller offsets land outside).
    if (!inside_double(t.a, t.b, t.c, hf).value_or(false)) continue;
    ++truly_inside;
    s.push(t.a, t.b, t.c, hf);
  }
  MESSAGE(truly_inside << " truly inside h within 1e-10..1e-6 rad of an edge or corner");
  REQUIRE(s.size() > n / 2);
  for (Method m : {Method::safe, Method::exact, Method::cone}) require_accepted(m, s, "near the boundary", 3000);
  // place: h inside, so the spot lies on the triangle: never `outside`.
  for (glint::Isa isa : glint::supported_isas()) {
    glint::force_isa(isa);
    std::vector<glint::Placement> out(s.size());
    glint::place(s.view(), s.h_view(), glint::Spot{64.0f}, out);
    CAPTURE(glint::to_string(isa));
    CHECK(std::count(out.begin(), out.end(), glint::Placement::outside) == 0);
  }
  glint::reset_isa();
}
