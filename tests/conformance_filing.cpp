// Per-ISA conformance of the index's SIMD filing caps (part of
// glint_conformance): detail::file_triangles with the ISA under test against
// the scalar ISA's, whose table has no file_caps (src/index_filing.cpp's
// scalar filing decides every triangle). Every cap's stored centre, radius
// and "inside" flag, every route and every second cap must be equal bit for
// bit: the SIMD lanes repeat the scalar double arithmetic operation by
// operation (kernels/simd/filing.hpp), so the proofs of docs/index.md §2
// cover them unchanged. And the SIMD caps must really decide: on mesh-like
// triangles at most a tenth may be left to the scalar filing.
// The stored caps are floats, which hide most one-ulp differences in the
// double arithmetic and every lane wrongly left to the scalar code (it then
// writes the right cap itself): the second test calls file_caps directly and
// compares each lane's double cap and verdict with src/region_caps.cpp's.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>

#include <glm/geometric.hpp>

#include "dispatch/kernels.hpp"
#include "src/index_filing.hpp"
#include "src/region_caps.hpp"
#include "support/conformance.hpp"
#include "support/generators.hpp"
#include "support/soa.hpp"

namespace {

using glint::Isa;
using glint::Method;

// The stored fields' bits (not the struct's padding).
bool same(const glint::detail::StoredCap& x, const glint::detail::StoredCap& y) {
  return !std::memcmp(x.centre, y.centre, sizeof x.centre) && !std::memcmp(&x.radius, &y.radius, sizeof x.radius) &&
         x.holds_inside == y.holds_inside;
}

std::size_t first_cap_mismatch(const glint::detail::Filings& a, const glint::detail::Filings& b, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (!same(a.caps[i], b.caps[i]) || a.route[i] != b.route[i]) return i;
  return n;
}

// The filings of `s` with the ISA under test and with the scalar ISA; returns
// the share of triangles the scalar filing decided under the ISA.
double require_same_filings(const glint::test::Soa& s, Method m, const std::string& corpus) {
  CAPTURE(corpus);
  CAPTURE(glint::to_string(m));
  const std::size_t n = s.size();
  glint::force_isa(Isa::scalar);
  const glint::detail::Filings expect = glint::detail::file_triangles(m, s.view());
  glint::force_isa(glint::test::g_isa);
  const glint::detail::Filings got = glint::detail::file_triangles(m, s.view());
  CHECK(expect.scalar_filed == n);
  const std::size_t at = first_cap_mismatch(got, expect, n);
  if (at < n) {
    CAPTURE(s.describe(at));
    const glint::detail::StoredCap &g = got.caps[at], &e = expect.caps[at];
    CAPTURE(g.centre[0]);
    CAPTURE(g.centre[1]);
    CAPTURE(g.centre[2]);
    CAPTURE(g.radius);
    CAPTURE(g.holds_inside);
    CAPTURE(e.centre[0]);
    CAPTURE(e.centre[1]);
    CAPTURE(e.centre[2]);
    CAPTURE(e.radius);
    CAPTURE(e.holds_inside);
    CAPTURE(int(got.route[at]));
    CAPTURE(int(expect.route[at]));
    CHECK(at == n);
  }
  REQUIRE(got.second.size() == expect.second.size());
  for (std::size_t e = 0; e < got.second.size(); ++e) {
    CHECK(got.second[e].first == expect.second[e].first);
    CHECK(same(got.second[e].second, expect.second[e].second));
  }
  return n ? double(got.scalar_filed) / double(n) : 0.0;
}

// Triangles like a tessellated surface's: corner normals 1e-5 to 3° apart
// (log-uniform), a tenth with non-unit corners; and slivers and tiny caps
// mixed in by random_triangle's layouts.
glint::test::Soa mesh_like(std::mt19937_64& rng, std::size_t n) {
  glint::test::Soa s;
  for (std::size_t i = 0; i < n; ++i) {
    const double radius = glint::test::log_uniform(rng, 1e-5, 0.05);
    const glint::test::Tri t = glint::test::random_triangle(rng, radius, i % 10 == 0);
    s.push(t.a, t.b, t.c, t.a);
  }
  return s;
}

// The double bits of a SIMD lane's cap against src/region_caps.cpp's, before
// the build rounds them to float (which would hide most one-ulp differences:
// an operation reordered or a constant changed in its last digits).
bool same_double(double x, double y) { return !std::memcmp(&x, &y, sizeof x); }
bool same_cap(const glint::detail::Cap& want, double cx, double cy, double cz, double r) {
  return same_double(want.centre[0], cx) && same_double(want.centre[1], cy) && same_double(want.centre[2], cz) &&
         same_double(want.radius, r);
}

struct LaneVerdicts {
  std::size_t has_cap = 0, no_cap = 0, scalar = 0;
  std::size_t beyond_series = 0;  // left to the scalar code for enclosing()'s asin alone
  std::size_t scalar_only = 0;     // left to the scalar code's rim_region or lift_holds
};

// file_caps of the ISA under test called directly, chunk by chunk, on the
// prepared forms of `s`; each lane against filing_of's steps
// (src/index_filing.cpp) done here with src/region_caps.cpp: a decided lane's
// centre and radius bit for bit in double, and Verdict::scalar exactly where
// filing_of needs what the lanes do not compute (the cone route, exact's
// two pieces, an enclosing arc beyond the series). With line_shift > 0, safe's
// lines (k, b, code, route) are rotated by that many triangles within each
// chunk before file_caps sees them: forms no triangle has, but file_caps's
// contract is per lane on whatever forms it gets, and only lines and planes of
// different triangles put the two caps' centres far enough apart (chord >
// 1.5) for enclosing()'s arc to leave the series.
LaneVerdicts require_same_lane_caps(const glint::test::Soa& s, Method m, const std::string& corpus,
                                    std::size_t line_shift = 0) {
  namespace filing = glint::detail::filing;
  namespace prepared = glint::prepared;
  CAPTURE(corpus);
  CAPTURE(glint::to_string(m));
  LaneVerdicts count;
  const glint::dispatch::Kernels& k = glint::dispatch::kernels_for(glint::test::g_isa);
  if (!k.file_caps) return count;
  constexpr std::size_t chunk = 2048;
  glint::detail::AlignedFloats lines(6, chunk), planes(12, chunk);
  std::vector<std::uint16_t> flags(chunk);
  std::vector<std::uint8_t> line_route(chunk), plane_route(chunk), verdict(chunk);
  std::vector<double> centre[3], radius(chunk);
  for (auto& c : centre) c.resize(chunk);
  const glint::TriangleNormalsView all = s.view();
  for (std::size_t first = 0; first < s.size(); first += chunk) {
    const std::size_t n = std::min(chunk, s.size() - first);
    const glint::TriangleNormalsView v{all.ax + first, all.ay + first, all.az + first, all.bx + first, all.by + first,
                                       all.bz + first, all.cx + first, all.cy + first, all.cz + first, n};
    if (m == Method::safe)
      k.prepare_projected(Method::safe, v, {{lines[0], lines[1], lines[2]}, {lines[3], lines[4], lines[5]}, flags.data()},
                          line_route.data());
    if (line_shift % n) {
      const std::size_t by = line_shift % n;
      for (int c = 0; c < 6; ++c) std::rotate(lines[c], lines[c] + by, lines[c] + n);
      std::rotate(flags.begin(), flags.begin() + by, flags.begin() + n);
      std::rotate(line_route.begin(), line_route.begin() + by, line_route.begin() + n);
    }
    prepared::ExactPlanes p;
    for (int i = 0; i < 9; ++i) p.normal[i] = planes[i];
    for (int i = 0; i < 3; ++i) p.tolerance[i] = planes[9 + i];
    k.prepare_exact(v, p, plane_route.data());
    const filing::Forms forms{{planes[0], planes[1], planes[2], planes[3], planes[4], planes[5], planes[6], planes[7],
                               planes[8]},
                              {planes[9], planes[10], planes[11]},
                              {lines[0], lines[1], lines[2]},
                              {lines[3], lines[4], lines[5]},
                              flags.data(),
                              line_route.data(),
                              plane_route.data()};
    k.file_caps(m, forms, n, {{centre[0].data(), centre[1].data(), centre[2].data()}, radius.data(), verdict.data()});
    for (std::size_t i = 0; i < n; ++i) {
      float normal[9], tolerance[3];
      for (int c = 0; c < 9; ++c) normal[c] = planes[c][i];
      for (int c = 0; c < 3; ++c) tolerance[c] = planes[9 + c][i];
      const auto exact = glint::detail::exact_region(normal, tolerance);
      const bool use_exact = m == Method::exact || line_route[i] == prepared::to_exact;
      std::optional<glint::detail::Cap> want;
      bool scalar = plane_route[i] == prepared::to_cone || !exact;
      if (!scalar && use_exact) want = exact;
      if (!scalar && !use_exact) {
        const float kl[3] = {lines[0][i], lines[1][i], lines[2][i]}, bl[3] = {lines[3][i], lines[4][i], lines[5][i]};
        bool scalar_only = false;
        const auto projected = glint::detail::projected_region(kl, bl, flags[i], &scalar_only);
        if (scalar_only) {  // rim_region, or nearly parallel lines: the scalar code's
          scalar = true;
          ++count.scalar_only;
        } else if (projected) {
          const glm::dvec3 a(projected->centre[0], projected->centre[1], projected->centre[2]);
          const glm::dvec3 b(exact->centre[0], exact->centre[1], exact->centre[2]);
          scalar = !(glm::length(a - b) / 2 <= 0.75);  // arc_bound's asin branch
          count.beyond_series += scalar;
          want = glint::detail::enclosing(*projected, *exact);
        }
      }
      const std::uint8_t expect = scalar ? filing::scalar : want ? filing::has_cap : filing::no_cap;
      const bool same = verdict[i] == expect &&
                        (expect != filing::has_cap ||
                         same_cap(*want, centre[0][i], centre[1][i], centre[2][i], radius[i]));
      if (!same) {
        CAPTURE(first + i);
        CAPTURE(s.describe(first + i));
        CAPTURE(int(verdict[i]));
        CAPTURE(int(expect));
        CAPTURE(centre[0][i]);
        CAPTURE(centre[1][i]);
        CAPTURE(centre[2][i]);
        CAPTURE(radius[i]);
        REQUIRE(same);
      }
      ++(expect == filing::scalar ? count.scalar : expect == filing::has_cap ? count.has_cap : count.no_cap);
    }
  }
  return count;
}

}  // namespace

TEST_CASE("index filing caps: the ISA's SIMD caps are the scalar filing's, bit for bit") {
  std::mt19937_64 rng(20261216);
  const bool simd = glint::test::g_isa != Isa::scalar;
  const glint::test::Soa random = glint::test::random_corpus(rng, glint::test::g_random_count / 10);  // 10^5; 10^4 with --small
  const glint::test::Soa smooth = mesh_like(rng, glint::test::g_random_count / 10);
  const glint::test::Soa adversarial = glint::test::adversarial_corpus();
  for (Method m : {Method::safe, Method::exact}) {
    require_same_filings(random, m, "random");
    require_same_filings(adversarial, m, "adversarial");
    const double left_to_scalar = require_same_filings(smooth, m, "mesh-like");
    CAPTURE(left_to_scalar);
    CHECK(left_to_scalar <= (simd ? 0.1 : 1.0));
    if (!simd) CHECK(left_to_scalar == 1.0);
  }
  // Chunk and register tails: every count up to two registers past a chunk.
  for (std::size_t count : {std::size_t{1}, std::size_t{3}, std::size_t{7}, std::size_t{17}, std::size_t{2047},
                            std::size_t{2048}, std::size_t{2049}, std::size_t{2063}}) {
    const glint::test::Soa part = mesh_like(rng, count);
    CAPTURE(count);
    require_same_filings(part, Method::safe, "tails");
    require_same_filings(part, Method::exact, "tails");
  }
  glint::force_isa(glint::test::g_isa);
}

TEST_CASE("index filing caps: every SIMD lane's double cap is src/region_caps.cpp's, bit for bit") {
  if (!glint::dispatch::kernels_for(glint::test::g_isa).file_caps) return;  // scalar: no lanes
  std::mt19937_64 rng(20261217);
  const glint::test::Soa random = glint::test::random_corpus(rng, glint::test::g_random_count / 10);
  const glint::test::Soa smooth = mesh_like(rng, glint::test::g_random_count / 10);
  const glint::test::Soa adversarial = glint::test::adversarial_corpus();
  for (Method m : {Method::safe, Method::exact}) {
    for (const auto& [corpus, name] :
         {std::pair{&random, std::string("random")}, std::pair{&smooth, std::string("mesh-like")},
          std::pair{&adversarial, std::string("adversarial")}}) {
      const LaneVerdicts v = require_same_lane_caps(*corpus, m, name);
      CAPTURE(name);
      CAPTURE(glint::to_string(m));
      INFO(name, " ", glint::to_string(m), ": has_cap ", v.has_cap, " no_cap ", v.no_cap, " scalar ", v.scalar,
           " (scalar only ", v.scalar_only, ")");
      CHECK(v.has_cap > 0);  // the comparison reaches decided lanes
      if (m == Method::safe && name == "random") CHECK(v.scalar_only > 0);  // and lanes the lines leave to scalar
    }
  }
  // Lines and planes of different triangles: far-apart caps, enclosing arcs
  // beyond the series (which no real triangle's forms reach: its exact
  // region lies in its lines' cap).
  const LaneVerdicts mixed = require_same_lane_caps(random, Method::safe, "random, lines of other triangles", 1);
  INFO("mixed safe: has_cap ", mixed.has_cap, " no_cap ", mixed.no_cap, " scalar ", mixed.scalar, " (beyond series ",
          mixed.beyond_series, ")");
  CHECK(mixed.has_cap > 0);
  CHECK(mixed.beyond_series > 0);
}
