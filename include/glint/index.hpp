// glint/index.hpp: a normal-space index for static meshes, so that a query
// costs time proportional to its answer instead of a scan of every triangle.
// Included by glint/glint.hpp; may also be included on its own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "glint/glint.hpp"

namespace glint {

// ---------------------------------------------------------------------------
// NormalIndex (docs/index.md)
// ---------------------------------------------------------------------------
//
// In the paper's setting (distant light, distant viewer) one h serves the
// whole mesh, and only a handful of triangles can hold the highlight centre.
// The index files every triangle once, by a cap on the sphere of directions
// proven to hold the region where detect() can answer 1 (docs/index.md): at
// the level of a multi-level cube map (levels of 6 x R x R equal-angle cells,
// R shrinking by sqrt 2 a level from the finest resolution down to 1) whose
// cells fit the cap (radius at most one cell side), in the cell holding the
// cap's centre. A query visits, at every level, the cells within that level's
// cap radius of h (about 3 x 3 of them), and an overflow list scanned in
// prepared form: triangles whose region cannot be bounded by a cap of at most
// ~80 degrees (very wide or ill-conditioned triangles). Triangles with a
// corner that is zero or not finite, which detect() accepts for every h
// (place(): outside_crossing), are in no cell and not scanned: every answer
// merges them in.
//
// The culled scan. Where cells cannot pay off (noisy scans, CAD parts with
// wide smooth facets, small meshes: a tail of wide caps forces the cells
// coarse), or where it is simply faster (smooth meshes of about 20K to
// 250K triangles for safe, to 82K for exact: docs/index.md §1), the index
// keeps every other triangle prepared in an order where neighbours have
// similar caps (grouped by prepared route, then by cap radius class:
// octaves, merged where their blocks would spread too wide; then by the cap
// centre's cube face and Hilbert index), cut into blocks of up to 64 within
// one class and face, with one bounding cap each; a query tests the
// blocks' caps against h (a float squared chord each), scans only the
// blocks whose cap holds h, plus a tail of the triangles with no single cap,
// sorts the hits, and merges in the triangles detect() accepts for every h,
// which it never scans. strategy() == IndexStrategy::scan, scan_blocks() > 0
// (a plan that finds no block to make is the plain scan).
// The plain scan (scan_blocks() == 0) scans every triangle in order.
//
// The rule (IndexPlan::automatic, resolution 0): estimate a query's cost in
// prepared-scan triangles, for uniform h, three ways:
// - cells: the triangles filed in the cells it visits at each level (about
//   9 / (6 R^2) of that level's triangles, each costing 12 for safe and 4
//   for exact: the fused kernel on staged normals against a prepared
//   triangle), plus 512 per level holding triangles, plus the overflow list,
//   all times four (the sum runs up to ~3x low on scanned meshes), plus 3
//   (safe) or 0.6 (exact) per always-hit triangle, merged into every answer;
// - the culled scan: over 128 fixed directions, 1.5 per triangle in a
//   scanned block, 200 (safe) or 100 (exact) per run of neighbouring
//   scanned blocks, 0.2 or 0.1 per block test, 1 per tail triangle, the
//   same merge as the cells'; against the plain scan also 10 or 2.5 per
//   expected hit, for sorting them (the sum over the caps of their share of
//   the sphere);
// - the plain scan: the triangle count.
// The culled scan is kept where its estimate is below 0.85 of the plain
// scan's (the estimate runs up to ~1.25x low there) and below half the
// cells' for safe, a quarter for exact (it holds more memory than cells);
// else the cheaper of cells and the plain scan. The
// culled scan is planned only where the cells' estimate is above 1/32 of the
// plain scan's (smooth meshes, where cells win, skip the sort). A level whose triangles cost
// less to scan than to visit joins the overflow list.
//
// Exactness: the filing region of each triangle is a cap proven to contain
// every direction for which the float kernels can accept it (the rounding of
// the kernels' own arithmetic included; docs/index.md gives the proof), so
//   query(h)          == { i : detect(method, tris, h)[i] == 1 }
//   query_spot(h, s)  == { i : place(tris, h, s)[i] != Placement::outside }
// for every h, on every ISA, byte for byte the same decisions as the scans,
// with every strategy: a block is skipped only when its cap, which holds
// every member's cap, misses dir(h).
//
// The index copies what it needs: the view may be destroyed after build().
// const members are safe to call from many threads at once (the culled
// scan sorts its hits in a per-thread bitmap that grows to the largest
// index the thread has queried: n / 8 bytes; the scans gather indices in a
// per-thread buffer of 64 KiB).

// How queries are answered (see above).
enum class IndexStrategy : std::uint8_t {
  cells,  // the multi-level cells and the overflow list
  scan,   // the prepared scan of every triangle, culled by blocks or plain
          // (scan_blocks()), and place() over every triangle for query_spot
};

// What build() makes: the rule above, or one of its outcomes forced (to
// measure them, or where a caller knows better).
enum class IndexPlan : std::uint8_t {
  automatic,    // the rule above
  cells,        // cells at IndexOptions::resolution (0: the default resolution)
  culled_scan,  // IndexStrategy::scan with blocks
  plain_scan,   // IndexStrategy::scan without blocks
};

enum class Threads : std::uint8_t;  // glint/mesh.hpp: calling, all

struct IndexOptions {
  // Cells per cube-face side of the finest level, R in [1, 4096]; each
  // coarser level divides it by sqrt 2 (rounded down) down to 1. 0: chosen
  // from the triangles (fine enough that a quarter of the caps fit the
  // finest level, coarse enough that the cells' offsets cost about 1.5 bytes
  // per triangle), and the strategy too.
  // Each of the ~12 R^2 cells of all levels costs 4 bytes (and the build 4
  // more while it runs): R = 4096 is 805 MB. A nonzero resolution means
  // IndexPlan::cells (another plan with it throws std::invalid_argument).
  std::uint32_t resolution = 0;
  IndexPlan plan = IndexPlan::automatic;
  // Who builds: Threads::all runs the filing (the caps and cells, most of
  // build()'s time), the writing of the records, the sharing of their
  // corner normals and the culled scan's sort and block caps on oneTBB's
  // workers. The index is the same either way, entry for entry.
  Threads threads = Threads{};  // Threads::calling
};

namespace detail {
struct IndexInspector;  // the tests' view of the layout (src/index_inspect.hpp)
}

class NormalIndex {
 public:
  NormalIndex() noexcept;  // empty: every query returns 0
  NormalIndex(NormalIndex&&) noexcept;
  NormalIndex& operator=(NormalIndex&&) noexcept;
  NormalIndex(const NormalIndex&) = delete;
  NormalIndex& operator=(const NormalIndex&) = delete;
  ~NormalIndex();

  // Method::safe or Method::exact; any other method throws
  // std::invalid_argument, as do a null array with count > 0, a resolution
  // above 4096 and a resolution with a plan other than automatic or cells;
  // more than 2^32 - 1 triangles: std::length_error.
  static NormalIndex build(Method, const TriangleNormalsView&, IndexOptions = {});

  // hits = the ascending indices i with detect(method, tris, h)[i] == 1
  // (replacing its contents); returns hits.size(). A hostile h (zero,
  // non-finite) rules nothing out: every index.
  std::size_t query(const glm::vec3& h, std::vector<std::uint32_t>& hits) const;
  // lit = the ascending indices i with place(tris, h, spot)[i] !=
  // Placement::outside; returns lit.size(). An invalid Spot throws
  // std::invalid_argument (before lit is touched), as place() does.
  std::size_t query_spot(const glm::vec3& h, Spot spot, std::vector<std::uint32_t>& lit) const;

  // All bytes the index holds. IndexStrategy::cells: records (triangle id,
  // cap, three corner indices: 2 bytes each where at most 2^16 distinct
  // normals, else 4), the corner normals (each distinct normal once:
  // docs/index.md §1, "Shared corners"), offsets, overflow; about 1.1x the
  // prepared data for safe and 0.6x for exact on a smooth welded mesh.
  // IndexStrategy::scan: the prepared data, the culled scan's order (16-bit
  // up to 2^16 triangles; the plain scan keeps none), the blocks and every
  // triangle's corners the same way; 1.3-1.9x for safe and 1.2-1.5x for
  // exact on welded meshes. A soup of unrelated corner normals keeps nine
  // floats a triangle instead (flat): about 0.7x the prepared safe data more.
  std::size_t memory_bytes() const noexcept;
  Method method() const noexcept;
  std::size_t size() const noexcept;              // triangles indexed
  IndexStrategy strategy() const noexcept;        // scan when empty
  std::uint32_t resolution() const noexcept;      // R of the finest level (0: empty or scan)
  std::size_t levels() const noexcept;            // levels of cells (0: empty or scan)
  std::size_t filed_entries() const noexcept;     // records in cells (a sliver's two caps: two)
  std::size_t overflow_count() const noexcept;    // triangles every query scans or returns,
                                                  // whatever h (the overflow list; the culled
                                                  // scan's tail and its always-hit triangles; all)
  std::size_t largest_cell() const noexcept;      // most triangles in one cell
  std::size_t scan_blocks() const noexcept;       // IndexStrategy::scan: blocks it may skip (0: plain scan)

  struct Data;  // internal

 private:
  friend struct detail::IndexInspector;
  std::unique_ptr<Data> data_;
};

}  // namespace glint
