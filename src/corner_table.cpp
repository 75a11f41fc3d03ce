// CornerTable::build: one pass over the items' corners, each looked up by
// its bits among the recent distinct normals (src/corner_table.hpp).
#include "corner_table.hpp"

#include <cstring>
#include <limits>
#include <vector>

namespace glint::detail {
namespace {

// Recent distinct normals the search remembers: 2^16 slots of 4 bytes, so
// the table stays in a 512 KB L2 next to the items' own lines.
constexpr int kRecentBits = 16;

std::uint32_t bits_of(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

std::uint32_t slot_of(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  std::uint64_t h = (std::uint64_t{x} << 32 | y) * 0x9E3779B97F4A7C15ull;
  h ^= (h >> 29) ^ std::uint64_t{z} * 0xC2B2AE3D27D4EB4Full;
  h *= 0x94D049BB133111EBull;
  return std::uint32_t(h >> (64 - kRecentBits));
}

}  // namespace

// The shared table of `count` items whose corner k of item i is
// corner(i, k) (three floats); flat() when sharing saves nothing.
template <class Corner, class Flat>
CornerTable CornerTable::share(std::size_t count, Corner&& corner, Flat&& flat) {
  CornerTable t;
  t.count_ = count;
  if (count == 0) return t;
  // Shared, while indices fit in 32 bits and sharing saves memory (fewer
  // than two distinct normals per item: 12 + 12 x distinct / items bytes
  // against 36).
  if (count <= std::numeric_limits<std::uint32_t>::max() / 3) {
    std::vector<float> normals;
    normals.reserve(3 * count);  // a welded mesh's ~count / 2 distinct normals, with room
    AlignedArray<std::uint32_t> corners(3 * count);
    std::vector<std::uint32_t> recent(std::size_t{1} << kRecentBits, 0);  // distinct index + 1; 0: empty
    // Flat is certain once 2 x count normals are distinct: stop there (the
    // rest of the pass would be wasted, and `normals` would grow past 24
    // bytes an item).
    const std::size_t flat_at = 6 * count;  // floats
    for (std::size_t i = 0; i < count && normals.size() < flat_at; ++i)
      for (int k = 0; k < 3; ++k) {
        float f[3];
        corner(i, k, f);
        std::uint32_t& slot = recent[slot_of(bits_of(f[0]), bits_of(f[1]), bits_of(f[2]))];
        std::uint32_t e = slot;
        if (e == 0 || std::memcmp(normals.data() + 3 * std::size_t(e - 1), f, sizeof f) != 0) {
          e = std::uint32_t(normals.size() / 3 + 1);
          normals.insert(normals.end(), f, f + 3);
          slot = e;
        }
        corners[3 * i + std::size_t(k)] = e - 1;
      }
    const std::size_t distinct = normals.size() / 3;
    if (normals.size() < flat_at) {
      t.normals_ = AlignedArray<float>(normals.size());
      std::memcpy(t.normals_.data(), normals.data(), normals.size() * sizeof(float));
      t.corners_ = std::move(corners);
      t.distinct_ = distinct;
      return t;
    }
  }
  t.normals_ = flat();  // nine floats per item in a row
  t.distinct_ = 3 * count;
  return t;
}

CornerTable CornerTable::build(const TriangleNormalsView& tris, const std::uint32_t* order, std::size_t count) {
  const float* src[9] = {tris.ax, tris.ay, tris.az, tris.bx, tris.by, tris.bz, tris.cx, tris.cy, tris.cz};
  const auto triangle = [&](std::size_t i) { return order ? std::size_t(order[i]) : i; };
  return share(
      count,
      [&](std::size_t i, int k, float f[3]) {
        const std::size_t tri = triangle(i);
        for (int c = 0; c < 3; ++c) f[c] = src[3 * k + c][tri];
      },
      [&] {
        AlignedArray<float> rows(9 * count);
        for (std::size_t i = 0; i < count; ++i)
          for (int c = 0; c < 9; ++c) rows[9 * i + std::size_t(c)] = src[c][triangle(i)];
        return rows;
      });
}

CornerTable CornerTable::from_rows(AlignedArray<float> rows, std::size_t count) {
  const float* r = rows.data();
  return share(
      count, [&](std::size_t i, int k, float f[3]) { std::memcpy(f, r + 9 * i + 3 * std::size_t(k), 3 * sizeof(float)); },
      [&] { return std::move(rows); });
}

void CornerTable::gather(std::size_t first, std::size_t m, float* const out[9]) const noexcept {
  for (std::size_t j = 0; j < m; ++j)
    for (int k = 0; k < 3; ++k) {
      const float* p = corner(first + j, k);
      out[3 * k][j] = p[0];
      out[3 * k + 1][j] = p[1];
      out[3 * k + 2][j] = p[2];
    }
}

}  // namespace glint::detail
