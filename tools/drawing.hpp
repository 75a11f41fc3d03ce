// A figure as a list of shapes in pixel coordinates (x right, y down), so
// that one drawing can be written as SVG (svg.hpp) and as PNG (raster.hpp)
// and the two never disagree about what is on the page.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace glint::tools::draw {

struct Colour {
  std::uint8_t r, g, b;
};

struct Point {
  double x, y;
};

struct Stroke {
  Colour colour;
  double width = 1.0;
  double dash = 0.0;  // dash and gap length in pixels; 0: solid
};

struct Paint {
  std::optional<Colour> fill;
  double fill_opacity = 1.0;
  std::optional<Stroke> stroke;
};

struct Path {
  std::vector<Point> points;
  bool closed = false;
  Paint paint;
};

struct Circle {
  Point centre;
  double radius;
  Paint paint;
};

enum class Anchor { start, middle, end };

// One line of ASCII text; `at` is the left (start), centre (middle) or right
// (end) end of its baseline. `size` is the font size in pixels.
struct Text {
  Point at;
  std::string text;
  double size = 14.0;
  Colour colour{0, 0, 0};
  Anchor anchor = Anchor::start;
  bool bold = false;
};

using Shape = std::variant<Path, Circle, Text>;

struct Drawing {
  int width = 0, height = 0;
  Colour background{255, 255, 255};
  std::vector<Shape> shapes;  // painted in order

  void add(Shape s) { shapes.push_back(std::move(s)); }
};

inline Paint filled(Colour c, double opacity = 1.0) { return {c, opacity, std::nullopt}; }
inline Paint stroked(Colour c, double width, double dash = 0.0) { return {std::nullopt, 1.0, Stroke{c, width, dash}}; }
inline Paint filled_and_stroked(Colour fill, double opacity, Colour line, double width) {
  return {fill, opacity, Stroke{line, width, 0.0}};
}

}  // namespace glint::tools::draw
