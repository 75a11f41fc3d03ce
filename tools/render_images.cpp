#include "render_images.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "font.hpp"
#include "render.hpp"

namespace glint::tools {
namespace {

const unsigned char kText[3] = {235, 235, 235};

void fill(Image& image, int x0, int y0, int w, int h, const unsigned char rgb[3]) {
  for (int y = std::max(y0, 0); y < std::min(y0 + h, image.height); ++y)
    for (int x = std::max(x0, 0); x < std::min(x0 + w, image.width); ++x) {
      std::uint8_t* p = image.at(x, y);
      p[0] = rgb[0], p[1] = rgb[1], p[2] = rgb[2];
    }
}

Image background(const VisibilityBuffer& vb) {
  Image image(vb.width, vb.height);
  for (std::size_t i = 0; i < vb.triangle.size(); ++i)
    std::copy(kBackground, kBackground + 3, image.rgb.begin() + std::ptrdiff_t(3 * i));
  return image;
}

// The heat map's colours, dark blue (none) through magenta to pale yellow
// (every light): piecewise linear between five stops.
void heat(double f, unsigned char out[3]) {
  static const double stops[5][3] = {{38, 52, 120}, {92, 60, 170}, {196, 62, 120}, {246, 140, 50}, {252, 236, 140}};
  f = std::clamp(f, 0.0, 1.0) * 4.0;
  const int k = std::min(int(f), 3);
  const double t = f - k;
  for (int c = 0; c < 3; ++c) out[c] = (unsigned char)std::lround(stops[k][c] * (1 - t) + stops[k + 1][c] * t);
}

}  // namespace

Image classes_image(const VisibilityBuffer& vb, const Mesh& mesh, const glm::vec3& light, const std::uint8_t* classes,
                    const std::string& caption) {
  static const unsigned char kColour[5][3] = {
      {70, 90, 130},    // outside: specular skipped
      {240, 150, 40},   // outside_crossing
      {60, 200, 90},    // inside
      {240, 230, 60},   // inside_crossing
      {230, 60, 60},    // covering
  };
  static const char* kName[5] = {"outside", "outside_crossing", "inside", "inside_crossing", "covering"};
  Image image = background(vb);
  for (std::size_t i = 0; i < vb.triangle.size(); ++i) {
    if (vb.triangle[i] == kNoTriangle) continue;
    const SurfacePoint s = surface_at(vb, mesh, i);
    const float shape = 0.45f + 0.55f * std::max(glm::dot(s.normal, glm::normalize(light - s.position)), 0.0f);
    const unsigned char* c = kColour[std::min<unsigned>(classes[vb.triangle[i]], 4)];
    for (int k = 0; k < 3; ++k) image.rgb[3 * i + k] = std::uint8_t(float(c[k]) * shape);
  }
  // Legend: a swatch and the class name per line, top-left, then the caption.
  const int scale = std::max(1, vb.height / 300);
  for (int k = 0; k < 5; ++k) {
    const int y = 8 * scale + k * 10 * scale;
    fill(image, 8 * scale, y, 7 * scale, 7 * scale, kColour[k]);
    draw_text(image, 18 * scale, y, kName[k], kText, scale);
  }
  draw_text(image, 8 * scale, 8 * scale + 50 * scale, caption, kText, scale);
  return image;
}

Image lights_image(const VisibilityBuffer& vb, const std::uint8_t* evaluated, int lights, double glint_mean,
                   double reference_mean) {
  Image image = background(vb);
  const double top = std::max(lights, 1);
  for (std::size_t i = 0; i < vb.triangle.size(); ++i)
    if (vb.triangle[i] != kNoTriangle) heat(evaluated[i] / top, image.rgb.data() + 3 * i);

  // Legend, top-left: the title, a colour bar from 0 to `lights` with ticks,
  // and the means.
  const int scale = std::max(1, vb.height / 300);
  int y = 8 * scale;
  draw_text(image, 8 * scale, y, "specular terms evaluated per pixel (glint)", kText, scale);
  y += 12 * scale;
  const int bar_x = 8 * scale, bar_w = std::min(image.width - 16 * scale, 200 * scale), bar_h = 8 * scale;
  for (int dx = 0; dx < bar_w; ++dx) {
    unsigned char c[3];
    // Discrete steps, one per count (the image holds whole counts).
    heat(std::min(std::floor(double(dx) / bar_w * (top + 1)), top) / top, c);
    fill(image, bar_x + dx, y, 1, bar_h, c);
  }
  y += bar_h + 2 * scale;
  const int ticks = std::min(lights, 4);
  for (int k = 0; k <= ticks; ++k) {
    const int value = ticks ? int(std::lround(double(k) * lights / ticks)) : 0;
    const std::string label = std::to_string(value);
    // Under the middle of the value's step.
    const int x = bar_x + int((value + 0.5) / (top + 1) * bar_w) - int(label.size()) * 3 * scale;
    draw_text(image, std::max(x, 0), y, label, kText, scale);
  }
  y += 10 * scale;
  char line[128];
  std::snprintf(line, sizeof line, "mean %.2f of %d lights; reference %.2f", glint_mean, lights, reference_mean);
  draw_text(image, 8 * scale, y, line, kText, scale);
  return image;
}

}  // namespace glint::tools
