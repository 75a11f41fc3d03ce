// Halfway vectors from a scene's light and eye (docs/method.md §1: H = normalize(L + V)).
#include <stdexcept>
#include <string>

#include "glint/glint.hpp"
#include "kernels/reference/geometry.hpp"

namespace glint {

glm::vec3 halfway(const glm::vec3& to_light, const glm::vec3& to_eye) {
  const reference::Unit l = reference::normalize(to_light), v = reference::normalize(to_eye);
  if (!l.ok || !v.ok) return glm::vec3(0.0f);
  const reference::Unit h = reference::normalize(l.n + v.n);
  return h.ok ? h.n : glm::vec3(0.0f);
}

void halfway_at_centroids(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                          const glm::vec3& light_position, const glm::vec3& eye_position, float* x, float* y,
                          float* z) {
  constexpr const char* who = "glint::halfway_at_centroids";
  if (indices.size() % 3 != 0)
    throw std::invalid_argument(std::string(who) + ": index count " + std::to_string(indices.size()) +
                                " is not a multiple of 3");
  for (std::size_t i = 0; i < indices.size(); ++i)
    if (indices[i] >= positions.size())
      throw std::out_of_range(std::string(who) + ": index " + std::to_string(indices[i]) + " at position " +
                              std::to_string(i) + " is out of range (" + std::to_string(positions.size()) +
                              " positions)");
  if (!indices.empty() && !(x && y && z)) throw std::invalid_argument(std::string(who) + ": an output array is null");
  for (std::size_t t = 0; t < indices.size() / 3; ++t) {
    const glm::vec3 centroid =
        (positions[indices[3 * t]] + positions[indices[3 * t + 1]] + positions[indices[3 * t + 2]]) / 3.0f;
    const glm::vec3 h = halfway(light_position - centroid, eye_position - centroid);
    x[t] = h.x, y[t] = h.y, z[t] = h.z;
  }
}

}  // namespace glint
