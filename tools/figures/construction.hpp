// What the reference computes for one triangle and h, gathered once, and the
// drawing pieces the projection and miss figures share (the overview disk,
// the region, lines, points, the verdict row, legend entries).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "figures.hpp"
#include "plane.hpp"

namespace glint::tools::figures {

struct Construction {
  Configuration input;
  reference::SphericalTriangle triangle;
  reference::Projection projection;       // the dominant axis's plane (paper and safe)
  reference::BoundingLines paper, safe;   // index 0: line c (|| a'b'), 1: line a (|| b'c'), 2: line b (|| c'a')
  bool safe_in_projection;                // false: safe gives this triangle the exact test
  reference::ProjectedConstruction points;
  glm::dvec2 h;                           // H', the projection of normalize(h)
  std::vector<glm::dvec2> region;         // the projected spherical triangle's outline
  std::uint8_t verdict[5];                // glint::detect per method, in all_methods order
  std::optional<bool> truly_inside;       // the exact oracle
};

// Throws std::invalid_argument for hostile or degenerate input.
Construction construct(const Configuration&);

// The public detect() on one triangle and h.
std::uint8_t detect_verdict(Method, const Configuration&);

// The square panel showing the whole unit circle of the projection plane, the
// region and H', with the zoomed window outlined.
void add_overview(draw::Drawing&, const Construction&, const Frame& zoom, double left, double top, double size);
// A frame around the region, H' and safe's points.
Frame zoom_frame(const Construction&, double left, double top, double width, double height);
void add_region(draw::Drawing&, const Frame&, const Construction&);
// Each of the three lines clipped to the frame. With points to keep clear of
// (the corners), each line is labelled a, b or c near whichever end of its
// segment lies farther from them.
void add_lines(draw::Drawing&, const Frame&, const reference::BoundingLines&, draw::Colour, double width,
               double dash, const std::vector<glm::dvec2>& label_clear_of);
void add_point(draw::Drawing&, const Frame&, glm::dvec2, double radius, draw::Colour, const std::string& label,
               glm::dvec2 label_direction);
// "verdict (glint::detect): paper_xoy 1  paper 0 ..." and the oracle's answer, from y down.
void add_verdicts(draw::Drawing&, const Construction&, double y);
enum class LegendMark { line, dashed_line, dot, patch };
void add_legend_item(draw::Drawing&, double x, double y, LegendMark, draw::Colour, const std::string& text);
void add_text(draw::Drawing&, double x, double y, const std::string& text, double size = 13,
              draw::Anchor anchor = draw::Anchor::start, bool bold = false, draw::Colour colour = palette::ink);

// The paper's name of BoundingLines' line i: 'c', 'a', 'b'.
char paper_line_name(int i);

}  // namespace glint::tools::figures
