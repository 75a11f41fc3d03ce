// Prepared mode: sizes, ownership, side tables; halfway vectors.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <glm/geometric.hpp>

#include "glint/glint.hpp"
#include "support/generators.hpp"
#include "support/soa.hpp"

using glint::Method;

TEST_CASE("prepared storage per method, side tables included") {
  std::mt19937_64 rng(3);
  const auto s = glint::test::random_corpus(rng, 20000);
  for (Method m : glint::all_methods) {
    const glint::Prepared p = glint::prepare(m, s.view());
    CAPTURE(glint::to_string(m));
    CHECK(p.method() == m);
    CHECK(p.size() == s.size());
    const std::size_t main = m == Method::exact ? 48 : m == Method::cone ? 16 : 26;
    // Padding to 16 triangles and the side tables add a little.
    CHECK(p.bytes_per_triangle() >= main);
    const std::size_t side = p.cone_side_count() * (16 + 4) + p.exact_side_count() * (48 + 4);
    CHECK(p.memory_bytes() >= s.size() * main + side);
    CHECK(p.memory_bytes() <= (s.size() + 16) * main + side);
    MESSAGE(glint::to_string(m) << ": " << p.bytes_per_triangle() << " bytes/triangle, side tables: "
                                << p.cone_side_count() << " cone, " << p.exact_side_count() << " exact");
    if (m == Method::cone) CHECK(p.cone_side_count() + p.exact_side_count() == 0);
    if (m != Method::safe) CHECK(p.exact_side_count() == 0);
  }
  // Wide triangles (up to 90°) put some safe triangles in the exact side table.
  CHECK(glint::prepare(Method::safe, s.view()).exact_side_count() > 0);
}

// detect(Prepared, one h per triangle) runs the main form, whose side-table
// triangles reject every h, then writes each side table's own verdicts over
// theirs: it must answer exactly as detect() on the normals, side tables
// included. random_corpus's wide triangles fill safe's exact side table, and
// its h (in a cap around each triangle, on its corners and edges) are
// accepted there often enough to see a side table's verdict go missing.
TEST_CASE("prepared detect with one h per triangle equals detect on the normals, side tables included") {
  std::mt19937_64 rng(19);
  const auto s = glint::test::random_corpus(rng, 20000);
  for (Method m : glint::all_methods) {
    CAPTURE(glint::to_string(m));
    const glint::Prepared p = glint::prepare(m, s.view());
    std::vector<std::uint8_t> direct(s.size()), prepared(s.size());
    glint::detect(m, s.view(), s.h_view(), direct);
    glint::detect(p, s.h_view(), prepared);
    CHECK(prepared == direct);
  }
  // The exact side table is in play, and accepts some of its h.
  const glint::Prepared safe = glint::prepare(Method::safe, s.view());
  REQUIRE(safe.exact_side_count() > 0);
  std::vector<std::uint8_t> out(s.size());
  glint::detect(safe, s.h_view(), out);
  std::size_t accepted = 0;
  for (std::uint8_t b : out) accepted += b;
  CHECK(accepted > 0);
}

TEST_CASE("prepared projected methods stay within 28 bytes per triangle on mesh-like triangles") {
  std::mt19937_64 rng(11);
  glint::test::Soa s;
  for (int i = 0; i < 20000; ++i) {
    const auto t = glint::test::random_triangle(rng, glint::test::log_uniform(rng, 0.001, 0.2));
    s.push(t.a, t.b, t.c, t.a);
  }
  for (Method m : {Method::paper_xoy, Method::paper, Method::safe}) {
    const glint::Prepared p = glint::prepare(m, s.view());
    CAPTURE(glint::to_string(m));
    CHECK(p.bytes_per_triangle() <= 28);
  }
}

TEST_CASE("a Prepared owns its data: the view may go away; moves empty the source; clone copies") {
  std::mt19937_64 rng(4);
  glint::Prepared p;
  std::vector<std::uint8_t> expect;
  glm::vec3 h;
  {
    const auto s = glint::test::random_corpus(rng, 1000);
    h = s.h(0);
    expect.resize(s.size());
    glint::detect(Method::safe, s.view(), h, expect);
    p = glint::prepare(Method::safe, s.view());
  }
  std::vector<std::uint8_t> out(expect.size());
  glint::detect(p, h, out);
  CHECK(out == expect);
  const glint::Prepared copy = p.clone();
  glint::Prepared moved = std::move(p);
  CHECK(p.size() == 0);  // NOLINT: moved-from is specified as empty
  CHECK(p.bytes_per_triangle() == 0);
  CHECK_NOTHROW(glint::detect(p, h, std::span<std::uint8_t>()));
  const glint::VectorsView none{nullptr, nullptr, nullptr, 0};
  CHECK_NOTHROW(glint::detect(p, none, std::span<std::uint8_t>()));
  std::fill(out.begin(), out.end(), 9);
  glint::detect(moved, h, out);
  CHECK(out == expect);
  std::fill(out.begin(), out.end(), 9);
  glint::detect(copy, h, out);
  CHECK(out == expect);
}

TEST_CASE("prepared contract") {
  const glint::TriangleNormalsView empty{nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, 0};
  const glint::Prepared e = glint::prepare(Method::exact, empty);
  CHECK(e.size() == 0);
  CHECK_NOTHROW(glint::detect(e, glm::vec3(0, 0, 1), std::span<std::uint8_t>()));
  glint::TriangleNormals t;
  t.push_back({1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  t.push_back({1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  auto v = t.view();
  v.cz = nullptr;
  CHECK_THROWS_AS(glint::prepare(Method::safe, v), std::invalid_argument);
  CHECK_THROWS_AS(glint::prepare(static_cast<Method>(5), t.view()), std::invalid_argument);
  const glint::Prepared p = glint::prepare(Method::safe, t.view());
  std::vector<std::uint8_t> small(1, 9);
  CHECK_THROWS_AS(glint::detect(p, glm::vec3(1, 1, 1), small), std::invalid_argument);
  CHECK(small[0] == 9);
  const float one = 1.0f;
  const glint::VectorsView wrong{&one, &one, &one, 1};
  std::vector<std::uint8_t> out(2, 9);
  CHECK_THROWS_AS(glint::detect(p, wrong, out), std::invalid_argument);
  CHECK(out == std::vector<std::uint8_t>(2, 9));
  // A hostile h rules nothing out.
  glint::detect(p, glm::vec3(NAN, 0, 0), out);
  CHECK(out == std::vector<std::uint8_t>(2, 1));
}

TEST_CASE("halfway: normalize(L + V) of the unit directions; undefined -> zero") {
  const glm::vec3 h = glint::halfway({0, 0, 2}, {2, 0, 0});
  CHECK(h.x == doctest::Approx(std::sqrt(0.5)));
  CHECK(h.z == doctest::Approx(std::sqrt(0.5)));
  CHECK(h.y == 0.0f);
  // Lengths do not bias it.
  const glm::vec3 g = glint::halfway({0, 0, 100}, {0.01f, 0, 0});
  CHECK(g.x == doctest::Approx(h.x));
  CHECK(glint::halfway({0, 0, 1}, {0, 0, -1}) == glm::vec3(0.0f));  // light opposite the eye
  CHECK(glint::halfway({0, 0, 0}, {0, 0, 1}) == glm::vec3(0.0f));
  CHECK(glint::halfway({NAN, 0, 0}, {0, 0, 1}) == glm::vec3(0.0f));
}

TEST_CASE("halfway_at_centroids against a direct computation") {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  std::vector<glm::vec3> pos(300);
  for (auto& p : pos) p = {u(rng), u(rng), u(rng)};
  std::vector<std::uint32_t> idx;
  for (int i = 0; i < 3 * 500; ++i) idx.push_back(std::uint32_t(rng() % pos.size()));
  const glm::vec3 light(5, 6, 7), eye(-3, 1, 9);
  std::vector<float> x(500), y(500), z(500);
  glint::halfway_at_centroids(pos, idx, light, eye, x.data(), y.data(), z.data());
  for (int t = 0; t < 500; ++t) {
    const glm::dvec3 c = (glm::dvec3(pos[idx[3 * t]]) + glm::dvec3(pos[idx[3 * t + 1]]) + glm::dvec3(pos[idx[3 * t + 2]])) / 3.0;
    const glm::dvec3 h = glm::normalize(glm::normalize(glm::dvec3(light) - c) + glm::normalize(glm::dvec3(eye) - c));
    CHECK(x[t] == doctest::Approx(h.x).epsilon(1e-5));
    CHECK(y[t] == doctest::Approx(h.y).epsilon(1e-5));
    CHECK(z[t] == doctest::Approx(h.z).epsilon(1e-5));
  }
  // The eye at a centroid: h undefined -> zero -> detect gives 1.
  const std::vector<glm::vec3> flat = {{0, 0, 0}, {3, 0, 0}, {0, 3, 0}};
  const std::vector<std::uint32_t> one = {0, 1, 2};
  float hx, hy, hz;
  glint::halfway_at_centroids(flat, one, {0, 0, 5}, {1, 1, 0}, &hx, &hy, &hz);
  CHECK((hx == 0.0f && hy == 0.0f && hz == 0.0f));
  // Bad input.
  CHECK_THROWS_AS(glint::halfway_at_centroids(flat, std::vector<std::uint32_t>{0, 1, 5}, light, eye, &hx, &hy, &hz),
                  std::out_of_range);
  CHECK_THROWS_AS(glint::halfway_at_centroids(flat, std::vector<std::uint32_t>{0, 1}, light, eye, &hx, &hy, &hz),
                  std::invalid_argument);
  CHECK_THROWS_AS(glint::halfway_at_centroids(flat, one, light, eye, nullptr, &hy, &hz), std::invalid_argument);
}
