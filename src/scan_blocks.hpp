// The culled scan of NormalIndex's IndexStrategy::scan (docs/index.md §1,
// "The scan's blocks"; the proof in docs/index.md §2): every triangle prepared in an order
// where neighbours have similar filing caps, cut into blocks with one
// bounding cap each, so that a query scans only the blocks whose cap holds
// dir(h), and the tail of triangles that have no single cap.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "glint/glint.hpp"
#include "glint/mesh.hpp"  // Threads
#include "index_filing.hpp"
#include "ranked_ids.hpp"

namespace glint::detail {

// Triangles per block: four AVX-512 frame steps, and a block's test (a
// double dot product) costs about a triangle's scan.
inline constexpr std::size_t kScanBlockSize = 64;

struct ScanBlocks {
  // order[k] is the triangle at scan position k, for the `positions`
  // positions. Positions [0, blocked) are the blocks; [blocked, positions)
  // the tail, ascending triangles. Empty when in_order(): the identity (4
  // bytes a triangle the plain scan no longer keeps).
  std::vector<std::uint32_t> order;
  // The same in 16 bits once narrow() has run on a mesh of at most 2^16
  // triangles (order is then empty).
  std::vector<std::uint16_t> narrow_order;
  std::size_t positions = 0;
  std::size_t blocked = 0;
  // The triangles detect() accepts for every h, ascending, and in no
  // position: a corner that is zero or not finite (the prepared forms
  // encode such a triangle to accept always: kernels/prepared_layout.hpp).
  // The query merges them into its hits without scanning them; on the
  // decimated dragons (924 of 202K triangles, a corner normal zero) they were
  // 83% of a safe query's hits (docs/index.md §1, "The scan's blocks").
  // Empty for the plain scan, whose positions are the triangles.
  RankedIds always;
  // Block b holds positions [first[b], first[b + 1]) (first has one entry
  // more). Blocks come in groups of one prepared route (prepared::Route),
  // consecutive: a side route's group holds consecutive entries of that side
  // table from group_entry. Each block's cap: a float centre (x, y, z) and
  // the square of its chord limit (limit2, +inf: every h passes); the query
  // scans the block when |h - centre|^2 <= limit2 (dispatch's chord_tests).
  std::vector<std::uint32_t> first;
  struct Group {
    std::uint8_t route;
    std::uint32_t first_block, end_block;
    std::uint32_t entry;  // side routes: the side table entry of its first position
  };
  std::vector<Group> groups;
  std::vector<float> x, y, z, limit2;

  std::size_t blocks() const { return limit2.size(); }
  std::size_t triangles() const { return positions + always.size(); }
  // The positions are the triangles (no block, none left out): the plain
  // scan, which is also what plan() returns when it finds no block to make.
  bool in_order() const { return blocked == 0 && always.empty(); }
  std::size_t bytes() const;
  // order as narrow_order where every triangle fits in 16 bits (after
  // prepare() has read order).
  void narrow();
  // The triangles at positions p[0, m), in place.
  void triangles_at(std::uint32_t* p, std::size_t m) const {
    if (!narrow_order.empty())
      for (std::size_t j = 0; j < m; ++j) p[j] = narrow_order[p[j]];
    else if (!order.empty())
      for (std::size_t j = 0; j < m; ++j) p[j] = order[p[j]];
  }

  // The scan order and blocks for the triangles of `filings` (filed for
  // `method`): those with one cap grouped by route, sorted by the cap's radius class (octaves,
  // merged by an estimate of the blocks' spread: scan_blocks.cpp), then by where
  // its centre lies (cube face, Hilbert order on a 1024 x 1024 grid), cut into
  // blocks of up to 64 within each route, class and face, each with a cap measured from a centre that
  // makes it narrow (the members' minimax); the rest (no cap, or two pieces
  // of the region its kernel tests) is the tail, but for `always` (read
  // from `tris`, the triangles filed).
  // With Threads::all the sort and the blocks' caps run on oneTBB's workers
  // (the same blocks either way).
  static ScanBlocks plan(Method method, const Filings& filings, const TriangleNormalsView& tris,
                         Threads threads = Threads{});
  // Every triangle in scan order, as the tail alone (a plain scan).
  static ScanBlocks plain(std::size_t n);
  // After prepare() of the triangles in scan order: each side group's first
  // entry. Throws std::logic_error unless the side tables hold exactly the
  // side blocks' positions besides the tail's (the same kernels route the
  // same floats the same way; the query relies on it).
  void bind(const Prepared& prepared);
  // A query's estimated cost in prepared-scan triangles of `method`, over a
  // fixed set of 128 directions spread evenly on the sphere.
  double estimated_cost(Method method) const;
};

// hits = the ascending triangles whose prepared byte (prepared: the
// triangles in blocks.order) is nonzero for the unit h, and blocks.always;
// the blocks whose cap misses dir(h) are skipped, so the answer equals the
// full scan's.
void scan_blocks(const ScanBlocks& blocks, const Prepared& prepared, const float unit_h[3],
                 std::vector<std::uint32_t>& hits);

// Triangle t has a corner that is zero or not finite (reference::triangle_at
// says it is not valid): prepare encodes it to accept every h, so detect()
// says 1 and place() outside_crossing for every h.
bool always_hit(const TriangleNormalsView& tris, std::size_t t);

// The limit2 of a block whose cap has radius `radius` around its unit
// double centre (+inf from pi - 1e-6 on, and for NaN): every float unit h
// (as reference::normalize makes them) whose direction lies in that cap
// passes the float chord test against the centre rounded to float
// (docs/index.md §2, "Why skipping a block is exact").
float block_limit2(double radius);

// Sorts distinct indices below n (a two-level bitmap, per thread).
void sort_by_bitmap(std::size_t n, std::vector<std::uint32_t>& hits);

}  // namespace glint::detail
