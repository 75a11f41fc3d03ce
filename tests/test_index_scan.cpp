// NormalIndex's scan (IndexStrategy::scan, and the overflow list of cells):
// the indices it collects block by block from the prepared frame's bytes
// (src/normal_index.cpp, the dispatched nonzero_indices) are exactly the
// kept triangles, on every ISA, for counts around every width the collection
// works in (16, 32, 64 bytes; the 4096-triangle scan block) and for kept
// patterns that are empty, full, single, alternating, dense in one 16-lane
// group, and block by block all or nothing; kept triangles of every kind the
// prepared frame decides in a different place (main pass, cone side table,
// exact side table, accept-all).
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "glint/glint.hpp"
#include "support/index_soup.hpp"

using glint::Method;
using glint::NormalIndex;
using glint::test::detect_scan;
using glint::test::Soup;

namespace {

struct IsaGuard {
  ~IsaGuard() { glint::reset_isa(); }
};

// Corners `polar` radians from axis at azimuths 0, 120 and 240 degrees: a
// triangle holding axis strictly inside.
void push_around(Soup& s, glm::vec3 axis, double polar) {
  const glm::vec3 u = glm::normalize(glm::cross(axis, std::abs(axis.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
  const glm::vec3 w = glm::cross(axis, u);
  glm::vec3 corner[3];
  for (int k = 0; k < 3; ++k) {
    const double az = 2.0943951023931953 * k;
    corner[k] = glm::normalize(float(std::cos(polar)) * axis +
                               float(std::sin(polar)) * (float(std::cos(az)) * u + float(std::sin(az)) * w));
  }
  s.push(corner[0], corner[1], corner[2]);
}

// Triangle i accepts h exactly when kept[i]: around h if kept, around -h if
// not, of a kind chosen by i: wide (no cap a cell could hold: the overflow
// list or the scan), small, degenerate (three equal corners: the cone side
// table) or, when kept, hostile (a zero corner: accepted always).
Soup soup_of(const std::vector<bool>& kept, glm::vec3 h) {
  Soup s;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const glm::vec3 axis = kept[i] ? h : -h;
    switch ((i * 7) % 5) {
      case 0: case 1: push_around(s, axis, 85.0 * 3.14159265358979 / 180); break;
      case 2: push_around(s, axis, 1.0 * 3.14159265358979 / 180); break;
      case 3: s.push(axis, axis, axis); break;
      default:
        if (kept[i]) s.push(glm::vec3(0.0f), axis, axis);
        else push_around(s, axis, 40.0 * 3.14159265358979 / 180);
    }
  }
  return s;
}

std::vector<std::vector<bool>> patterns(std::size_t n, std::mt19937_64& rng) {
  std::vector<std::vector<bool>> p;
  p.emplace_back(n, false);  // none kept
  p.emplace_back(n, true);   // all kept
  std::vector<bool> first(n, false), last(n, false), alternate(n), group(n, false), blocks(n), sparse(n);
  first[0] = true;
  last[n - 1] = true;
  std::bernoulli_distribution rare(0.02);
  for (std::size_t i = 0; i < n; ++i) {
    alternate[i] = i % 2 == 1;
    group[i] = i % 64 >= 16 && i % 64 < 33;   // one full 16-lane group and a lane of the next
    blocks[i] = (i / 64) % 2 == 0;            // 64-byte blocks all kept, then none
    sparse[i] = rare(rng);
  }
  for (auto* q : {&first, &last, &alternate, &group, &blocks, &sparse}) p.push_back(*q);
  return p;
}

std::vector<std::uint32_t> kept_indices(const std::vector<bool>& kept) {
  std::vector<std::uint32_t> ids;
  for (std::size_t i = 0; i < kept.size(); ++i)
    if (kept[i]) ids.push_back(std::uint32_t(i));
  return ids;
}

}  // namespace

TEST_CASE("index scan: ragged counts and all/none/single/dense kept patterns, every ISA") {
  IsaGuard guard;
  std::mt19937_64 rng(23);
  const glm::vec3 h = glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f));
  const std::size_t counts[] = {1, 2, 15, 16, 17, 31, 32, 33, 63, 64, 65, 127, 128, 129, 4095, 4096, 4097, 8192 + 65};
  std::size_t scans = 0;
  for (std::size_t n : counts) {
    for (const std::vector<bool>& kept : patterns(n, rng)) {
      const Soup s = soup_of(kept, h);
      const auto truth = kept_indices(kept);
      for (Method method : {Method::safe, Method::exact}) {
        glint::reset_isa();
        const NormalIndex index = NormalIndex::build(method, s.view());
        scans += index.strategy() == glint::IndexStrategy::scan;
        CAPTURE(n);
        CAPTURE(glint::to_string(method));
        CAPTURE(truth.size());
        // The construction is the oracle: the scan itself must agree with it.
        REQUIRE(detect_scan(method, s.view(), h) == truth);
        for (glint::Isa isa : glint::supported_isas()) {
          glint::force_isa(isa);
          CAPTURE(glint::to_string(isa));
          std::vector<std::uint32_t> hits{7, 7, 7};  // query clears what it is given
          REQUIRE(index.query(h, hits) == truth.size());
          REQUIRE(hits == truth);
        }
      }
    }
  }
  // Mostly wide triangles: the scan strategy, or cells with a long overflow list.
  MESSAGE(scans << " of " << std::size(counts) * 8 * 2 << " indexes chose the scan");
  CHECK(scans > 0);
}
