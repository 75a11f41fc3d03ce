// What the index tests share (tests/test_index*.cpp): triangles as nine
// owned SoA arrays, and the detect scan's accepted indices, the answer every
// NormalIndex::query must equal.
#pragma once

#include <cstdint>
#include <vector>

#include "glint/glint.hpp"

namespace glint::test {

struct Soup {
  std::vector<float> c[9];
  void push(glm::vec3 a, glm::vec3 b, glm::vec3 cc) {
    const float v[9] = {a.x, a.y, a.z, b.x, b.y, b.z, cc.x, cc.y, cc.z};
    for (int i = 0; i < 9; ++i) c[i].push_back(v[i]);
  }
  std::size_t size() const { return c[0].size(); }
  TriangleNormalsView view() const {
    return {c[0].data(), c[1].data(), c[2].data(), c[3].data(), c[4].data(),
            c[5].data(), c[6].data(), c[7].data(), c[8].data(), size()};
  }
  glm::vec3 corner(std::size_t i, int k) const { return {c[3 * k][i], c[3 * k + 1][i], c[3 * k + 2][i]}; }
};

inline std::vector<std::uint32_t> detect_scan(Method m, const TriangleNormalsView& v, glm::vec3 h) {
  std::vector<std::uint8_t> out(v.count);
  detect(m, v, h, out);
  std::vector<std::uint32_t> ids;
  for (std::size_t i = 0; i < v.count; ++i)
    if (out[i]) ids.push_back(std::uint32_t(i));
  return ids;
}

}  // namespace glint::test
