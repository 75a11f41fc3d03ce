// Internal: an ascending set of triangle indices with a rank table, merged
// into a query's ascending hits (the triangles every h hits, which the
// index's queries add without scanning: src/scan_blocks.hpp, ScanBlocks::
// always, and NormalIndex's cells; docs/index.md §1, "The scan's blocks").
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace glint::detail {

class RankedIds {
 public:
  RankedIds() = default;
  // ids: ascending, distinct, each below n.
  RankedIds(const std::vector<std::uint32_t>& ids, std::size_t n);

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::span<const std::uint32_t> ids() const { return {ids_.data(), size_}; }
  std::size_t bytes() const;

  // How many of the ids are below t (t < n).
  [[gnu::always_inline]] std::size_t rank(std::uint32_t t) const {
    if (size_ == 0) return 0;  // (no table)
    const std::size_t w = t >> 6;
    const std::uint64_t below = (std::uint64_t{1} << (t & 63)) - 1;
    return before_[w] + std::size_t(__builtin_popcountll(words_[w] & below));
  }

  // hits = hits and the ids, ascending; hits must be ascending, below n, and
  // share no index with the ids. Through a per-thread buffer as large as the
  // largest answer merged on that thread (kept, like the sort's bitmap, and
  // not counted in NormalIndex::memory_bytes()).
  void merge_into(std::vector<std::uint32_t>& hits) const;

  // Entries every copy of merge_into moves, whether or not they are there.
  static constexpr std::size_t kCopy = 16;

 private:
  std::vector<std::uint32_t> ids_;     // size_ + kCopy (the copies read past the last)
  std::vector<std::uint64_t> words_;   // bit t % 64 of word t / 64: t is an id
  std::vector<std::uint32_t> before_;  // ids below 64 w
  std::size_t size_ = 0;
};

}  // namespace glint::detail
