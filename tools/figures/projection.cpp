// Figure `projection`: the paper's Fig. 2 as glint computes it.
#include <glm/geometric.hpp>

#include "construction.hpp"

namespace glint::tools::figures {

Configuration projection_example() {
  // A 20-30 degree triangle whose dominant axis is z, so the plane is the
  // paper's own XOY, with H inside it near corner Nb.
  return {{0.30f, 0.10f, 0.95f}, {0.85f, 0.25f, 0.50f}, {0.35f, 0.80f, 0.50f}, {0.62f, 0.30f, 0.72f}};
}

draw::Drawing projection_figure(const Configuration& input) {
  const Construction c = construct(input);
  draw::Drawing d;
  d.width = 800, d.height = 760;
  add_text(d, 20, 28, "The projected spherical triangle (the paper's Fig. 2)", 16, draw::Anchor::start, true);
  add_text(d, 20, 50,
           "projected on the " + plane_axes(c.projection.axis) + " plane: the dominant axis of Na+Nb+Nc is " +
               std::string(1, "xyz"[c.projection.axis]),
           13);

  const Frame zoom = zoom_frame(c, 300, 64, 480, 400);
  add_overview(d, c, zoom, 20, 64, 260);
  add_panel_border(d, zoom);
  add_region(d, zoom, c);
  const auto& q = c.points;
  const glm::dvec2 corner[3] = {{q.corner[0].x, q.corner[0].y}, {q.corner[1].x, q.corner[1].y},
                                {q.corner[2].x, q.corner[2].y}};
  const glm::dvec2 middle = (corner[0] + corner[1] + corner[2]) / 3.0;
  for (int i = 0; i < 3; ++i)  // chords a'b', b'c', c'a'
    d.add(draw::Path{map_all(zoom, {corner[i], corner[(i + 1) % 3]}), false, draw::stroked(palette::grey, 1.2, 5)});
  add_lines(d, zoom, c.safe, palette::safe, 1.6, 0, {});
  add_lines(d, zoom, c.paper, palette::paper, 2.0, 0,
            {glm::dvec2(c.points.corner[0]), glm::dvec2(c.points.corner[1]), glm::dvec2(c.points.corner[2])});
  for (int j = 3; j < 9; ++j)
    d.add(draw::Circle{zoom.map({q.hull[j].x, q.hull[j].y}), 3.5, draw::stroked(palette::safe, 1.5)});
  static const char* kCorner[3] = {"N'a", "N'b", "N'c"};
  static const char* kBisector[3] = {"M_ab", "M_bc", "M_ca"};
  for (int i = 0; i < 3; ++i) {
    add_point(d, zoom, corner[i], 4, palette::ink, kCorner[i], corner[i] - middle);
    const glm::dvec2 m{q.bisector[i].x, q.bisector[i].y};
    add_point(d, zoom, m, 4, palette::ink, kBisector[i], m - middle);
  }
  add_point(d, zoom, c.h, 5, palette::h, "H'", {1, 1});

  double y = 494;
  add_legend_item(d, 20, y, LegendMark::line, palette::ink, "projected arc");
  add_legend_item(d, 215, y, LegendMark::dashed_line, palette::grey, "chords");
  add_legend_item(d, 410, y, LegendMark::line, palette::paper, "paper's lines");
  add_legend_item(d, 605, y, LegendMark::line, palette::safe, "safe's lines");
  y += 22;
  add_legend_item(d, 20, y, LegendMark::dot, palette::ink, "corners, M");
  d.add(draw::Circle{{226, y - 4}, 3.5, draw::stroked(palette::safe, 1.5)});
  add_text(d, 243, y, "safe's extra points", 13);
  add_legend_item(d, 605, y, LegendMark::dot, palette::h, "H'");

  y += 32;
  add_text(d, 20, y, "Na = " + vector_text(input.a), 13);
  add_text(d, 410, y, "Nb = " + vector_text(input.b), 13);
  y += 20;
  add_text(d, 20, y, "Nc = " + vector_text(input.c), 13);
  add_text(d, 410, y, "H = " + vector_text(input.h), 13);

  // The lines as glint stores them: k from formula (1), b through M (paper, formula (2)) or pushed out (safe).
  y += 32;
  const double column[4] = {20, 170, 380, 590};
  add_text(d, column[0], y, "line", 13, draw::Anchor::start, true);
  static const char* kParallel[3] = {"c || N'aN'b", "a || N'bN'c", "b || N'cN'a"};
  static const int kOrder[3] = {1, 2, 0};  // the paper's a, b, c
  for (int col = 0; col < 3; ++col) add_text(d, column[col + 1], y, kParallel[kOrder[col]], 13, draw::Anchor::start, true);
  const struct {
    const char* name;
    std::string (*value)(const Construction&, int);
  } rows[] = {
      {"form", [](const Construction& k, int i) { return line_form(k.paper.line[i]); }},
      {"k", [](const Construction& k, int i) { return fixed(k.paper.line[i].k, 5); }},
      {"paper's b", [](const Construction& k, int i) { return fixed(k.paper.line[i].b, 5); }},
      {"safe's b", [](const Construction& k, int i) { return fixed(k.safe.line[i].b, 5); }},
  };
  for (const auto& row : rows) {
    y += 20;
    add_text(d, column[0], y, row.name, 13);
    for (int col = 0; col < 3; ++col) add_text(d, column[col + 1], y, row.value(c, kOrder[col]), 13);
  }
  if (!c.safe_in_projection) {
    y += 20;
    add_text(d, column[0], y, "(a corner is near the plane: safe gives this triangle the exact test)", 13);
  }
  add_verdicts(d, c, y + 34);
  return d;
}

}  // namespace glint::tools::figures
