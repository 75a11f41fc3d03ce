// The public place() entry points: check the spot, turn it into the limits
// the kernels compare against (once per call, in double), run the active path.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "checks.hpp"
#include "dispatch/kernels.hpp"
#include "kernels/margins.hpp"
#include "kernels/reference/geometry.hpp"
#include "spot_limits.hpp"

namespace glint {

double spot_radius(Spot spot) {
  if (!std::isfinite(spot.shininess) || !(spot.shininess > 0.0f))
    throw std::invalid_argument("glint::Spot: shininess must be finite and > 0, got " +
                                std::to_string(spot.shininess));
  if (!(spot.cutoff > 0.0f && spot.cutoff < 1.0f))
    throw std::invalid_argument("glint::Spot: cutoff must be in (0, 1), got " + std::to_string(spot.cutoff));
  // cos(rho) = cutoff^(1/n), in (0, 1): rho in (0°, 90°).
  return std::acos(std::pow(double(spot.cutoff), 1.0 / double(spot.shininess)));
}

void place(const TriangleNormalsView& tris, const glm::vec3& h, Spot spot, std::span<Placement> out) {
  constexpr const char* who = "glint::place";
  const placement::SpotLimits s = detail::spot_limits(spot);
  checks::output(out.size(), tris.count, who);
  checks::triangles(tris, who);
  const dispatch::Kernels& k = dispatch::active_kernels();
  if (tris.count == 0) return;
  const reference::Unit unit = reference::normalize(h);
  if (!unit.ok) {
    std::fill_n(out.begin(), tris.count, Placement::outside_crossing);
    return;
  }
  const float unit_h[3] = {unit.n.x, unit.n.y, unit.n.z};
  k.place_uniform(tris, unit_h, s, reinterpret_cast<std::uint8_t*>(out.data()));
}

void place(const TriangleNormalsView& tris, const VectorsView& h, Spot spot, std::span<Placement> out) {
  constexpr const char* who = "glint::place";
  const placement::SpotLimits s = detail::spot_limits(spot);
  checks::output(out.size(), tris.count, who);
  checks::triangles(tris, who);
  checks::vectors(h, tris.count, who);
  const dispatch::Kernels& k = dispatch::active_kernels();
  if (tris.count == 0) return;
  k.place_varying(tris, h, s, reinterpret_cast<std::uint8_t*>(out.data()));
}

}  // namespace glint
