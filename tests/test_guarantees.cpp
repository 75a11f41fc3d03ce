// The guarantees of docs/method.md §5, checked against the independent oracle of
// tests/support/oracle.hpp (exact sign of double-precision triple products
// on the float inputs):
// - safe, exact and cone never reject an h that is truly inside, over more
//   than 10^6 random triangles of radius 0.1° to 60° with h in a cap around
//   them and on, just inside and just outside their edges and corners;
// - exact and safe are tight: per radius bucket, accepted / truly inside.
// paper and paper_xoy miss (docs/method.md §4): their rates are printed.
#include <doctest/doctest.h>

#include <cstdio>
#include <random>
#include <vector>

#include "glint/glint.hpp"
#include "support/generators.hpp"
#include "support/oracle.hpp"
#include "support/soa.hpp"

using glint::Method;
using namespace glint::test;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Tally {
  long inside = 0;
  long accepted[5] = {};
  long missed[5] = {};
};

// Runs every method on the corpus and compares with the oracle.
Tally tally(const Soa& s) {
  std::vector<signed char> truth(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto in = inside_double(s.corner(i, 0), s.corner(i, 1), s.corner(i, 2), s.h(i));
    truth[i] = in ? (*in ? 1 : 0) : -1;  // -1: degenerate for the oracle, not counted
  }
  Tally t;
  for (std::size_t i = 0; i < s.size(); ++i) t.inside += truth[i] == 1;
  std::vector<std::uint8_t> out(s.size());
  for (Method m : glint::all_methods) {
    const auto k = static_cast<int>(m);
    glint::detect(m, s.view(), s.h_view(), out);
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (truth[i] < 0) continue;
      t.accepted[k] += out[i];
      t.missed[k] += truth[i] == 1 && out[i] == 0;
    }
  }
  return t;
}

}  // namespace

TEST_CASE("safe, exact and cone never miss: 1.2M random and adversarial cases") {
  std::mt19937_64 rng(424242);
  Soa s;
  const std::size_t n = 1200000;
  for (std::size_t i = 0; i < n; ++i) {
    const double radius = log_uniform(rng, 0.1 * kDeg, 60.0 * kDeg);
    const Tri t = random_triangle(rng, radius, i % 8 == 0);
    const glm::vec3 h = i % 5 < 2 ? random_in_cap(rng, centre(t), 1.5 * radius)
                                  : adversarial_h(rng, t, uniform_int(rng, adversarial_kind_count()));
    s.push(t.a, t.b, t.c, h);
  }
  const Tally t = tally(s);
  std::printf("%zu cases, %ld truly inside\n", n, t.inside);
  std::printf("%-10s %10s %10s %14s\n", "method", "missed", "miss rate", "accepted/true");
  for (Method m : glint::all_methods) {
    const auto k = static_cast<int>(m);
    std::printf("%-10s %10ld %9.3f%% %14.3f\n", std::string(glint::to_string(m)).c_str(), t.missed[k],
                100.0 * double(t.missed[k]) / double(t.inside), double(t.accepted[k]) / double(t.inside));
  }
  CHECK(t.inside > 300000);
  CHECK(t.missed[int(Method::safe)] == 0);
  CHECK(t.missed[int(Method::exact)] == 0);
  CHECK(t.missed[int(Method::cone)] == 0);
  // The reproductions do miss, as docs/method.md §4 says they do.
  CHECK(t.missed[int(Method::paper)] > 0);
  CHECK(t.missed[int(Method::paper_xoy)] > t.missed[int(Method::paper)]);
}

TEST_CASE("tightness per radius bucket, h in a cap 1.5x the radius") {
  std::printf("%8s %9s %9s %9s %9s %9s %9s %9s\n", "radius", "inside", "xoy miss", "paper miss",
              "paper", "safe", "exact", "cone");
  for (double radius_deg : {0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 45.0}) {
    std::mt19937_64 rng(std::uint64_t(radius_deg * 1000));
    Soa s;
    const double radius = radius_deg * kDeg;
    for (int i = 0; i < 400000; ++i) {
      const Tri t = random_triangle(rng, radius);
      s.push(t.a, t.b, t.c, random_in_cap(rng, centre(t), 1.5 * radius));
    }
    const Tally t = tally(s);
    const auto ratio = [&](Method m) { return double(t.accepted[int(m)]) / double(t.inside); };
    const auto miss = [&](Method m) { return 100.0 * double(t.missed[int(m)]) / double(t.inside); };
    std::printf("%7.1f° %9ld %8.2f%% %9.2f%% %9.3f %9.3f %9.3f %9.3f\n", radius_deg, t.inside,
                miss(Method::paper_xoy), miss(Method::paper), ratio(Method::paper),
                ratio(Method::safe), ratio(Method::exact), ratio(Method::cone));
    CAPTURE(radius_deg);
    CHECK(t.inside > 20000);
    CHECK(ratio(Method::exact) <= 1.005);  // docs/margins.md: exact dilates by ~10u in angle
    if (radius_deg <= 5.0) CHECK(ratio(Method::safe) <= 1.06);
    CHECK(t.missed[int(Method::safe)] == 0);
    CHECK(t.missed[int(Method::exact)] == 0);
    CHECK(t.missed[int(Method::cone)] == 0);
  }
}
