// CornerTable::build: one pass over the items' corners, each looked up by
// its bits among the recent distinct normals (src/corner_table.hpp).
#include "corner_table.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <vector>

#include "parallel_ranges.hpp"

namespace glint::detail {
namespace {

// Recent distinct normals the search remembers: 2^16 slots of 4 bytes (256
// KB), so the table stays in L2 next to the items' own lines.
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

// Items per segment of the sharing pass. Each segment has a recent table of
// its own, which starts empty, so the segments run in any order, on any
// thread, and the table is the same whatever `Threads` says; a segment's
// first use of a normal the segment before it had is stored again (on the
// index's 983K records, 4 segments: about 1% more normals, 0.2% more of the
// index's memory).
constexpr std::size_t kSegment = std::size_t{1} << 18;

// A table of at most this many normals keeps 2-byte indices.
constexpr std::size_t kNarrowNormals = std::size_t{1} << 16;

// Items [first, last): their distinct normals in out.normals and, in
// corners, their corners' indices into those plus out.base. Stops
// (out.stopped) before an item once `limit` floats are stored.
struct Segment {
  std::vector<float> normals;
  std::uint32_t base = 0;  // added to the indices written (the calling thread knows the offset)
  bool stopped = false;
};

template <class Corner>
void share_segment(std::size_t first, std::size_t last, Corner& corner, std::uint32_t* corners, std::size_t limit,
                   Segment& out) {
  out.normals.clear();
  out.normals.reserve(std::min<std::size_t>(limit, 3 * (last - first)));  // a welded mesh's ~1/2 an item, with room
  out.stopped = false;
  std::vector<std::uint32_t> recent(std::size_t{1} << kRecentBits, 0);  // distinct index + 1; 0: empty
  std::vector<float>& normals = out.normals;
  for (std::size_t i = first; i < last; ++i) {
    if (normals.size() >= limit) {
      out.stopped = true;
      return;
    }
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
      corners[3 * i + std::size_t(k)] = e - 1 + out.base;
    }
  }
}

}  // namespace

// The shared table of `count` items whose corner k of item i is
// corner(i, k) (three floats); flat() when sharing saves nothing.
template <class Corner, class Flat>
CornerTable CornerTable::share(std::size_t count, Threads threads, Corner&& corner, Flat&& flat) {
  CornerTable t;
  t.count_ = count;
  if (count == 0) return t;
  // Shared, while indices fit in 32 bits and sharing saves memory (fewer
  // than two distinct normals per item: 12 + 12 x distinct / items bytes
  // against 36).
  if (count <= std::numeric_limits<std::uint32_t>::max() / 3) {
    AlignedArray<std::uint32_t> corners(3 * count);
    const std::size_t segments = (count + kSegment - 1) / kSegment;
    std::vector<Segment> seg(segments);
    const auto items = [&](std::size_t s) { return std::min(count, (s + 1) * kSegment) - s * kSegment; };
    // A segment stops at two distinct normals an item: flat is then likely,
    // and the rest of its pass would grow `normals` past 24 bytes an item
    // for nothing. Whether it is flat is the whole table's sum.
    const auto run = [&](std::size_t s, std::size_t limit) {
      share_segment(s * kSegment, s * kSegment + items(s), corner, corners.data(), limit, seg[s]);
    };
    // The calling thread, in order, writes each segment's indices with its
    // offset so far (the final one unless a segment before it stopped);
    // workers write them local, and place() below moves them.
    const auto run_all = [&](auto&& limit_of) {
      if (threads == Threads::calling || segments < 2) {
        std::size_t so_far = 0;
        for (std::size_t s = 0; s < segments; ++s) {
          if (const std::size_t limit = limit_of(s)) seg[s].base = std::uint32_t(so_far / 3), run(s, limit);
          so_far += seg[s].normals.size();
        }
        return;
      }
      parallel_ranges(segments, 1, [&](std::size_t b, std::size_t e) {
        for (std::size_t s = b; s < e; ++s)
          if (const std::size_t limit = limit_of(s)) seg[s].base = 0, run(s, limit);
      });
    };
    const std::size_t flat_at = 6 * count;  // floats: two distinct normals an item
    run_all([&](std::size_t s) { return 6 * items(s); });
    // A stopped segment counts its 2 x items, a lower bound; below the
    // table's limit with one stopped, the stopped ones run to their end.
    std::size_t floats = 0;
    bool any_stopped = false;
    for (const Segment& g : seg) floats += g.normals.size(), any_stopped |= g.stopped;
    if (floats < flat_at && any_stopped) {
      run_all([&](std::size_t s) { return seg[s].stopped ? 9 * items(s) + 1 : std::size_t{0}; });
      floats = 0;
      for (const Segment& g : seg) floats += g.normals.size();
    }
    if (floats < flat_at) {
      // Each segment's normals at its offset, its indices moved by it.
      std::vector<std::size_t> offset(segments + 1, 0);
      for (std::size_t s = 0; s < segments; ++s) offset[s + 1] = offset[s] + seg[s].normals.size();
      t.normals_ = AlignedArray<float>(floats);
      // Two-byte indices where they reach every normal.
      const bool narrow = floats / 3 <= kNarrowNormals;
      if (narrow) t.narrow_ = AlignedArray<std::uint16_t>(3 * count);
      const auto place = [&](std::size_t b, std::size_t e) {
        for (std::size_t s = b; s < e; ++s) {
          if (!seg[s].normals.empty())
            std::memcpy(t.normals_.data() + offset[s], seg[s].normals.data(), seg[s].normals.size() * sizeof(float));
          const std::uint32_t move = std::uint32_t(offset[s] / 3) - seg[s].base;
          const std::size_t first = 3 * s * kSegment, end = first + 3 * items(s);
          if (narrow)
            for (std::size_t j = first; j < end; ++j) t.narrow_[j] = std::uint16_t(corners[j] + move);
          else if (move)
            for (std::size_t j = first; j < end; ++j) corners[j] += move;
          std::vector<float>().swap(seg[s].normals);
        }
      };
      for_ranges(segments, threads, 1, place);
      if (!narrow) t.wide_ = std::move(corners);
      t.index_bytes_ = narrow ? 2 : 4;
      t.distinct_ = floats / 3;
      return t;
    }
  }
  t.normals_ = flat();  // nine floats per item in a row
  t.distinct_ = 3 * count;
  return t;
}

CornerTable CornerTable::build(const TriangleNormalsView& tris, const std::uint32_t* order, std::size_t count,
                               Threads threads) {
  const float* src[9] = {tris.ax, tris.ay, tris.az, tris.bx, tris.by, tris.bz, tris.cx, tris.cy, tris.cz};
  const auto triangle = [&](std::size_t i) { return order ? std::size_t(order[i]) : i; };
  return share(
      count, threads,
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

CornerTable CornerTable::from_rows(AlignedArray<float> rows, std::size_t count, Threads threads) {
  const float* r = rows.data();
  return share(
      count, threads, [&](std::size_t i, int k, float f[3]) { std::memcpy(f, r + 9 * i + 3 * std::size_t(k), 3 * sizeof(float)); },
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
