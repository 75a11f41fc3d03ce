// Figure `accuracy`: accepted / truly inside and the miss rate per method,
// as tally_against_truth() counted them (glint detect --truth-samples).
#include <algorithm>
#include <cmath>

#include "construction.hpp"

namespace glint::tools::figures {
namespace {

struct Chart {
  const char* title;
  double left, top, width, height;
  double (*value)(const TruthTally&);
  std::string (*label)(const TruthTally&);
};

// A round step for about five ticks up to `top`.
double tick_step(double top) {
  const double raw = top / 5, power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * power) return m * power;
  return 10 * power;
}

void add_chart(draw::Drawing& d, const Chart& chart, const std::vector<MeshAccuracy>& meshes) {
  add_text(d, chart.left + chart.width / 2, chart.top - 12, chart.title, 13, draw::Anchor::middle, true);
  double highest = 0;
  for (const auto& m : meshes)
    for (const auto& t : m.per_method) highest = std::max(highest, chart.value(t));
  const double step = tick_step(std::max(highest * 1.15, 1e-9));
  // At least one step: every value 0 (a flat-shaded mesh, where no sampled h
  // is truly inside any triangle) would make the axis 0 high and y_of 0/0.
  const double top_value = step * std::max(1.0, std::ceil(highest * 1.15 / step));
  const double bottom = chart.top + chart.height;
  const auto y_of = [&](double v) { return bottom - v / top_value * chart.height; };
  for (double v = 0; v <= top_value * (1 + 1e-9); v += step) {
    d.add(draw::Path{{{chart.left, y_of(v)}, {chart.left + chart.width, y_of(v)}}, false,
                     draw::stroked({225, 225, 230}, 1.0)});
    add_text(d, chart.left - 6, y_of(v) + 4, fixed(v, step < 1 ? (step < 0.1 ? 2 : 1) : 0), 12, draw::Anchor::end);
  }
  d.add(draw::Path{{{chart.left, chart.top}, {chart.left, bottom}, {chart.left + chart.width, bottom}}, false,
                   draw::stroked(palette::ink, 1.2)});
  const double group = chart.width / double(meshes.size());
  const double bar = std::min(60.0, (group - 16) / double(std::size(all_methods)));
  for (std::size_t g = 0; g < meshes.size(); ++g) {
    const double start = chart.left + g * group + (group - bar * double(std::size(all_methods))) / 2;
    for (Method m : all_methods) {
      const TruthTally& t = meshes[g].per_method[std::size_t(m)];
      const double x = start + int(m) * bar, y = y_of(chart.value(t));
      d.add(draw::Path{{{x + 3, y}, {x + bar - 3, y}, {x + bar - 3, bottom}, {x + 3, bottom}}, true,
                       draw::filled(palette::method(m))});
      add_text(d, x + bar / 2, y - 6, chart.label(t), 12, draw::Anchor::middle);
    }
    add_text(d, chart.left + (g + 0.5) * group, bottom + 20, meshes[g].name, 13, draw::Anchor::middle);
  }
}

}  // namespace

draw::Drawing accuracy_figure(const std::vector<MeshAccuracy>& meshes, const TruthSampling& sampling) {
  draw::Drawing d;
  d.width = 800, d.height = 690;
  add_text(d, 20, 28, "How often each method is right, on real meshes", 16, draw::Anchor::start, true);
  std::string names;
  std::size_t inside = 0;
  for (const auto& m : meshes) {
    names += (names.empty() ? "" : ", ") + m.name + " (" + std::to_string(m.triangles) + " triangles)";
    inside += m.per_method.front().truly_inside;
  }
  add_text(d, 20, 50, names, 13);
  add_text(d, 20, 70,
           std::to_string(sampling.rounds) + " h per triangle in a cap 1.5x its radius (seed " +
               std::to_string(sampling.seed) + ")",
           13);
  add_text(d, 20, 90, "truth: the exact oracle, " + std::to_string(inside) + " of those h truly inside", 13);
  // Stacked, full width: room for 60 px bars and their labels with several meshes.
  const Chart ratio{"accepted / truly inside (1 = exact)", 70, 140, 700, 200,
                    [](const TruthTally& t) { return t.accepted_per_true(); },
                    [](const TruthTally& t) { return fixed(t.accepted_per_true(), 2); }};
  const Chart miss{"% of truly inside h missed", 70, 420, 700, 200,
                   [](const TruthTally& t) { return 100.0 * t.miss_rate(); },
                   [](const TruthTally& t) { return t.missed == 0 ? std::string("0") : fixed(100.0 * t.miss_rate(), 1); }};
  add_chart(d, ratio, meshes);
  add_chart(d, miss, meshes);
  double x = 20;
  for (Method m : all_methods) {
    add_legend_item(d, x, 674, LegendMark::patch, palette::method(m), std::string(to_string(m)));
    x += 156;
  }
  return d;
}

}  // namespace glint::tools::figures
