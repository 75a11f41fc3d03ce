// Per-ISA conformance: `glint_conformance ISA` runs every method and entry
// point on ISA and on Isa::scalar and requires identical bytes, over a random
// set of 10^6 triangles, an adversarial corpus of special values, and every
// awkward count and alignment. Exit code 77 (CTest: skipped) when this CPU
// lacks ISA: an ISA that cannot run is reported, never silently passed.
// (tests/CMakeLists.txt registers only the ISAs of the build: x86-64's three,
// or neon on AArch64.) glint::Mesh's part is tests/conformance_mesh.cpp.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "glint/glint.hpp"
#include "support/conformance.hpp"
#include "support/generators.hpp"
#include "support/soa.hpp"

namespace glint::test {
Isa g_isa = Isa::scalar;
std::size_t g_random_count = 1000000;
}  // namespace glint::test

using glint::Isa;
using glint::Method;
using glint::test::g_isa;
using glint::test::g_random_count;
using glint::test::Soa;

namespace {

std::vector<std::uint8_t> run_on(Isa isa, Method m, const Soa& s, const glm::vec3* uniform_h) {
  glint::force_isa(isa);
  REQUIRE(glint::active_isa() == isa);
  std::vector<std::uint8_t> out(s.size(), 0xAB);
  if (uniform_h)
    glint::detect(m, s.view(), *uniform_h, out);
  else
    glint::detect(m, s.view(), s.h_view(), out);
  return out;
}

// First index where the two paths differ, or -1.
long first_difference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) return long(i);
  return -1;
}

std::vector<std::uint8_t> run_prepared(Isa prepare_on, Isa frame_on, Method m, const Soa& s,
                                       const glm::vec3* uniform_h) {
  glint::force_isa(prepare_on);
  const glint::Prepared p = glint::prepare(m, s.view());
  REQUIRE(p.size() == s.size());
  glint::force_isa(frame_on);
  std::vector<std::uint8_t> out(s.size(), 0xAB);
  if (uniform_h)
    glint::detect(p, *uniform_h, out);
  else
    glint::detect(p, s.h_view(), out);
  return out;
}

// The prepared form, prepared and evaluated on the ISA under test, and
// prepared on scalar then evaluated on it (so the prepared data itself must
// match across ISAs), against the fused scalar reference.
void require_prepared_identical(const Soa& s, const char* corpus, const std::vector<glm::vec3>& uniform_hs) {
  for (Method m : glint::all_methods) {
    CAPTURE(glint::to_string(m));
    CAPTURE(corpus);
    std::vector<const glm::vec3*> hs = {nullptr};
    for (const glm::vec3& h : uniform_hs) hs.push_back(&h);
    for (const glm::vec3* h : hs) {
      const auto expect = run_on(Isa::scalar, m, s, h);
      for (Isa prepare_on : {g_isa, Isa::scalar}) {
        const auto got = run_prepared(prepare_on, g_isa, m, s, h);
        const long at = first_difference(expect, got);
        if (at >= 0)
          MESSAGE("prepared on " << std::string(glint::to_string(prepare_on))
                                 << std::string(h ? " uniform h" : " per-triangle h")
                                 << " differs at " << at << ": " << s.describe(std::size_t(at)));
        CHECK(at == -1);
      }
    }
  }
}

std::vector<glint::Placement> place_on(Isa isa, const Soa& s, glint::Spot spot, const glm::vec3* uniform_h) {
  glint::force_isa(isa);
  std::vector<glint::Placement> out(s.size(), glint::Placement(0xAB));
  if (uniform_h)
    glint::place(s.view(), *uniform_h, spot, out);
  else
    glint::place(s.view(), s.h_view(), spot, out);
  return out;
}

void require_place_identical(const Soa& s, const char* corpus, const std::vector<glm::vec3>& uniform_hs) {
  for (glint::Spot spot : {glint::Spot{1.0f}, glint::Spot{32.0f}, glint::Spot{512.0f, 0.01f}, glint::Spot{1e5f}}) {
    CAPTURE(spot.shininess);
    CAPTURE(corpus);
    std::vector<const glm::vec3*> hs = {nullptr};
    for (const glm::vec3& h : uniform_hs) hs.push_back(&h);
    for (const glm::vec3* h : hs) {
      const auto expect = place_on(Isa::scalar, s, spot, h);
      const auto got = place_on(g_isa, s, spot, h);
      long at = -1;
      for (std::size_t i = 0; i < expect.size() && at < 0; ++i)
        if (expect[i] != got[i]) at = long(i);
      if (at >= 0)
        MESSAGE("place" << (h ? " uniform h" : " per-triangle h") << " differs at " << at << ": "
                        << s.describe(std::size_t(at)) << " scalar " << glint::to_string(expect[std::size_t(at)])
                        << " vs " << glint::to_string(got[std::size_t(at)]));
      CHECK(at == -1);
    }
  }
}

void require_identical(const Soa& s, const char* corpus, const std::vector<glm::vec3>& uniform_hs) {
  require_prepared_identical(s, corpus, uniform_hs);
  require_place_identical(s, corpus, uniform_hs);
  for (Method m : glint::all_methods) {
    CAPTURE(glint::to_string(m));
    CAPTURE(corpus);
    const auto expect = run_on(Isa::scalar, m, s, nullptr);
    const auto got = run_on(g_isa, m, s, nullptr);
    const long at = first_difference(expect, got);
    if (at >= 0) {
      const auto i = std::size_t(at);
      MESSAGE("per-triangle h differs at " << i << ": " << s.describe(i) << " scalar "
                                           << int(expect[i]) << " " << glint::to_string(g_isa)
                                           << " " << int(got[i]));
    }
    CHECK(at == -1);
    for (const glm::vec3& h : uniform_hs) {
      const auto e = run_on(Isa::scalar, m, s, &h);
      const auto g = run_on(g_isa, m, s, &h);
      const long u = first_difference(e, g);
      if (u >= 0)
        MESSAGE("uniform h (" << h.x << "," << h.y << "," << h.z << ") differs at " << u << ": "
                              << s.describe(std::size_t(u)));
      CHECK(u == -1);
    }
  }
}

}  // namespace

TEST_CASE("random triangles, radii 0.1° to 90°") {
  std::mt19937_64 rng(20261213);
  const Soa s = glint::test::random_corpus(rng, g_random_count);
  std::vector<glm::vec3> hs;
  for (int i = 0; i < 3; ++i) hs.push_back(glint::test::detail::to_f(glint::test::random_unit_d(rng)));
  require_identical(s, "random", hs);
}

TEST_CASE("adversarial corpus") {
  const Soa s = glint::test::adversarial_corpus();
  MESSAGE(s.size() << " adversarial triangles");
  require_identical(s, "adversarial", glint::test::special_vectors());
}

TEST_CASE("every count from 0 to 40 and 2^k +- 1, every offset from alignment") {
  std::mt19937_64 rng(7);
  const Soa pool = glint::test::random_corpus(rng, 5000);
  std::vector<std::size_t> counts;
  for (std::size_t n = 0; n <= 40; ++n) counts.push_back(n);
  for (int k = 6; k <= 12; ++k) counts.insert(counts.end(), {(1u << k) - 1, 1u << k, (1u << k) + 1});
  const glm::vec3 h = pool.h(0);
  for (std::size_t count : counts) {
    for (std::size_t offset = 0; offset < 16; ++offset) {
      // Each array its own exact-size allocation, so an out-of-bounds read is
      // a sanitizer report; `out` carries guard bytes after `count`.
      const glint::test::OffsetSoa o(pool, count, offset);
      for (Method m : glint::all_methods) {
        for (bool uniform : {true, false}) {
          std::vector<std::uint8_t> expect(count + 8, 0xAB), got(count + 8, 0xAB), prep(count + 8, 0xAB);
          for (auto [isa, out] : {std::pair{Isa::scalar, &expect}, std::pair{g_isa, &got}}) {
            glint::force_isa(isa);
            if (uniform)
              glint::detect(m, o.view(), h, std::span(*out));
            else
              glint::detect(m, o.view(), o.h_view(), std::span(*out));
          }
          const glint::Prepared p = glint::prepare(m, o.view());
          if (uniform)
            glint::detect(p, h, std::span(prep));
          else
            glint::detect(p, o.h_view(), std::span(prep));
          CAPTURE(count);
          CAPTURE(offset);
          CHECK(first_difference(expect, got) == -1);
          CHECK(first_difference(expect, prep) == -1);
          for (std::size_t g = count; g < count + 8; ++g) CHECK((got[g] == 0xAB && prep[g] == 0xAB));
        }
      }
      for (bool uniform : {true, false}) {
        std::vector<glint::Placement> expect(count + 8, glint::Placement(0xAB)), got = expect;
        for (auto [isa, out] : {std::pair{Isa::scalar, &expect}, std::pair{g_isa, &got}}) {
          glint::force_isa(isa);
          if (uniform)
            glint::place(o.view(), h, glint::Spot{64.0f}, std::span(*out));
          else
            glint::place(o.view(), o.h_view(), glint::Spot{64.0f}, std::span(*out));
        }
        CAPTURE(count);
        CAPTURE(offset);
        CHECK(expect == got);
        for (std::size_t g = count; g < count + 8; ++g) CHECK(got[g] == glint::Placement(0xAB));
      }
    }
  }
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s ISA [--small] [doctest options]\n"
                         "  ISA: sse4_1, avx2, avx512 (x86-64 builds) or neon (AArch64 builds)\n", argv[0]);
    return 2;
  }
  const auto isa = glint::parse_isa(argv[1]);
  if (!isa) {
    std::fprintf(stderr, "unknown ISA '%s'\n", argv[1]);
    return 2;
  }
  const auto supported = glint::supported_isas();
  if (std::find(supported.begin(), supported.end(), *isa) == supported.end()) {
    std::printf("SKIPPED: this build or CPU does not support %s\n", argv[1]);
    return 77;
  }
  g_isa = *isa;
  int first = 2;
  if (argc > 2 && std::string(argv[2]) == "--small") {  // for slow emulated or sanitized runs
    g_random_count = 100000;
    first = 3;
  }
  std::printf("conformance of %s against scalar\n", argv[1]);
  doctest::Context context;
  context.applyCommandLine(argc - first + 1, argv + first - 1);
  const int rc = context.run();
  glint::reset_isa();
  return rc;
}
