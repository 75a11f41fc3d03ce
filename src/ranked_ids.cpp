// The always-hit merge (src/ranked_ids.hpp).
#include "ranked_ids.hpp"

#include <algorithm>
#include <cassert>
#include <cstring>
#include <stdexcept>

namespace glint::detail {

RankedIds::RankedIds(const std::vector<std::uint32_t>& ids, std::size_t n) : size_(ids.size()) {
  if (ids.empty()) return;
  ids_.assign(ids.size() + kCopy, 0);
  std::copy(ids.begin(), ids.end(), ids_.begin());
  const std::size_t words = (n + 63) / 64;
  words_.assign(words, 0);
  before_.assign(words, 0);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (ids[k] >= n || (k > 0 && ids[k] <= ids[k - 1]))
      throw std::logic_error("glint::detail::RankedIds: ids not ascending below n");
    words_[ids[k] >> 6] |= std::uint64_t{1} << (ids[k] & 63);
  }
  std::uint32_t count = 0;
  for (std::size_t w = 0; w < words; ++w) {
    before_[w] = count;
    count += std::uint32_t(__builtin_popcountll(words_[w]));
  }
}

std::size_t RankedIds::bytes() const {
  return ids_.size() * sizeof(std::uint32_t) + words_.size() * sizeof(std::uint64_t) +
         before_.size() * sizeof(std::uint32_t);
}

// Forward into a per-thread buffer. Hit j lands at j + rank(hit j), and the
// ids between it and the previous hit just before it: one copy of kCopy
// entries moves them whatever their number (rarely more: the rest is a
// second copy), and what it writes past them the next copy or hit
// overwrites. Each hit's place is its own popcount, so the hits do not wait
// on one another: a merge from the back, one select per entry, waited on
// each comparison (about 2 ns an entry on the 202K dragon, 924 always-hit
// triangles and ~190 others a query), and a search for each hit's place
// mispredicted its loop exits.
namespace {

// The merge itself, inlined into each of the two entry points below.
[[gnu::always_inline]] inline void merge(const RankedIds& ids, const std::uint32_t* more, std::size_t size,
                                         std::vector<std::uint32_t>& hits) {
  constexpr std::size_t kCopy = RankedIds::kCopy;
  const std::size_t h = hits.size(), total = h + size;
  thread_local std::vector<std::uint32_t> merged;
  if (merged.size() < total + kCopy) merged.resize(total + kCopy);
  std::uint32_t* const out = merged.data();
  std::size_t taken = 0;  // ids placed so far
  for (std::size_t j = 0; j < h; ++j) {
    const std::uint32_t t = hits[j];
    const std::size_t r = ids.rank(t);
    assert(r >= taken && (j == 0 || hits[j - 1] < t));  // ascending hits (else r - taken wraps)
    std::memcpy(out + taken + j, more + taken, kCopy * sizeof(std::uint32_t));
    if (r - taken > kCopy)
      std::memcpy(out + taken + j + kCopy, more + taken + kCopy, (r - taken - kCopy) * sizeof(std::uint32_t));
    out[j + r] = t;
    taken = r;
  }
  std::memcpy(out + taken + h, more + taken, (size - taken) * sizeof(std::uint32_t));
  hits.resize(total);
  std::memcpy(hits.data(), out, total * sizeof(std::uint32_t));
}

#if defined(__x86_64__) || defined(__i386__)
// The library is built for any x86-64, where __builtin_popcountll is a
// call into libgcc (2.7% of a safe query on the 202K dragon, perf): the
// same merge with the popcnt instruction, where the CPU has it.
[[gnu::target("popcnt")]] void merge_popcnt(const RankedIds& ids, const std::uint32_t* more, std::size_t size,
                                             std::vector<std::uint32_t>& hits) {
  merge(ids, more, size, hits);
}
bool has_popcnt() {
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("popcnt") != 0;
  }();
  return has;
}
#endif

}  // namespace

void RankedIds::merge_into(std::vector<std::uint32_t>& hits) const {
  if (size_ == 0) return;
#if defined(__x86_64__) || defined(__i386__)
  if (has_popcnt()) return merge_popcnt(*this, ids_.data(), size_, hits);
#endif
  merge(*this, ids_.data(), size_, hits);
}

}  // namespace glint::detail
