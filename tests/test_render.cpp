// The render demo's parts (tools/render_frame.hpp), checked against
// independent double-precision computations: Embree's visibility against a
// brute-force ray-triangle test, and every specular term the glint image
// skips against its light's share of the error budget (docs/render.md §3).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "support/obj_mesh.hpp"
#include "tools/default_scene.hpp"
#include "tools/lighting.hpp"
#include "tools/render_frame.hpp"
#include "tools/scene_defaults.hpp"
#include "tools/visibility.hpp"

using namespace glint::tools;

namespace {

Mesh bunny() {
  const auto obj = glint::test::load_obj(GLINT_TEST_DATA "/bunny.obj");
  return Mesh{obj.positions, obj.normals, obj.indices};
}

struct Bounds {
  glm::vec3 lo{INFINITY}, hi{-INFINITY}, centre;
  float radius = 0;
  explicit Bounds(const Mesh& m) {
    for (const auto& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    centre = (lo + hi) * 0.5f;
    for (const auto& p : m.positions) radius = std::max(radius, glm::length(p - centre));
  }
};

// Möller-Trumbore in double, both sides: t > 0 and the barycentrics of
// corners 1 and 2, or nothing. `slack` admits barycentrics down to -slack.
std::optional<glm::dvec3> intersect(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a, const glm::dvec3& b,
                                    const glm::dvec3& c, double slack) {
  const glm::dvec3 e1 = b - a, e2 = c - a, q = glm::cross(d, e2);
  const double det = glm::dot(e1, q);
  if (std::fabs(det) < 1e-300) return std::nullopt;
  const glm::dvec3 s = o - a;
  const double u = glm::dot(s, q) / det;
  const glm::dvec3 r = glm::cross(s, e1);
  const double v = glm::dot(d, r) / det, t = glm::dot(e2, r) / det;
  if (u < -slack || v < -slack || u + v > 1 + slack || !(t > 0)) return std::nullopt;
  return glm::dvec3(t, u, v);
}

struct BruteForce {
  std::uint32_t nearest = kNoTriangle;
  double t = INFINITY, second_t = INFINITY, u = 0, v = 0;
  bool near_miss = false;  // missed, but hit with barycentrics within -slack
};
BruteForce trace_brute_force(const Mesh& m, const glm::dvec3& o, const glm::dvec3& d, double slack) {
  BruteForce r;
  for (std::size_t t = 0; t < m.indices.size() / 3; ++t) {
    const glm::dvec3 a(m.positions[m.indices[3 * t]]), b(m.positions[m.indices[3 * t + 1]]),
        c(m.positions[m.indices[3 * t + 2]]);
    if (const auto hit = intersect(o, d, a, b, c, slack)) {
      const bool inside = intersect(o, d, a, b, c, 0.0).has_value();
      if (!inside) {
        r.near_miss = true;
        r.second_t = std::min(r.second_t, hit->x);  // an edge near the ray: a hit there is not clear
        continue;
      }
      if (hit->x < r.t) {
        r.second_t = std::min(r.second_t, r.t);
        r.nearest = std::uint32_t(t), r.t = hit->x, r.u = hit->y, r.v = hit->z;
      } else {
        r.second_t = std::min(r.second_t, hit->x);
      }
    }
  }
  return r;
}

}  // namespace

TEST_CASE("Embree's primary rays find the triangle a double-precision brute-force test finds") {
  const Mesh meshes[] = {bunny(), bumpy_sphere(3)};
  for (const Mesh& mesh : meshes) {
    const Bounds b(mesh);
    // A size that is no multiple of the tile or packet: edge packets are partial.
    const int width = 203, height = 117;
    const Camera camera = framing_camera(b.lo, b.hi, b.centre, default_view_direction(), width, height);
    const RayScene scene(mesh);
    VisibilityBuffer vb;
    scene.trace(camera, width, height, vb);
    REQUIRE(vb.triangle.size() == std::size_t(width) * height);
    const RayDirections rays(camera, width, height);

    // Pixels anywhere, and pixels within the screen bounds of the mesh's box.
    float x_lo = INFINITY, y_lo = INFINITY, x_hi = -INFINITY, y_hi = -INFINITY;
    for (const auto& p : mesh.positions) {
      float px = 0, py = 0;
      REQUIRE(rays.pixel_of(p, px, py));
      x_lo = std::min(x_lo, px), x_hi = std::max(x_hi, px), y_lo = std::min(y_lo, py), y_hi = std::max(y_hi, py);
    }
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> over_x(x_lo, x_hi), over_y(y_lo, y_hi);
    int clear_hits = 0, clear_misses = 0;
    std::vector<std::pair<int, int>> pixels;
    for (int k = 0; k < 100; ++k) pixels.emplace_back(int(rng() % width), int(rng() % height));
    for (int k = 0; k < 300; ++k) pixels.emplace_back(std::clamp(int(over_x(rng)), 0, width - 1), std::clamp(int(over_y(rng)), 0, height - 1));
    for (int k = 0; k < width; k += 7) pixels.emplace_back(k, height - 1);  // the last, partial row
    for (int k = 0; k < height; k += 5) pixels.emplace_back(width - 1, k);  // the last, partial column
    for (const auto& [x, y] : pixels) {
      const glm::dvec3 o(camera.eye), d(rays.at(x, y));
      const BruteForce ref = trace_brute_force(mesh, o, d, 1e-4);
      const std::size_t i = std::size_t(y) * width + x;
      CAPTURE(x);
      CAPTURE(y);
      if (ref.nearest == kNoTriangle) {
        if (ref.near_miss) continue;  // a silhouette edge within 1e-4 of the ray
        ++clear_misses;
        CHECK(vb.triangle[i] == kNoTriangle);
        continue;
      }
      const double min_bary = std::min({ref.u, ref.v, 1 - ref.u - ref.v});
      if (min_bary < 1e-4 || (ref.second_t - ref.t) < 1e-4 * ref.t) continue;  // an edge or another surface near
      ++clear_hits;
      CHECK(vb.triangle[i] == ref.nearest);
      CHECK(std::fabs(vb.b1[i] - ref.u) < 1e-3);
      CHECK(std::fabs(vb.b2[i] - ref.v) < 1e-3);
      // The pixel that sees the hit point is this one (RayDirections inverts).
      float px = 0, py = 0;
      REQUIRE(rays.pixel_of(glm::vec3(o + ref.t * d), px, py));
      CHECK(std::fabs(px - (x + 0.5f)) < 1e-2f);
      CHECK(std::fabs(py - (y + 0.5f)) < 1e-2f);
    }
    MESSAGE((mesh.indices.size() / 3) << " triangles: " << clear_hits << " clear hits, " << clear_misses << " clear misses");
    CHECK(clear_hits >= 150);
    CHECK(clear_misses >= 40);
  }
}

TEST_CASE("the image is upright and the framing camera keeps the mesh inside the frame") {
  const Mesh mesh = bunny();
  const Bounds b(mesh);
  const int width = 160, height = 90;
  const Camera camera = framing_camera(b.lo, b.hi, b.centre, default_view_direction(), width, height);
  const RayDirections rays(camera, width, height);
  float top = INFINITY, bottom = -INFINITY, x_lo = INFINITY, x_hi = -INFINITY;
  for (const auto& p : mesh.positions) {
    float px = 0, py = 0;
    REQUIRE(rays.pixel_of(p, px, py));
    if (p.y == b.hi.y) top = py;
    if (p.y == b.lo.y) bottom = py;
    x_lo = std::min(x_lo, px), x_hi = std::max(x_hi, px);
  }
  CHECK(top < bottom);  // the highest vertex is drawn above the lowest
  CHECK(x_lo >= 0.0f);
  CHECK(x_hi <= float(width));
}

namespace {

// The distance from p to triangle abc, in double (Ericson, Real-Time
// Collision Detection, 5.1.5: the closest point by Voronoi region).
double point_triangle_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return glm::length(p - a);
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return glm::length(p - b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return glm::length(p - (a + d1 / (d1 - d3) * ab));
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return glm::length(p - c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return glm::length(p - (a + d2 / (d2 - d6) * ac));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return glm::length(p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b)));
  const double denom = 1 / (va + vb + vc);
  return glm::length(p - (a + ab * (vb * denom) + ac * (vc * denom)));
}

double nearest_distance(const Mesh& m, const glm::dvec3& p) {
  double d = INFINITY;
  for (std::size_t t = 0; t < m.indices.size() / 3; ++t)
    d = std::min(d, point_triangle_distance(p, glm::dvec3(m.positions[m.indices[3 * t]]),
                                            glm::dvec3(m.positions[m.indices[3 * t + 1]]),
                                            glm::dvec3(m.positions[m.indices[3 * t + 2]])));
  return d;
}

// A light `height` radii above vertex v along its normal: close to the surface.
PointLight light_above(const Mesh& m, std::size_t v, float height, float radius, glm::vec3 colour, float intensity) {
  return {m.positions[v] + glm::normalize(m.normals[v]) * (height * radius), colour, intensity};
}

// The vertex of `m` that faces the eye most directly, among every `step`-th.
std::size_t facing_vertex(const Mesh& m, const glm::vec3& eye, std::size_t skip) {
  std::size_t best = 0;
  double score = -2;
  for (std::size_t v = skip; v < m.positions.size(); v += 97) {
    const double s = glm::dot(glm::normalize(m.normals[v]), glm::normalize(eye - m.positions[v]));
    if (s > score) score = s, best = v;
  }
  return best;
}

struct Tally {
  double worst_ratio = 0;  // largest skipped term / its light's share
  double worst_sum = 0;    // largest sum of skipped terms at a pixel
  long skipped = 0, evaluated = 0;
};

// Every (covered pixel, light) pair whose bit is 0: the term the reference
// adds there, computed independently in double, against the light's share.
void check_skipped_terms(const Mesh& mesh, const Lighting& lighting, const RenderFrame& frame, const glm::vec3& eye,
                         Tally& tally) {
  const VisibilityBuffer& vb = frame.visibility_buffer();
  const std::size_t n = lighting.lights.size();
  const double share = 0.95 / 255.0 / double(n);  // docs/render.md §3, written out: the test's own budget
  for (std::size_t i = 0; i < vb.triangle.size(); ++i) {
    const std::uint32_t t = vb.triangle[i];
    if (t == kNoTriangle) continue;
    const std::uint32_t* v = mesh.indices.data() + 3 * std::size_t(t);
    const double b1 = vb.b1[i], b2 = vb.b2[i], b0 = 1 - b1 - b2;
    const auto blend = [&](const std::vector<glm::vec3>& a) {
      return b0 * glm::dvec3(a[v[0]]) + b1 * glm::dvec3(a[v[1]]) + b2 * glm::dvec3(a[v[2]]);
    };
    const glm::dvec3 p = blend(mesh.positions), normal = glm::normalize(blend(mesh.normals));
    const glm::dvec3 to_eye = glm::normalize(glm::dvec3(eye) - p);
    const std::uint64_t bits = frame.masks()[t];
    const double s = frame.triangle_shininess()[t];  // the exponent the frame shades triangle t with
    double sum = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (bits >> j & 1) {
        ++tally.evaluated;
        continue;
      }
      ++tally.skipped;
      const PointLight& l = lighting.lights[j];
      const glm::dvec3 to_light = glm::dvec3(l.position) - p;
      const double d = glm::length(to_light) / double(lighting.falloff);
      const glm::dvec3 h = glm::normalize(to_light / glm::length(to_light) + to_eye);
      const double brightest = std::max({l.colour.r, l.colour.g, l.colour.b});
      const double term = double(lighting.material.specular) * double(l.intensity) * brightest / (1 + d * d) *
                          std::pow(std::max(0.0, glm::dot(normal, h)), s);
      CHECK(term <= share);
      tally.worst_ratio = std::max(tally.worst_ratio, term / share);
      sum += term;
    }
    CHECK(sum <= 0.95 / 255.0);
    tally.worst_sum = std::max(tally.worst_sum, sum);
  }
}

}  // namespace

TEST_CASE("skipped specular terms stay within each light's share, the images within 1/255 (1 to 64 lights, near and far)") {
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const Mesh meshes[] = {bunny(), bumpy_sphere(4)};
  Tally all;
  for (const Mesh& mesh : meshes) {
    const Bounds b(mesh);
    const int width = 160, height = 120;
    const Camera camera = framing_camera(b.lo, b.hi, b.centre, default_view_direction(), width, height);
    struct Case {
      std::string name;
      Lighting lighting;
    };
    std::vector<Case> cases = {
        {"1 light, far", single_light(b.centre + default_light_offset() * (3.0f * b.radius), b.centre, b.radius)},
        {"1 light, close", single_light(light_above(mesh, facing_vertex(mesh, camera.eye, 0), 0.02f, b.radius, {}, 1).position,
                                        b.centre, b.radius)},
        {"3 lights, one close", default_lighting(3, b.centre, b.radius)},
        {"64 lights", default_lighting(64, b.centre, b.radius)},
        {"8 lights, all close", default_lighting(8, b.centre, b.radius)},
    };
    cases[2].lighting.lights[1] = light_above(mesh, facing_vertex(mesh, camera.eye, 5), 0.05f, b.radius, {1, 0.5f, 0.3f}, 0.5f);
    for (std::size_t j = 0; j < 8; ++j)
      cases[4].lighting.lights[j] = light_above(mesh, facing_vertex(mesh, camera.eye, 11 * j), 0.01f + 0.03f * j,
                                                b.radius, {1, 1, 1}, 0.4f);
    for (float shininess : {128.0f, 20.0f, 1000.0f}) {
      for (Case& c : cases) {
        CAPTURE(mesh.indices.size() / 3);
        CAPTURE(c.name);
        CAPTURE(shininess);
        c.lighting.material.shininess = shininess;
        RenderFrame frame(in_locality_order(mesh), c.lighting, camera, width, height);
        frame.visibility();
        frame.classification();
        Image reference, culled;
        frame.reference_shading(reference);
        frame.glint_shading(culled);
        CHECK(max_channel_difference(reference, culled) <= 1);
        // The cutoffs: equal shares of the budget; the nearest distance a
        // lower bound of the true one.
        for (std::size_t j = 0; j < c.lighting.lights.size(); ++j) {
          const LightBudget& cut = frame.budgets()[j];
          CHECK(cut.share == doctest::Approx(0.95 / 255.0 / double(c.lighting.lights.size())).epsilon(1e-12));
          const double exact = nearest_distance(mesh, glm::dvec3(c.lighting.lights[j].position));
          CHECK(cut.nearest_distance <= exact);
          CHECK(cut.nearest_distance >= exact * (1 - 1e-9));
        }
        Tally tally;
        check_skipped_terms(frame.mesh(), c.lighting, frame, camera.eye, tally);
        MESSAGE((mesh.indices.size() / 3) << " triangles, " << c.name << ", shininess " << shininess << ": skipped "
                                        << tally.skipped << " of " << tally.skipped + tally.evaluated
                                        << " (pixel, light) pairs, largest skipped term " << tally.worst_ratio
                                        << " of its share, largest sum " << tally.worst_sum * 255 << "/255");
        all.worst_ratio = std::max(all.worst_ratio, tally.worst_ratio);
        all.skipped += tally.skipped, all.evaluated += tally.evaluated;
      }
    }
  }
  // Not vacuous: most pairs are skipped, and some skipped term comes near its share.
  CHECK(all.skipped > all.evaluated);
  CHECK(all.worst_ratio > 0.05);
}

TEST_CASE("per-material exponents: each triangle shaded and classified with its own, the bound held for the sum") {
  // Three exponents over regions of the mesh (a rough left, a glossy right,
  // a mid top), as a scene's materials: triangles sorted by exponent, one
  // glint::Mesh per exponent, every light's cutoff per exponent.
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const Mesh meshes[] = {bunny(), bumpy_sphere(4)};
  for (const Mesh& mesh : meshes) {
    const Bounds b(mesh);
    const int width = 160, height = 120;
    const Camera camera = framing_camera(b.lo, b.hi, b.centre, default_view_direction(), width, height);
    const std::size_t n = mesh.indices.size() / 3;
    std::vector<float> exponent(n);
    for (std::size_t t = 0; t < n; ++t) {
      const glm::vec3 c = (mesh.positions[mesh.indices[3 * t]] + mesh.positions[mesh.indices[3 * t + 1]] +
                           mesh.positions[mesh.indices[3 * t + 2]]) / 3.0f;
      exponent[t] = c.y > b.centre.y + 0.3f * b.radius ? 128.0f : c.x < b.centre.x ? 20.0f : 1000.0f;
    }
    const LocalityOrder ordered = locality_order(mesh, exponent);
    // The order is a permutation that keeps each triangle's corners; the exponents come out sorted.
    std::vector<std::uint32_t> seen(ordered.source_triangle);
    std::sort(seen.begin(), seen.end());
    for (std::size_t t = 0; t < n; ++t) REQUIRE(seen[t] == t);
    std::vector<float> sorted(n);
    for (std::size_t t = 0; t < n; ++t) {
      const std::uint32_t src = ordered.source_triangle[t];
      sorted[t] = exponent[src];
      for (int k = 0; k < 3; ++k)
        REQUIRE(ordered.mesh.positions[ordered.mesh.indices[3 * t + k]] == mesh.positions[mesh.indices[3 * src + k]]);
    }
    REQUIRE(std::is_sorted(sorted.begin(), sorted.end()));
    Lighting lightings[] = {default_lighting(8, b.centre, b.radius), default_lighting(64, b.centre, b.radius),
                            single_light(light_above(mesh, facing_vertex(mesh, camera.eye, 3), 0.02f, b.radius, {}, 1).position,
                                         b.centre, b.radius)};
    for (std::size_t j = 0; j < 8; j += 2)  // some lights close to the surface
      lightings[0].lights[j] =
          light_above(mesh, facing_vertex(mesh, camera.eye, 7 * j), 0.02f + 0.02f * j, b.radius, {1, 1, 1}, 0.4f);
    for (const Lighting& lighting : lightings) {
      CAPTURE(n);
      CAPTURE(lighting.lights.size());
      RenderFrame frame(ordered.mesh, lighting, camera, width, height, sorted);
      REQUIRE(frame.groups().size() == 3);
      for (const ShininessGroup& g : frame.groups()) {
        CHECK(g.classifier.size() == g.count);
        for (std::uint32_t t = g.first; t < g.first + g.count; ++t) REQUIRE(frame.triangle_shininess()[t] == g.shininess);
      }
      frame.visibility();
      frame.classification();
      Image reference, culled;
      std::vector<std::uint8_t> evaluated_reference(std::size_t(width) * height), evaluated_glint(evaluated_reference.size());
      frame.reference_shading(reference, evaluated_reference.data());
      frame.glint_shading(culled, evaluated_glint.data());
      CHECK(max_channel_difference(reference, culled) <= 1);
      // Every skipped term, in double with its triangle's exponent, within its light's share.
      Tally tally;
      check_skipped_terms(frame.mesh(), lighting, frame, camera.eye, tally);
      CHECK(tally.skipped > 0);
      // Teeth: the glossy triangles' spots are narrower, so more of their terms are skipped.
      std::array<double, 3> reference_terms{}, glint_terms{};
      for (std::size_t i = 0; i < evaluated_reference.size(); ++i) {
        const std::uint32_t t = frame.visibility_buffer().triangle[i];
        if (t == kNoTriangle) continue;
        reference_terms[frame.group_of(t)] += evaluated_reference[i], glint_terms[frame.group_of(t)] += evaluated_glint[i];
      }
      // groups() are in exponent order: 20, 128, 1000.
      CHECK(frame.groups()[0].shininess == 20.0f);
      CHECK(frame.groups()[2].shininess == 1000.0f);
      REQUIRE(reference_terms[0] > 0);
      REQUIRE(reference_terms[2] > 0);
      CHECK(glint_terms[2] / reference_terms[2] < glint_terms[0] / reference_terms[0]);
      for (std::size_t j = 0; j < lighting.lights.size(); ++j)
        if (!frame.groups()[0].cutoffs[j].always_evaluated)
          CHECK(glint::spot_radius(frame.groups()[2].cutoffs[j].spot) < glint::spot_radius(frame.groups()[0].cutoffs[j].spot));
    }
  }
  // Bad exponents are refused.
  const Mesh m = bumpy_sphere(2);
  const Bounds b(m);
  const Lighting l = default_lighting(2, b.centre, b.radius);
  const Camera camera = framing_camera(b.lo, b.hi, b.centre, default_view_direction(), 32, 32);
  std::vector<float> bad(m.indices.size() / 3, 30.0f);
  CHECK_THROWS_AS(RenderFrame(m, l, camera, 32, 32, std::vector<float>(3, 30.0f)), std::invalid_argument);
  bad[5] = NAN;
  CHECK_THROWS_AS(RenderFrame(m, l, camera, 32, 32, bad), std::invalid_argument);
  bad[5] = 0.0f;
  CHECK_THROWS_AS(RenderFrame(m, l, camera, 32, 32, bad), std::invalid_argument);
  bad[5] = NAN;
  CHECK_THROWS_AS(locality_order(m, bad), std::invalid_argument);
}

TEST_CASE("cutoffs: a light or eye touching the mesh is always evaluated; a dimmer light skips more") {
  const Mesh mesh = bumpy_sphere(3);
  const Bounds b(mesh);
  const RayScene scene(mesh);
  const glm::vec3 eye = b.centre + glm::vec3(0, 0, 3 * b.radius);
  Lighting l = default_lighting(3, b.centre, b.radius);
  l.lights[0].position = mesh.positions[0];       // on the surface
  l.lights[2].intensity = l.lights[1].intensity / 10;  // as light 1, ten times dimmer
  l.lights[2].position = l.lights[1].position;
  const auto cut = choose_cutoffs(l, scene, eye);
  CHECK(cut[0].always_evaluated);
  CHECK_FALSE(cut[1].always_evaluated);
  CHECK(cut[2].spot.cutoff > cut[1].spot.cutoff);
  CHECK(glint::spot_radius(cut[2].spot) < glint::spot_radius(cut[1].spot));
  // The eye on the mesh: nothing can be skipped.
  const auto touching = choose_cutoffs(l, scene, mesh.positions[0]);
  for (const auto& c : touching) CHECK(c.always_evaluated);
}

TEST_CASE("in_locality_order keeps every triangle, reorders them, and leaves a mesh with a non-finite vertex alone") {
  const Mesh mesh = bumpy_sphere(3);
  const Mesh ordered = in_locality_order(mesh);
  const auto corners = [](const Mesh& m) {
    std::vector<std::array<float, 9>> out;
    for (std::size_t t = 0; t < m.indices.size() / 3; ++t) {
      std::array<float, 9> c{};
      for (int k = 0; k < 3; ++k)
        for (int a = 0; a < 3; ++a) c[3 * k + a] = m.positions[m.indices[3 * t + k]][a];
      out.push_back(c);
    }
    return out;
  };
  auto before = corners(mesh), after = corners(ordered);
  CHECK(before != after);  // reordered
  std::sort(before.begin(), before.end()), std::sort(after.begin(), after.end());
  CHECK(before == after);  // the same triangles, corners in the same order
  for (std::size_t v = 0; v < ordered.indices.size(); ++v) {
    // Each corner keeps its normal.
    const auto it = std::find(mesh.positions.begin(), mesh.positions.end(), ordered.positions[ordered.indices[v]]);
    REQUIRE(it != mesh.positions.end());
    CHECK(mesh.normals[std::size_t(it - mesh.positions.begin())] == ordered.normals[ordered.indices[v]]);
  }
  Mesh hostile = mesh;
  hostile.positions[5].x = NAN;
  CHECK(in_locality_order(hostile).indices == hostile.indices);
}
