// A real mesh (docs/method.md §7: real meshes are harder than random triangles):
// the Stanford bunny with its smooth vertex normals, 100 random h.
#include <doctest/doctest.h>

#include <cstdio>
#include <random>
#include <vector>

#include "glint/glint.hpp"
#include "support/generators.hpp"
#include "support/obj_mesh.hpp"
#include "support/oracle.hpp"

using glint::Method;

TEST_CASE("bunny: safe, exact and cone miss nothing; safe stays close to exact") {
  const auto mesh = glint::test::load_obj(GLINT_TEST_DATA "/bunny.obj");
  REQUIRE(mesh.indices.size() % 3 == 0);
  const auto tris = glint::TriangleNormals::gather(mesh.normals, mesh.indices);
  const auto v = tris.view();
  REQUIRE(v.count > 3000);

  std::mt19937_64 rng(5);
  long inside = 0, accepted[5] = {}, missed[5] = {};
  std::vector<std::uint8_t> out(v.count);
  for (int trial = 0; trial < 100; ++trial) {
    const glm::vec3 h = glint::test::detail::to_f(glint::test::random_unit_d(rng));
    std::vector<signed char> truth(v.count);
    for (std::size_t i = 0; i < v.count; ++i) {
      const auto in = glint::test::inside_double({v.ax[i], v.ay[i], v.az[i]}, {v.bx[i], v.by[i], v.bz[i]},
                                                 {v.cx[i], v.cy[i], v.cz[i]}, h);
      truth[i] = in ? *in : -1;
      inside += truth[i] == 1;
    }
    for (Method m : glint::all_methods) {
      glint::detect(m, v, h, out);
      for (std::size_t i = 0; i < v.count; ++i) {
        if (truth[i] < 0) continue;
        accepted[int(m)] += out[i];
        missed[int(m)] += truth[i] == 1 && !out[i];
      }
    }
  }
  std::printf("bunny: %zu triangles x 100 h, %ld truly inside\n", v.count, inside);
  for (Method m : glint::all_methods)
    std::printf("  %-10s missed %5ld  accepted/true %.3f\n", std::string(glint::to_string(m)).c_str(),
                missed[int(m)], double(accepted[int(m)]) / double(inside));
  CHECK(inside >= 100);
  CHECK(missed[int(Method::safe)] == 0);
  CHECK(missed[int(Method::exact)] == 0);
  CHECK(missed[int(Method::cone)] == 0);
  CHECK(double(accepted[int(Method::safe)]) <= 1.6 * double(accepted[int(Method::exact)]));
}
