// CornerTable: the corner normals of a list of triangles, each distinct
// normal stored once (docs/index.md §1, "Shared corners").
//
// A mesh's vertex normal is a corner of about six triangles, and the index
// keeps corner normals twice over: in its records (every filed cap, read by
// the query's kernel once the cap passes) and, for the culled and plain
// scans, in a copy for query_spot. Stored per corner they are 36 bytes a
// triangle, more than prepared `safe`'s 27. Stored as three 4-byte indices
// into a table of distinct normals, in the order the items first use them,
// they are 12 bytes plus about 6 for the table on a welded mesh.
//
// Distinct means distinct bits: two corners share an entry only when their
// three floats are the same bit patterns, so the kernels read exactly the
// floats they would have read from the caller's arrays (-0 and +0 stay
// apart; a NaN is shared only with the same NaN). The search for an earlier
// equal corner looks in one slot of a hash table of 2^16 (each the latest
// distinct normal that hashed there; 256 KB, so it stays in L2), not in all
// of them: a corner whose equal was pushed out is stored again. That costs
// memory, never an answer, and keeps build() to a few nanoseconds a corner
// (the index's build: docs/index.md §1, "Shared corners"); items that
// come in mesh order or in the index's cell order (neighbours in normal
// space, whose corners are mostly the same few vertices) find nearly all
// of their equals. Where sharing would not save memory (at least two
// distinct normals per item: a soup of unrelated normals), the table is
// flat: nine floats per item, no indices.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>

#include "aligned_floats.hpp"
#include "glint/glint.hpp"

namespace glint::detail {

class CornerTable {
 public:
  CornerTable() = default;
  CornerTable(CornerTable&& o) noexcept
      : normals_(std::move(o.normals_)), corners_(std::move(o.corners_)),
        count_(std::exchange(o.count_, 0)), distinct_(std::exchange(o.distinct_, 0)) {}
  CornerTable& operator=(CornerTable&& o) noexcept {
    normals_ = std::move(o.normals_);
    corners_ = std::move(o.corners_);
    count_ = std::exchange(o.count_, 0);
    distinct_ = std::exchange(o.distinct_, 0);
    return *this;
  }
  // Item i is triangle order[i] of tris (triangle i when order is null),
  // for i < count.
  static CornerTable build(const TriangleNormalsView& tris, const std::uint32_t* order, std::size_t count);
  // Item i's nine floats are rows[9 i .. 9 i + 8] (ax, ay, ..., cz), for
  // i < count; a flat table keeps `rows` itself.
  static CornerTable from_rows(AlignedArray<float> rows, std::size_t count);

  std::size_t size() const noexcept { return count_; }
  bool shared() const noexcept { return !corners_.empty(); }
  std::size_t distinct() const noexcept { return distinct_; }  // normals in the table
  std::size_t bytes() const noexcept { return normals_.size() * sizeof(float) + corners_.size() * sizeof(std::uint32_t); }

  // The three floats of corner k (0, 1, 2: a, b, c) of item i.
  const float* corner(std::size_t i, int k) const noexcept {
    return normals_.data() + 3 * (shared() ? std::size_t(corners_[3 * i + std::size_t(k)]) : 3 * i + std::size_t(k));
  }
  // Asks for the lines that say where item i's normals are (shared: its
  // three indices; flat: the normals themselves).
  void prefetch_item(std::size_t i) const noexcept {
    const char* p = shared() ? reinterpret_cast<const char*>(corners_.data() + 3 * i)
                             : reinterpret_cast<const char*>(normals_.data() + 9 * i);
    const std::size_t last = shared() ? 3 * sizeof(std::uint32_t) - 1 : 9 * sizeof(float) - 1;
    __builtin_prefetch(p);
    __builtin_prefetch(p + last);
  }
  // Asks for item i's three normals (shared: reads its indices, so after
  // prefetch_item has had time to bring them).
  void prefetch_normals(std::size_t i) const noexcept {
    if (!shared()) return;
    for (int k = 0; k < 3; ++k) {
      const float* p = corner(i, k);
      __builtin_prefetch(p);
      __builtin_prefetch(p + 2);
    }
  }
  // The byte range of the lines prefetch_item asks for, for items [first, last).
  const void* item_lines(std::size_t first, std::size_t last, std::size_t& bytes) const noexcept {
    const std::size_t per = shared() ? 3 * sizeof(std::uint32_t) : 9 * sizeof(float);
    bytes = (last - first) * per;
    return shared() ? static_cast<const void*>(corners_.data() + 3 * first)
                    : static_cast<const void*>(normals_.data() + 9 * first);
  }
  // Items [first, first + m) as nine SoA arrays (ax, ay, ..., cz).
  void gather(std::size_t first, std::size_t m, float* const out[9]) const noexcept;

 private:
  template <class Corner, class Flat>
  static CornerTable share(std::size_t count, Corner&& corner, Flat&& flat);

  AlignedArray<float> normals_;          // 3 floats per distinct normal (flat: 9 per item)
  AlignedArray<std::uint32_t> corners_;  // 3 indices into normals_ per item; empty: flat
  std::size_t count_ = 0;
  std::size_t distinct_ = 0;
};

}  // namespace glint::detail
