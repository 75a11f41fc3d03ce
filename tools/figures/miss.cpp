// Figure `miss`: where the paper's literal construction loses a highlight.
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "construction.hpp"
#include "tests/support/oracle.hpp"

namespace glint::tools::figures {
namespace {

struct Random {
  std::uint64_t state;
  double next() {  // SplitMix64, top 53 bits: the same on every platform
    std::uint64_t x = (state += 0x9e3779b97f4a7c15ull);
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return double((x ^ (x >> 31)) >> 11) * 0x1p-53;
  }
  double between(double lo, double hi) { return lo + (hi - lo) * next(); }
};

double between_degrees(Random& r, double lo, double hi) { return r.between(lo, hi) * std::numbers::pi / 180.0; }

glm::dvec3 direction(double polar, double azimuth) {
  return {std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth), std::cos(polar)};
}

// The point at angular distance `angle` from unit c, towards azimuth phi.
glm::dvec3 around(const glm::dvec3& c, double angle, double phi) {
  const glm::dvec3 helper = std::fabs(c.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 e1 = glm::normalize(glm::cross(c, helper)), e2 = glm::cross(c, e1);
  return std::cos(angle) * c + std::sin(angle) * (std::cos(phi) * e1 + std::sin(phi) * e2);
}

// How far h' lies beyond the paper line that rejects it (0 when none does).
double rejection_depth(const Construction& c) {
  double depth = 0;
  for (int i = 0; i < 3; ++i) {
    const float v = reference::side_value(glm::vec2(c.h), c.paper.line[i]);
    if (!reference::on_kept_side(v, c.paper.keep_positive[i])) depth = std::max(depth, double(std::fabs(v)));
  }
  return depth;
}

}  // namespace

Configuration find_miss(std::uint64_t seed) {
  constexpr int kCandidates = 64, kSamples = 400;
  Random rng{seed};
  Configuration best{};
  int best_misses = 0;
  double best_depth = 0;
  for (int candidate = 0; candidate < kCandidates; ++candidate) {
    // Large triangles well away from the projection axis, where docs/method.md §4
    // says the arcs dent into the region.
    const glm::dvec3 centre = direction(between_degrees(rng, 30, 50), rng.between(0, 2 * std::numbers::pi));
    const double radius = between_degrees(rng, 15, 30), turn = rng.between(0, 2 * std::numbers::pi);
    Configuration tri{};
    tri.a = glm::vec3(around(centre, radius, turn));
    tri.b = glm::vec3(around(centre, radius * rng.between(0.7, 1.0), turn + rng.between(1.6, 2.6)));
    tri.c = glm::vec3(around(centre, radius * rng.between(0.7, 1.0), turn + rng.between(3.7, 4.7)));
    // h spread over the spherical triangle; the public detect() decides them all at once.
    TriangleNormals tris;
    std::vector<float> hx, hy, hz;
    for (int s = 0; s < kSamples; ++s) {
      const double u = rng.next(), v = rng.next();
      const double su = std::sqrt(u);
      const glm::dvec3 h = (1 - su) * glm::dvec3(tri.a) + su * (1 - v) * glm::dvec3(tri.b) + su * v * glm::dvec3(tri.c);
      const glm::vec3 hf(glm::normalize(h));
      tris.push_back(tri.a, tri.b, tri.c);
      hx.push_back(hf.x), hy.push_back(hf.y), hz.push_back(hf.z);
    }
    std::vector<std::uint8_t> paper(kSamples), safe(kSamples);
    const VectorsView hs{hx.data(), hy.data(), hz.data(), std::size_t(kSamples)};
    detect(Method::paper, tris.view(), hs, paper);
    detect(Method::safe, tris.view(), hs, safe);
    int misses = 0;
    Configuration deepest = tri;
    double depth = -1;
    for (int s = 0; s < kSamples; ++s) {
      const glm::vec3 h(hx[s], hy[s], hz[s]);
      if (paper[s] != 0 || safe[s] != 1 || !test::inside_double(tri.a, tri.b, tri.c, h).value_or(false)) continue;
      ++misses;
      Configuration with_h = tri;
      with_h.h = h;
      const double dh = rejection_depth(construct(with_h));
      if (dh > depth) depth = dh, deepest = with_h;
    }
    if (misses > best_misses || (misses == best_misses && misses > 0 && depth > best_depth))
      best = deepest, best_misses = misses, best_depth = depth;
  }
  if (best_misses == 0) throw std::logic_error("no triangle among the candidates makes paper miss");
  return best;
}

draw::Drawing miss_figure(const Configuration& input) {
  const Construction c = construct(input);
  // The figure says "missed": hold it to that.
  if (c.verdict[int(Method::paper)] != 0 || c.verdict[int(Method::safe)] != 1 || !c.truly_inside.value_or(false))
    throw std::invalid_argument("this h is not a miss (want paper 0, safe 1, truly inside; got paper " +
                                std::to_string(c.verdict[int(Method::paper)]) + ", safe " +
                                std::to_string(c.verdict[int(Method::safe)]) + ", " +
                                (c.truly_inside.value_or(false) ? "inside" : "not inside") + ")");
  draw::Drawing d;
  d.width = 800, d.height = 680;
  add_text(d, 20, 28, "Where the paper's construction misses a highlight", 16, draw::Anchor::start, true);
  add_text(d, 20, 50, "each paper line touches its arc at M: an inward arc is cut", 13);

  const Frame zoom = zoom_frame(c, 300, 64, 480, 420);
  add_overview(d, c, zoom, 20, 64, 260);
  add_panel_border(d, zoom);
  add_region(d, zoom, c);
  // The missed sliver: the part of the true region that a paper line rejects.
  double region_area = 0, missed_area = 0;
  const auto area = [](const std::vector<glm::dvec2>& p) {
    double a = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const glm::dvec2 u = p[i], v = p[(i + 1) % p.size()];
      a += u.x * v.y - v.x * u.y;
    }
    return std::fabs(a) / 2;
  };
  region_area = area(c.region);
  for (int i = 0; i < 3; ++i) {
    const auto sliver = rejected_part(c.region, c.paper.line[i], c.paper.keep_positive[i]);
    if (sliver.size() < 3) continue;
    missed_area += area(sliver);
    d.add(draw::Path{map_all(zoom, sliver), true, draw::filled(palette::miss, 0.55)});
  }
  add_lines(d, zoom, c.safe, palette::safe, 1.6, 0, {});
  add_lines(d, zoom, c.paper, palette::paper, 2.0, 0,
            {glm::dvec2(c.points.corner[0]), glm::dvec2(c.points.corner[1]), glm::dvec2(c.points.corner[2])});
  const auto& q = c.points;
  const glm::dvec2 middle = (glm::dvec2(q.corner[0]) + glm::dvec2(q.corner[1]) + glm::dvec2(q.corner[2])) / 3.0;
  static const char* kCorner[3] = {"N'a", "N'b", "N'c"};
  static const char* kBisector[3] = {"M_ab", "M_bc", "M_ca"};
  for (int i = 0; i < 3; ++i) {
    add_point(d, zoom, q.corner[i], 4, palette::ink, kCorner[i], glm::dvec2(q.corner[i]) - middle);
    add_point(d, zoom, q.bisector[i], 3.5, palette::ink, kBisector[i], glm::dvec2(q.bisector[i]) - middle);
  }
  add_point(d, zoom, c.h, 5, palette::h, "H'", {-1, -0.3});  // towards the outside of the sliver

  double y = 514;
  add_legend_item(d, 20, y, LegendMark::line, palette::ink, "projected arc");
  add_legend_item(d, 215, y, LegendMark::line, palette::paper, "paper's lines");
  add_legend_item(d, 410, y, LegendMark::line, palette::safe, "safe's lines");
  add_legend_item(d, 605, y, LegendMark::patch, palette::miss, "missed");
  y += 30;
  add_text(d, 20, y,
           "shaded: " + fixed(100.0 * missed_area / region_area, 2) + "% of the projected region, rejected by paper",
           13);
  y += 20;
  add_text(d, 20, y, "Na = " + vector_text(input.a), 13);
  add_text(d, 410, y, "Nb = " + vector_text(input.b), 13);
  y += 20;
  add_text(d, 20, y, "Nc = " + vector_text(input.c), 13);
  add_text(d, 410, y, "H = " + vector_text(input.h), 13);
  add_verdicts(d, c, y + 34);
  return d;
}

}  // namespace glint::tools::figures
