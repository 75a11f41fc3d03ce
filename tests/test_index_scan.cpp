// NormalIndex's scan (IndexStrategy::scan, and the overflow list of cells):
// the indices it collects block by block from the prepared frame's bytes
// (src/normal_index.cpp, the dispatched nonzero_indices) are exactly the
// kept triangles, on every ISA, for counts around every width the collection
// works in (16, 32, 64 bytes; the 4096-triangle scan block) and for kept
// patterns that are empty, full, single, alternating, dense in one 16-lane
// group, and block by block all or nothing; kept triangles of every kind the
// prepared frame decides in a different place (main pass, cone side table,
// exact side table, accept-all).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "glint/glint.hpp"
#include "kernels/reference/geometry.hpp"
#include "kernels/reference/reference.hpp"
#include "src/cube_map.hpp"
#include "src/record_caps.hpp"
#include "src/scan_blocks.hpp"
#include "support/generators.hpp"
#include "support/index_soup.hpp"
#include "support/obj_mesh.hpp"
#include "support/small_run.hpp"

using glint::Method;
using glint::NormalIndex;
using glint::test::detect_scan;
using glint::test::Soup;

namespace {

struct IsaGuard {
  ~IsaGuard() { glint::reset_isa(); }
};

// Corners `polar` radians from axis at azimuths 0, 120 and 240 degrees: a
// triangle holding axis strictly inside.
void push_around(Soup& s, glm::vec3 axis, double polar) {
  const glm::vec3 u = glm::normalize(glm::cross(axis, std::abs(axis.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
  const glm::vec3 w = glm::cross(axis, u);
  glm::vec3 corner[3];
  for (int k = 0; k < 3; ++k) {
    const double az = 2.0943951023931953 * k;
    corner[k] = glm::normalize(float(std::cos(polar)) * axis +
                               float(std::sin(polar)) * (float(std::cos(az)) * u + float(std::sin(az)) * w));
  }
  s.push(corner[0], corner[1], corner[2]);
}

// Triangle i accepts h exactly when kept[i]: around h if kept, around -h if
// not, of a kind chosen by i: wide (no cap a cell could hold: the overflow
// list or the scan), small, degenerate (three equal corners: the cone side
// table) or, when kept, hostile (a zero corner: accepted always).
Soup soup_of(const std::vector<bool>& kept, glm::vec3 h) {
  Soup s;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const glm::vec3 axis = kept[i] ? h : -h;
    switch ((i * 7) % 5) {
      case 0: case 1: push_around(s, axis, 85.0 * 3.14159265358979 / 180); break;
      case 2: push_around(s, axis, 1.0 * 3.14159265358979 / 180); break;
      case 3: s.push(axis, axis, axis); break;
      default:
        if (kept[i]) s.push(glm::vec3(0.0f), axis, axis);
        else push_around(s, axis, 40.0 * 3.14159265358979 / 180);
    }
  }
  return s;
}

std::vector<std::vector<bool>> patterns(std::size_t n, std::mt19937_64& rng) {
  std::vector<std::vector<bool>> p;
  p.emplace_back(n, false);  // none kept
  p.emplace_back(n, true);   // all kept
  std::vector<bool> first(n, false), last(n, false), alternate(n), group(n, false), blocks(n), sparse(n);
  first[0] = true;
  last[n - 1] = true;
  std::bernoulli_distribution rare(0.02);
  for (std::size_t i = 0; i < n; ++i) {
    alternate[i] = i % 2 == 1;
    group[i] = i % 64 >= 16 && i % 64 < 33;   // one full 16-lane group and a lane of the next
    blocks[i] = (i / 64) % 2 == 0;            // 64-byte blocks all kept, then none
    sparse[i] = rare(rng);
  }
  for (auto* q : {&first, &last, &alternate, &group, &blocks, &sparse}) p.push_back(*q);
  return p;
}

std::vector<std::uint32_t> kept_indices(const std::vector<bool>& kept) {
  std::vector<std::uint32_t> ids;
  for (std::size_t i = 0; i < kept.size(); ++i)
    if (kept[i]) ids.push_back(std::uint32_t(i));
  return ids;
}

}  // namespace

TEST_CASE("index scan: ragged counts and all/none/single/dense kept patterns, every ISA") {
  IsaGuard guard;
  std::mt19937_64 rng(23);
  const glm::vec3 h = glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f));
  const std::size_t counts[] = {1, 2, 15, 16, 17, 31, 32, 33, 63, 64, 65, 127, 128, 129, 4095, 4096, 4097, 8192 + 65};
  std::size_t scans = 0;
  for (std::size_t n : counts) {
    for (const std::vector<bool>& kept : patterns(n, rng)) {
      const Soup s = soup_of(kept, h);
      const auto truth = kept_indices(kept);
      for (Method method : {Method::safe, Method::exact}) {
        glint::reset_isa();
        const NormalIndex index = NormalIndex::build(method, s.view());
        scans += index.strategy() == glint::IndexStrategy::scan;
        CAPTURE(n);
        CAPTURE(glint::to_string(method));
        CAPTURE(truth.size());
        // The construction is the oracle: the scan itself must agree with it.
        REQUIRE(detect_scan(method, s.view(), h) == truth);
        for (glint::Isa isa : glint::supported_isas()) {
          glint::force_isa(isa);
          CAPTURE(glint::to_string(isa));
          std::vector<std::uint32_t> hits{7, 7, 7};  // query clears what it is given
          REQUIRE(index.query(h, hits) == truth.size());
          REQUIRE(hits == truth);
        }
      }
    }
  }
  // Mostly wide triangles: the scan strategy, or cells with a long overflow list.
  MESSAGE(scans << " of " << std::size(counts) * 8 * 2 << " indexes chose the scan");
  CHECK(scans > 0);
}

// The culled scan's blocks (src/scan_blocks.cpp, docs/index.md §1): a block
// is skipped only when its cap misses dir(h), and its cap's radius is taken
// from the centre the build picks for it (the members' minimax, not their
// mean), over every member. Every triangle accepts h at its own corners,
// which lie on or inside its cap's edge; the probes here are every member's
// corners, in meshes whose blocks' members spread far from their mean: a
// real scan (the bunny), triangles scattered over the whole sphere with caps
// of one octave (blocks spanning tens of degrees, where the minimax centre
// is far from the mean), and a dense clump inside a sparse background (the
// blocks at the clump's rim are lopsided). A block radius measured from the
// mean centre, or one that skips a member, misses triangles here.
namespace {

Soup bunny_soup() {
  const auto m = glint::test::load_obj(GLINT_TEST_DATA "/bunny.obj");
  Soup s;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3)
    s.push(m.normals[m.indices[t]], m.normals[m.indices[t + 1]], m.normals[m.indices[t + 2]]);
  return s;
}

// `count` triangles around directions drawn by `where`, `polar` radians
// from each (caps of about that radius, one octave for polar in [p, 2p)).
template <class Where>
void push_scattered(Soup& s, std::mt19937_64& rng, int count, double polar_lo, Where where) {
  for (int i = 0; i < count; ++i)
    push_around(s, glm::vec3(where(rng)), glint::test::uniform(rng, polar_lo, 1.9 * polar_lo));
}

Soup scattered_soup() {
  std::mt19937_64 rng(41);
  Soup s;
  push_scattered(s, rng, 3000, 0.02, [](std::mt19937_64& r) { return glint::test::random_unit_d(r); });
  return s;
}

Soup clump_soup() {
  std::mt19937_64 rng(43);
  Soup s;
  const glm::dvec3 centre = glm::normalize(glm::dvec3(0.3, 0.8, -0.5));
  // 1500 triangles within 3 degrees of one direction, 1500 anywhere.
  push_scattered(s, rng, 1500, 0.01, [&](std::mt19937_64& r) {
    return glm::normalize(centre + glint::test::random_unit_d(r) * glint::test::uniform(r, 0, 0.05));
  });
  push_scattered(s, rng, 1500, 0.01, [](std::mt19937_64& r) { return glint::test::random_unit_d(r); });
  return s;
}

}  // namespace

TEST_CASE("index scan: the culled scan's blocks hold every member's corners, every ISA") {
  IsaGuard guard;
  constexpr glint::IndexOptions culled{0, glint::IndexPlan::culled_scan};
  const Soup rabbit = bunny_soup(), scattered = scattered_soup(), clump = clump_soup();
  for (const Soup* s : {&rabbit, &scattered, &clump}) {
    const auto v = s->view();
    for (Method m : {Method::safe, Method::exact}) {
      CAPTURE(v.count);
      CAPTURE(glint::to_string(m));
      glint::reset_isa();
      const NormalIndex index = NormalIndex::build(m, v, culled);
      REQUIRE(index.scan_blocks() >= v.count / 64 * 9 / 10);  // nearly every triangle in a block
      // Each triangle's own answer at each of its corners, by the fused
      // kernel on it alone (the active ISA's; every ISA's detect agrees).
      std::vector<std::uint8_t> accepts(v.count * 3);
      for (std::size_t t = 0; t < v.count; ++t)
        for (int k = 0; k < 3; ++k) {
          const glint::TriangleNormalsView one{v.ax + t, v.ay + t, v.az + t, v.bx + t, v.by + t,
                                               v.bz + t, v.cx + t, v.cy + t, v.cz + t, 1};
          glint::detect(m, one, s->corner(t, k), std::span<std::uint8_t>(&accepts[3 * t + std::size_t(k)], 1));
        }
      for (glint::Isa isa : glint::supported_isas()) {
        glint::force_isa(isa);
        CAPTURE(glint::to_string(isa));
        std::vector<std::uint32_t> hits;
        std::size_t found = 0;
        for (std::size_t t = 0; t < v.count; ++t)
          for (int k = 0; k < 3; ++k) {
            const glm::vec3 h = s->corner(t, k);
            index.query(h, hits);
            CAPTURE(t);
            CAPTURE(k);
            REQUIRE(bool(accepts[3 * t + std::size_t(k)]) == std::binary_search(hits.begin(), hits.end(), std::uint32_t(t)));
            found += accepts[3 * t + std::size_t(k)];
            if (t % 61 == 0 && k == 0) REQUIRE(hits == detect_scan(m, v, h));
          }
        CHECK(found > v.count * 3 * 9 / 10);  // the corners are accepted: the probes test what they should
      }
    }
  }
}

// Float unit vectors near the edge of caps of radius R from 0 to 3.14 rad
// around random double centres C (a direction R from C, each component of
// a scaled copy rounded either way; scales across the float range,
// subnormal to huge), normalized as query() does: probe(C, uh, edge) with
// edge the exact angle of uh's direction from C. `tangent(C, rng)` picks
// the direction from C towards the probe.
template <class Tangent, class Probe>
std::size_t edge_probes(std::uint64_t seed, Tangent&& tangent, Probe&& probe) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int samples = glint::test::small_run() ? 10000 : 100000;
  std::size_t probes = 0;
  for (const double R : {0.0, 1e-7, 5e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 0.5, 1.0, 2.0, 3.0, 3.14}) {
    for (int i = 0; i < samples; ++i) {
      const glm::dvec3 C = glm::normalize(glm::dvec3(normal(rng), normal(rng), normal(rng)));
      const glm::dvec3 q = tangent(C, rng);
      const glm::dvec3 d = std::cos(R) * C + std::sin(R) * q;
      const int binade = i % 16 == 0 ? int(rng() % 267) - 140 : int(rng() % 41) - 20;  // 2^-140 .. 2^126
      const double scale = std::ldexp(1.0 + unit(rng), binade);
      for (int way = 0; way < 8; ++way) {
        float h[3];
        for (int c = 0; c < 3; ++c) {
          const double e = d[c] * scale;
          h[c] = float(e);
          if (way >> c & 1 && double(h[c]) != e) h[c] = std::nextafter(h[c], double(h[c]) < e ? INFINITY : -INFINITY);
        }
        const glint::reference::Unit u = glint::reference::normalize(glm::vec3(h[0], h[1], h[2]));
        const float uh[3] = {u.n.x, u.n.y, u.n.z};
        // dir(h) of the float unit h the kernels and the test see (the caps
        // hold it: docs/index.md §2, notation), in double.
        const glm::dvec3 exact(uh[0], uh[1], uh[2]);
        if (!(glm::length(exact) > 0)) continue;  // (a subnormal copy can round to zero)
        REQUIRE(u.ok);
        probe(C, uh, std::atan2(glm::length(glm::cross(C, exact)), glm::dot(C, exact)));
        ++probes;
      }
    }
  }
  return probes;
}

glm::dvec3 random_tangent(const glm::dvec3& C, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  return glm::normalize(glm::cross(C, glm::dvec3(normal(rng), normal(rng), normal(rng))));
}

// One probe's float chord test against a decoded centre and limit: it must
// pass; returns the share of the pad (the limit's chord over `bound`, the
// exact chord bound the pad is added to) the probe's computed chord used.
double chord_probe(const float centre[3], float limit2, const float uh[3], double bound, double edge) {
  const double pad = std::sqrt(double(limit2)) - bound;
  std::uint64_t bit = 0;
  glint::reference::chord_tests(&centre[0], &centre[1], &centre[2], &limit2, 1, uh, &bit);
  if (bit != 1 || !(pad > 0)) {  // (one REQUIRE per probe costs more than the probe)
    CAPTURE(edge);
    REQUIRE(pad > 0);
    REQUIRE(bit == 1);
  }
  if (!std::isfinite(limit2)) return 0;
  const float dx = centre[0] - uh[0], dy = centre[1] - uh[1], dz = centre[2] - uh[2];
  return (std::sqrt(double((dx * dx + dy * dy) + dz * dz)) - bound) / pad;
}

// The block test's pad (src/scan_blocks.cpp, block_limit2; docs/index.md §2,
// "Why skipping a block is exact"), alone: the members' caps are widened
// more than it, so a query cannot see it. Probes on caps' edges must pass
// the float chord test against float(C) with the limit of the cap whose
// edge each unit h's direction lies on exactly. And the probes must spend
// over 0.28 of the pad somewhere (they spend 0.32), so that a quarter of it
// fails this case.
TEST_CASE("index scan: a block's chord test passes every direction on its cap's edge, and the pad is tight") {
  double most_used = 0;  // the largest share of the pad a probe needed
  const std::size_t probes = edge_probes(2027, random_tangent, [&](const glm::dvec3& C, const float uh[3], double edge) {
    const float centre[3] = {float(C.x), float(C.y), float(C.z)};
    most_used = std::max(most_used, chord_probe(centre, glint::detail::block_limit2(edge), uh, 2 * std::sin(edge / 2), edge));
  });
  MESSAGE("probes " << probes << ", the largest share of the pad used " << most_used);
  CHECK(most_used > 0.28);
}

// A record's cap (src/record_caps.hpp; docs/index.md §2, "Why skipping a
// record is exact"), alone, as the block test's above: the record caps of
// caps whose edge each probe lies on, decoded, must pass the float chord
// test. Half the probes lie on the side of C away from the decoded centre,
// where the chord bound (radius + the centre's offset) is tight, and they
// must spend over a quarter of the pad, so that a quarter of it (or of its
// slope on the widest caps) fails this case. The offset itself and the
// radius are bitten on by the query tests (tests/test_index.cpp).
TEST_CASE("index: a record's cap test passes every direction on its cap's edge, and the pad is tight") {
  double most_used = 0;
  int side = 0;
  const auto away_from_decoded = [&](const glm::dvec3& C, std::mt19937_64& rng) {
    if (++side % 2) return random_tangent(C, rng);
    const glint::detail::RecordCap r = glint::detail::record_cap({{C.x, C.y, C.z}, 0.0});
    const glm::dvec3 q(glint::detail::decode_component(r.x), glint::detail::decode_component(r.y),
                       glint::detail::decode_component(r.z));
    const glm::dvec3 away = (C - q) - glm::dot(C - q, C) * C;
    return glm::length(away) > 0 ? glm::normalize(away) : random_tangent(C, rng);
  };
  const std::size_t probes = edge_probes(2028, away_from_decoded, [&](const glm::dvec3& C, const float uh[3], double edge) {
    const glint::detail::RecordCap r = glint::detail::record_cap({{C.x, C.y, C.z}, edge});
    const float centre[3] = {glint::detail::decode_component(r.x), glint::detail::decode_component(r.y),
                             glint::detail::decode_component(r.z)};
    const glm::dvec3 q(centre[0], centre[1], centre[2]);
    most_used = std::max(most_used, chord_probe(centre, glint::detail::decode_limit2(r.limit2), uh, edge + glm::length(q - C), edge));
  });
  MESSAGE("probes " << probes << ", the largest share of the pad used " << most_used);
  CHECK(most_used > 0.25);
}

TEST_CASE("index: a record's cap at its edges: axis centres, caps wide enough for every h, a centre that is not unit") {
  using glint::detail::decode_component;
  using glint::detail::decode_limit2;
  using glint::detail::record_cap;
  const glint::detail::RecordCap axis = record_cap({{1.0, 0.0, -1.0 * 0.0}, 0.01});
  CHECK(axis.x == 32767);
  CHECK(axis.y == 0);
  CHECK(decode_component(axis.x) == 1.0f);
  const double k = 0.01 + 3.6e-7 + 2e-7 * 0.01;  // the bound for a centre decoded exactly
  CHECK(double(decode_limit2(axis.limit2)) >= k * k);
  CHECK(double(decode_limit2(axis.limit2)) <= k * k * (1 + 1.0 / 128));  // one bfloat16 step up at most
  const glint::detail::RecordCap minus = record_cap({{0.0, -1.0, 0.0}, 0.5});
  CHECK(minus.y == -32767);
  CHECK(std::isinf(decode_limit2(record_cap({{0.0, 0.0, 1.0}, 3.14159265358979323846 - 1e-6}).limit2)));
  CHECK(std::isfinite(decode_limit2(record_cap({{0.0, 0.0, 1.0}, 3.14159265358979323846 - 2e-6}).limit2)));
  const glint::detail::RecordCap nan = record_cap({{NAN, 0.0, 1.0}, 0.1});
  CHECK(nan.x == 0);
  CHECK(std::isinf(decode_limit2(nan.limit2)));
  CHECK(std::isinf(decode_limit2(record_cap({{1.5, 0.0, 0.0}, 0.1}).limit2)));
}

// A stored cap (src/index_filing.hpp): its float centre is within 2^-24 rad
// of the double centre it rounds, so widened() (+ kStoredCapWidening) holds
// the double cap. Every query and the culled scan's blocks rest on it, but
// the caps' own 1e-6 slack hides it from them, so it is tested alone:
// unit double centres of every kind (random, near an axis, components
// across many binades), rounded as the filing stores them (centre to
// nearest, radius up), must lie within the widened cap together with their
// whole radius, and the centres must move by over 0.28 of the widening
// somewhere (they move by 0.32 of it: a quarter of it fails this case).
TEST_CASE("index scan: a stored cap's widening holds the cap it rounded, and is tight") {
  std::mt19937_64 rng(1507);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double most_used = 0;
  for (int i = 0; i < 400000; ++i) {
    glm::dvec3 c(normal(rng), normal(rng), normal(rng));
    if (i % 4 == 1) c[int(rng() % 3)] *= std::ldexp(1.0, -int(rng() % 120));  // near a plane or an axis
    if (i % 4 == 2) c = glm::dvec3(1.0, std::ldexp(unit(rng), -int(rng() % 60)), std::ldexp(unit(rng), -int(rng() % 60)));
    c = glm::normalize(c);
    const double radius = i % 8 == 0 ? 0.0 : 3.0 * unit(rng);
    glint::detail::StoredCap s{{float(c.x), float(c.y), float(c.z)}, float(radius), true};
    if (double(s.radius) < radius) s.radius = std::nextafter(s.radius, INFINITY);
    const glint::detail::Cap w = s.widened();
    const glm::dvec3 wc(w.centre[0], w.centre[1], w.centre[2]);
    const double moved = std::atan2(glm::length(glm::cross(c, wc)), glm::dot(c, wc));
    if (!(moved + radius <= w.radius)) {
      CAPTURE(i);
      CAPTURE(moved);
      REQUIRE(moved + radius <= w.radius);
    }
    most_used = std::max(most_used, moved / glint::detail::kStoredCapWidening);
  }
  MESSAGE("the largest move of a centre, as a share of the widening: " << most_used);
  CHECK(most_used > 0.28);
}

// The cells a query reads (CubeMap::boxes_near, as NormalIndex::query asks
// for them: docs/index.md §2, "Why looking around suffices" and "Cells of
// a small cap without trigonometry"): the box for a cap of radius rho
// around the query's centre must hold the cell of every direction in that
// cap. It is tight where the cap is tangent to the box's edge, so caps are
// placed there: a centre is turned about its face's v axis until its cap's
// largest alpha lies within 4e-7, 1e-12 or 1e-15 of a cell border, either
// side; the extreme's column must be in the box. Caps from 1e-5 to 2e-3 rad
// at R = 64, 1000 and 4096. (The centre is a double: query() renormalizes
// the kernels' float unit h in double, and the caps hold its direction.)
TEST_CASE("index scan: the cells a query reads hold its cap's extreme at cell borders") {
  constexpr double kPi = 3.14159265358979323846, kQuarter = kPi / 4;
  std::mt19937_64 rng(4096);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int samples = glint::test::small_run() ? 10000 : 100000;
  std::size_t probes = 0, near_border = 0;
  for (const std::uint32_t R : {64u, 1000u, 4096u}) {
    const glint::detail::CubeMap map(R);
    const double step = (kPi / 2) / double(R);
    for (int i = 0; i < samples; ++i) {
      const int axis = i % 3, u_axis = (axis + 1) % 3, v_axis = (axis + 2) % 3;
      const double rho = std::exp(std::log(1e-5) + (std::log(2e-3) - std::log(1e-5)) * unit(rng));
      // The centre at angles (alpha, beta) on face +axis, its cap's largest
      // alpha alpha + asin(sin rho / hypot(x_u, x_axis)); turning about v
      // adds to alpha and keeps that hypot.
      const double alpha = (2 * unit(rng) - 1) * (kQuarter - 0.05), beta = (2 * unit(rng) - 1) * (kQuarter - 0.05);
      glm::dvec3 d(0.0);
      d[axis] = 1, d[u_axis] = std::tan(alpha), d[v_axis] = std::tan(beta);
      d = glm::normalize(d);
      const double reach = std::hypot(d[u_axis], d[axis]);
      const double top = alpha + std::asin(std::sin(rho) / reach);
      const double border = -kQuarter + std::ceil((top + kQuarter) / step) * step;
      const double turn = border - top + (2 * unit(rng) - 1) * (i / 3 % 3 == 0 ? 4e-7 : i / 3 % 3 == 1 ? 1e-12 : 1e-15);
      const double a = d[axis], b = d[u_axis];
      d[axis] = a * std::cos(turn) - b * std::sin(turn), d[u_axis] = a * std::sin(turn) + b * std::cos(turn);
      // The query's centre (NormalIndex::query: dir(h) in double), and
      // the column of its cap's extreme.
      const glm::dvec3 q = glm::normalize(d);
      const double centre[3] = {q.x, q.y, q.z};
      const glint::detail::FaceView view = glint::detail::CubeMap::view_of(centre);
      const double extreme = view.alpha + std::asin(std::sin(rho) / view.reach_alpha);
      if (!(extreme < kQuarter)) continue;  // (the cap leaves the face: boxes() decides)
      const double cells = (extreme + kQuarter) / step;
      const std::uint32_t column = std::uint32_t(std::floor(cells));
      near_border += std::fabs(cells - std::round(cells)) * step < 1e-9;
      glint::detail::CellBox box[6];
      const int boxes = map.boxes_near(view, rho, std::sin(rho), box);
      bool held = false;
      for (int k = 0; k < boxes; ++k) held = held || (box[k].face == std::uint32_t(2 * axis) && box[k].i1 >= column);
      if (!held) {
        CAPTURE(R);
        CAPTURE(i);
        CAPTURE(rho);
        REQUIRE(held);
      }
      ++probes;
    }
  }
  MESSAGE("probes " << probes << ", within 1e-9 of a border " << near_border);
  CHECK(near_border > probes / 4);
}

