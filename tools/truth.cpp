#include "truth.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "tests/support/oracle.hpp"

namespace glint::tools {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Uniform in [0, 1), from the top 53 bits.
double unit_interval(std::uint64_t bits) { return double(bits >> 11) * 0x1p-53; }

// h uniform in the cap of 1.5x the triangle's angular radius around its centre.
glm::vec3 h_in_spread(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, std::uint64_t key) {
  const auto unit = [](glm::dvec3 v) {
    const double l = glm::length(v);
    return std::isfinite(l) && l > 0 ? v / l : glm::dvec3(0, 0, 1);
  };
  a = unit(a), b = unit(b), c = unit(c);
  const glm::dvec3 centre = unit(a + b + c);
  const auto angle = [&](glm::dvec3 n) { return std::acos(std::clamp(glm::dot(n, centre), -1.0, 1.0)); };
  const double radius = std::min(1.5 * std::max({angle(a), angle(b), angle(c)}), std::numbers::pi);
  const double u1 = unit_interval(splitmix64(key)), u2 = unit_interval(splitmix64(key ^ 0x5851f42d4c957f2dull));
  const double cos_t = 1.0 - u1 * (1.0 - std::cos(radius));
  const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
  const double phi = 2.0 * std::numbers::pi * u2;
  // An orthonormal pair around the centre, from the axis it is least aligned with.
  const glm::dvec3 helper = std::fabs(centre.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 e1 = glm::normalize(glm::cross(centre, helper)), e2 = glm::cross(centre, e1);
  return glm::vec3(cos_t * centre + sin_t * (std::cos(phi) * e1 + std::sin(phi) * e2));
}

}  // namespace

std::vector<TruthTally> tally_against_truth(std::span<const Method> methods, const TriangleNormals& tris,
                                            const TruthSampling& sampling) {
  if (sampling.rounds < 1) throw std::invalid_argument("truth sampling needs at least one h per triangle");
  const TriangleNormalsView v = tris.view();
  std::vector<TruthTally> tallies(methods.size());
  std::vector<float> hx(v.count), hy(v.count), hz(v.count);
  std::vector<signed char> truth(v.count);
  std::vector<std::uint8_t> out(v.count);
  for (int round = 0; round < sampling.rounds; ++round) {
    const std::uint64_t round_key = splitmix64(sampling.seed ^ splitmix64(std::uint64_t(round)));
    for (std::size_t i = 0; i < v.count; ++i) {
      const glm::vec3 a(v.ax[i], v.ay[i], v.az[i]), b(v.bx[i], v.by[i], v.bz[i]), c(v.cx[i], v.cy[i], v.cz[i]);
      const glm::vec3 h = h_in_spread(a, b, c, splitmix64(round_key + i));
      hx[i] = h.x, hy[i] = h.y, hz[i] = h.z;
      const auto inside = test::inside_double(a, b, c, h);
      truth[i] = inside ? (*inside ? 1 : 0) : -1;
    }
    for (std::size_t m = 0; m < methods.size(); ++m) {
      detect(methods[m], v, VectorsView{hx.data(), hy.data(), hz.data(), v.count}, out);
      TruthTally& t = tallies[m];
      for (std::size_t i = 0; i < v.count; ++i) {
        if (truth[i] < 0) continue;
        ++t.decided;
        t.truly_inside += truth[i];
        t.accepted += out[i];
        t.missed += truth[i] == 1 && out[i] == 0;
      }
    }
  }
  return tallies;
}

nlohmann::json truth_json(const TruthTally& t, int samples, std::uint64_t seed) {
  return {{"samples", samples},
          {"seed", seed},
          {"decided", t.decided},
          {"truly_inside", t.truly_inside},
          {"accepted", t.accepted},
          {"missed", t.missed},
          {"accepted_per_true", t.accepted_per_true()},
          {"miss_rate", t.miss_rate()}};
}

}  // namespace glint::tools
