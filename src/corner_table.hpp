// CornerTable: the corner normals of a list of triangles, each distinct
// normal stored once (docs/index.md §1, "Shared corners").
//
// A mesh's vertex normal is a corner of about six triangles, and the index
// keeps corner normals twice over: in its records (every filed cap, read by
// the query's kernel once the cap passes) and, for the culled and plain
// scans, in a copy for query_spot. Stored per corner they are 36 bytes a
// triangle, more than prepared `safe`'s 27. Stored as three 4-byte indices
// into a table of distinct normals, in the order the items first use them,
// they are 12 bytes plus about 6 for the table on a welded mesh (6 bytes
// of 2-byte indices when the table has at most 2^16 normals).
//
// Distinct means distinct bits: two corners share an entry only when their
// three floats are the same bit patterns, so the kernels read exactly the
// floats they would have read from the caller's arrays (-0 and +0 stay
// apart; a NaN is shared only with the same NaN). The search for an earlier
// equal corner looks in one slot of a hash table of 2^16 (each the latest
// distinct normal that hashed there; 256 KB, so it stays in L2), not in all
// of them: a corner whose equal was pushed out is stored again. The pass
// runs in segments of 2^18 items, each starting with an empty table, so
// that Threads::all can run them on oneTBB's workers and the table is the
// same whoever runs it. That costs memory, never an answer, and keeps
// build() to a few nanoseconds a corner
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
#include "glint/mesh.hpp"  // Threads

namespace glint::detail {

class CornerTable {
 public:
  CornerTable() = default;
  CornerTable(CornerTable&& o) noexcept
      : normals_(std::move(o.normals_)), wide_(std::move(o.wide_)), narrow_(std::move(o.narrow_)),
        count_(std::exchange(o.count_, 0)), distinct_(std::exchange(o.distinct_, 0)),
        index_bytes_(std::exchange(o.index_bytes_, 0)) {}
  CornerTable& operator=(CornerTable&& o) noexcept {
    normals_ = std::move(o.normals_);
    wide_ = std::move(o.wide_);
    narrow_ = std::move(o.narrow_);
    count_ = std::exchange(o.count_, 0);
    distinct_ = std::exchange(o.distinct_, 0);
    index_bytes_ = std::exchange(o.index_bytes_, 0);
    return *this;
  }
  // Item i is triangle order[i] of tris (triangle i when order is null),
  // for i < count.
  static CornerTable build(const TriangleNormalsView& tris, const std::uint32_t* order, std::size_t count,
                           Threads threads = Threads{});
  // Item i's nine floats are rows[9 i .. 9 i + 8] (ax, ay, ..., cz), for
  // i < count; a flat table keeps `rows` itself.
  static CornerTable from_rows(AlignedArray<float> rows, std::size_t count, Threads threads = Threads{});

  std::size_t size() const noexcept { return count_; }
  bool shared() const noexcept { return index_bytes_ != 0; }
  // Bytes per corner index: 2 when the table has at most 2^16 normals (most
  // meshes of under ~100K triangles, as 16-bit index buffers), else 4; 0
  // when flat.
  std::size_t index_bytes() const noexcept { return index_bytes_; }
  std::size_t distinct() const noexcept { return distinct_; }  // normals in the table
  std::size_t bytes() const noexcept {
    return normals_.size() * sizeof(float) + wide_.size() * sizeof(std::uint32_t) + narrow_.size() * sizeof(std::uint16_t);
  }
  // The three floats of corner k (0, 1, 2: a, b, c) of item i.
  const float* corner(std::size_t i, int k) const noexcept { return normals_.data() + 3 * normal_of(3 * i + std::size_t(k)); }
  // Asks for the lines that say where item i's normals are (shared: its
  // three indices; flat: the normals themselves).
  void prefetch_item(std::size_t i) const noexcept {
    const std::size_t per = item_bytes();
    const char* p = static_cast<const char*>(item_base()) + per * i;
    __builtin_prefetch(p);
    __builtin_prefetch(p + per - 1);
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
    bytes = (last - first) * item_bytes();
    return static_cast<const char*>(item_base()) + first * item_bytes();
  }
  // Items [first, first + m) as nine SoA arrays (ax, ay, ..., cz).
  void gather(std::size_t first, std::size_t m, float* const out[9]) const noexcept;

 private:
  template <class Corner, class Flat>
  static CornerTable share(std::size_t count, Threads threads, Corner&& corner, Flat&& flat);
  // Corner j = 3 i + k's normal: its index, or j itself when flat.
  std::size_t normal_of(std::size_t j) const noexcept {
    if (index_bytes_ == 2) return narrow_[j];
    if (index_bytes_ == 4) return wide_[j];
    return j;
  }
  std::size_t item_bytes() const noexcept { return shared() ? 3 * index_bytes_ : 9 * sizeof(float); }
  const void* item_base() const noexcept {
    if (index_bytes_ == 2) return narrow_.data();
    if (index_bytes_ == 4) return wide_.data();
    return normals_.data();
  }

  AlignedArray<float> normals_;          // 3 floats per distinct normal (flat: 9 per item)
  AlignedArray<std::uint32_t> wide_;     // 3 indices into normals_ per item (index_bytes_ 4)
  AlignedArray<std::uint16_t> narrow_;   // the same in 16 bits (index_bytes_ 2)
  std::size_t count_ = 0;
  std::size_t distinct_ = 0;
  std::uint8_t index_bytes_ = 0;         // 0: flat
};

}  // namespace glint::detail
