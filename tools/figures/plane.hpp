// Drawing helpers shared by the figures: the projection plane mapped to a
// panel of pixels, projected great-circle arcs and spot circles sampled on
// the sphere, and lines of the reference clipped to a panel. Everything here
// draws what kernels/reference computes; none of it decides anything.
#pragma once

#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "kernels/reference/reference.hpp"
#include "tools/drawing.hpp"

namespace glint::tools::figures {

// A square window [centre ± half_extent] of the projection plane, drawn in the
// pixel rectangle (left, top, width, height) with the plane's y axis upwards.
struct Frame {
  double left, top, width, height;
  glm::dvec2 centre;
  double half_extent;

  double scale() const;  // pixels per plane unit
  draw::Point map(glm::dvec2 p) const;
  glm::dvec2 window_min() const;
  glm::dvec2 window_max() const;
};

// The smallest square window holding `points`, widened by `pad` (a fraction).
Frame frame_around(const std::vector<glm::dvec2>& points, double pad, double left, double top, double width,
                   double height);

// The projection of the great-circle arc from a to b (unit), `samples` points
// spaced evenly in angle, each projected by reference::project.
std::vector<glm::dvec2> projected_arc(const glm::vec3& a, const glm::vec3& b, int axis, int samples = 48);
// The projected spherical triangle's outline: its three arcs, closed.
std::vector<glm::dvec2> projected_region(const reference::SphericalTriangle&, int axis);
// The projected boundary of the cap of angular radius rho around unit h.
std::vector<glm::dvec2> projected_cap(const glm::vec3& h, double rho, int axis, int samples = 96);

// The part of `line` inside the frame's window, as two plane points; empty
// when the line misses the window.
std::vector<glm::dvec2> clipped_line(const reference::Line&, const Frame&);
// The part of `polygon` on the side of `line` where the kept side's test fails
// (the side a method rejects), by Sutherland-Hodgman against the half-plane.
std::vector<glm::dvec2> rejected_part(const std::vector<glm::dvec2>& polygon, const reference::Line&,
                                      bool keep_positive);

std::vector<draw::Point> map_all(const Frame&, const std::vector<glm::dvec2>&);

// "y = k x + b" or, for a steep line, "x = k y + b", as the line stores it.
std::string line_form(const reference::Line&);
// A number with `digits` decimals and no negative zero.
std::string fixed(double v, int digits);
// "(x, y, z)" with three decimals.
std::string vector_text(const glm::vec3&);
// The letters of the plane's coordinates, e.g. "x, y" for axis 2.
std::string plane_axes(int axis);

// Colours shared by the figures, so a method looks the same in each.
namespace palette {
inline constexpr draw::Colour ink{35, 35, 40}, grey{150, 150, 155}, light{232, 232, 240}, paper{225, 110, 20},
    safe{30, 100, 200}, h{205, 25, 35}, miss{225, 40, 40}, spot{245, 190, 30}, spot_edge{190, 135, 0};
draw::Colour method(Method);
}  // namespace palette

// Adds a thin border around the frame's panel.
void add_panel_border(draw::Drawing&, const Frame&);

}  // namespace glint::tools::figures
