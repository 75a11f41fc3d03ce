#include "construction.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "tests/support/oracle.hpp"

namespace glint::tools::figures {

char paper_line_name(int i) { return "cab"[i]; }

std::uint8_t detect_verdict(Method m, const Configuration& c) {
  TriangleNormals tris;
  tris.push_back(c.a, c.b, c.c);
  std::uint8_t out = 0;
  detect(m, tris.view(), c.h, std::span(&out, 1));
  return out;
}

Construction construct(const Configuration& in) {
  Construction c;
  c.input = in;
  c.triangle = reference::analyse(in.a, in.b, in.c);
  const reference::Unit h = reference::normalize(in.h);
  if (!c.triangle.valid || !h.ok) throw std::invalid_argument("the normals and h must be finite and non-zero");
  if (c.triangle.degenerate)
    throw std::invalid_argument("the three normals lie on one great circle: glint decides them by the cone rule");
  c.projection = reference::dominant_projection(c.triangle);
  c.paper = reference::paper_lines(c.triangle, c.projection);
  c.safe = reference::safe_lines(c.triangle, c.projection);
  c.safe_in_projection = reference::safe_decidable(c.triangle, c.projection);
  c.points = reference::projected_construction(c.triangle, c.projection);
  const glm::vec2 hp = reference::project(h.n, c.projection.axis);
  c.h = {hp.x, hp.y};
  c.region = projected_region(c.triangle, c.projection.axis);
  for (Method m : all_methods) c.verdict[int(m)] = detect_verdict(m, in);
  c.truly_inside = test::inside_double(in.a, in.b, in.c, in.h);
  return c;
}

Frame zoom_frame(const Construction& c, double left, double top, double width, double height) {
  std::vector<glm::dvec2> points = c.region;
  for (const auto& p : c.points.hull) points.push_back({p.x, p.y});
  points.push_back(c.h);
  return frame_around(points, 0.3, left, top, width, height);
}

void add_text(draw::Drawing& d, double x, double y, const std::string& text, double size, draw::Anchor anchor,
              bool bold, draw::Colour colour) {
  d.add(draw::Text{{x, y}, text, size, colour, anchor, bold});
}

void add_overview(draw::Drawing& d, const Construction& c, const Frame& zoom, double left, double top,
                  double size) {
  const Frame f{left, top, size, size, {0, 0}, 1.1};
  add_panel_border(d, f);
  const draw::Point o = f.map({0, 0});
  d.add(draw::Path{{f.map({-1.08, 0}), f.map({1.08, 0})}, false, draw::stroked(palette::grey, 0.8)});
  d.add(draw::Path{{f.map({0, -1.08}), f.map({0, 1.08})}, false, draw::stroked(palette::grey, 0.8)});
  d.add(draw::Circle{o, f.scale(), draw::stroked(palette::ink, 1.2)});
  d.add(draw::Path{map_all(f, c.region), true, draw::filled_and_stroked(palette::light, 1.0, palette::ink, 1.0)});
  const glm::dvec2 lo = zoom.window_min(), hi = zoom.window_max();
  d.add(draw::Path{map_all(f, {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}}), true, draw::stroked(palette::grey, 1.0, 3.0)});
  d.add(draw::Circle{f.map(c.h), 2.5, draw::filled(palette::h)});
  const std::string axes = plane_axes(c.projection.axis);
  add_text(d, f.map({1.0, 0}).x, o.y + 16, axes.substr(0, 1), 12, draw::Anchor::middle);
  add_text(d, o.x + 8, f.map({0, 1.0}).y + 4, axes.substr(3, 1), 12);
  add_text(d, left + size / 2, top + size + 18, "unit circle", 12, draw::Anchor::middle);
}

void add_region(draw::Drawing& d, const Frame& f, const Construction& c) {
  d.add(draw::Path{map_all(f, c.region), true, draw::filled(palette::light)});
  const auto& t = c.triangle;
  for (const auto& [from, to] : {std::pair{t.a, t.b}, std::pair{t.b, t.c}, std::pair{t.c, t.a}})
    d.add(draw::Path{map_all(f, projected_arc(from, to, c.projection.axis)), false, draw::stroked(palette::ink, 2.2)});
}

void add_lines(draw::Drawing& d, const Frame& f, const reference::BoundingLines& lines, draw::Colour colour,
               double width, double dash, const std::vector<glm::dvec2>& label_clear_of) {
  for (int i = 0; i < 3; ++i) {
    const auto ends = clipped_line(lines.line[i], f);
    if (ends.empty()) continue;
    d.add(draw::Path{map_all(f, ends), false, draw::stroked(colour, width, dash)});
    if (label_clear_of.empty()) continue;
    const auto clearance = [&](glm::dvec2 p) {
      double nearest = 1e300;
      for (const auto& q : label_clear_of) nearest = std::min(nearest, glm::length(p - q));
      return nearest;
    };
    const glm::dvec2 near_first = ends[0] + 0.07 * (ends[1] - ends[0]), near_second = ends[1] + 0.07 * (ends[0] - ends[1]);
    const bool first = clearance(near_first) >= clearance(near_second);
    const draw::Point p = f.map(first ? near_first : near_second), q = f.map(first ? ends[1] : ends[0]);
    const double dx = q.x - p.x, dy = q.y - p.y, l = std::hypot(dx, dy);
    add_text(d, p.x - dy / l * 12, p.y + dx / l * 12 + 5, std::string(1, paper_line_name(i)), 16,
             draw::Anchor::middle, true, colour);
  }
}

void add_point(draw::Drawing& d, const Frame& f, glm::dvec2 p, double radius, draw::Colour colour,
               const std::string& label, glm::dvec2 label_direction) {
  const draw::Point q = f.map(p);
  d.add(draw::Circle{q, radius, draw::filled(colour)});
  if (label.empty()) return;
  const double l = glm::length(label_direction);
  const glm::dvec2 u = l > 0 ? label_direction / l : glm::dvec2(1, 0);
  // Screen y is down: flip the plane direction's y.
  add_text(d, q.x + u.x * 20, q.y - u.y * 20 + 5, label, 13, draw::Anchor::middle, false, colour);
}

void add_verdicts(draw::Drawing& d, const Construction& c, double y) {
  const std::string truth = !c.truly_inside ? "undecidable" : *c.truly_inside ? "inside" : "outside";
  add_text(d, 20, y, "detect() on H (1: may hold the centre); exact oracle: " + truth, 13, draw::Anchor::start, true);
  double x = 20;
  for (Method m : all_methods) {
    add_legend_item(d, x, y + 24, LegendMark::patch, palette::method(m),
                    std::string(to_string(m)) + " " + std::to_string(c.verdict[int(m)]));
    x += 156;
  }
}

void add_legend_item(draw::Drawing& d, double x, double y, LegendMark mark, draw::Colour colour,
                     const std::string& text) {
  switch (mark) {
    case LegendMark::line: d.add(draw::Path{{{x, y - 4}, {x + 22, y - 4}}, false, draw::stroked(colour, 2.2)}); break;
    case LegendMark::dashed_line:
      d.add(draw::Path{{{x, y - 4}, {x + 22, y - 4}}, false, draw::stroked(colour, 1.4, 4)});
      break;
    case LegendMark::dot: d.add(draw::Circle{{x + 11, y - 4}, 4, draw::filled(colour)}); break;
    case LegendMark::patch: d.add(draw::Path{{{x, y - 11}, {x + 16, y - 11}, {x + 16, y + 1}, {x, y + 1}}, true,
                                             draw::filled(colour, 0.85)});
      break;
  }
  add_text(d, x + (mark == LegendMark::patch ? 22 : 28), y, text, 13);
}

}  // namespace glint::tools::figures
