// The per-operation rounding model of the enclosure tests
// (docs/margins.md §7, "Enclosures"): a kernel's float construction re-evaluated in long double
// from the same float inputs, every rounding replaced by a chosen relative
// error of exactly +u or -u of that operation's result (or none, for the
// exact value). Unlike an interval enclosure this keeps the errors'
// correlations: a value used twice carries one error.
#pragma once

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include <glm/vec3.hpp>

namespace glint::test::rounding_model {

using real = long double;
inline constexpr real kU = 0x1p-24L;

// The rounding of each operation in evaluation order: x (1 + sign u), or
// exact when there are no signs.
struct Rounding {
  const std::vector<int>* signs = nullptr;
  std::size_t next = 0;
  real operator()(real x) {
    const std::size_t i = next++;
    return signs ? x * (1 + real((*signs)[i]) * kU) : x;
  }
};

struct R3 {
  real v[3];
};
inline R3 of(glm::vec3 v) { return {{v.x, v.y, v.z}}; }

// normalize() of kernels/reference/geometry.hpp: divide by the largest
// |component| (exact for that one, and its square is 1), sum the squares
// left to right, take the square root, divide.
inline R3 normalized(const R3& in, Rounding& r) {
  int big = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(in.v[i]) > std::fabs(in.v[big])) big = i;
  const real m = std::fabs(in.v[big]);
  R3 s, sq, n;
  for (int i = 0; i < 3; ++i) s.v[i] = i == big ? in.v[i] / m : r(in.v[i] / m);
  for (int i = 0; i < 3; ++i) sq.v[i] = i == big ? real(1) : r(s.v[i] * s.v[i]);
  const real length = r(std::sqrt(r(r(sq.v[0] + sq.v[1]) + sq.v[2])));
  for (int i = 0; i < 3; ++i) n.v[i] = r(s.v[i] / length);
  return n;
}

// dot() of geometry.hpp: (x x' + y y') + z z', each operation rounded.
inline real dot(const R3& a, const R3& b, Rounding& r) {
  return r(r(r(a.v[0] * b.v[0]) + r(a.v[1] * b.v[1])) + r(a.v[2] * b.v[2]));
}

// cross() of geometry.hpp: a.y b.z - a.z b.y, ..., each product and the
// difference rounded.
inline R3 cross(const R3& a, const R3& b, Rounding& r) {
  R3 c;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    c.v[i] = r(r(a.v[j] * b.v[k]) - r(a.v[k] * b.v[j]));
  }
  return c;
}

// a - b, each component rounded.
inline R3 minus(const R3& a, const R3& b, Rounding& r) {
  return {{r(a.v[0] - b.v[0]), r(a.v[1] - b.v[1]), r(a.v[2] - b.v[2])}};
}

// The worst rounding the model allows at one input: the largest need(signs)
// over the signs of `operations` roundings, from a random start, each sign
// flipped in turn when that raises the need (the need is linear in them to
// first order, so two passes reach the worst choice).
template <class Need>
real worst_signs(std::size_t operations, Need need, std::mt19937_64& rng) {
  std::vector<int> signs(operations);
  for (int& x : signs) x = rng() & 1 ? 1 : -1;
  real best = need(signs);
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < signs.size(); ++i) {
      signs[i] = -signs[i];
      const real v = need(signs);
      if (v > best) best = v;
      else signs[i] = -signs[i];
    }
  return best;
}

}  // namespace glint::test::rounding_model
