// Per-ISA conformance of the index's SIMD filing caps (part of
// glint_conformance): detail::file_triangles with the ISA under test against
// the scalar ISA's, whose table has no file_caps (src/index_filing.cpp's
// scalar filing decides every triangle). Every cap's stored centre, radius
// and "inside" flag, every route and every second cap must be equal bit for
// bit: the SIMD lanes repeat the scalar double arithmetic operation by
// operation (kernels/simd/filing.hpp), so the proofs of docs/index.md §2
// cover them unchanged. And the SIMD caps must really decide: on mesh-like
// triangles at most a tenth may be left to the scalar filing.
#include <doctest/doctest.h>

#include <cstring>
#include <random>
#include <string>

#include "src/index_filing.hpp"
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
