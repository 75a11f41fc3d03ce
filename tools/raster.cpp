#include "raster.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "font.hpp"

namespace glint::tools::draw {
namespace {

constexpr int kSubScanlines = 4;

// Coverage of one shape over its pixel bounding box, in [0, 1]. Pieces of a
// shape (a stroke's segments, its joins) are combined by max, so overlaps
// are painted once and a translucent shape stays evenly translucent.
struct Coverage {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  std::vector<float> value;

  Coverage(const Image& image, double xmin, double ymin, double xmax, double ymax) {
    // int(floor(NaN or 1e300)) is undefined: a drawing's coordinates must be
    // finite (to_svg refuses them too).
    for (const double v : {xmin, ymin, xmax, ymax})
      if (!std::isfinite(v) || std::fabs(v) > 1e9) throw std::runtime_error("png: non-finite or huge coordinate");
    x0 = std::clamp(int(std::floor(xmin)) - 1, 0, image.width);
    y0 = std::clamp(int(std::floor(ymin)) - 1, 0, image.height);
    const int x1 = std::clamp(int(std::ceil(xmax)) + 1, 0, image.width);
    const int y1 = std::clamp(int(std::ceil(ymax)) + 1, 0, image.height);
    width = x1 - x0, height = y1 - y0;
    value.assign(std::size_t(std::max(width, 0)) * std::size_t(std::max(height, 0)), 0.0f);
  }

  // Adds a polygon (non-zero winding) into this coverage by max.
  void fill(const std::vector<Point>& polygon) {
    if (polygon.size() < 3 || width <= 0 || height <= 0) return;
    double ymin = polygon[0].y, ymax = ymin;
    for (const Point& p : polygon) ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
    const int row0 = std::max(y0, int(std::floor(ymin))), row1 = std::min(y0 + height, int(std::ceil(ymax)));
    std::vector<float> row(static_cast<std::size_t>(width));
    std::vector<std::pair<double, int>> crossings;
    for (int y = row0; y < row1; ++y) {
      std::fill(row.begin(), row.end(), 0.0f);
      for (int s = 0; s < kSubScanlines; ++s) {
        const double sy = y + (s + 0.5) / kSubScanlines;
        crossings.clear();
        for (std::size_t i = 0; i < polygon.size(); ++i) {
          const Point& a = polygon[i];
          const Point& b = polygon[(i + 1) % polygon.size()];
          if ((a.y <= sy) == (b.y <= sy)) continue;
          const double x = a.x + (sy - a.y) / (b.y - a.y) * (b.x - a.x);
          crossings.push_back({x, b.y > a.y ? 1 : -1});
        }
        std::sort(crossings.begin(), crossings.end());
        int winding = 0;
        for (std::size_t i = 0; i + 1 < crossings.size(); ++i) {
          winding += crossings[i].second;
          if (winding != 0) span(row, crossings[i].first, crossings[i + 1].first);
        }
      }
      float* out = value.data() + std::size_t(y - y0) * std::size_t(width);
      for (int x = 0; x < width; ++x) out[x] = std::max(out[x], std::min(row[std::size_t(x)], 1.0f));
    }
  }

 private:
  // Adds the exact horizontal overlap of [xa, xb] with each pixel, for one sub-scanline.
  void span(std::vector<float>& row, double xa, double xb) const {
    xa -= x0, xb -= x0;
    const int first = std::max(0, int(std::floor(xa))), last = std::min(width - 1, int(std::floor(xb)));
    for (int x = first; x <= last; ++x)
      row[std::size_t(x)] += float((std::min(xb, x + 1.0) - std::max(xa, double(x))) / kSubScanlines);
  }
};

void composite(Image& image, const Coverage& c, Colour colour, double opacity) {
  const float rgb[3] = {float(colour.r), float(colour.g), float(colour.b)};
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      const float a = c.value[std::size_t(y) * std::size_t(c.width) + std::size_t(x)] * float(opacity);
      if (a <= 0.0f) continue;
      std::uint8_t* p = image.at(c.x0 + x, c.y0 + y);
      for (int k = 0; k < 3; ++k) p[k] = std::uint8_t(std::lround(float(p[k]) * (1.0f - a) + rgb[k] * a));
    }
}

std::vector<Point> circle_polygon(Point centre, double radius) {
  const int sides = std::clamp(int(radius * 1.5), 12, 360);
  std::vector<Point> polygon;
  for (int i = 0; i < sides; ++i) {
    const double t = 2.0 * std::numbers::pi * i / sides;
    polygon.push_back({centre.x + radius * std::cos(t), centre.y + radius * std::sin(t)});
  }
  return polygon;
}

// The dashes of a polyline: pieces `dash` long separated by gaps as long.
std::vector<std::vector<Point>> dashes(const std::vector<Point>& line, double dash) {
  if (dash <= 0) return {line};
  std::vector<std::vector<Point>> out;
  bool on = true;
  double left = dash;
  std::vector<Point> current{line.front()};
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    Point a = line[i];
    const Point b = line[i + 1];
    double length = std::hypot(b.x - a.x, b.y - a.y);
    while (length > left) {
      const double t = left / length;
      a = {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t};
      length -= left;
      if (on) current.push_back(a), out.push_back(current);
      current = {a};
      on = !on;
      left = dash;
    }
    left -= length;
    if (on) current.push_back(b);
  }
  if (on && current.size() > 1) out.push_back(current);
  return out;
}

void stroke_line(Image& image, std::vector<Point> line, bool closed, const Stroke& s) {
  if (line.empty()) return;
  if (closed) line.push_back(line.front());
  double xmin = line[0].x, xmax = xmin, ymin = line[0].y, ymax = ymin;
  for (const Point& p : line)
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x), ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  const double r = s.width / 2;
  Coverage c(image, xmin - r, ymin - r, xmax + r, ymax + r);
  for (const auto& piece : dashes(line, s.dash)) {
    for (std::size_t i = 0; i + 1 < piece.size(); ++i) {
      const Point a = piece[i], b = piece[i + 1];
      const double length = std::hypot(b.x - a.x, b.y - a.y);
      if (length == 0) continue;
      const double nx = -(b.y - a.y) / length * r, ny = (b.x - a.x) / length * r;
      c.fill({{a.x + nx, a.y + ny}, {b.x + nx, b.y + ny}, {b.x - nx, b.y - ny}, {a.x - nx, a.y - ny}});
    }
    if (r >= 0.75)  // round joins and caps; thinner lines do not show them
      for (const Point& p : piece) c.fill(circle_polygon(p, r));
  }
  composite(image, c, s.colour, 1.0);
}

void fill_polygon(Image& image, const std::vector<Point>& polygon, Colour colour, double opacity) {
  if (polygon.empty()) return;
  double xmin = polygon[0].x, xmax = xmin, ymin = polygon[0].y, ymax = ymin;
  for (const Point& p : polygon)
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x), ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  Coverage c(image, xmin, ymin, xmax, ymax);
  c.fill(polygon);
  composite(image, c, colour, opacity);
}

int font_scale(double size) { return std::max(1, int(std::lround(size / 7.0))); }

}  // namespace

double raster_text_width(const Text& t) {
  const int scale = font_scale(t.size);
  return t.text.empty() ? 0.0 : double(6 * scale) * double(t.text.size()) - scale;
}

Image rasterize(const Drawing& d) {
  Image image(d.width, d.height);
  for (std::size_t i = 0; i < image.rgb.size(); i += 3)
    image.rgb[i] = d.background.r, image.rgb[i + 1] = d.background.g, image.rgb[i + 2] = d.background.b;
  for (const Shape& s : d.shapes) {
    if (const auto* p = std::get_if<Path>(&s)) {
      if (p->paint.fill) fill_polygon(image, p->points, *p->paint.fill, p->paint.fill_opacity);
      if (p->paint.stroke) stroke_line(image, p->points, p->closed, *p->paint.stroke);
    } else if (const auto* c = std::get_if<Circle>(&s)) {
      const auto polygon = circle_polygon(c->centre, c->radius);
      if (c->paint.fill) fill_polygon(image, polygon, *c->paint.fill, c->paint.fill_opacity);
      if (c->paint.stroke) stroke_line(image, polygon, true, *c->paint.stroke);
    } else if (const auto* t = std::get_if<Text>(&s)) {
      const int scale = font_scale(t->size);
      const double width = raster_text_width(*t);
      const double left = t->anchor == Anchor::start ? t->at.x : t->anchor == Anchor::middle ? t->at.x - width / 2
                                                                                              : t->at.x - width;
      const unsigned char rgb[3] = {t->colour.r, t->colour.g, t->colour.b};
      const int x = int(std::lround(left)), y = int(std::lround(t->at.y)) - 7 * scale;
      draw_text(image, x, y, t->text, rgb, scale, FontCase::as_written);
      if (t->bold) draw_text(image, x + 1, y, t->text, rgb, scale, FontCase::as_written);
    }
  }
  return image;
}

}  // namespace glint::tools::draw
