#include "svg.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace glint::tools::draw {

std::string svg_number(double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("svg: non-finite number");
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  std::string s = buffer;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n')
          throw std::invalid_argument("svg: control character in text");
        out += c;
    }
  }
  return out;
}

namespace {

std::string colour(Colour c) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", c.r, c.g, c.b);
  return buffer;
}

std::string paint_attributes(const Paint& p) {
  std::string a = " fill=\"" + (p.fill ? colour(*p.fill) : std::string("none")) + "\"";
  if (p.fill && p.fill_opacity < 1.0) a += " fill-opacity=\"" + svg_number(p.fill_opacity) + "\"";
  if (p.stroke) {
    a += " stroke=\"" + colour(p.stroke->colour) + "\" stroke-width=\"" + svg_number(p.stroke->width) +
         "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"";
    if (p.stroke->dash > 0) a += " stroke-dasharray=\"" + svg_number(p.stroke->dash) + "\"";
  }
  return a;
}

std::string path_element(const Path& p) {
  std::string points;
  for (const Point& q : p.points) points += (points.empty() ? "" : " ") + svg_number(q.x) + "," + svg_number(q.y);
  return std::string(p.closed ? "<polygon" : "<polyline") + " points=\"" + points + "\"" + paint_attributes(p.paint) +
         "/>\n";
}

std::string circle_element(const Circle& c) {
  return "<circle cx=\"" + svg_number(c.centre.x) + "\" cy=\"" + svg_number(c.centre.y) + "\" r=\"" +
         svg_number(c.radius) + "\"" + paint_attributes(c.paint) + "/>\n";
}

std::string text_element(const Text& t) {
  const char* anchor = t.anchor == Anchor::start ? "start" : t.anchor == Anchor::middle ? "middle" : "end";
  return "<text x=\"" + svg_number(t.at.x) + "\" y=\"" + svg_number(t.at.y) + "\" font-size=\"" +
         svg_number(t.size) + "\" text-anchor=\"" + anchor + "\" fill=\"" + colour(t.colour) + "\"" +
         (t.bold ? " font-weight=\"bold\"" : "") + ">" + xml_escape(t.text) + "</text>\n";
}

}  // namespace

std::string to_svg(const Drawing& d) {
  const std::string w = std::to_string(d.width), h = std::to_string(d.height);
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + w + "\" height=\"" + h + "\" viewBox=\"0 0 " + w +
         " " + h + "\" font-family=\"DejaVu Sans, Verdana, Arial, sans-serif\">\n";
  out += "<rect x=\"0\" y=\"0\" width=\"" + w + "\" height=\"" + h + "\" fill=\"" + colour(d.background) + "\"/>\n";
  for (const Shape& s : d.shapes) {
    if (const auto* p = std::get_if<Path>(&s)) out += path_element(*p);
    if (const auto* c = std::get_if<Circle>(&s)) out += circle_element(*c);
    if (const auto* t = std::get_if<Text>(&s)) out += text_element(*t);
  }
  out += "</svg>\n";
  return out;
}

}  // namespace glint::tools::draw
