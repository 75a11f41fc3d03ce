// parallel_ranges: oneTBB's parallel_for over [0, n), with the ordering it
// guarantees spelled out in atomics that ThreadSanitizer can see.
//
// oneTBB orders the caller's writes before every range's body, and every
// body before parallel_for returns. That ordering lives in libtbb's task
// scheduler, and Debian's libtbb is not built with -fsanitize=thread, so TSan
// does not see it: a worker fills its part of an output, the caller reads it
// after the join, and TSan reports a race. tests/tsan.supp hides reports
// whose stacks pass through libtbb, but the worker's stack is an old one by
// the time the caller reads, and when TSan's history has lost it the report
// has no libtbb frame to match (CI failed on exactly this, in the index's
// threaded build). So every parallel loop of the library goes through here:
// the caller's release store of `started` is acquired by each range, and each
// range's release increment of `done` is acquired by the caller after the
// loop (a read-modify-write continues the release sequence, so one counter
// carries every range's writes). Two atomics, not one: a range acquires only
// what the caller released, never another range's increment, so TSan still
// sees two ranges that touch the same memory as unordered, as they are. The
// increment runs even when f throws (the caller then unwinds through what
// the ranges wrote). The cost is two atomic operations per range, and a range
// here is hundreds to thousands of triangles.
#pragma once

#include <atomic>
#include <cstddef>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include "glint/mesh.hpp"  // Threads

namespace glint::detail {

// f(begin, end) over pieces of [0, n), on oneTBB's workers and the calling
// thread; a piece is split only while it is longer than `grain` (oneTBB
// halves it, so pieces of a longer [0, n) are grain / 2 or more). Returns
// after every piece has run; their writes are visible to the caller (as
// they are by oneTBB, and now to TSan).
template <class F>
void parallel_ranges(std::size_t n, std::size_t grain, F&& f) {
  std::atomic<bool> started{false};
  std::atomic<std::size_t> done{0};
  started.store(true, std::memory_order_release);
  done.store(0, std::memory_order_release);  // (TSan: no clock left at this stack address by an earlier call)
  struct Finished {
    std::atomic<std::size_t>& done;
    ~Finished() { done.fetch_add(1, std::memory_order_release); }
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain), [&](const tbb::blocked_range<std::size_t>& r) {
    (void)started.load(std::memory_order_acquire);
    const Finished finished{done};
    f(r.begin(), r.end());
  });
  (void)done.load(std::memory_order_acquire);
}

// f(begin, end) over [0, n): all of it on the calling thread when `threads`
// says so or n < 2 * grain (no split would be made), else parallel_ranges.
template <class F>
void for_ranges(std::size_t n, Threads threads, std::size_t grain, F&& f) {
  if (threads == Threads::calling || n < 2 * grain) return f(std::size_t{0}, n);
  parallel_ranges(n, grain, f);
}

}  // namespace glint::detail
