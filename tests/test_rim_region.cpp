// The filing cap of a `safe` region that reaches the rim of its projection's
// hemisphere (src/region_caps.cpp, rim_region; docs/index.md §2, "The rim").
//
// 1. The geometry, against an independent sampling in double: lines made
//    directly (random slopes, intercepts, kept sides and steepness), and
//    for each pushed triangle Q past the unit circle that gets a cap, every
//    sampled point of Q n D lifted to the hemisphere (the rim densely, the
//    edges, the vertices, random points) must lie in the cap, and the
//    farthest sample must reach nearly its radius (a cap cut to 0.98 of
//    itself fails). Dropping the crossing points from the cap, or the test
//    that keeps the rim point opposite the centre out of Q, fails this case.
// 2. End to end: wide `safe` triangles whose regions reach the rim, indexed
//    with cells and the culled scan, queried at h on and near the rim and at
//    random: the answers must be the scan's.
// 3. The edge cases the reviews found: an edge from a far vertex nearly
//    tangent to the circle (crossings from the line itself), and nearly
//    parallel lines whose vertex lies near the circle, inside it or computed
//    just outside it, where the vertex's error must refuse the cap (without
//    the lift checks, or treating the just-outside vertex as outside, the
//    cases fail).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "glint/glint.hpp"
#include "glint/index.hpp"
#include "kernels/filing_layout.hpp"
#include "kernels/prepared_layout.hpp"
#include "src/region_caps.hpp"
#include "support/soa.hpp"

namespace {

namespace prepared = glint::prepared;
using glm::dvec2;
using glm::dvec3;

// Line l of the code as projected_region reads it: g.x' >= c in the plane
// (x, y) = (dir[axis + 1], dir[axis + 2]), pushed by its rounding
// allowance (docs/index.md §2, "safe lines").
struct Lines {
  dvec2 g[3];
  double c[3];
  bool holds(const dvec2& p) const {
    for (int l = 0; l < 3; ++l)
      if (glm::dot(g[l], p) < c[l]) return false;
    return true;
  }
};

Lines lines_of(const float k[3], const float b[3], std::uint16_t code) {
  Lines out;
  for (int l = 0; l < 3; ++l) {
    const double sigma = (code & prepared::line_negative(l)) ? -1.0 : 1.0;
    const bool steep = !(code & prepared::line_not_steep(l));
    out.g[l] = steep ? dvec2(sigma, -double(k[l])) : dvec2(-double(k[l]), sigma);
    out.c[l] = double(b[l]) - glint::detail::filing::line_rounding * (std::fabs(double(k[l])) + 4 * std::fabs(double(b[l])));
  }
  return out;
}

dvec3 lift(const dvec2& p, int axis, double side) {
  double x[3];
  x[(axis + 1) % 3] = p.x;
  x[(axis + 2) % 3] = p.y;
  x[axis] = side * std::sqrt(std::max(0.0, 1 - glm::dot(p, p)));
  return glm::normalize(dvec3(x[0], x[1], x[2]));
}

double angle(const dvec3& a, const dvec3& b) { return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)); }

// Two nearly parallel non-steep lines, Y >= k0 X + b0 and Y <= k1 X + b1
// (axis 0, positive side), opening to +X, and a steep third X <= vertex.x +
// 0.3 closing them: the ill-conditioned vertex cases below.
struct Wedge {
  static constexpr bool steep[3] = {false, false, true}, keep[3] = {true, false, false};
  std::uint16_t code = prepared::code_of(0, true, steep, keep);
  float k0, k1;
  // Where the two pushed lines meet, in double as projected_region finds it.
  dvec2 vertex(float b0, float b1) const {
    const float k[3] = {k0, -k1, 0}, b[3] = {b0, -b1, 0};
    const Lines two = lines_of(k, b, code);
    const double det = two.g[0].x * two.g[1].y - two.g[0].y * two.g[1].x;
    return dvec2((two.c[0] * two.g[1].y - two.c[1] * two.g[0].y) / det,
                 (two.g[0].x * two.c[1] - two.g[1].x * two.c[0]) / det);
  }
  // The triangle closed at v.x + 0.3 is left to the scalar code and gets no cap.
  void require_refused(float b0, float b1, const dvec2& v, double w) const {
    const float k[3] = {k0, -k1, 0}, b[3] = {b0, -b1, -float(v.x + 0.3)};  // -X >= b': X <= v.x + 0.3
    bool scalar_only = false;
    const std::optional<glint::detail::Cap> cap = glint::detail::projected_region(k, b, code, &scalar_only);
    CAPTURE(b0);
    CAPTURE(b1);
    CAPTURE(w);
    CHECK(scalar_only);
    CHECK(!cap);
  }
};

}  // namespace

TEST_CASE("rim_region: every lifted point of the pushed triangle inside the disc lies in the cap, and the farthest reaches it") {
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::size_t capped = 0, refused = 0, tried = 0;
  double loosest = 0;  // the largest (radius - farthest sample) / radius
  for (int t = 0; t < 60000 && capped < 400; ++t) {
    const int axis = int(rng() % 3);
    const bool positive = rng() % 2;
    bool steep[3], keep[3];
    float k[3], b[3];
    // Three lines around a random point near the rim, their normals spread
    // around the circle so that they bound a triangle.
    const double base = 3.14159265358979 * unit(rng);
    // Every other triangle large, up to covering most of the disc with one
    // edge cutting off a small piece of it: its region is then nearly the
    // hemisphere, but the cap through its crossings alone would be small.
    const bool large = t % 2;
    const dvec2 around = (large ? 0.3 : 0.7) * dvec2(std::cos(base), std::sin(base)) + 0.25 * dvec2(unit(rng), unit(rng));
    for (int l = 0; l < 3; ++l) {
      const double phi = base + 2.0943951023931957 * l + 0.5 * unit(rng);  // inward normal's angle
      const dvec2 n(std::cos(phi), std::sin(phi));
      const double u = (unit(rng) + 1) / 2;
      const double reach = large ? 0.5 + 2.5 * u : 0.05 + 0.6 * u;  // the line's distance behind `around`
      // n.x' >= n.around - reach as sigma * primary - k * secondary >= b
      // (the stored, folded k and b), primary = x for a steep line.
      steep[l] = std::fabs(n.x) >= std::fabs(n.y);
      const double primary = steep[l] ? n.x : n.y, secondary = steep[l] ? n.y : n.x;
      keep[l] = primary > 0;
      k[l] = float(-secondary / std::fabs(primary));
      b[l] = float((glm::dot(n, around) - reach) / std::fabs(primary));
    }
    const std::uint16_t code = prepared::code_of(axis, positive, steep, keep);
    bool scalar_only = false;
    const std::optional<glint::detail::Cap> cap = glint::detail::projected_region(k, b, code, &scalar_only);
    if (!scalar_only) continue;
    ++tried;
    const Lines lines = lines_of(k, b, code);
    const double side = positive ? 1.0 : -1.0;
    // Samples of Q n D: the rim, the edges (each line's points of Q n D), the
    // vertices, random points.
    std::vector<dvec2> samples;
    for (int i = 0; i < 8192; ++i) {
      const double a = 2 * 3.14159265358979 * i / 8192;
      samples.push_back({std::cos(a), std::sin(a)});
    }
    for (int l = 0; l < 3; ++l) {
      const dvec2 n = lines.g[l] / glm::length(lines.g[l]), along(-n.y, n.x);
      const dvec2 foot = n * (lines.c[l] / glm::length(lines.g[l]));
      for (int i = -4096; i <= 4096; ++i) samples.push_back(foot + along * (i / 2048.0) + n * 1e-12);
      const int i = (l + 1) % 3, j = (l + 2) % 3;
      const double det = lines.g[i].x * lines.g[j].y - lines.g[i].y * lines.g[j].x;
      if (det != 0)
        samples.push_back({(lines.c[i] * lines.g[j].y - lines.c[j] * lines.g[i].y) / det,
                           (lines.g[i].x * lines.c[j] - lines.g[j].x * lines.c[i]) / det});
    }
    for (int i = 0; i < 4096; ++i) samples.push_back({unit(rng), unit(rng)});
    std::vector<dvec3> region;
    for (const dvec2& p : samples)
      if (glm::dot(p, p) <= 1 && lines.holds(p)) region.push_back(lift(p, axis, side));
    if (!cap) {
      refused += !region.empty();
      continue;
    }
    REQUIRE(!region.empty());
    ++capped;
    const dvec3 centre(cap->centre[0], cap->centre[1], cap->centre[2]);
    double farthest = 0;
    for (const dvec3& x : region) farthest = std::max(farthest, angle(x, centre));
    CAPTURE(t);
    CAPTURE(cap->radius);
    REQUIRE(farthest <= cap->radius);
    loosest = std::max(loosest, (cap->radius - farthest) / cap->radius);
  }
  INFO("left to the scalar code ", tried, ", capped ", capped, ", refused with a region ", refused, ", loosest ", loosest);
  CHECK(capped >= 100);
  CHECK(refused > 0);      // some regions hold the rim point opposite their cap's centre
  CHECK(loosest < 0.02);   // every cap is reached within 2% of its radius
}

TEST_CASE("rim_region: the index of wide safe triangles is the scan, h on the rim and at random") {
  std::mt19937_64 rng(71);
  std::normal_distribution<float> g;
  glint::test::Soa tris;
  // Corners 20-50 degrees apart around a centre 40-60 degrees from an axis:
  // safe's straight triangles reach past the projection's unit circle.
  std::vector<glm::vec3> hs;
  for (int t = 0; t < 3000; ++t) {
    const int axis = int(rng() % 3);
    const double tilt = (40 + 20 * double(rng() % 1000) / 1000) * 3.14159265358979 / 180;
    const double turn = 2 * 3.14159265358979 * double(rng() % 1000) / 1000;
    glm::vec3 centre(0);
    centre[axis] = float(std::cos(tilt) * (rng() % 2 ? 1 : -1));
    centre[(axis + 1) % 3] = float(std::sin(tilt) * std::cos(turn));
    centre[(axis + 2) % 3] = float(std::sin(tilt) * std::sin(turn));
    const float spread = float((20 + 30 * double(rng() % 1000) / 1000) * 3.14159265358979 / 180);
    glm::vec3 corner[3];
    for (auto& c : corner) c = glm::normalize(centre + spread * glm::normalize(glm::vec3(g(rng), g(rng), g(rng))));
    tris.push(corner[0], corner[1], corner[2], centre);
    // h on the rim of the centre's axis (h[axis] = 0 and a hair either side)
    // and near the corners.
    glm::vec3 rim = centre;
    rim[axis] = 0;
    rim = glm::normalize(rim);
    hs.push_back(rim);
    glm::vec3 above = rim;
    above[axis] = 1e-7f;
    hs.push_back(above);
    hs.push_back(corner[t % 3]);
  }
  for (int i = 0; i < 1500; ++i) hs.push_back(glm::normalize(glm::vec3(g(rng), g(rng), g(rng))));
  for (const glint::IndexPlan plan : {glint::IndexPlan::cells, glint::IndexPlan::culled_scan}) {
    glint::IndexOptions options;
    options.plan = plan;
    const glint::NormalIndex index = glint::NormalIndex::build(glint::Method::safe, tris.view(), options);
    // Most of these triangles reach the rim; without rim_region they would
    // all overflow (the cells) or be the tail (the culled scan).
    CAPTURE(index.overflow_count());
    CHECK(index.overflow_count() < tris.size() / 4);
    std::vector<std::uint8_t> scan(tris.size());
    std::vector<std::uint32_t> hits, want;
    for (std::size_t i = 0; i < hs.size(); ++i) {
      glint::detect(glint::Method::safe, tris.view(), hs[i], scan);
      want.clear();
      for (std::size_t j = 0; j < scan.size(); ++j)
        if (scan[j]) want.push_back(std::uint32_t(j));
      index.query(hs[i], hits);
      CAPTURE(int(plan));
      CAPTURE(i);
      REQUIRE(hits == want);
    }
  }
}

// Two nearly parallel lines meet far away (vertices at 1e4-3e6) and a third
// cuts a thin lens off the top of the disc, nearly tangent to the circle: the
// crossings must come from the line itself (a quadratic along the edge from
// its far vertex erred by sqrt(eps) times that vertex's distance, and the
// cap of radius 1e-6 it gave missed rim points 3.5e-4 rad away).
TEST_CASE("rim_region: an edge from a far vertex nearly tangent to the circle") {
  const bool steep[3] = {false, false, false}, keep[3] = {false, false, true};
  const std::uint16_t code = prepared::code_of(0, true, steep, keep);
  int capped = 0;
  for (const double far : {1e4, 1e5, 1e6, 3e6})
    for (const float top : {1 - 0x1p-24f, 1 - 1e-6f, 1 - 1e-4f, 0.999f, 0.99f}) {
      const float k[3] = {float(1 / far), float(-1 / far), 0}, b[3] = {-2, -2, top};
      const std::optional<glint::detail::Cap> cap = glint::detail::projected_region(k, b, code);
      if (!cap) continue;
      ++capped;
      const Lines lines = lines_of(k, b, code);
      const dvec3 centre(cap->centre[0], cap->centre[1], cap->centre[2]);
      for (int i = -100000; i <= 100000; ++i) {
        const double a = 0.2 * i / 100000;
        for (const double height : {0.0, 1e-9, 1e-6}) {  // on the rim and just above it
          const dvec2 p = std::sqrt(1 - height * height) * dvec2(std::sin(a), std::cos(a));
          if (!lines.holds(p)) continue;
          CAPTURE(far);
          CAPTURE(top);
          CAPTURE(a);
          REQUIRE(angle(lift(p, 0, 1.0), centre) <= cap->radius);
        }
      }
    }
  CHECK(capped > 0);
}

// Two nearly parallel lines (relative determinant ~1e-5) meeting just inside
// the circle (1 - |q|^2 below 1e-6, the rim_region case): their vertex is
// good to ~4e-10 only, and its lift there magnifies that past the caps'
// slack, so projected_region must give no cap (lift_holds), where the SIMD
// filing leaves it to the scalar code.
TEST_CASE("rim_region: an ill-conditioned vertex near the circle gets no cap") {
  // b1 puts the vertex near X = -0.5, then both intercepts move together
  // (the vertex up or down) until it is just inside the circle.
  const Wedge wedge{.k0 = 0.01f, .k1 = 0.01001f};
  float b0 = 0.86f, b1 = b0;
  while (wedge.vertex(b0, b1).x > -0.5) b1 = std::nextafter(b1, 1.0f);
  int found = 0;
  for (int step = 0; step < 400000 && found < 10; ++step) {
    const dvec2 v = wedge.vertex(b0, b1);
    const double w = 1 - glm::dot(v, v);
    if (w < 0) break;
    if (w < 1e-6) {
      wedge.require_refused(b0, b1, v, w);
      ++found;
    }
    b0 = std::nextafter(b0, 1.0f);
    b1 = std::nextafter(b1, 1.0f);
  }
  CHECK(found > 0);
}

// The plain path's lift check: two lines 128 float ulps apart in slope
// (relative determinant ~1.2e-7) meeting 3e-6 to 0.01 inside the circle,
// where their vertex, good to ~1e-8, lifts with an error past the slack. No
// cap; the SIMD filing leaves such a lane to the scalar code.
TEST_CASE("rim_region: an ill-conditioned vertex inside the circle gets no cap either (the plain path)") {
  float k1 = 0.01f;
  for (int i = 0; i < 128; ++i) k1 = std::nextafter(k1, 1.0f);
  const Wedge wedge{.k0 = 0.01f, .k1 = k1};
  // b1 puts the vertex near the Y axis (the pushes alone move it 4 units
  // away: the lines are 1.2e-7 apart in slope), then both intercepts move up
  // together, 1.1e-7 of w a step, until the vertex is 0.01 to 3e-6 inside
  // (its lift error bound, ~3e-8 / sqrt(w), passes the check above ~0.017).
  float b0 = 0.95f, b1 = b0;
  while (wedge.vertex(b0, b1).x < -0.3) b1 = std::nextafter(b1, 0.0f);
  while (wedge.vertex(b0, b1).x > 0.3) b1 = std::nextafter(b1, 1.0f);
  int found = 0;
  for (int step = 0; step < 1000000 && found < 20; ++step) {
    const dvec2 v = wedge.vertex(b0, b1);
    const double w = 1 - glm::dot(v, v);
    if (w < 3e-6) break;
    if (w < 0.01 && step % 97 == 0) {
      wedge.require_refused(b0, b1, v, w);
      ++found;
    }
    b0 = std::nextafter(b0, 1.0f);
    b1 = std::nextafter(b1, 1.0f);
  }
  CHECK(found > 0);
}

// The plain path's wedge (two lines 128 float ulps apart in slope, their
// vertex good to ~1e-8), its vertex now computed just outside the circle
// (|q| - 1 below 5e-9): the true vertex may be inside, where its lift is a
// point of the region that neither the rim crossings nor the other vertices
// stand in for, so the vertex must be bounded as the rim point q/|q| (within
// e + |q| - 1 of it) and, with that error, gets no cap. Skipping it as
// outside the circle gave a cap.
TEST_CASE("rim_region: an ill-conditioned vertex computed just outside the circle gets no cap") {
  int found = 0;
  // Many slopes (each its own lattice of vertices), each wedge walked up
  // from inside the circle (both intercepts together, ~7e-8 of |q| a step)
  // until the vertex leaves the window: a crossing lands in it about one
  // time in fourteen.
  for (int slope = 0; slope < 400; ++slope) {
    float k1 = 0.01f + 1e-5f * float(slope);
    const float k0 = k1;
    for (int i = 0; i < 128; ++i) k1 = std::nextafter(k1, 1.0f);
    const Wedge wedge{.k0 = k0, .k1 = k1};
    float b0 = 0.9975f, b1 = b0;
    while (wedge.vertex(b0, b1).x < -0.3) b1 = std::nextafter(b1, 0.0f);
    while (wedge.vertex(b0, b1).x > 0.3) b1 = std::nextafter(b1, 1.0f);
    for (int step = 0; step < 100000; ++step) {
      const dvec2 v = wedge.vertex(b0, b1);
      const double outside = glm::length(v) - 1;
      if (outside > 5e-9) break;
      if (outside > 0) {
        wedge.require_refused(b0, b1, v, -outside);
        ++found;
      }
      b0 = std::nextafter(b0, 1.0f);
      b1 = std::nextafter(b1, 1.0f);
    }
  }
  MESSAGE("found ", found);
  CHECK(found >= 5);
}
