// CornerTable (src/corner_table.hpp): every item reads back exactly the bits
// of its triangle's corners, through corner() and gather(), shared or flat,
// in mesh order, in a shuffled order and past the recent table's reach; a
// welded mesh stores each vertex normal about once; a soup of unrelated
// normals falls back to nine floats an item; Threads::all builds the same
// table.
#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "glint/mesh.hpp"
#include "src/corner_table.hpp"
#include "support/index_soup.hpp"
#include "support/small_run.hpp"
#include "tools/default_scene.hpp"

using glint::detail::CornerTable;
using glint::test::Soup;

namespace {

// small_run() (emulated and sanitized runs): a level-7 sphere for the
// level-8 one and a quarter of the twins.

std::uint32_t bits(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

using Key = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>;

// Distinct corner bit patterns of the soup's triangles (those in `order`).
std::size_t distinct_corners(const Soup& s, const std::vector<std::uint32_t>* order = nullptr) {
  std::set<Key> seen;
  const std::size_t n = order ? order->size() : s.size();
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t i = order ? (*order)[j] : j;
    for (int k = 0; k < 3; ++k) seen.emplace(bits(s.c[3 * k][i]), bits(s.c[3 * k + 1][i]), bits(s.c[3 * k + 2][i]));
  }
  return seen.size();
}

// Every item's nine floats, bit for bit, through corner() and gather().
void check_round_trip(const CornerTable& t, const Soup& s, const std::vector<std::uint32_t>* order) {
  REQUIRE(t.size() == (order ? order->size() : s.size()));
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const std::size_t tri = order ? (*order)[i] : i;
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) wrong += bits(t.corner(i, k)[c]) != bits(s.c[3 * k + c][tri]);
  }
  CHECK(wrong == 0);
  // gather() of ragged chunks at odd offsets.
  std::vector<float> soa[9];
  for (auto& a : soa) a.resize(777);
  float* out[9];
  for (int c = 0; c < 9; ++c) out[c] = soa[c].data();
  wrong = 0;
  for (std::size_t first = 0, m = 0; first < t.size(); first += m) {
    m = std::min<std::size_t>(777 - first % 5, t.size() - first);
    t.gather(first, m, out);
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t tri = order ? (*order)[first + j] : first + j;
      for (int c = 0; c < 9; ++c) wrong += bits(soa[c][j]) != bits(s.c[c][tri]);
    }
  }
  CHECK(wrong == 0);
}

Soup welded_sphere(int level) {
  const auto m = glint::tools::bumpy_sphere(level);
  Soup s;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3)
    s.push(m.normals[m.indices[t]], m.normals[m.indices[t + 1]], m.normals[m.indices[t + 2]]);
  return s;
}

}  // namespace

TEST_CASE("corner table: a welded mesh shares its vertices' normals, and reads back bit for bit") {
  const Soup s = welded_sphere(5);  // 20,480 triangles, 10,242 vertices
  const std::size_t exact = distinct_corners(s);
  const CornerTable t = CornerTable::build(s.view(), nullptr, s.size());
  CHECK(t.shared());
  CHECK(t.distinct() >= exact);
  CHECK(double(t.distinct()) <= 1.02 * double(exact));  // mesh order: nearly every equal corner found
  CHECK(t.index_bytes() == 2);  // at most 2^16 normals
  CHECK(t.bytes() == 6 * s.size() + 12 * t.distinct());
  check_round_trip(t, s, nullptr);
}

TEST_CASE("corner table: items in another order, and more distinct normals than the recent table holds") {
  // 1.3M triangles of a level-8 sphere (655K vertices, ten times the recent
  // table; small: 328K of level 7) in a shuffled order: equal corners far apart are stored twice,
  // never read back wrong; in cell-like order (sorted by the first corner's
  // direction) most are found.
  const Soup s = welded_sphere(glint::test::small_run() ? 7 : 8);
  std::vector<std::uint32_t> order(s.size());
  std::iota(order.begin(), order.end(), 0u);
  std::mt19937_64 rng(7);
  std::shuffle(order.begin(), order.end(), rng);
  const CornerTable shuffled = CornerTable::build(s.view(), order.data(), order.size());
  check_round_trip(shuffled, s, &order);
  // A subset, by a sort on the corners' longitude band and latitude: a
  // coarse stand-in for the index's cell order.
  std::vector<std::uint32_t> sorted(order.begin(), order.begin() + std::ptrdiff_t(order.size() / 2));
  const auto band = [&](std::uint32_t i) {
    const double lat = std::asin(std::clamp<double>(s.c[2][i], -1, 1)), lon = std::atan2(s.c[1][i], s.c[0][i]);
    return std::pair<int, double>(int(std::floor(lat * 64)), lon);
  };
  std::sort(sorted.begin(), sorted.end(), [&](std::uint32_t a, std::uint32_t b) { return band(a) < band(b); });
  const CornerTable banded = CornerTable::build(s.view(), sorted.data(), sorted.size());
  check_round_trip(banded, s, &sorted);
  CHECK(banded.shared());
  CHECK(banded.index_bytes() == 4);  // more than 2^16 normals
  CHECK(banded.bytes() == 12 * banded.size() + 12 * banded.distinct());
  const std::size_t exact = distinct_corners(s, &sorted);
  CHECK(banded.distinct() >= exact);
  CHECK(double(banded.distinct()) <= 1.05 * double(exact));
  MESSAGE("shuffled: ", shuffled.distinct(), " distinct for ", shuffled.size(), " items (shared ", shuffled.shared(),
          "); banded: ", banded.distinct(), " for ", banded.size(), " (", exact, " distinct bit patterns)");
}

TEST_CASE("corner table: from rows (the index's records) equals the table built from the arrays") {
  const Soup s = welded_sphere(6);
  for (const bool soup : {false, true}) {
    Soup src = s;
    if (soup) {  // unrelated normals: flat, the rows kept as they are
      std::mt19937_64 rng(5);
      std::normal_distribution<float> g;
      for (auto& c : src.c)
        for (float& f : c) f = g(rng);
    }
    std::vector<std::uint32_t> order(src.size());
    std::iota(order.begin(), order.end(), 0u);
    std::mt19937_64 rng(9);
    std::shuffle(order.begin(), order.end() - std::ptrdiff_t(order.size() / 2), rng);  // half shuffled
    glint::detail::AlignedArray<float> rows(9 * order.size());
    for (std::size_t i = 0; i < order.size(); ++i)
      for (int c = 0; c < 9; ++c) rows[9 * i + std::size_t(c)] = src.c[c][order[i]];
    const CornerTable a = CornerTable::build(src.view(), order.data(), order.size());
    const CornerTable b = CornerTable::from_rows(std::move(rows), order.size());
    CAPTURE(soup);
    CHECK(a.shared() == !soup);
    CHECK(b.shared() == a.shared());
    CHECK(b.distinct() == a.distinct());
    CHECK(b.bytes() == a.bytes());
    check_round_trip(a, src, &order);
    check_round_trip(b, src, &order);
  }
}

// The sharing pass runs in segments of 2^18 items, each with a recent table
// of its own (src/corner_table.cpp), so that Threads::all can run them on
// oneTBB's workers: the table is the same, index for index, either way.
// Welded over several segments, a segment's restart stores few normals
// again; a first segment of unrelated normals stops at two distinct an item
// and runs again to its end when the whole table stays shared; a soup over
// several segments is flat either way.
TEST_CASE("corner table: segments on worker threads make the calling thread's table") {
  constexpr std::size_t kSegment = std::size_t{1} << 18;
  const auto index_of = [](const CornerTable& t, std::size_t i, int k) { return t.corner(i, k) - t.corner(0, 0); };
  // (Same indices, same width: same() compares bytes() too.)
  const auto same = [&](const CornerTable& a, const CornerTable& b) {
    REQUIRE(a.size() == b.size());
    CHECK(a.shared() == b.shared());
    CHECK(a.distinct() == b.distinct());
    CHECK(a.bytes() == b.bytes());
    if (!a.shared() || !b.shared()) return;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      for (int k = 0; k < 3; ++k) differ += index_of(a, i, k) != index_of(b, i, k);
    CHECK(differ == 0);
  };
  const Soup welded = welded_sphere(glint::test::small_run() ? 7 : 8);  // 327K or 1.3M triangles: 2 or 5 segments
  REQUIRE(welded.size() > kSegment);
  {
    const CornerTable a = CornerTable::build(welded.view(), nullptr, welded.size());
    const CornerTable b = CornerTable::build(welded.view(), nullptr, welded.size(), glint::Threads::all);
    const std::size_t exact = distinct_corners(welded);
    CHECK(a.index_bytes() == 4);
    CHECK(a.distinct() >= exact);
    CHECK(double(a.distinct()) <= 1.02 * double(exact));
    same(a, b);
    check_round_trip(a, welded, nullptr);
    check_round_trip(b, welded, nullptr);
  }
  std::mt19937_64 rng(13);
  std::normal_distribution<float> g;
  const auto random_normal = [&] { return glm::vec3{g(rng), g(rng), g(rng)}; };
  Soup mixed;  // one segment of unrelated normals, then the welded mesh
  for (std::size_t i = 0; i < kSegment; ++i) mixed.push(random_normal(), random_normal(), random_normal());
  for (std::size_t i = 0; i < welded.size(); ++i) mixed.push(welded.corner(i, 0), welded.corner(i, 1), welded.corner(i, 2));
  {
    const CornerTable a = CornerTable::build(mixed.view(), nullptr, mixed.size());
    const CornerTable b = CornerTable::build(mixed.view(), nullptr, mixed.size(), glint::Threads::all);
    CHECK(a.index_bytes() == 4);  // 3 x 2^18 + ~welded / 2 distinct: under two an item
    CHECK(a.distinct() >= 3 * kSegment + distinct_corners(welded));
    same(a, b);
    check_round_trip(a, mixed, nullptr);
    check_round_trip(b, mixed, nullptr);
  }
  Soup repeated;  // a small welded mesh 16 times over two segments: 2-byte indices
  const Soup small_sphere = welded_sphere(5);
  for (int r = 0; r < 16; ++r)
    for (std::size_t i = 0; i < small_sphere.size(); ++i)
      repeated.push(small_sphere.corner(i, 0), small_sphere.corner(i, 1), small_sphere.corner(i, 2));
  REQUIRE(repeated.size() > kSegment);
  {
    const CornerTable a = CornerTable::build(repeated.view(), nullptr, repeated.size());
    const CornerTable b = CornerTable::build(repeated.view(), nullptr, repeated.size(), glint::Threads::all);
    CHECK(a.index_bytes() == 2);
    // Each segment stores them again, and a normal whose slot another one
    // took stores again at each repetition (about 8% of them, 25 times).
    CHECK(a.distinct() >= 2 * distinct_corners(small_sphere));
    CHECK(a.distinct() <= 65536);
    same(a, b);
    check_round_trip(a, repeated, nullptr);
    check_round_trip(b, repeated, nullptr);
  }
  Soup soup;  // unrelated normals over two segments and a bit
  for (std::size_t i = 0; i < 2 * kSegment + 1000; ++i) soup.push(random_normal(), random_normal(), random_normal());
  {
    const CornerTable a = CornerTable::build(soup.view(), nullptr, soup.size());
    const CornerTable b = CornerTable::build(soup.view(), nullptr, soup.size(), glint::Threads::all);
    CHECK_FALSE(a.shared());
    CHECK(a.bytes() == 36 * soup.size());
    same(a, b);
    check_round_trip(b, soup, nullptr);
  }
}

TEST_CASE("corner table: signed zeros, NaN payloads and infinities are kept apart by their bits") {
  Soup s;
  const float nan1 = std::bit_cast<float>(0x7fc00001u), nan2 = std::bit_cast<float>(0x7fc00002u);
  const float inf = std::numeric_limits<float>::infinity();
  for (int rep = 0; rep < 50; ++rep) {
    s.push({0.0f, 0.0f, 1.0f}, {-0.0f, 0.0f, 1.0f}, {0.0f, -0.0f, 1.0f});
    s.push({nan1, 0, 1}, {nan2, 0, 1}, {nan1, 0, 1});
    s.push({inf, 0, 0}, {-inf, 0, 0}, {0, 0, -0.0f});
  }
  const CornerTable t = CornerTable::build(s.view(), nullptr, s.size());
  CHECK(t.shared());
  CHECK(t.distinct() == 8);  // (0,0,1) (-0,0,1) (0,-0,1) (nan1..) (nan2..) (inf..) (-inf..) (0,0,-0)
  check_round_trip(t, s, nullptr);
  // Twins that differ only in a zero's sign, or a NaN's payload, meet in the
  // same slot of the recent table only now and then (a hash collision):
  // there only the comparison keeps them apart. Of these 2^20 pairs (half
  // of each kind) 21 meet there (13 zero twins, 8 NaN twins; the small run's
  // 2^18, 5); items (A, B, A) and (A, A, A) keep the table shared (one
  // distinct normal an item).
  Soup twins;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int j = 0; j < (glint::test::small_run() ? 1 << 18 : 1 << 20); ++j) {
    const float x = u(rng), z = u(rng);
    const glm::vec3 a = j % 2 ? glm::vec3{x, 0.0f, z} : glm::vec3{nan1, x, z};
    const glm::vec3 b = j % 2 ? glm::vec3{x, -0.0f, z} : glm::vec3{nan2, x, z};
    twins.push(a, b, a);
    twins.push(a, a, a);
  }
  const CornerTable tw = CornerTable::build(twins.view(), nullptr, twins.size());
  CHECK(tw.shared());
  CHECK(tw.distinct() >= twins.size());  // both of every pair
  check_round_trip(tw, twins, nullptr);
}

TEST_CASE("corner table: a soup of unrelated normals is flat, nine floats an item") {
  Soup s;
  std::mt19937_64 rng(3);
  std::normal_distribution<float> g;
  for (int i = 0; i < 5000; ++i) s.push({g(rng), g(rng), g(rng)}, {g(rng), g(rng), g(rng)}, {g(rng), g(rng), g(rng)});
  const CornerTable t = CornerTable::build(s.view(), nullptr, s.size());
  CHECK_FALSE(t.shared());
  CHECK(t.bytes() == 36 * s.size());
  check_round_trip(t, s, nullptr);
  // Flat shading (three equal corners, faces apart): one normal an item, shared.
  Soup flat;
  for (int i = 0; i < 5000; ++i) {
    const glm::vec3 n{g(rng), g(rng), g(rng)};
    flat.push(n, n, n);
  }
  const CornerTable f = CornerTable::build(flat.view(), nullptr, flat.size());
  CHECK(f.shared());
  CHECK(f.distinct() == flat.size());
  CHECK(f.bytes() == 18 * flat.size());  // 2-byte indices
  check_round_trip(f, flat, nullptr);
  // 2-byte indices while they reach every normal: 2^16 distinct normals
  // (indices up to 65,535) are narrow, one more is not.
  for (const std::size_t n : {std::size_t{1} << 16, (std::size_t{1} << 16) + 1}) {
    while (flat.size() < n) {
      const glm::vec3 m{g(rng), g(rng), g(rng)};
      flat.push(m, m, m);
    }
    const CornerTable w = CornerTable::build(flat.view(), nullptr, n);
    CAPTURE(n);
    CHECK(w.distinct() == n);
    CHECK(w.index_bytes() == (n <= 65536 ? 2u : 4u));
    CHECK(w.bytes() == (n <= 65536 ? 18 : 24) * n);
    check_round_trip(w, flat, nullptr);
  }
  // Empty.
  const CornerTable e = CornerTable::build(Soup{}.view(), nullptr, 0);
  CHECK(e.size() == 0);
  CHECK(e.bytes() == 0);
}
