#include "flat_culling.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include <glm/geometric.hpp>

namespace glint::bench {
namespace {

// An upper bound of the angle between h at the centroid and h at any point
// of triangle t: R (1/(dL - R) + 1/(dV - R)) / (|l_c + v_c| - R (1/(dL - R) +
// 1/(dV - R))), R the centroid's farthest corner; pi when it does not exist.
double halfway_spread(const tools::Mesh& mesh, std::size_t t, const glm::vec3& light, const glm::vec3& eye) {
  const glm::dvec3 p0(mesh.positions[mesh.indices[3 * t]]), p1(mesh.positions[mesh.indices[3 * t + 1]]),
      p2(mesh.positions[mesh.indices[3 * t + 2]]);
  const glm::dvec3 c = (p0 + p1 + p2) / 3.0;
  const double r = std::max({glm::length(p0 - c), glm::length(p1 - c), glm::length(p2 - c)});
  const double to_light = glm::length(glm::dvec3(light) - c), to_eye = glm::length(glm::dvec3(eye) - c);
  if (!(to_light > r && to_eye > r)) return M_PI;
  const double turn = r * (1.0 / (to_light - r) + 1.0 / (to_eye - r));
  const double w = glm::length((glm::dvec3(light) - c) / to_light + (glm::dvec3(eye) - c) / to_eye);
  if (!(w - turn > 1e-9)) return M_PI;
  return turn / (w - turn);
}

}  // namespace

void flat_classify(const tools::Mesh& mesh, const TriangleNormals& tris, const glm::vec3& light, const glm::vec3& eye,
                   Spot spot, FlatCulling& out) {
  const std::size_t n = tris.size();
  auto& h = out.h;
  for (auto& c : h) c.resize(n);
  halfway_at_centroids(mesh.positions, mesh.indices, light, eye, h[0].data(), h[1].data(), h[2].data());

  // Spread ladder: group g widens the spot by 1e-5 * 2^g rad (g = 0..19);
  // the last group is "widened past 90°": never skipped.
  constexpr int kGroups = 21;
  const double rho = spot_radius(spot);
  auto& group = out.group;
  group.resize(n);
  std::size_t start_of[kGroups + 1] = {};
  for (std::size_t t = 0; t < n; ++t) {
    const double spread = halfway_spread(mesh, t, light, eye) + 1e-6;
    int g = spread <= 1e-5 ? 0 : std::min(kGroups - 1, int(std::ceil(std::log2(spread / 1e-5))));
    if (rho + 1e-5 * std::ldexp(1.0, g) >= M_PI / 2) g = kGroups - 1;
    group[t] = std::uint8_t(g);
    ++start_of[g + 1];
  }
  for (int g = 0; g < kGroups; ++g) start_of[g + 1] += start_of[g];

  const TriangleNormalsView all = tris.view();
  const float* src[12] = {all.ax, all.ay, all.az, all.bx, all.by, all.bz, all.cx, all.cy, all.cz,
                          h[0].data(), h[1].data(), h[2].data()};
  auto& sorted = out.sorted;
  for (auto& c : sorted) c.resize(n);
  auto& order = out.order;
  order.resize(n);
  std::size_t next[kGroups];
  std::copy(start_of, start_of + kGroups, next);
  for (std::size_t t = 0; t < n; ++t) order[next[group[t]]++] = std::uint32_t(t);
  for (int c = 0; c < 12; ++c)
    for (std::size_t j = 0; j < n; ++j) sorted[c][j] = src[c][order[j]];

  out.classes.assign(n, Placement::outside_crossing);
  auto& classes = out.grouped;
  classes.assign(n, Placement::outside_crossing);
  for (int g = 0; g < kGroups - 1; ++g) {
    const std::size_t first = start_of[g], count = start_of[g + 1] - first;
    if (count == 0) continue;
    const double widened = rho + 1e-5 * std::ldexp(1.0, g);
    const Spot wide{float(std::log(double(spot.cutoff)) / std::log(std::cos(widened))), spot.cutoff};
    const auto at = [&](int c) { return sorted[c].data() + first; };
    const TriangleNormalsView v{at(0), at(1), at(2), at(3), at(4), at(5), at(6), at(7), at(8), count};
    place(v, VectorsView{at(9), at(10), at(11), count}, wide, std::span(classes.data() + first, count));
  }
  for (std::size_t j = 0; j < n; ++j) out.classes[order[j]] = classes[j];
}

}  // namespace glint::bench
