#include "plane.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

namespace glint::tools::figures {

double Frame::scale() const { return std::min(width, height) / (2.0 * half_extent); }

draw::Point Frame::map(glm::dvec2 p) const {
  return {left + width / 2 + (p.x - centre.x) * scale(), top + height / 2 - (p.y - centre.y) * scale()};
}

glm::dvec2 Frame::window_min() const { return centre - glm::dvec2(width, height) / (2.0 * scale()); }
glm::dvec2 Frame::window_max() const { return centre + glm::dvec2(width, height) / (2.0 * scale()); }

Frame frame_around(const std::vector<glm::dvec2>& points, double pad, double left, double top, double width,
                   double height) {
  glm::dvec2 lo = points.front(), hi = lo;
  for (const auto& p : points) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const glm::dvec2 size = glm::max(hi - lo, glm::dvec2(1e-6));
  // The largest scale at which the box, widened by `pad`, fits the panel.
  const double scale = std::min(width / size.x, height / size.y) / (1.0 + pad);
  return {left, top, width, height, (lo + hi) / 2.0, std::min(width, height) / (2.0 * scale)};
}

namespace {

glm::dvec2 projected(const glm::dvec3& v, int axis) {
  const glm::vec2 p = reference::project(glm::vec3(v), axis);
  return {p.x, p.y};
}

glm::dvec3 unit(const glm::vec3& v) { return glm::normalize(glm::dvec3(v)); }

}  // namespace

std::vector<glm::dvec2> projected_arc(const glm::vec3& a, const glm::vec3& b, int axis, int samples) {
  const glm::dvec3 p = unit(a), q = unit(b);
  const double angle = std::acos(std::clamp(glm::dot(p, q), -1.0, 1.0));
  std::vector<glm::dvec2> out;
  for (int i = 0; i <= samples; ++i) {
    const double t = double(i) / samples;
    // Spherical interpolation; a zero-length arc is its end point.
    const glm::dvec3 v = angle > 1e-12 ? (std::sin((1 - t) * angle) * p + std::sin(t * angle) * q) / std::sin(angle) : p;
    out.push_back(projected(v, axis));
  }
  return out;
}

std::vector<glm::dvec2> projected_region(const reference::SphericalTriangle& t, int axis) {
  std::vector<glm::dvec2> out;
  for (const auto& [from, to] : {std::pair{t.a, t.b}, std::pair{t.b, t.c}, std::pair{t.c, t.a}}) {
    auto arc = projected_arc(from, to, axis);
    out.insert(out.end(), arc.begin(), arc.end() - 1);
  }
  return out;
}

std::vector<glm::dvec2> projected_cap(const glm::vec3& h, double rho, int axis, int samples) {
  const glm::dvec3 c = unit(h);
  const glm::dvec3 helper = std::fabs(c.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 e1 = glm::normalize(glm::cross(c, helper)), e2 = glm::cross(c, e1);
  std::vector<glm::dvec2> out;
  for (int i = 0; i < samples; ++i) {
    const double phi = 2.0 * M_PI * i / samples;
    out.push_back(projected(std::cos(rho) * c + std::sin(rho) * (std::cos(phi) * e1 + std::sin(phi) * e2), axis));
  }
  return out;
}

std::vector<glm::dvec2> clipped_line(const reference::Line& line, const Frame& f) {
  // The line's points: primary = k * secondary + b, i.e. P(s) = P0 + s * D.
  const glm::dvec2 p0 = line.steep ? glm::dvec2(line.b, 0) : glm::dvec2(0, line.b);
  const glm::dvec2 d = line.steep ? glm::dvec2(line.k, 1) : glm::dvec2(1, line.k);
  const glm::dvec2 lo = f.window_min(), hi = f.window_max();
  double s0 = -1e9, s1 = 1e9;
  for (int axis = 0; axis < 2; ++axis) {  // Liang-Barsky against the window's slabs
    if (d[axis] == 0) {
      if (p0[axis] < lo[axis] || p0[axis] > hi[axis]) return {};
      continue;
    }
    double a = (lo[axis] - p0[axis]) / d[axis], b = (hi[axis] - p0[axis]) / d[axis];
    if (a > b) std::swap(a, b);
    s0 = std::max(s0, a), s1 = std::min(s1, b);
  }
  if (s0 >= s1) return {};
  return {p0 + s0 * d, p0 + s1 * d};
}

std::vector<glm::dvec2> rejected_part(const std::vector<glm::dvec2>& polygon, const reference::Line& line,
                                      bool keep_positive) {
  // Signed so that > 0 is the rejected side, from the reference's own side_value.
  const auto outside = [&](glm::dvec2 p) {
    const double v = reference::side_value(glm::vec2(p), line);
    return keep_positive ? -v : v;
  };
  std::vector<glm::dvec2> out;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const glm::dvec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
    const double va = outside(a), vb = outside(b);
    if (va > 0) out.push_back(a);
    if ((va > 0) != (vb > 0)) out.push_back(a + (b - a) * (va / (va - vb)));
  }
  return out;
}

std::vector<draw::Point> map_all(const Frame& f, const std::vector<glm::dvec2>& points) {
  std::vector<draw::Point> out;
  for (const auto& p : points) out.push_back(f.map(p));
  return out;
}

std::string fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  std::string s = buffer;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);
  return s;
}

std::string line_form(const reference::Line& l) { return l.steep ? "x = k y + b" : "y = k x + b"; }

std::string vector_text(const glm::vec3& v) {
  return "(" + fixed(v.x, 3) + ", " + fixed(v.y, 3) + ", " + fixed(v.z, 3) + ")";
}

std::string plane_axes(int axis) {
  const char* names = "xyz";
  return std::string(1, names[(axis + 1) % 3]) + ", " + std::string(1, names[(axis + 2) % 3]);
}

draw::Colour palette::method(Method m) {
  switch (m) {
    case Method::paper_xoy: return {200, 80, 20};
    case Method::paper: return {240, 160, 50};
    case Method::safe: return {30, 100, 200};
    case Method::exact: return {40, 150, 80};
    case Method::cone: return {140, 100, 180};
  }
  return ink;
}

void add_panel_border(draw::Drawing& d, const Frame& f) {
  d.add(draw::Path{{{f.left, f.top}, {f.left + f.width, f.top}, {f.left + f.width, f.top + f.height},
                    {f.left, f.top + f.height}},
                   true,
                   draw::stroked({200, 200, 205}, 1.0)});
}

}  // namespace glint::tools::figures
