// NormalIndex: every query equals the full scan it replaces (detect for
// query, place for query_spot), on every ISA, for meshes and soups and for h
// where a grid is most likely to be wrong: cube-face seams, cube corners,
// poles, cell corners and cell edges of the index's own grid, the exact
// normals of the vertices, and hostile h.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <set>
#include <thread>
#include <vector>

#include "glint/glint.hpp"
#include "src/index_inspect.hpp"
#include "support/index_soup.hpp"
#include "support/generators.hpp"
#include "support/obj_mesh.hpp"
#include "support/small_run.hpp"
#include "support/soa.hpp"
#include "tools/default_scene.hpp"

using glint::Method;
using glint::NormalIndex;
using glint::test::detect_scan;
using glint::test::Soup;

namespace {

constexpr double kPi = 3.14159265358979323846;

// GLINT_TEST_SMALL=1 (set by CTest for the emulated AArch64 run): a sixteenth
// of the probes of every kind (the cube corners, poles and hostile h all).
int scaled(int count) { return glint::test::small_run() ? std::max(count / 16, 8) : count; }

Soup from_mesh(const std::vector<glm::vec3>& normals, const std::vector<std::uint32_t>& indices) {
  Soup s;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
    s.push(normals[indices[t]], normals[indices[t + 1]], normals[indices[t + 2]]);
  return s;
}

Soup tiled_sphere(int level = 5) {  // 20 * 4^level triangles: 20,480
  const auto m = glint::tools::bumpy_sphere(level);
  return from_mesh(m.normals, m.indices);
}

Soup bunny() {
  const auto m = glint::test::load_obj(GLINT_TEST_DATA "/bunny.obj");
  return from_mesh(m.normals, m.indices);
}

// A scanned-looking sphere: the tiled sphere (20 * 4^level triangles) with
// each vertex normal turned by up to `jitter` radians at random, as a
// scan's noise turns them, so that caps mix small and wide ones.
Soup noisy_sphere(int level, double jitter, std::uint64_t seed) {
  auto m = glint::tools::bumpy_sphere(level);
  std::mt19937_64 rng(seed);
  for (glm::vec3& n : m.normals) {
    const glm::dvec3 off = glint::test::random_unit_d(rng) * glint::test::uniform(rng, 0, std::tan(jitter));
    n = glm::vec3(glm::normalize(glm::dvec3(n) + off));
  }
  return from_mesh(m.normals, m.indices);
}

// Flat shading: every corner is its face's normal (degenerate triangles,
// decided by the prepared data's cone side table).
Soup flat_sphere(int level) {
  const auto m = glint::tools::bumpy_sphere(level);
  Soup s;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
    const glm::vec3 face = glm::normalize(glm::cross(b - a, c - a));
    s.push(face, face, face);
  }
  return s;
}

// Random triangles from 0.01° to 120° across, a tenth with non-unit corners,
// plus degenerate ones (repeated, collinear, antipodal corners), flat
// patches (three equal normals) and a slice of the hostile corpus (NaN, Inf,
// zero, denormal and huge normals).
Soup random_soup(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Soup s;
  for (int i = 0; i < 3000; ++i) {
    const double radius = glint::test::log_uniform(rng, 1e-4 * kPi / 180, 60 * kPi / 180);
    const auto t = glint::test::random_triangle(rng, radius, i % 10 == 0);
    s.push(t.a, t.b, t.c);
  }
  for (int i = 0; i < 300; ++i) {
    const glm::vec3 a = glint::test::detail::to_f(glint::test::random_unit_d(rng));
    const glm::vec3 b = glint::test::detail::to_f(glint::test::random_unit_d(rng));
    switch (i % 5) {
      case 0: s.push(a, a, a); break;            // flat patch
      case 1: s.push(a, a, b); break;            // two equal corners
      case 2: s.push(a, -a, b); break;           // antipodal corners
      case 3: s.push(a, glm::normalize(a + b), b); break;  // (nearly) on one great circle
      default: s.push(a, b, a * 2.0f); break;    // repeated direction, other length
    }
  }
  const auto hostile = glint::test::adversarial_corpus();
  for (std::size_t i = 0; i < hostile.size(); i += 37) s.push(hostile.corner(i, 0), hostile.corner(i, 1), hostile.corner(i, 2));
  return s;
}

glm::vec3 on_face(int face, double alpha, double beta) {
  const int axis = face / 2;
  double x[3];
  x[axis] = face % 2 ? -1.0 : 1.0;
  x[(axis + 1) % 3] = std::tan(alpha);
  x[(axis + 2) % 3] = std::tan(beta);
  return {float(x[0]), float(x[1]), float(x[2])};
}

// The h of the tests: random, seams, corners, poles, the grid's own cell
// corners and edges, vertex normals (and their float neighbours), hostile.
std::vector<glm::vec3> probe_directions(const Soup& s, std::uint32_t resolution, std::uint64_t seed, int random_count) {
  std::mt19937_64 rng(seed);
  std::vector<glm::vec3> h;
  const auto unit = [&] { return glint::test::detail::to_f(glint::test::random_unit_d(rng)); };
  random_count = scaled(random_count);
  for (int i = 0; i < random_count; ++i) h.push_back(unit());
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) h.push_back({float(sx), float(sy), float(sz)});  // cube corners
  for (int axis = 0; axis < 3; ++axis)
    for (float sign : {-1.0f, 1.0f}) {
      glm::vec3 p(0.0f);
      p[axis] = sign;
      h.push_back(p);  // poles
    }
  for (int i = 0; i < random_count / 4; ++i) {  // face seams |x_a| == |x_b| >= |x_c|
    const int a = glint::test::uniform_int(rng, 3), b = (a + 1 + glint::test::uniform_int(rng, 2)) % 3;
    glm::vec3 p;
    p[a] = glint::test::uniform01(rng) < 0.5 ? -1.0f : 1.0f;
    p[b] = glint::test::uniform01(rng) < 0.5 ? -1.0f : 1.0f;
    p[3 - a - b] = float(glint::test::uniform(rng, -1, 1));
    h.push_back(p * float(glint::test::log_uniform(rng, 1e-3, 1e3)));
  }
  // (The scans have no cells: the corners and edges of R = 16's then.)
  if (resolution == 0) resolution = 16;
  const double step = (kPi / 2) / resolution;
  for (int i = 0; i < random_count / 4; ++i) {  // cell corners and cell edges
    const int face = glint::test::uniform_int(rng, 6);
    const int ci = glint::test::uniform_int(rng, int(resolution) + 1), cj = glint::test::uniform_int(rng, int(resolution) + 1);
    const double alpha = -kPi / 4 + ci * step;
    const double beta = i % 2 ? -kPi / 4 + cj * step : glint::test::uniform(rng, -kPi / 4, kPi / 4);
    glm::vec3 p = on_face(face, alpha, beta);
    h.push_back(p);
    h.push_back(glm::vec3(std::nextafter(p.x, 2.0f), p.y, p.z));
    h.push_back(glm::vec3(p.x, std::nextafter(p.y, -2.0f), p.z));
  }
  for (int i = 0; i < random_count / 4 && s.size() > 0; ++i) {  // vertex normals, exactly and one ulp off
    const std::size_t t = std::size_t(rng() % s.size());
    const glm::vec3 v = s.corner(t, glint::test::uniform_int(rng, 3));
    h.push_back(v);
    h.push_back(glm::vec3(v.x, std::nextafter(v.y, 2.0f), v.z));
  }
  const float nan = NAN, inf = INFINITY;
  for (glm::vec3 p : {glm::vec3(0.0f), glm::vec3(nan, 0, 1), glm::vec3(inf, 0, 0), glm::vec3(1e-45f, 0, 0),
                      glm::vec3(1e-40f, 1e-40f, 0), glm::vec3(3e38f, 3e38f, 3e38f), glm::vec3(-0.0f, 0.0f, -1.0f)})
    h.push_back(p);
  return h;
}

std::vector<std::uint32_t> place_scan(const glint::TriangleNormalsView& v, glm::vec3 h, glint::Spot spot) {
  std::vector<glint::Placement> out(v.count);
  glint::place(v, h, spot, out);
  std::vector<std::uint32_t> ids;
  for (std::size_t i = 0; i < v.count; ++i)
    if (out[i] != glint::Placement::outside) ids.push_back(std::uint32_t(i));
  return ids;
}

struct IsaGuard {
  ~IsaGuard() { glint::reset_isa(); }
};

// query == scan for every probe h, on every ISA; the scan is recomputed on
// each ISA for every `rescan`-th h (the conformance tests prove the scans
// byte-identical across ISAs; this keeps the test direct without paying a
// scalar scan per h).
void check_queries(const Soup& soup, Method method, glint::IndexOptions options, int random_count, int rescan) {
  IsaGuard guard;
  const auto v = soup.view();
  glint::reset_isa();
  const NormalIndex index = NormalIndex::build(method, v, options);
  REQUIRE(index.size() == v.count);
  const auto probes = probe_directions(soup, index.resolution(), 7 + options.resolution, random_count);
  std::vector<std::vector<std::uint32_t>> expected;
  for (glm::vec3 h : probes) expected.push_back(detect_scan(method, v, h));
  std::size_t hits_total = 0;
  for (glint::Isa isa : glint::supported_isas()) {
    glint::force_isa(isa);
    CAPTURE(glint::to_string(isa));
    std::vector<std::uint32_t> hits;
    for (std::size_t p = 0; p < probes.size(); ++p) {
      CAPTURE(probes[p].x);
      CAPTURE(probes[p].y);
      CAPTURE(probes[p].z);
      const std::size_t n = index.query(probes[p], hits);
      REQUIRE(n == hits.size());
      REQUIRE(hits == expected[p]);
      if (p % std::size_t(rescan) == 0) REQUIRE(hits == detect_scan(method, v, probes[p]));
      hits_total += n;
    }
  }
  MESSAGE(glint::to_string(method) << " R=" << index.resolution() << " blocks=" << index.scan_blocks() << " entries/triangle="
          << double(index.filed_entries()) / double(std::max<std::size_t>(v.count, 1))
          << " overflow=" << index.overflow_count() << " largest cell=" << index.largest_cell()
          << " probes=" << probes.size() << " mean hits=" << double(hits_total) / double(probes.size()) / double(glint::supported_isas().size()));
}

void check_spots(const Soup& soup, Method method, int random_count, int rescan, glint::IndexOptions options = {}) {
  IsaGuard guard;
  const auto v = soup.view();
  glint::reset_isa();
  const NormalIndex index = NormalIndex::build(method, v, options);
  const auto probes = probe_directions(soup, index.resolution(), 11, random_count);
  for (float shininess : {8.0f, 64.0f, 512.0f}) {
    const glint::Spot spot{shininess};
    CAPTURE(shininess);
    std::vector<std::vector<std::uint32_t>> expected;
    for (glm::vec3 h : probes) expected.push_back(place_scan(v, h, spot));
    for (glint::Isa isa : glint::supported_isas()) {
      glint::force_isa(isa);
      CAPTURE(glint::to_string(isa));
      std::vector<std::uint32_t> lit;
      for (std::size_t p = 0; p < probes.size(); ++p) {
        CAPTURE(probes[p].x);
        CAPTURE(probes[p].y);
        CAPTURE(probes[p].z);
        const std::size_t n = index.query_spot(probes[p], spot, lit);
        REQUIRE(n == lit.size());
        REQUIRE(lit == expected[p]);
        if (p % std::size_t(rescan) == 0) REQUIRE(lit == place_scan(v, probes[p], spot));
      }
    }
  }
}

}  // namespace

TEST_CASE("index: query equals the detect scan on the tiled sphere, every ISA") {
  // The automatic plan (at 20K triangles the culled scan) and the cells at
  // their default resolution.
  const Soup s = tiled_sphere();
  for (Method m : {Method::safe, Method::exact})
    for (const glint::IndexPlan plan : {glint::IndexPlan::automatic, glint::IndexPlan::cells})
      check_queries(s, m, {0, plan}, 1200, 16);
}

TEST_CASE("index: query equals the detect scan on the bunny, every ISA") {
  const Soup s = bunny();
  for (Method m : {Method::safe, Method::exact}) check_queries(s, m, {}, 1200, 8);
}

TEST_CASE("index: query equals the detect scan on random soups with wide, degenerate and hostile triangles") {
  for (std::uint64_t seed : {1u, 2u}) {
    const Soup s = random_soup(seed);
    for (Method m : {Method::safe, Method::exact}) check_queries(s, m, {}, 800, 8);
  }
}


// Random slivers (two corners 1e-4 to 1 rad apart, the third off their
// arc's midpoint by 1e-7 to 1e-2 of that) whose exact region reaches their
// antipode, as detect(exact) says: about 4% of such slivers.
void push_antipodal_slivers(Soup& out, std::vector<glm::vec3>& antipodes, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  while (antipodes.size() < count) {
    Soup candidates;
    std::vector<float> ax, ay, az;
    for (int i = 0; i < 4096; ++i) {
      const glm::dvec3 a = glint::test::random_unit_d(rng);
      const glm::dvec3 t = glm::normalize(glm::cross(a, glint::test::random_unit_d(rng)));
      const double length = glint::test::log_uniform(rng, 1e-4, 1.0);
      const glm::dvec3 b = glm::normalize(a * std::cos(length) + t * std::sin(length));
      const double off = length * glint::test::log_uniform(rng, 1e-7, 1e-2);
      const glm::dvec3 c = glm::normalize(glm::normalize(a + b) + glm::normalize(glm::cross(a, b)) * off);
      candidates.push(glm::vec3(a), glm::vec3(b), glm::vec3(c));
      const glm::vec3 anti = -glm::vec3(glm::normalize(a + b + c));
      ax.push_back(anti.x), ay.push_back(anti.y), az.push_back(anti.z);
    }
    std::vector<std::uint8_t> accepts(candidates.size());
    glint::detect(Method::exact, candidates.view(), glint::VectorsView{ax.data(), ay.data(), az.data(), ax.size()},
                  accepts);
    for (std::size_t i = 0; i < candidates.size() && antipodes.size() < count; ++i)
      if (accepts[i]) {
        out.push(candidates.corner(i, 0), candidates.corner(i, 1), candidates.corner(i, 2));
        antipodes.push_back({ax[i], ay[i], az[i]});
      }
  }
}

// Thin slivers of a finely tessellated mesh whose exact tolerances admit
// h near the antipode of the triangle: their exact region has two pieces,
// filed under two antipodal caps. Probes: the antipodes and their
// neighbourhoods, where only that second piece can make a triangle count.
// Since exact's near-form tolerance (docs/margins.md) such slivers are rare:
// 1 of the level-7 sphere's 327,680 triangles (138 before); it still takes
// the two-cap path, and so do 200 random slivers that accept their antipode.
TEST_CASE("index: slivers whose exact region reaches the antipode") {
  const auto m = glint::tools::bumpy_sphere(7);
  Soup all = from_mesh(m.normals, m.indices);
  std::vector<float> ax(all.size()), ay(all.size()), az(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    const glm::vec3 anti = -glm::normalize(all.corner(i, 0) + all.corner(i, 1) + all.corner(i, 2));
    ax[i] = anti.x, ay[i] = anti.y, az[i] = anti.z;
  }
  std::vector<std::uint8_t> out(all.size());
  glint::detect(Method::exact, all.view(), glint::VectorsView{ax.data(), ay.data(), az.data(), all.size()}, out);
  Soup slivers;
  std::vector<glm::vec3> antipodes;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (out[i]) {
      slivers.push(all.corner(i, 0), all.corner(i, 1), all.corner(i, 2));
      antipodes.push_back({ax[i], ay[i], az[i]});
    }
  MESSAGE(slivers.size() << " of " << all.size() << " triangles accept their antipode under exact");
  REQUIRE(slivers.size() >= 1);
  // And random slivers that do, many of them (the sphere has one or two).
  push_antipodal_slivers(slivers, antipodes, glint::test::small_run() ? 20 : 200, 41);
  // Some ordinary triangles too, so cells are shared.
  for (std::size_t i = 0; i < all.size(); i += 97) slivers.push(all.corner(i, 0), all.corner(i, 1), all.corner(i, 2));
  std::mt19937_64 rng(23);
  std::vector<glm::vec3> probes;
  for (glm::vec3 a : antipodes) {
    probes.push_back(a);
    for (int k = 0; k < 3; ++k) probes.push_back(glint::test::random_in_cap(rng, a, 0.02));
  }
  IsaGuard guard;
  // Cells file both pieces (few overflow); the culled scan keeps exact's
  // two-piece slivers in its tail, safe's main-pass ones in blocks.
  for (const glint::IndexPlan plan : {glint::IndexPlan::cells, glint::IndexPlan::culled_scan}) {
    for (Method method : {Method::exact, Method::safe}) {
      glint::reset_isa();
      const NormalIndex index = NormalIndex::build(method, slivers.view(), {0, plan});
      if (plan == glint::IndexPlan::cells) CHECK(index.overflow_count() * 4 < slivers.size());
      for (glint::Isa isa : glint::supported_isas()) {
        glint::force_isa(isa);
        std::vector<std::uint32_t> hits;
        std::size_t found = 0;
        for (glm::vec3 h : probes) {
          index.query(h, hits);
          const auto expected = detect_scan(method, slivers.view(), h);
          REQUIRE(hits == expected);
          found += hits.size();
          index.query_spot(h, glint::Spot{512.0f}, hits);
          REQUIRE(hits == place_scan(slivers.view(), h, glint::Spot{512.0f}));
        }
        if (method == Method::exact) CHECK(found >= antipodes.size());  // the antipodes are hits
      }
    }
  }
}

// safe files a sliver's first cap around its own region and exact's front
// piece, so the first cap may be wider, and a level coarser, than the
// second (exact's antipodal piece, which serves query_spot). A level with
// few records joins the overflow list: when the second cap's level does and
// the first's does not, both pieces must leave the cells, or the second
// stays in a level no query visits and query_spot misses the sliver near its
// antipode. At R = 1024 the slivers' caps spread over the fine levels, which
// hold little else (the tiled sphere's 20,480 caps are coarser), and the
// overflow list has room (n / 256) for them. (Seed 5 alone catches the
// mutant that keeps the second cap; GLINT_TEST_SMALL runs it alone.)
TEST_CASE("index: a sliver whose second cap's level joins the overflow list leaves the cells whole") {
  for (std::uint64_t seed : {5u, 6u, 7u}) {
    if (glint::test::small_run() && seed != 5) continue;
    CAPTURE(seed);
    Soup s = tiled_sphere(5);
    std::vector<glm::vec3> antipodes;
    push_antipodal_slivers(s, antipodes, 40, seed);
    const NormalIndex index = NormalIndex::build(Method::safe, s.view(), {1024});
    std::mt19937_64 rng(seed);
    for (glm::vec3 a : antipodes)
      for (int k = 0; k < 4; ++k) {
        const glm::vec3 h = k == 0 ? a : glint::test::random_in_cap(rng, a, 0.02);
        CAPTURE(h.x);
        CAPTURE(h.y);
        CAPTURE(h.z);
        for (float shininess : {8.0f, 512.0f}) {
          std::vector<std::uint32_t> lit;
          index.query_spot(h, glint::Spot{shininess}, lit);
          REQUIRE(lit == place_scan(s.view(), h, glint::Spot{shininess}));
        }
      }
  }
}

TEST_CASE("index: exact at explicit resolutions, the coarsest and finer than the default") {
  const Soup sphere = tiled_sphere();
  const Soup soup = random_soup(3);
  for (std::uint32_t r : {1u, 2u, 5u, 64u, 301u}) {
    if (glint::test::small_run() && (r == 2 || r == 301)) continue;
    CAPTURE(r);
    check_queries(sphere, Method::safe, {r}, 300, 64);
    check_queries(soup, Method::exact, {r}, 300, 64);
  }
}

TEST_CASE("index: query_spot equals the place scan for shininess 8, 64 and 512, every ISA") {
  for (const glint::IndexPlan plan : {glint::IndexPlan::automatic, glint::IndexPlan::cells})
    check_spots(tiled_sphere(), Method::safe, 150, 16, {0, plan});
  check_spots(bunny(), Method::exact, 150, 16);
  check_spots(random_soup(4), Method::safe, 150, 16);
}

TEST_CASE("index: a query touches a small part of the mesh; the records share their corners") {
  const Soup s = tiled_sphere();  // welded: 10,242 vertices for 20,480 triangles
  for (Method m : {Method::safe, Method::exact}) {
    const NormalIndex index = NormalIndex::build(m, s.view(), {0, glint::IndexPlan::cells});
    const glint::Prepared prepared = glint::prepare(m, s.view());
    CAPTURE(glint::to_string(m));
    CHECK(index.overflow_count() * 200 < s.size());
    CHECK(index.largest_cell() * 20 < s.size());
    CHECK(index.filed_entries() < s.size() * 3);
    // A record is an id, a cap and three corner indices (4 + 8 + 6 bytes:
    // the table's 10K normals take 2-byte indices), each vertex normal is
    // stored about once (12 bytes), and the cells' offsets are under 3 bytes
    // a triangle: 4-byte indices (24-byte records), or records of nine
    // floats (48), would be past the bound.
    const std::size_t n = s.size(), records = index.filed_entries(), vertices = n / 2 + 2;
    CHECK(index.memory_bytes() > records * 18 + vertices * 12);
    CHECK(index.memory_bytes() < records * 18 + vertices * 12 * 11 / 10 + n * 3);
    CHECK(index.memory_bytes() < (m == Method::safe ? 3 : 2) * prepared.memory_bytes() / 2);
  }
}

TEST_CASE("index: queries from many threads at once") {
  const Soup s = bunny();
  const auto v = s.view();
  const NormalIndex index = NormalIndex::build(Method::safe, v);
  const auto probes = probe_directions(s, index.resolution(), 3, 400);
  std::vector<std::vector<std::uint32_t>> expected;
  for (glm::vec3 h : probes) expected.push_back(detect_scan(Method::safe, v, h));
  std::vector<int> failures(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      std::vector<std::uint32_t> hits, lit;
      for (int round = 0; round < 3; ++round)
        for (std::size_t p = 0; p < probes.size(); ++p) {
          index.query(probes[(p + std::size_t(t) * 97) % probes.size()], hits);
          failures[t] += hits != expected[(p + std::size_t(t) * 97) % probes.size()];
          index.query_spot(probes[p], glint::Spot{64.0f}, lit);
        }
    });
  for (auto& th : threads) th.join();
  for (int f : failures) CHECK(f == 0);
}

TEST_CASE("index: contract") {
  const Soup s = bunny();
  const auto v = s.view();
  for (Method m : {Method::paper_xoy, Method::paper, Method::cone, Method(17)})
    CHECK_THROWS_AS(NormalIndex::build(m, v), std::invalid_argument);
  CHECK_THROWS_AS(NormalIndex::build(Method::safe, v, {4097}), std::invalid_argument);
  glint::TriangleNormalsView null_view = v;
  null_view.by = nullptr;
  CHECK_THROWS_AS(NormalIndex::build(Method::exact, null_view), std::invalid_argument);

  std::vector<std::uint32_t> out{1, 2, 3};
  const NormalIndex empty;
  CHECK(empty.query({0, 0, 1}, out) == 0);
  CHECK(out.empty());
  CHECK(empty.memory_bytes() == 0);
  const NormalIndex none = NormalIndex::build(Method::safe, glint::TriangleNormalsView{});
  CHECK(none.query({0, 0, 1}, out) == 0);
  CHECK(none.query({NAN, 0, 1}, out) == 0);
  CHECK(none.query_spot({0, 0, 1}, glint::Spot{8.0f}, out) == 0);

  NormalIndex index = NormalIndex::build(Method::exact, v);
  CHECK(index.method() == Method::exact);
  out = {42};
  CHECK_THROWS_AS(index.query_spot({0, 0, 1}, glint::Spot{-1.0f}, out), std::invalid_argument);
  CHECK_THROWS_AS(index.query_spot({0, 0, 1}, glint::Spot{8.0f, 1.5f}, out), std::invalid_argument);
  CHECK(out == std::vector<std::uint32_t>{42});  // untouched by a rejected spot
  CHECK(index.query({0, 0, 0}, out) == v.count);  // hostile h: everything, like detect()
  CHECK(out.front() == 0);
  CHECK(out.back() == v.count - 1);
  NormalIndex moved = std::move(index);
  CHECK(moved.size() == v.count);
  CHECK(index.size() == 0);
  CHECK(index.query({0, 0, 1}, out) == 0);
}

// The default strategy keeps the prepared scan for the bunny and the soups
// (IndexStrategy::scan); these build cells on them at explicit resolutions,
// so the levels, the overflow list, the folded levels and the spot list are
// all checked on wide, degenerate and hostile triangles too.
TEST_CASE("index: cells on the bunny and random soups at explicit resolutions") {
  const Soup b = bunny();
  const Soup soup = random_soup(5);
  for (std::uint32_t r : {3u, 12u, 40u}) {
    if (glint::test::small_run() && r == 40) continue;
    CAPTURE(r);
    for (Method m : {Method::safe, Method::exact}) {
      const NormalIndex index = NormalIndex::build(m, b.view(), {r});
      CHECK(index.strategy() == glint::IndexStrategy::cells);
      CHECK(index.resolution() == r);
      CHECK(index.levels() >= 2);
      check_queries(b, m, {r}, 300, 32);
      check_queries(soup, m, {r}, 300, 32);
    }
  }
}

// The levels from the finest R down to 1, each sqrt 2 coarser rounded down
// (src/normal_index.cpp, docs/index.md §1): 175 123 86 60 42 29 20 14 9 6 4
// 2 1. A factor 2 (175 87 43 21 10 5 2 1) would read wider cells for the
// narrow caps of each level.
TEST_CASE("index: levels are sqrt 2 apart") {
  const Soup b = bunny();
  for (const auto& [r, levels] : std::initializer_list<std::pair<std::uint32_t, std::size_t>>{
           {1, 1}, {2, 2}, {3, 3}, {4, 3}, {6, 4}, {175, 13}, {1000, 18}}) {
    if (glint::test::small_run() && r == 1000) continue;
    CAPTURE(r);
    const NormalIndex index = NormalIndex::build(Method::exact, b.view(), {r});
    CHECK(index.resolution() == r);
    CHECK(index.levels() == levels);
  }
}

TEST_CASE("index: query_spot on cells at explicit resolutions") {
  IsaGuard guard;
  const Soup soup = random_soup(6);
  const Soup b = bunny();
  for (const Soup* s : {&soup, &b}) {
    const auto v = s->view();
    for (Method m : {Method::safe, Method::exact}) {
      glint::reset_isa();
      const NormalIndex index = NormalIndex::build(m, v, {16});
      REQUIRE(index.strategy() == glint::IndexStrategy::cells);
      const auto probes = probe_directions(*s, 16, 13, 60);
      for (float shininess : {8.0f, 128.0f}) {
        const glint::Spot spot{shininess};
        std::vector<std::uint32_t> lit;
        for (glm::vec3 h : probes) {
          index.query_spot(h, spot, lit);
          REQUIRE(lit == place_scan(v, h, spot));
        }
      }
    }
  }
}

TEST_CASE("index: the scan strategy answers as the scans and says so") {
  IsaGuard guard;
  const auto m = glint::test::load_obj(GLINT_TEST_DATA "/teapot.obj");
  const Soup s = from_mesh(m.normals, m.indices);
  const auto v = s.view();
  for (Method method : {Method::safe, Method::exact}) {
    const NormalIndex index = NormalIndex::build(method, v);
    // 992 triangles: a query would read most of them through the cells.
    REQUIRE(index.strategy() == glint::IndexStrategy::scan);
    CHECK(index.resolution() == 0);
    CHECK(index.levels() == 0);
    CHECK(index.filed_entries() == 0);
    CHECK(index.scan_blocks() == 0);  // the plain scan: every triangle, every query
    CHECK(index.overflow_count() == v.count);
    const auto probes = probe_directions(s, 7, 17, 200);
    for (glint::Isa isa : glint::supported_isas()) {
      glint::force_isa(isa);
      std::vector<std::uint32_t> hits;
      for (glm::vec3 h : probes) {
        const std::size_t n = index.query(h, hits);
        REQUIRE(n == hits.size());
        REQUIRE(hits == detect_scan(method, v, h));
        index.query_spot(h, glint::Spot{32.0f}, hits);
        REQUIRE(hits == place_scan(v, h, glint::Spot{32.0f}));
      }
    }
  }
}

// The culled scan (IndexPlan::culled_scan, src/scan_blocks.cpp): a block is
// skipped only when its cap misses dir(h), so the answers are the scan's.
constexpr glint::IndexOptions kCulled{0, glint::IndexPlan::culled_scan};

TEST_CASE("index: the culled scan equals the detect scan, every ISA") {
  const Soup noisy = noisy_sphere(5, 0.1, 3), flat = flat_sphere(4), rabbit = bunny(), soup = random_soup(5);
  for (const Soup* s : {&noisy, &flat, &rabbit, &soup})
    for (Method m : {Method::safe, Method::exact}) {
      const NormalIndex index = NormalIndex::build(m, s->view(), kCulled);
      REQUIRE(index.strategy() == glint::IndexStrategy::scan);
      REQUIRE(index.scan_blocks() >= s->size() / 2 / 64);  // most triangles in blocks
      check_queries(*s, m, kCulled, 600, 16);
    }
}

// Triangles with a corner that is zero or not finite: detect() accepts them
// for every h (place(): outside_crossing), and the culled scan and the cells
// merge them into their hits without scanning them (ScanBlocks::always,
// Data::always_ids). As on a decimated scan (the 202K
// dragon: 924 zero vertex normals), a noisy sphere with one triangle in 20
// given such a corner, spread over the ids, one in 200 given a denormal or
// huge corner (which normalizes: not always-hit), built on the calling
// thread and on oneTBB's, query and query_spot; also a mesh of them alone,
// and one of them but for one wide triangle last (no cap): a culled plan
// that finds no block to make is the plain scan, which scans them with the
// rest, as does the plain scan forced on the mixed mesh.
TEST_CASE("index: the always-hit triangles come back without a scan, culled scan and cells, every ISA") {
  const float nan = NAN, inf = INFINITY;
  const glm::vec3 hostile[] = {glm::vec3(0.0f), glm::vec3(-0.0f, 0.0f, -0.0f), glm::vec3(nan, 0, 1),
                               glm::vec3(0, inf, 0), glm::vec3(-inf, 1, 1), glm::vec3(nan)};
  const glm::vec3 normalizable[] = {glm::vec3(1e-45f, 0, 0), glm::vec3(3e38f, -3e38f, 3e38f), glm::vec3(0, 0, 1e-40f)};
  std::mt19937_64 rng(924);
  Soup noisy = noisy_sphere(4, 0.1, 11), mixed;
  std::size_t always = 0;
  for (std::size_t t = 0; t < noisy.size(); ++t) {
    glm::vec3 corner[3] = {noisy.corner(t, 0), noisy.corner(t, 1), noisy.corner(t, 2)};
    if (rng() % 20 == 0) {
      corner[rng() % 3] = hostile[rng() % std::size(hostile)];
      ++always;
    } else if (rng() % 200 == 0) {
      corner[rng() % 3] = normalizable[rng() % std::size(normalizable)];
    }
    mixed.push(corner[0], corner[1], corner[2]);
  }
  REQUIRE(always > mixed.size() / 30);
  Soup only, one;
  for (int i = 0; i < 300; ++i) only.push(hostile[i % 6], glm::vec3(0, 0, 1), hostile[(i / 6) % 6]);
  one = only;
  one.push(glm::vec3(1, 0, 0.2f), glm::vec3(0, 1, 0.2f), glm::vec3(-1, -1, 0.2f));
  for (Method m : {Method::safe, Method::exact}) {
    CAPTURE(glint::to_string(m));
    const NormalIndex index = NormalIndex::build(m, mixed.view(), kCulled);
    REQUIRE(index.strategy() == glint::IndexStrategy::scan);
    REQUIRE(index.scan_blocks() >= mixed.size() / 2 / 64);
    CHECK(index.overflow_count() >= always);
    check_queries(mixed, m, kCulled, 600, 16);
    check_spots(mixed, m, 100, 16, kCulled);
    glint::IndexOptions threaded = kCulled;
    threaded.threads = glint::Threads::all;
    check_queries(mixed, m, threaded, 100, 16);
    for (const glint::IndexOptions cells : {glint::IndexOptions{0, glint::IndexPlan::cells}, glint::IndexOptions{16}}) {
      const NormalIndex filed = NormalIndex::build(m, mixed.view(), cells);
      REQUIRE(filed.strategy() == glint::IndexStrategy::cells);
      CHECK(filed.overflow_count() >= always);
      check_queries(mixed, m, cells, 300, 16);
      check_spots(mixed, m, 100, 16, cells);
    }
    constexpr glint::IndexOptions plain{0, glint::IndexPlan::plain_scan};
    const NormalIndex scanned = NormalIndex::build(m, mixed.view(), plain);
    REQUIRE(scanned.strategy() == glint::IndexStrategy::scan);
    REQUIRE(scanned.scan_blocks() == 0);
    check_queries(mixed, m, plain, 600, 16);
    check_spots(mixed, m, 100, 16, plain);
    for (const Soup* s : {&only, &one}) {
      const NormalIndex alone = NormalIndex::build(m, s->view(), kCulled);
      CHECK(alone.overflow_count() == s->size());
      CHECK(alone.scan_blocks() == 0);
      check_queries(*s, m, kCulled, 100, 4);
    }
    std::vector<std::uint32_t> hits;
    CHECK(NormalIndex::build(m, only.view(), kCulled).query({0.3f, -0.2f, 0.9f}, hits) == 300);
    CHECK(NormalIndex::build(m, one.view(), kCulled).query({0, 0, -1}, hits) == 300);  // the wide one faces +z
  }
}

// Every triangle accepts h at its own corners, which lie on its cap's edge
// or inside: the probes that find a block's cap too small. On the noisy
// sphere the blocks are tight (a few degrees) and their members' corners
// reach their edges: dropping a member's own radius from the block's, or
// quartering the block's radius, misses triangles here.
TEST_CASE("index: the culled scan finds triangles at their own corners") {
  IsaGuard guard;
  const Soup s = noisy_sphere(5, 0.05, 9);
  const auto v = s.view();
  const std::size_t stride = glint::test::small_run() ? 97 : 7;
  for (Method m : {Method::safe, Method::exact}) {
    CAPTURE(glint::to_string(m));
    glint::reset_isa();
    const NormalIndex index = NormalIndex::build(m, v, kCulled);
    REQUIRE(index.scan_blocks() > v.count / 64 * 9 / 10);
    for (glint::Isa isa : glint::supported_isas()) {
      glint::force_isa(isa);
      CAPTURE(glint::to_string(isa));
      std::vector<std::uint32_t> hits;
      std::size_t probed = 0, found = 0;
      for (std::size_t t = 0; t < v.count; t += stride)
        for (int k = 0; k < 3; ++k) {
          const glm::vec3 h = s.corner(t, k);
          index.query(h, hits);
          // t's own answer, by the fused kernel on t alone.
          const glint::TriangleNormalsView one{v.ax + t, v.ay + t, v.az + t, v.bx + t, v.by + t,
                                               v.bz + t, v.cx + t, v.cy + t, v.cz + t, 1};
          std::uint8_t accepted = 0;
          glint::detect(m, one, h, std::span<std::uint8_t>(&accepted, 1));
          CAPTURE(t);
          CAPTURE(k);
          REQUIRE(bool(accepted) == std::binary_search(hits.begin(), hits.end(), std::uint32_t(t)));
          probed += 1, found += accepted;
          if (t % (stride * 64) == 0) REQUIRE(hits == detect_scan(m, v, h));
        }
      CHECK(found > probed * 9 / 10);  // the corners are accepted: the probes test what they should
    }
  }
}

TEST_CASE("index: query_spot with the culled scan equals the place scan") {
  check_spots(noisy_sphere(4, 0.1, 5), Method::safe, 150, 16, kCulled);
}

TEST_CASE("index: plans and the automatic rule") {
  // The level-7 sphere (327K triangles, the demo's; the emulated run skips
  // it) keeps cells; at 20K-82K triangles the culled scan is chosen, and
  // measured 1.6-2.9x faster than the cells (docs/index.md §1, "The scan's
  // blocks").
  const Soup noisy = noisy_sphere(5, 0.3, 3), small_sphere = tiled_sphere(),
             sphere = glint::test::small_run() ? Soup{} : tiled_sphere(7);
  for (Method m : {Method::safe, Method::exact}) {
    CAPTURE(glint::to_string(m));
    // The noisy sphere (normals turned up to 17 degrees): cells cannot pay
    // off, the culled scan can.
    const NormalIndex automatic = NormalIndex::build(m, noisy.view());
    CHECK(automatic.strategy() == glint::IndexStrategy::scan);
    CHECK(automatic.scan_blocks() > 0);
    CHECK(automatic.resolution() == 0);
    const NormalIndex culled = NormalIndex::build(m, small_sphere.view());
    CHECK(culled.strategy() == glint::IndexStrategy::scan);
    CHECK(culled.scan_blocks() > 0);
    // The large smooth sphere keeps cells, and no blocks.
    if (!glint::test::small_run()) {
      const NormalIndex cells = NormalIndex::build(m, sphere.view());
      CHECK(cells.strategy() == glint::IndexStrategy::cells);
      CHECK(cells.scan_blocks() == 0);
    }
    // Forced plans.
    const NormalIndex plain = NormalIndex::build(m, noisy.view(), {0, glint::IndexPlan::plain_scan});
    CHECK(plain.strategy() == glint::IndexStrategy::scan);
    CHECK(plain.scan_blocks() == 0);
    const NormalIndex forced = NormalIndex::build(m, noisy.view(), {0, glint::IndexPlan::cells});
    CHECK(forced.strategy() == glint::IndexStrategy::cells);
    CHECK(forced.resolution() > 0);
    CHECK_THROWS_AS(NormalIndex::build(m, noisy.view(), {8, glint::IndexPlan::culled_scan}), std::invalid_argument);
    CHECK_THROWS_AS(NormalIndex::build(m, noisy.view(), {8, glint::IndexPlan::plain_scan}), std::invalid_argument);
    CHECK(NormalIndex::build(m, noisy.view(), {8, glint::IndexPlan::cells}).resolution() == 8);
    // An empty mesh and a single triangle, culled.
    const Soup empty;
    CHECK(NormalIndex::build(m, empty.view(), kCulled).size() == 0);
    Soup one;
    one.push(glm::vec3(0, 0, 1), glm::normalize(glm::vec3(0.1f, 0, 1)), glm::normalize(glm::vec3(0, 0.1f, 1)));
    const NormalIndex single = NormalIndex::build(m, one.view(), kCulled);
    std::vector<std::uint32_t> hits;
    CHECK(single.query(glm::vec3(0.02f, 0.02f, 1), hits) == 1);
    CHECK(single.query(glm::vec3(0, 0, -1), hits) == 0);
    CHECK(single.query(glm::vec3(0.0f), hits) == 1);  // a hostile h rules nothing out
    // Memory: the prepared data, the scan order (2 bytes a triangle: 20K
    // triangles) and query_spot's corners, each vertex's normal once (6
    // bytes of 2-byte indices a triangle, 10K normals, and 12 a vertex:
    // src/corner_table.hpp), the blocks (under a byte a triangle); a 4-byte
    // order or 4-byte indices would be past the bound.
    const glint::Prepared p = glint::prepare(m, noisy.view());
    const std::size_t n = noisy.size(), vertices = n / 2 + 2, floor = p.memory_bytes() + n * 8 + vertices * 12;
    CHECK(automatic.memory_bytes() > floor);
    CHECK(automatic.memory_bytes() < floor + n);
    // The plain scan: the prepared data and query_spot's corners, no scan
    // order (its positions are the triangles; an identity list would be 4
    // bytes a triangle past the bound).
    CHECK(plain.memory_bytes() > p.memory_bytes() + n * 6 + vertices * 12);
    CHECK(plain.memory_bytes() < p.memory_bytes() + n * 6 + vertices * 12 * 11 / 10 + 4096);
  }
}


// IndexOptions::threads = Threads::all files the triangles on oneTBB's
// workers (chunks of the filing pass, pieces of the cell pass): the same
// index as the calling thread's, entry for entry. A mesh of 328K noisy
// triangles (many chunks and pieces), random soups and antipodal slivers
// (second caps from several chunks, joined in order), on cells and on a
// culled scan (its plan reads the threaded filings).
TEST_CASE("index: a threaded build is the calling thread's index") {
  // 327,680 triangles of a sphere, two random soups and 40 antipodal
  // slivers (second caps). A sliver sits at every triangle where the
  // threaded build may start a piece of the records (n p / q for q <= 8
  // pieces, as many as the arena's threads: 21 places), the rest one per
  // ~8,000 triangles, so that second caps come from many chunks, from every
  // piece, and first in a piece.
  const Soup sphere = noisy_sphere(7, 0.05, 21);
  Soup slivers, rest, s;
  std::vector<glm::vec3> antipodes;
  push_antipodal_slivers(slivers, antipodes, 40, 23);
  for (std::size_t i = 0; i < sphere.size(); ++i) rest.push(sphere.corner(i, 0), sphere.corner(i, 1), sphere.corner(i, 2));
  for (std::uint64_t seed : {31u, 32u}) {
    const Soup r = random_soup(seed);
    for (std::size_t i = 0; i < r.size(); ++i) rest.push(r.corner(i, 0), r.corner(i, 1), r.corner(i, 2));
  }
  const std::size_t n = rest.size() + slivers.size();
  std::set<std::size_t> sliver_at;
  for (std::size_t q = 2; q <= 8; ++q)
    for (std::size_t p = 1; p < q; ++p) sliver_at.insert(n * p / q);
  REQUIRE(sliver_at.size() == 21);
  for (std::size_t i = 4000; sliver_at.size() < slivers.size(); i += 8000) sliver_at.insert(i);
  for (std::size_t i = 0, next_sliver = 0, next_rest = 0; i < n; ++i) {
    const Soup& from = sliver_at.count(i) ? slivers : rest;
    const std::size_t k = sliver_at.count(i) ? next_sliver++ : next_rest++;
    s.push(from.corner(k, 0), from.corner(k, 1), from.corner(k, 2));
  }
  REQUIRE(s.size() == n);
  using glint::detail::IndexInspector;
  for (Method m : {Method::safe, Method::exact}) {
    // Triangles with two records (a second cap filed too: this method's
    // slivers and soups), swapped to every place a piece may start, so that
    // a piece's first triangle has a second record to write.
    Soup sm = s;
    {
      const NormalIndex cells = NormalIndex::build(m, s.view(), {0, glint::IndexPlan::cells});
      std::vector<std::uint32_t> ids = IndexInspector::record_ids(cells);
      std::sort(ids.begin(), ids.end());
      std::vector<std::uint32_t> doubles;
      for (std::size_t i = 1; i < ids.size(); ++i)
        if (ids[i] == ids[i - 1] && !sliver_at.count(ids[i])) doubles.push_back(ids[i]);
      CAPTURE(doubles.size());
      REQUIRE(doubles.size() >= 21);
      std::size_t j = 0;
      for (std::size_t q = 2; q <= 8; ++q)
        for (std::size_t p = 1; p < q; ++p) {
          const std::size_t at = n * p / q;
          if (std::binary_search(doubles.begin(), doubles.end(), std::uint32_t(at))) continue;  // one already
          while (j < doubles.size() && doubles[j] < 4096) ++j;  // (keep a few for the chunks before)
          REQUIRE(j < doubles.size());
          for (auto& array : sm.c) std::swap(array[at], array[doubles[j]]);
          ++j;
        }
    }
    const auto v = sm.view();
    for (glint::IndexPlan plan : {glint::IndexPlan::cells, glint::IndexPlan::culled_scan}) {
      CAPTURE(glint::to_string(m));
      CAPTURE(int(plan));
      glint::IndexOptions serial, threaded;
      serial.plan = threaded.plan = plan;
      threaded.threads = glint::Threads::all;
      const NormalIndex a = NormalIndex::build(m, v, serial), b = NormalIndex::build(m, v, threaded);
      CHECK(a.strategy() == b.strategy());
      CHECK(a.resolution() == b.resolution());
      CHECK(a.levels() == b.levels());
      CHECK(a.filed_entries() == b.filed_entries());
      CHECK(a.overflow_count() == b.overflow_count());
      CHECK(a.largest_cell() == b.largest_cell());
      CHECK(a.scan_blocks() == b.scan_blocks());
      CHECK(a.memory_bytes() == b.memory_bytes());
      // Entry for entry: the records (cells), their caps, the offsets, the
      // corner indices and the scan order (culled scan).
      CHECK(IndexInspector::record_ids(a) == IndexInspector::record_ids(b));
      CHECK(IndexInspector::record_caps(a) == IndexInspector::record_caps(b));
      CHECK(IndexInspector::cell_begin(a) == IndexInspector::cell_begin(b));
      CHECK(IndexInspector::corner_indices(a) == IndexInspector::corner_indices(b));
      CHECK(IndexInspector::scan_order(a) == IndexInspector::scan_order(b));
      CHECK(IndexInspector::corner_indices(a).size() == 3 * (plan == glint::IndexPlan::cells ? a.filed_entries() : n));
      std::vector<glm::vec3> probes = antipodes;  // each checked against the scan
      const auto more = probe_directions(sm, a.resolution(), 5, scaled(300));
      probes.insert(probes.end(), more.begin(), more.end());
      std::vector<std::uint32_t> hits_a, hits_b;
      for (std::size_t p = 0; p < probes.size(); ++p) {
        a.query(probes[p], hits_a);
        b.query(probes[p], hits_b);
        REQUIRE(hits_a == hits_b);
        if (p < antipodes.size() || p % 8 == 0) REQUIRE(hits_b == detect_scan(m, v, probes[p]));
        if (p % 16 == 0) {
          a.query_spot(probes[p], glint::Spot{64.0f}, hits_a);
          b.query_spot(probes[p], glint::Spot{64.0f}, hits_b);
          REQUIRE(hits_a == hits_b);
        }
      }
    }
  }
}
