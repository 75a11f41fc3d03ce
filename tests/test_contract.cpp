// The contract of the public API: sizes, null pointers, gather, names.
#include <doctest/doctest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "glint/glint.hpp"

using glint::Method;

namespace {

glint::TriangleNormals octant(std::size_t n) {
  glint::TriangleNormals t;
  for (std::size_t i = 0; i < n; ++i) t.push_back({1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  return t;
}

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("out shorter than count throws and writes nothing") {
  const auto t = octant(5);
  std::vector<std::uint8_t> out(4, 9);
  for (Method m : glint::all_methods) {
    const std::string msg = message_of([&] { glint::detect(m, t.view(), glm::vec3(1, 1, 1), out); });
    CHECK(msg.find("out holds 4 bytes") != std::string::npos);
  }
  CHECK(out == std::vector<std::uint8_t>(4, 9));
}

TEST_CASE("only the first count bytes are written") {
  const auto t = octant(5);
  std::vector<std::uint8_t> out(8, 9);
  glint::detect(Method::safe, t.view(), glm::vec3(1, 1, 1), out);
  CHECK(out == std::vector<std::uint8_t>{1, 1, 1, 1, 1, 9, 9, 9});
}

TEST_CASE("null pointers with count > 0 throw; count 0 accepts null") {
  auto v = octant(3).view();
  const auto t = octant(3);
  v = t.view();
  v.by = nullptr;
  std::vector<std::uint8_t> out(3, 9);
  CHECK(message_of([&] { glint::detect(Method::exact, v, glm::vec3(1, 1, 1), out); }).find("by is null") !=
        std::string::npos);
  CHECK(out == std::vector<std::uint8_t>(3, 9));
  const glint::TriangleNormalsView empty{nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, 0};
  CHECK_NOTHROW(glint::detect(Method::exact, empty, glm::vec3(1, 1, 1), std::span<std::uint8_t>()));
  const glint::VectorsView no_h{nullptr, nullptr, nullptr, 0};
  CHECK_NOTHROW(glint::detect(Method::exact, empty, no_h, std::span<std::uint8_t>()));
  const std::vector<float> hx(3, 1.0f);
  const glint::VectorsView null_y{hx.data(), nullptr, hx.data(), 3};
  CHECK(message_of([&] { glint::detect(Method::exact, t.view(), null_y, out); }).find("null") != std::string::npos);
}

TEST_CASE("per-triangle h with a different count throws") {
  const auto t = octant(3);
  std::vector<float> x(2, 1.0f);
  const glint::VectorsView h{x.data(), x.data(), x.data(), 2};
  std::vector<std::uint8_t> out(3, 9);
  CHECK(message_of([&] { glint::detect(Method::cone, t.view(), h, out); }).find("2 h vectors for 3 triangles") !=
        std::string::npos);
  CHECK(out == std::vector<std::uint8_t>(3, 9));
}

TEST_CASE("an out-of-range Method value throws") {
  const auto t = octant(1);
  std::uint8_t out = 9;
  CHECK_THROWS_AS(glint::detect(static_cast<Method>(17), t.view(), glm::vec3(1, 1, 1), std::span(&out, 1)),
                  std::invalid_argument);
  CHECK(out == 9);
}

TEST_CASE("TriangleNormals: aligned, padded, gathered") {
  glint::TriangleNormals t;
  CHECK(t.size() == 0);
  CHECK(t.view().count == 0);
  for (int i = 0; i < 37; ++i) t.push_back({float(i), 0, 0}, {0, float(i), 0}, {0, 0, float(i)});
  const auto v = t.view();
  CHECK(v.count == 37);
  for (const float* p : {v.ax, v.ay, v.az, v.bx, v.by, v.bz, v.cx, v.cy, v.cz})
    CHECK(reinterpret_cast<std::uintptr_t>(p) % 64 == 0);
  CHECK((v.ay - v.ax) % 16 == 0);
  CHECK(v.ax[36] == 36.0f);
  CHECK(v.by[36] == 36.0f);
  CHECK(v.cz[20] == 20.0f);
  CHECK(v.ax[37] == 0.0f);  // zero padding

  const std::vector<glm::vec3> normals = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<std::uint32_t> idx = {0, 1, 2, 2, 1, 0};
  const auto g = glint::TriangleNormals::gather(normals, idx);
  REQUIRE(g.size() == 2);
  CHECK(g.view().cx[1] == 1.0f);
  CHECK(g.view().az[1] == 1.0f);
  const std::vector<std::uint32_t> bad = {0, 1, 3};
  CHECK_THROWS_AS(glint::TriangleNormals::gather(normals, bad), std::out_of_range);
  const std::vector<std::uint32_t> uneven = {0, 1};
  CHECK_THROWS_AS(glint::TriangleNormals::gather(normals, uneven), std::invalid_argument);
  CHECK(glint::TriangleNormals::gather(normals, {}).size() == 0);
}

TEST_CASE("method and ISA names round-trip") {
  for (Method m : glint::all_methods) CHECK(glint::parse_method(glint::to_string(m)) == m);
  CHECK(glint::parse_method("Safe") == std::nullopt);
  CHECK(glint::parse_method("") == std::nullopt);
  CHECK(glint::to_string(Method::paper_xoy) == "paper_xoy");
  // Every name parses in every build, its ISA compiled in or not.
  for (glint::Isa i : {glint::Isa::scalar, glint::Isa::sse4_1, glint::Isa::avx2, glint::Isa::avx512, glint::Isa::neon})
    CHECK(glint::parse_isa(glint::to_string(i)) == i);
  CHECK(glint::to_string(glint::Isa::neon) == "neon");
  CHECK(glint::parse_isa("avx512f") == std::nullopt);
  CHECK(glint::parse_isa("neon64") == std::nullopt);
}
