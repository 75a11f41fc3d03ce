// NormalIndex: build (each triangle filed once, at the level of a multi-level
// cube map whose cells fit its proven cap, in the cell holding the cap's
// centre), query (at every level, the cells within that level's cap radius
// of h, plus the overflow list) and query_spot (the same with the spot's
// reach added), or the prepared scan where cells cannot beat it.
// Layout and the strategy rule: docs/index.md §1 and §2 (the proof).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <span>
#include <string>

#include <glm/geometric.hpp>
#include <oneapi/tbb/task_arena.h>

#include "aligned_floats.hpp"
#include "checks.hpp"
#include "corner_table.hpp"
#include "cube_map.hpp"
#include "dispatch/kernels.hpp"
#include "glint/index.hpp"
#include "hit_bits.hpp"
#include "index_inspect.hpp"
#include "index_filing.hpp"
#include "kernels/margins.hpp"
#include "kernels/reference/geometry.hpp"
#include "parallel_ranges.hpp"
#include "prepared_frames.hpp"
#include "record_caps.hpp"
#include "scan_blocks.hpp"
#include "spot_limits.hpp"

namespace glint {
namespace {

using detail::AlignedArray;
using detail::AlignedFloats;
using detail::Cap;
using detail::CellBox;
using detail::CubeMap;

constexpr std::uint32_t kMaxResolution = 4096;
constexpr double kPi = 3.14159265358979323846;
// A level files the caps whose radius is at most this many of its cell
// sides (pi/2 / R at a face's centre line): a query then meets about 3 x 3
// of its cells around h.
constexpr double kCapPerCell = 1.0;
// The default finest level is as fine as the smallest quarter of the caps
// need (default_finest).
constexpr double kFinestCapQuantile = 0.25;
// Resolution of a level over the next coarser one. A level holds caps of
// radius (rho / kLevelRatio, rho] and a query visits the cells within rho of
// h: with 2 most caps at a level were much narrower than what the query
// reads for them. sqrt 2 visits 31% fewer records on the default scene at
// 983K triangles (131 -> 90 a query) for half again the cells (12 R^2 in
// all, not 8 R^2): 13-17% less time a query, +0.02x memory
// (docs/index.md §1). R is rounded down: the coarsest steps, 4 -> 2 -> 1,
// are wider.
constexpr double kLevelRatio = 1.4142135623730951;
// The strategy rule (include/glint/index.hpp): a query's cost in prepared
// scan triangles. Reading a triangle from a cell (staging its normals and
// the fused kernel) costs about 12 prepared safe triangles, 4 exact ones;
// a level about 512 (finding its cells and the memory latency of reading them).
constexpr double kCellTriangleCost[2] = {12.0, 4.0};  // safe, exact
constexpr double kLevelCost = 512.0;
// The estimate above is low by up to ~3x on scanned meshes (their wide
// triangles take the fused kernel's extra rungs; cells cost memory latency):
// cells are kept only where the estimate is a quarter of the scan.
constexpr double kScanMargin = 4.0;
// The culled scan's estimate (src/scan_blocks.hpp) is within about 1.5x of
// its measured cost on the scanned dragon (up to 3x high on CAD parts;
// the hits' sort is counted below). It keeps
// the prepared data and the normals, about 1.7x the cells' memory for safe
// and 2.2x for exact: it is chosen over cells only where it promises half
// their estimate for safe and a quarter for exact, and over the plain scan
// where it promises less than the scan alone. On the default scene at 61K
// triangles (AVX-512, docs/index.md §1) safe's culled scan promised 0.34 of
// the cells' estimate and measured 0.37-0.48 of their time; exact's promised
// 0.38 and measured the same time as the cells (the cells' estimate is ~5x
// high for exact on smooth meshes). Both before the radius classes of
// src/scan_blocks.cpp; since, the culled scan is chosen and faster for both
// methods at 61K, and kept for safe at 245K (docs/index.md §1).
constexpr double kBlocksMargin[2] = {0.5, 0.25};  // safe, exact
// What that estimate leaves out: the culled scan's hits come in scan order
// and are sorted (sort_by_bitmap, about 4 ns a hit), which the plain scan's
// need not be. Per expected hit, in prepared-scan triangles on AVX-512: 10
// for safe (its scan costs about 0.35 ns a triangle in cache), 2.5 for
// exact (1.8 ns). A triangle's expected hits for uniform h are at most its
// cap's share of the sphere, (1 - cos r) / 2, and the sum of those was
// 1.14-1.4x the measured hits on the scanned dragons. Without this term the
// 11K dragon's safe index chose the culled scan at an estimate of 0.93 of
// the plain scan and measured 0.6-0.75x of its speed.
constexpr double kHitSortCost[2] = {10.0, 2.5};  // safe, exact
// The triangles every h hits (ScanBlocks::always) are merged into each
// query's hits (src/ranked_ids.cpp), about 1.1 ns apiece (924 into 190 hits,
// 512 different queries: 1.0-1.35 us on AVX-512; the select merge it
// replaced took 2 ns).
constexpr double kAlwaysMergeCost[2] = {3.0, 0.6};  // safe, exact
// With the sort counted the estimate is still low by up to ~1.25x near the
// plain scan's cost: the 11K dragon's safe culled scan promised 0.96 of the
// plain scan and measured 1.19x its time (AVX-512; its hits' runs are short
// and many). The culled scan must promise 0.85 of the plain scan; the next
// closest on the real meshes of docs/performance.md are exact's on the
// bunny (0.80 promised, measured half the scan's time) and safe's on the
// 48K dragon (0.45).
constexpr double kPlainMargin = 0.85;

// The sum over the triangles' caps of their share of the sphere: the hits
// a uniform h can expect from them. Triangles without a cap (the culled
// scan's tail) are left out: no cap bounds their hits, though the sort
// takes theirs too whenever the blocks found any.
double expected_cap_hits(const detail::Filings& filings, std::size_t n) {
  double hits = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (const float r = filings.caps[i].radius; r >= 0) hits += (1 - std::cos(double(r))) / 2;
  return hits;
}
// Where the cells' estimate is below 1/32 of the scan (smooth meshes), the
// culled scan cannot win by that margin: its n/64 block tests and a few runs
// alone cost about as much (on the default scene at 983K and 7.9M triangles
// it measured 2x and 6x slower than the cells), so it is not planned.
constexpr double kPlanFloor = 32.0;
// Levels join the overflow list only while it stays within 1/kOverflowShare
// of the mesh.
constexpr std::size_t kOverflowShare = 256;
// Cells a query visits per level, on average: a cap of kCapPerCell cell
// sides around h spans 1 + 2 kCapPerCell cells each way.
constexpr double kCellsPerQuery = (1 + 2 * kCapPerCell) * (1 + 2 * kCapPerCell);
constexpr std::size_t kStage = 256;  // triangles per kernel call of a query
// Threads::all writes the records in at most this many pieces of at least
// kPutPiece triangles each (build(), step 4).
constexpr std::size_t kMaxPutPieces = 8;
constexpr std::size_t kPutPiece = std::size_t{1} << 16;

double cap_limit(std::uint32_t r) { return kCapPerCell * (kPi / 2) / double(r); }

TriangleNormalsView view_of(const AlignedFloats& f, std::size_t n) {
  return {f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8], n};
}

// A box's rows, each as its first cell and its number of cells: a row's
// cells are consecutive, and so are their records.
template <class F>
void for_each_row(const CubeMap& map, const CellBox& box, F&& f) {
  for (std::uint32_t j = box.j0; j <= box.j1; ++j) f(map.cell(box.face, box.i0, j), box.i1 - box.i0 + 1);
}

struct Level {
  CubeMap map{1};
  double cap_limit = 0;    // caps filed here have radius <= this
  double query_radius = 0, query_sine = 0;  // a query's cap around dir(h): cap_limit
  std::uint32_t first = 0;  // its cells' offsets start at cell_begin[first]
  std::size_t count = 0;    // records filed here
};

// Levels from the finest resolution down to 1, each kLevelRatio coarser
// (rounded down).
std::vector<Level> levels_from(std::uint32_t finest) {
  std::vector<std::uint32_t> rs;
  for (std::uint32_t r = finest;; r = std::uint32_t(double(r) / kLevelRatio)) {
    rs.push_back(r);
    if (r == 1) break;
  }
  std::vector<Level> levels(rs.size());
  std::uint32_t first = 0;
  for (std::size_t l = 0; l < rs.size(); ++l) {  // levels[0] is the coarsest
    const std::uint32_t r = rs[rs.size() - 1 - l];
    levels[l].map = CubeMap(r);
    levels[l].cap_limit = cap_limit(r);
    // The query centres its cells on dir(h) of the kernels' own float unit
    // h, which the caps hold (docs/index.md §2, "Why looking around
    // suffices"): no pad beyond the boxes' own 1e-9.
    levels[l].query_radius = levels[l].cap_limit;
    levels[l].query_sine = std::sin(std::min(levels[l].query_radius, kPi / 2));
    levels[l].first = first;
    first += levels[l].map.cell_count();
  }
  return levels;
}

// The default finest resolution: fine enough for the smaller caps (a
// quarter of the filed caps have radius at most rho_q: R = kCapPerCell *
// (pi/2) / rho_q files them at the finest level), coarse enough that all
// levels' cells (about 12 R^2: 6 R^2 / (1 - 1 / kLevelRatio^2)) cost at most
// ~1.5 bytes per triangle.
std::uint32_t default_finest(const AlignedArray<detail::StoredCap>& caps) {
  const std::size_t n = caps.size();
  const std::size_t stride = std::max<std::size_t>(1, n / 65536);
  std::vector<float> radii;
  for (std::size_t i = 0; i < n; i += stride)
    if (caps[i].radius >= 0) radii.push_back(caps[i].radius);
  if (radii.empty()) return 1;
  const std::size_t q = std::size_t(double(radii.size() - 1) * kFinestCapQuantile);
  std::nth_element(radii.begin(), radii.begin() + std::ptrdiff_t(q), radii.end());
  const double rho = std::max(double(radii[q]) + detail::kStoredCapWidening, 1e-6);
  const double by_caps = kCapPerCell * (kPi / 2) / rho;
  const double by_memory = std::sqrt(double(n) / 32.0);
  return std::uint32_t(std::clamp(std::floor(std::min(by_caps, by_memory)), 1.0, double(kMaxResolution)));
}

// Triangles or cells per oneTBB range of the build's passes
// (detail::for_ranges: pieces of 8192 or more, ranges over 16384 halved).
constexpr std::size_t kRangeGrain = 16384;

// The finest level whose caps may be this wide, or -1 (overflow).
int level_for(const std::vector<Level>& levels, double radius) {
  for (int l = int(levels.size()) - 1; l >= 0; --l)
    if (radius <= levels[std::size_t(l)].cap_limit) return l;
  return -1;
}

}  // namespace

struct NormalIndex::Data {
  Method method = Method::safe;
  IndexStrategy strategy = IndexStrategy::cells;
  std::size_t count = 0;
  std::vector<Level> levels;  // coarsest first
  // Every filed cap is stored as a record of its triangle's three corner
  // normals (shared with the records filed before it: src/corner_table.hpp),
  // level by level, cell by cell, ascending triangle index within a cell.
  // cell_begin[levels[l].first + c] .. [+ 1] is cell c of level l (one more
  // offset closes the last cell).
  detail::CornerTable records;            // record -> its corners' normals
  AlignedArray<std::uint32_t> ids;        // record -> triangle index
  AlignedArray<detail::RecordCap> record_caps;  // record -> its cap, tested by query() first
  std::vector<std::uint32_t> cell_begin;  // total cells + 1 offsets into records
  AlignedFloats overflow_normals;         // cells: SoA, scanned by every query_spot
  Prepared overflow_prepared;             // the same triangles prepared: query's scan
  std::vector<std::uint32_t> overflow_ids;  // ascending
  AlignedFloats spot_normals;               // filed, but scanned by every query_spot too
  std::vector<std::uint32_t> spot_ids;      // ascending
  // Cells: the triangles every h hits (detail::always_hit), in no cell and
  // not scanned: merged into every query's and query_spot's answer.
  detail::RankedIds always_ids;
  std::size_t largest_cell = 0;
  // IndexStrategy::scan: scan_normals holds every triangle's corners in
  // order (query_spot's scan), overflow_prepared holds them prepared in the
  // order of scan.order (all but scan.always), and query runs scan_blocks
  // (src/scan_blocks.hpp).
  detail::CornerTable scan_normals;
  detail::ScanBlocks scan;

  TriangleNormalsView overflow_view() const { return view_of(overflow_normals, overflow_ids.size()); }
  TriangleNormalsView spot_view() const { return view_of(spot_normals, spot_ids.size()); }
};

namespace {

// Runs `run(view, out)` over records staged kStage at a time into SoA, and
// appends the triangle index of every one whose output byte passes `keep`.
template <class Run, class Keep>
class Stager {
 public:
  // With unit_h, a record reaches the kernel only when h passes its cap's
  // chord test (query(); src/record_caps.hpp); without, every record does
  // (query_spot(), whose reach is wider than the caps).
  Stager(const NormalIndex::Data& d, Run& run, Keep& keep, std::vector<std::uint32_t>& hits,
         const float* unit_h = nullptr)
      : d_(d), run_(run), keep_(keep), hits_(hits), unit_h_(unit_h) {}
  ~Stager() { flush(); }
  // The cells come as runs of consecutive cells (a box's rows), whose
  // records are consecutive too: one range each (a run rather than a cell
  // at a time measured 2-10% faster at 983K and 3.9M, best of alternated
  // processes). The runs' record ranges are read first (their offsets load
  // in parallel) and every cache line of their records prefetched (of up to
  // kPrefetchRecords a run), and of their ids, then staged (query(): their
  // caps instead, and the records that pass): a query's cost is
  // mostly the memory latency of its few dozen cells. Only a cell's first
  // line, as before, left the others to miss one after another (~10% of a
  // query at 1M); the ids, read only for the hits, missed after the kernel
  // had run (prefetched: 3-5% faster at 983K).
  void add_cells(std::size_t first, std::size_t count) {
    if (cells_ == kCells) stage_cells();
    cell_[cells_] = first;
    cell_end_[cells_++] = first + count;
  }
  void stage_cells() {
    std::uint32_t begin[kCells], end[kCells];
    for (std::size_t c = 0; c < cells_; ++c) {
      begin[c] = d_.cell_begin[cell_[c]];
      end[c] = d_.cell_begin[cell_end_[c]];
    }
    if (unit_h_) {
      // The runs' caps first (8 bytes a record): only the records whose cap
      // holds h are read further, their normals and ids prefetched as they
      // pass (docs/index.md §1, "A record's cap").
      for (std::size_t c = 0; c < cells_; ++c)
        prefetch_lines(d_.record_caps.data(), begin[c] * sizeof(detail::RecordCap),
                       std::min<std::size_t>(end[c], begin[c] + kPrefetchCaps) * sizeof(detail::RecordCap));
      for (std::size_t c = 0; c < cells_; ++c)
        for (std::uint32_t r = begin[c]; r < end[c]; ++r) {
          const detail::RecordCap& q = d_.record_caps[r];
          cap_[0][capped_] = detail::decode_component(q.x);
          cap_[1][capped_] = detail::decode_component(q.y);
          cap_[2][capped_] = detail::decode_component(q.z);
          cap_[3][capped_] = detail::decode_limit2(q.limit2);
          capped_record_[capped_++] = r;
          if (capped_ == kStage) test_caps();
        }
      cells_ = 0;
      return;
    }
    // query_spot: every record of the runs, through passed_ as well (its
    // normals asked for before it is staged).
    const std::size_t ahead =
        d_.records.shared() ? kPrefetchRecords * 36 / (3 * d_.records.index_bytes()) : kPrefetchRecords;
    for (std::size_t c = 0; c < cells_; ++c) {
      const std::size_t first = begin[c], last = std::min<std::size_t>(end[c], first + ahead);
      std::size_t bytes = 0;
      prefetch_lines(d_.records.item_lines(first, last, bytes), 0, bytes);
      prefetch_lines(d_.ids.data(), first * sizeof(std::uint32_t), last * sizeof(std::uint32_t));
    }
    for (std::size_t c = 0; c < cells_; ++c)
      for (std::uint32_t r = begin[c]; r < end[c]; ++r) {
        passed_[passed_count_++] = r;
        if (passed_count_ == kStage) stage_passed();
      }
    cells_ = 0;
  }
  void flush() {
    if (cells_) stage_cells();
    test_caps();
    stage_passed();
    run_stage();
  }

 private:
  void stage(std::uint32_t r) {
    for (int k = 0; k < 3; ++k) {
      const float* p = d_.records.corner(r, k);
      stage_[3 * k][staged_] = p[0];
      stage_[3 * k + 1][staged_] = p[1];
      stage_[3 * k + 2][staged_] = p[2];
    }
    where_[staged_++] = r;
    if (staged_ == kStage) run_stage();
  }
  // The chord test of the caps decoded so far; the records that pass wait
  // in passed_ (their lines on the way) until it is full or the query ends.
  void test_caps() {
    if (!capped_) return;
    std::uint64_t bits[kStage / 64];
    dispatch::active_kernels().chord_tests(cap_[0], cap_[1], cap_[2], cap_[3], capped_, unit_h_, bits);
    for (std::size_t w = 0; 64 * w < capped_; ++w)
      for (std::uint64_t word = bits[w]; word; word &= word - 1) {
        const std::uint32_t r = capped_record_[64 * w + std::size_t(__builtin_ctzll(word))];
        d_.records.prefetch_item(r);
        __builtin_prefetch(d_.ids.data() + r);
        passed_[passed_count_++] = r;
        if (passed_count_ == kStage) stage_passed();
      }
    capped_ = 0;
  }
  // The passed records' normals are asked for first (their corner indices
  // arrived while the caps were tested), then staged.
  void stage_passed() {
    for (std::size_t i = 0; i < passed_count_; ++i) d_.records.prefetch_normals(passed_[i]);
    for (std::size_t i = 0; i < passed_count_; ++i) stage(passed_[i]);
    passed_count_ = 0;
  }

  void run_stage() {
    if (!staged_) return;
    const TriangleNormalsView v{stage_[0], stage_[1], stage_[2], stage_[3], stage_[4],
                                stage_[5], stage_[6], stage_[7], stage_[8], staged_};
    run_(v, out_);
    for (std::size_t i = 0; i < staged_; ++i)
      if (keep_(out_[i])) hits_.push_back(d_.ids[where_[i]]);
    staged_ = 0;
  }

  const NormalIndex::Data& d_;
  Run& run_;
  Keep& keep_;
  std::vector<std::uint32_t>& hits_;
  const float* unit_h_;
  alignas(64) float cap_[4][kStage];  // decoded caps: centre x, y, z, limit2
  std::uint32_t capped_record_[kStage];
  std::size_t capped_ = 0;
  std::uint32_t passed_[kStage];
  std::size_t passed_count_ = 0;
  static constexpr std::size_t kPrefetchCaps = 256;  // 32 lines of caps
  alignas(64) float stage_[9][kStage];
  std::uint32_t where_[kStage];
  std::uint8_t out_[kStage];
  std::size_t staged_ = 0;
  static constexpr std::size_t kCells = 64;
  // 32 lines of a run's records: 56 flat ones (36 bytes), three or six
  // times as many shared (12 or 6 bytes of corner indices).
  static constexpr std::size_t kPrefetchRecords = 56;
  // The lines of bytes [from, to) of an array, a line (64 bytes) apart from
  // `from`; none when from == to. A range that straddles one line more than
  // its length needs leaves its last line to the next cell's range, often
  // the same row's next cell: rounding `from` down to its line to reach it
  // measured 3-7% slower at 983K and 7.9M (A/B).
  static void prefetch_lines(const void* base, std::size_t from, std::size_t to) {
    for (std::size_t at = from; at < to; at += 64)
      __builtin_prefetch(static_cast<const char*>(base) + at);
  }
  std::size_t cell_[kCells], cell_end_[kCells];  // runs of consecutive cells
  std::size_t cells_ = 0;
};

// Appends the ids of the triangles of `v` whose kernel output byte passes
// `keep`, calling `run(view, out)` on chunks.
template <class Run, class Keep>
void scan(const TriangleNormalsView& v, const std::uint32_t* ids, Run&& run, Keep&& keep,
          std::vector<std::uint32_t>& hits) {
  constexpr std::size_t chunk = 2048;
  std::uint8_t out[chunk];
  for (std::size_t first = 0; first < v.count; first += chunk) {
    const std::size_t m = std::min(chunk, v.count - first);
    const TriangleNormalsView part{v.ax + first, v.ay + first, v.az + first, v.bx + first, v.by + first,
                                   v.bz + first, v.cx + first, v.cy + first, v.cz + first, m};
    run(part, out);
    for (std::size_t i = 0; i < m; ++i)
      if (keep(out[i])) hits.push_back(ids[first + i]);
  }
}

// scan() over every item of a CornerTable (triangle i is item i), gathered
// into SoA a chunk at a time.
template <class Run, class Keep>
void scan_corners(const detail::CornerTable& table, Run&& run, Keep&& keep, std::vector<std::uint32_t>& hits) {
  constexpr std::size_t chunk = 512;
  alignas(64) float soa[9][chunk];
  float* const out[9] = {soa[0], soa[1], soa[2], soa[3], soa[4], soa[5], soa[6], soa[7], soa[8]};
  std::uint8_t classes[chunk];
  for (std::size_t first = 0; first < table.size(); first += chunk) {
    const std::size_t m = std::min(chunk, table.size() - first);
    table.gather(first, m, out);
    run(TriangleNormalsView{out[0], out[1], out[2], out[3], out[4], out[5], out[6], out[7], out[8], m}, classes);
    for (std::size_t i = 0; i < m; ++i)
      if (keep(classes[i])) hits.push_back(std::uint32_t(first + i));
  }
}

// The prepared scan of the cells' overflow list (IndexStrategy::scan runs
// scan_blocks instead), kScanBlock triangles at a time: the frame writes a
// block's verdicts as bits, which become indices while they are in L1 (one
// pass; no byte per triangle written and read back). docs/index.md §1.
constexpr std::size_t kScanBlock = 4096;

void scan_overflow(const NormalIndex::Data& d, const float unit_h[3], std::vector<std::uint32_t>& hits) {
  const std::size_t n = d.overflow_ids.size();
  std::uint64_t words[kScanBlock / 64];
  std::uint32_t found[kScanBlock + detail::kSetBitIndicesSlack];
  for (std::size_t first = 0; first < n; first += kScanBlock) {
    const std::size_t m = std::min(kScanBlock, n - first);
    detail::PreparedFrames::detect_range_bits(d.overflow_prepared, unit_h, first, m, words);
    const std::size_t kept = detail::set_bit_indices(words, m, std::uint32_t(first), found);
    for (std::size_t j = 0; j < kept; ++j) found[j] = d.overflow_ids[found[j]];
    hits.insert(hits.end(), found, found + kept);
  }
}

void every_index(std::size_t n, std::vector<std::uint32_t>& out) {
  out.resize(n);
  std::iota(out.begin(), out.end(), 0u);
}

// The cells' overflow triangles as normals for query_spot and prepared for
// query.
void keep_for_scans(NormalIndex::Data& d, Method method, const TriangleNormalsView& tris,
                    const std::vector<std::uint32_t>& which) {
  d.overflow_normals = AlignedFloats(9, which.size());
  const float* src[9] = {tris.ax, tris.ay, tris.az, tris.bx, tris.by, tris.bz, tris.cx, tris.cy, tris.cz};
  for (int c = 0; c < 9; ++c)
    for (std::size_t e = 0; e < which.size(); ++e) d.overflow_normals[c][e] = src[c][which[e]];
  d.overflow_ids = which;
  d.overflow_prepared = prepare(method, d.overflow_view());
}

// IndexStrategy::scan: every triangle's normals in order (query_spot), and
// prepared in the scan order of `scan` (all but its always-hit triangles).
void keep_for_scan_strategy(NormalIndex::Data& d, Method method, const TriangleNormalsView& tris,
                            detail::ScanBlocks scan, Threads threads) {
  d.scan_normals = detail::CornerTable::build(tris, nullptr, tris.count, threads);
  const float* src[9] = {tris.ax, tris.ay, tris.az, tris.bx, tris.by, tris.bz, tris.cx, tris.cy, tris.cz};
  if (scan.in_order()) {  // the plain scan: triangle order
    d.overflow_prepared = prepare(method, tris);
  } else {
    const std::size_t scanned = scan.order.size();  // (scan.always is not)
    AlignedFloats ordered(9, scanned);
    for (int c = 0; c < 9; ++c)
      for (std::size_t k = 0; k < scanned; ++k) ordered[c][k] = src[c][scan.order[k]];
    d.overflow_prepared = prepare(method, view_of(ordered, scanned));
  }
  scan.bind(d.overflow_prepared);
  scan.narrow();
  d.scan = std::move(scan);
}

}  // namespace

NormalIndex::NormalIndex() noexcept = default;
NormalIndex::NormalIndex(NormalIndex&&) noexcept = default;
NormalIndex& NormalIndex::operator=(NormalIndex&&) noexcept = default;
NormalIndex::~NormalIndex() = default;

NormalIndex NormalIndex::build(Method method, const TriangleNormalsView& tris, IndexOptions options) {
  constexpr const char* who = "glint::NormalIndex::build";
  checks::method(method, who);
  if (method != Method::safe && method != Method::exact)
    throw std::invalid_argument(std::string(who) + ": the index serves Method::safe and Method::exact, not " +
                                std::string(to_string(method)));
  checks::triangles(tris, who);
  if (options.resolution != 0 && options.plan != IndexPlan::automatic && options.plan != IndexPlan::cells)
    throw std::invalid_argument(std::string(who) + ": an explicit resolution builds cells, not " +
                                (options.plan == IndexPlan::culled_scan ? "a culled scan" : "a plain scan"));
  if (options.resolution > kMaxResolution)
    throw std::invalid_argument(std::string(who) + ": resolution " + std::to_string(options.resolution) +
                                " is above " + std::to_string(kMaxResolution));
  if (tris.count > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error(std::string(who) + ": more than 2^32 - 1 triangles");
  const std::size_t n = tris.count;

  NormalIndex index;
  index.data_ = std::make_unique<Data>();
  Data& d = *index.data_;
  d.method = method;
  d.count = n;

  // 1. Each triangle's filing cap (and second cap), from its prepared forms.
  detail::Filings filings = detail::file_triangles(method, tris, options.threads);
  AlignedArray<detail::StoredCap>& caps = filings.caps;

  // 2. The levels, and each cap's level and cell: a global cell number, or
  // none (the overflow list).
  d.levels = levels_from(options.resolution ? options.resolution : default_finest(caps));
  const std::uint32_t total_cells = d.levels.back().first + d.levels.back().map.cell_count();
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  const auto slot_of = [&](const detail::StoredCap& cap) {
    if (cap.radius < 0) return none;
    const Cap c = cap.widened();
    const int l = level_for(d.levels, c.radius);
    if (l < 0) return none;
    const Level& level = d.levels[std::size_t(l)];
    return level.first + level.map.cell_of(c.centre[0], c.centre[1], c.centre[2]);
  };
  // Each cap's cell is its own (on oneTBB's workers with Threads::all);
  // then, in order, both pieces or neither, and the cells' counts.
  AlignedArray<std::uint32_t> slot(n);  // written for every triangle
  detail::for_ranges(n, options.threads, kRangeGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t t = begin; t < end; ++t) slot[t] = slot_of(caps[t]);
  });
  std::vector<std::uint32_t> second_slot(filings.second.size());
  for (std::size_t e = 0; e < filings.second.size(); ++e) second_slot[e] = slot_of(filings.second[e].second);
  std::vector<std::uint32_t> count(total_cells + 1, 0);
  for (std::size_t t = 0, next = 0; t < n; ++t) {
    if (next < filings.second.size() && filings.second[next].first == t) {
      if (second_slot[next] == none) slot[t] = none;  // both pieces or neither
      if (slot[t] != none) ++count[second_slot[next]];
      ++next;
    }
    if (slot[t] != none) ++count[slot[t]];
  }
  for (Level& level : d.levels)
    for (std::uint32_t c = 0; c < level.map.cell_count(); ++c) level.count += count[level.first + c];

  // 3. A level whose triangles the prepared overflow scan reads faster than a
  // query would visit the level joins the overflow list; then the strategy:
  // cells, unless a query would read so much of the mesh that the prepared
  // scan is as fast (include/glint/index.hpp).
  const double cell_cost = kCellTriangleCost[method == Method::exact];
  const auto visit_cost = [&](const Level& level) {
    return kLevelCost + double(level.count) * std::min(1.0, kCellsPerQuery / double(level.map.cell_count())) * cell_cost;
  };
  // Smallest levels first, while the overflow list stays within 1/256 of
  // the mesh (it is read by every query).
  std::vector<bool> folded(d.levels.size(), false);
  std::size_t overflow_count = 0;
  for (std::size_t t = 0; t < n; ++t) overflow_count += slot[t] == none && !detail::always_hit(tris, t);
  std::vector<std::size_t> by_size(d.levels.size());
  std::iota(by_size.begin(), by_size.end(), std::size_t{0});
  std::sort(by_size.begin(), by_size.end(), [&](std::size_t a, std::size_t b) { return d.levels[a].count < d.levels[b].count; });
  for (std::size_t l : by_size) {
    const Level& level = d.levels[l];
    if (!level.count || double(level.count) >= visit_cost(level)) continue;
    if ((overflow_count + level.count) * kOverflowShare > n) break;
    folded[l] = true;
    overflow_count += level.count;
  }
  const auto level_of_slot = [&](std::uint32_t s) {
    std::size_t l = 0;
    while (l + 1 < d.levels.size() && s >= d.levels[l + 1].first) ++l;
    return l;
  };
  const bool any_folded = std::find(folded.begin(), folded.end(), true) != folded.end();
  std::vector<std::uint32_t> overflow, spot_only, always;
  std::size_t records = 0;
  for (std::size_t t = 0, next = 0; t < n; ++t) {
    const bool has_second = next < filings.second.size() && filings.second[next].first == t;
    std::uint32_t& s = slot[t];
    if (s != none && any_folded &&
        (folded[level_of_slot(s)] || (has_second && folded[level_of_slot(second_slot[next])]))) {
      // Both pieces leave their cells and their levels' counts (a level left
      // with none is not visited).
      --count[s], --d.levels[level_of_slot(s)].count;
      if (has_second) --count[second_slot[next]], --d.levels[level_of_slot(second_slot[next])].count;
      s = none;
    }
    if (s == none) {
      (detail::always_hit(tris, t) ? always : overflow).push_back(std::uint32_t(t));
    } else {
      records += 1 + has_second;
      if (!caps[t].holds_inside) spot_only.push_back(std::uint32_t(t));
    }
    next += has_second;
  }
  if (records > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error(std::string(who) + ": more than 2^32 - 1 cell entries");
  double query_cost = double(overflow.size());
  for (std::size_t l = 0; l < d.levels.size(); ++l) {
    Level& level = d.levels[l];
    if (folded[l]) level.count = 0;
    if (level.count) query_cost += visit_cost(level);
  }
  // The strategy (include/glint/index.hpp): the cheapest of cells, the
  // culled scan and the plain scan by estimated cost in prepared-scan
  // triangles. Planning the culled scan sorts the triangles: skipped where
  // the cells promise less than 1/kPlanFloor of the scan.
  IndexPlan plan = options.resolution ? IndexPlan::cells : options.plan;
  std::optional<detail::ScanBlocks> blocks;
  if (plan == IndexPlan::automatic) {
    const int m = method == Method::exact;
    // The always-hit triangles' merge, which the cells and the culled scan
    // both pay (known, so outside the cells' margin for memory latency).
    const double merge_cost = kAlwaysMergeCost[m] * double(always.size());
    const double cells_cost = kScanMargin * query_cost + merge_cost, plain_cost = double(n);
    plan = cells_cost > plain_cost ? IndexPlan::plain_scan : IndexPlan::cells;
    if (cells_cost * kPlanFloor > plain_cost) {
      blocks = detail::ScanBlocks::plan(method, filings, tris, options.threads);
      // Against the plain scan, whose hits ascend as found, the culled scan's
      // sort counts too; the cells sort theirs as well.
      const double cost = blocks->estimated_cost(method) + merge_cost;
      const double sorted_cost = cost + kHitSortCost[m] * expected_cap_hits(filings, n);
      if (cost < kBlocksMargin[m] * cells_cost && sorted_cost < kPlainMargin * plain_cost) plan = IndexPlan::culled_scan;
    }
  }
  if (plan == IndexPlan::culled_scan || plan == IndexPlan::plain_scan) {
    d.strategy = IndexStrategy::scan;
    d.levels.clear();
    if (plan == IndexPlan::plain_scan)
      blocks = detail::ScanBlocks::plain(n);
    else if (!blocks)
      blocks = detail::ScanBlocks::plan(method, filings, tris, options.threads);
    keep_for_scan_strategy(d, method, tris, std::move(*blocks), options.threads);
    return index;
  }

  // 4. Offsets, then the records, in triangle order so that each cell ascends.
  d.cell_begin.assign(std::size_t(total_cells) + 1, 0);
  for (std::uint32_t c = 0; c < total_cells; ++c) {
    d.cell_begin[c + 1] = d.cell_begin[c] + count[c];
    d.largest_cell = std::max<std::size_t>(d.largest_cell, count[c]);
  }
  AlignedArray<float> rows(records * 9);  // the records' normals, shared below
  d.ids = AlignedArray<std::uint32_t>(records);
  d.record_caps = AlignedArray<detail::RecordCap>(records);
  const float* src[9] = {tris.ax, tris.ay, tris.az, tris.bx, tris.by, tris.bz, tris.cx, tris.cy, tris.cz};
  // Record r: triangle t's normals, id and cap.
  const auto write = [&](std::uint32_t r, std::size_t t, const detail::StoredCap& cap) {
    float* out = rows.data() + std::size_t(r) * 9;
    for (int c = 0; c < 9; ++c) out[c] = src[c][t];
    d.ids[r] = std::uint32_t(t);
    d.record_caps[r] = detail::record_cap(cap.widened());
  };
  // Triangles [begin, end) (second caps from `second`) into their cells'
  // records, next[cell] the next free record of each. (The calling thread's
  // pass below is the same loop on `count`: through this one's pointer it
  // measured 2-3% slower.)
  const auto put_range = [&](std::size_t begin, std::size_t end, std::size_t second, std::uint32_t* next) {
    for (std::size_t t = begin; t < end; ++t) {
      const bool has_second = second < filings.second.size() && filings.second[second].first == t;
      if (slot[t] != none) {
        write(next[slot[t]]++, t, caps[t]);
        if (has_second) write(next[second_slot[second]]++, t, filings.second[second].second);
      }
      second += has_second;
    }
  };
  // With Threads::all, pieces of the triangles in order, each with its own
  // next free record per cell (after the pieces before it): the records land
  // where one pass would put them, however many pieces. Pieces cost a count
  // per cell each (4 bytes a cell while the build runs), so there are no
  // more than the arena's threads, and none on a mesh with more cells than
  // a quarter of its triangles.
  const std::size_t threads = std::size_t(std::max(1, tbb::this_task_arena::max_concurrency()));
  const std::size_t pieces =
      options.threads == Threads::calling
          ? 1
          : std::max<std::size_t>(
                1, std::min({kMaxPutPieces, threads, n / kPutPiece, 4 * n / (std::size_t(total_cells) + 1)}));
  if (pieces == 1) {
    std::copy(d.cell_begin.begin(), d.cell_begin.end() - 1, count.begin());  // next free record per cell
    for (std::size_t t = 0, second = 0; t < n; ++t) {
      const bool has_second = second < filings.second.size() && filings.second[second].first == t;
      if (slot[t] != none) {
        write(count[slot[t]]++, t, caps[t]);
        if (has_second) write(count[second_slot[second]]++, t, filings.second[second].second);
      }
      second += has_second;
    }
  } else {
    const auto piece_begin = [&](std::size_t p) { return n * p / pieces; };
    const auto second_at = [&](std::size_t t) {
      return std::size_t(std::lower_bound(filings.second.begin(), filings.second.end(), t,
                                          [](const auto& e, std::size_t v) { return e.first < v; }) -
                         filings.second.begin());
    };
    std::vector<std::vector<std::uint32_t>> next(pieces);
    detail::parallel_ranges(pieces, 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t p = b; p < e; ++p) {
        std::vector<std::uint32_t>& c = next[p];
        c.assign(total_cells, 0);
        std::size_t second = second_at(piece_begin(p));
        for (std::size_t t = piece_begin(p), end = piece_begin(p + 1); t < end; ++t) {
          const bool has_second = second < filings.second.size() && filings.second[second].first == t;
          if (slot[t] != none) {
            ++c[slot[t]];
            if (has_second) ++c[second_slot[second]];
          }
          second += has_second;
        }
      }
    });
    detail::for_ranges(total_cells, options.threads, kRangeGrain, [&](std::size_t b, std::size_t e) {
      for (std::size_t cell = b; cell < e; ++cell) {
        std::uint32_t at = d.cell_begin[cell];
        for (std::size_t p = 0; p < pieces; ++p) at += std::exchange(next[p][cell], at);
      }
    });
    detail::parallel_ranges(pieces, 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t p = b; p < e; ++p)
        put_range(piece_begin(p), piece_begin(p + 1), second_at(piece_begin(p)), next[p].data());
    });
  }
  // The records' normals shared in record order: a cell's triangles are
  // neighbours in normal space, mostly the same few vertices. (Written as
  // rows in triangle order first, as the records were: the table's pass
  // reads them in a row, and a flat table keeps them as they are.)
  d.records = detail::CornerTable::from_rows(std::move(rows), records, options.threads);
  d.spot_normals = AlignedFloats(9, spot_only.size());
  for (int c = 0; c < 9; ++c)
    for (std::size_t e = 0; e < spot_only.size(); ++e) d.spot_normals[c][e] = src[c][spot_only[e]];
  d.spot_ids = std::move(spot_only);
  d.always_ids = detail::RankedIds(always, n);  // (the culled scan keeps its own: ScanBlocks::always)
  keep_for_scans(d, method, tris, overflow);
  return index;
}

std::size_t NormalIndex::query(const glm::vec3& h, std::vector<std::uint32_t>& hits) const {
  hits.clear();
  if (!data_ || data_->count == 0) return 0;
  const Data& d = *data_;
  const reference::Unit unit = reference::normalize(h);
  if (!unit.ok) {  // as detect(): a hostile h rules nothing out
    every_index(d.count, hits);
    return hits.size();
  }
  const float unit_h[3] = {unit.n.x, unit.n.y, unit.n.z};
  if (d.strategy == IndexStrategy::scan) {
    detail::scan_blocks(d.scan, d.overflow_prepared, unit_h, hits);
    return hits.size();
  }
  scan_overflow(d, unit_h, hits);
  const dispatch::Kernels& k = dispatch::active_kernels();
  auto run = [&](const TriangleNormalsView& v, std::uint8_t* out) { k.detect_uniform(d.method, v, unit_h, out); };
  auto accepted = [](std::uint8_t b) { return b != 0; };
  {
    Stager stage(d, run, accepted, hits, unit_h);
    // A triangle accepting h has its cap's centre within its radius (at most
    // the level's cap_limit) of dir(h): in a cell of that cap around dir(h).
    const glm::dvec3 c = glm::normalize(glm::dvec3(unit.n.x, unit.n.y, unit.n.z));
    const double centre[3] = {c.x, c.y, c.z};
    const detail::FaceView view = CubeMap::view_of(centre);
    CellBox box[6];
    for (const Level& level : d.levels) {
      if (!level.count) continue;
      const int boxes = level.map.boxes_near(view, level.query_radius, level.query_sine, box);
      for (int b = 0; b < boxes; ++b)
        for_each_row(level.map, box[b], [&](std::uint32_t cell, std::uint32_t n) { stage.add_cells(level.first + cell, n); });
    }
  }
  // Each triangle once, but a sliver's two caps may both be visited.
  std::sort(hits.begin(), hits.end());
  hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
  d.always_ids.merge_into(hits);
  return hits.size();
}

std::size_t NormalIndex::query_spot(const glm::vec3& h, Spot spot, std::vector<std::uint32_t>& lit) const {
  const placement::SpotLimits limits = detail::spot_limits(spot);  // throws for an invalid spot
  lit.clear();
  if (!data_ || data_->count == 0) return 0;
  const Data& d = *data_;
  const dispatch::Kernels& k = dispatch::active_kernels();
  const reference::Unit unit = reference::normalize(h);
  if (!unit.ok) {  // as place(): outside_crossing everywhere
    every_index(d.count, lit);
    return lit.size();
  }
  const float unit_h[3] = {unit.n.x, unit.n.y, unit.n.z};
  auto run = [&](const TriangleNormalsView& v, std::uint8_t* out) { k.place_uniform(v, unit_h, limits, out); };
  auto lit_class = [](std::uint8_t c) { return c != std::uint8_t(Placement::outside); };
  if (d.strategy == IndexStrategy::scan) {
    scan_corners(d.scan_normals, run, lit_class, lit);
    return lit.size();
  }
  {
    Stager stage(d, run, lit_class, lit);
    // place() says something other than `outside` only when h is in the
    // triangle's exact (or cone) region, which its cap holds, or when the
    // spot nearly reaches a corner, which the cap holds too (a corner is a
    // direction the triangle truly contains, so detect(exact) accepts it):
    // within spot_cap_reach of the cap's centre (src/spot_limits.hpp), which
    // grows with the cap's radius, at most the level's cap_limit.
    const glm::dvec3 c = glm::normalize(glm::dvec3(unit.n.x, unit.n.y, unit.n.z));
    CellBox box[6];
    for (const Level& level : d.levels) {
      if (!level.count) continue;
      const double around = detail::spot_cap_reach(limits, level.cap_limit);
      const int boxes = level.map.boxes(Cap{{c.x, c.y, c.z}, std::min(around, kPi)}, box);
      for (int b = 0; b < boxes; ++b)
        for_each_row(level.map, box[b], [&](std::uint32_t cell, std::uint32_t n) { stage.add_cells(level.first + cell, n); });
    }
  }
  scan(d.overflow_view(), d.overflow_ids.data(), run, lit_class, lit);
  scan(d.spot_view(), d.spot_ids.data(), run, lit_class, lit);
  // A triangle on the spot list (or with two caps) may appear twice.
  if (lit.size() > d.count / 32) {
    std::vector<std::uint64_t> seen((d.count + 63) / 64, 0);
    for (std::uint32_t i : lit) seen[i / 64] |= std::uint64_t{1} << (i % 64);
    lit.clear();
    for (std::size_t w = 0; w < seen.size(); ++w)
      for (std::uint64_t bits = seen[w]; bits; bits &= bits - 1)
        lit.push_back(std::uint32_t(w * 64 + std::size_t(__builtin_ctzll(bits))));
  } else {
    std::sort(lit.begin(), lit.end());
    lit.erase(std::unique(lit.begin(), lit.end()), lit.end());
  }
  d.always_ids.merge_into(lit);  // place(): outside_crossing
  return lit.size();
}

std::size_t NormalIndex::memory_bytes() const noexcept {
  if (!data_) return 0;
  const Data& d = *data_;
  const std::size_t words =
      d.ids.size() + d.cell_begin.size() + d.overflow_ids.size() + d.spot_ids.size();
  std::size_t tables = 0;
  for (const Level& level : d.levels) tables += level.map.table_bytes();
  return sizeof(Data) + d.levels.size() * sizeof(Level) + tables + d.records.bytes() + d.scan_normals.bytes() +
         d.record_caps.size() * sizeof(detail::RecordCap) + words * sizeof(std::uint32_t) +
         d.overflow_normals.bytes() + d.overflow_prepared.memory_bytes() + d.spot_normals.bytes() + d.scan.bytes() +
         d.always_ids.bytes();
}

Method NormalIndex::method() const noexcept { return data_ ? data_->method : Method::safe; }
IndexStrategy NormalIndex::strategy() const noexcept { return data_ ? data_->strategy : IndexStrategy::scan; }
std::size_t NormalIndex::size() const noexcept { return data_ ? data_->count : 0; }
std::uint32_t NormalIndex::resolution() const noexcept {
  return data_ && !data_->levels.empty() ? data_->levels.back().map.resolution() : 0;
}
std::size_t NormalIndex::levels() const noexcept { return data_ ? data_->levels.size() : 0; }
std::size_t NormalIndex::filed_entries() const noexcept { return data_ ? data_->ids.size() : 0; }
std::size_t NormalIndex::overflow_count() const noexcept {
  if (!data_) return 0;
  if (data_->strategy == IndexStrategy::cells) return data_->overflow_ids.size() + data_->always_ids.size();
  return data_->count - data_->scan.blocked;  // the tail (everything for the plain scan)
}
std::size_t NormalIndex::scan_blocks() const noexcept { return data_ ? data_->scan.blocks() : 0; }
std::size_t NormalIndex::largest_cell() const noexcept { return data_ ? data_->largest_cell : 0; }

namespace detail {

std::vector<std::uint32_t> IndexInspector::record_ids(const NormalIndex& index) {
  if (!index.data_) return {};
  const auto& ids = index.data_->ids;
  return std::vector<std::uint32_t>(ids.data(), ids.data() + ids.size());
}

std::vector<std::uint8_t> IndexInspector::record_caps(const NormalIndex& index) {
  if (!index.data_) return {};
  const auto& caps = index.data_->record_caps;
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(caps.data());
  return std::vector<std::uint8_t>(bytes, bytes + caps.size() * sizeof(RecordCap));
}

std::vector<std::uint32_t> IndexInspector::cell_begin(const NormalIndex& index) {
  return index.data_ ? index.data_->cell_begin : std::vector<std::uint32_t>{};
}

std::vector<std::uint32_t> IndexInspector::corner_indices(const NormalIndex& index) {
  if (!index.data_) return {};
  const NormalIndex::Data& d = *index.data_;
  const CornerTable& t = d.strategy == IndexStrategy::cells ? d.records : d.scan_normals;
  std::vector<std::uint32_t> out;
  if (!t.shared()) return out;
  out.reserve(3 * t.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    for (int k = 0; k < 3; ++k) out.push_back(std::uint32_t((t.corner(i, k) - t.corner(0, 0)) / 3));
  return out;
}

std::vector<std::uint32_t> IndexInspector::scan_order(const NormalIndex& index) {
  if (!index.data_ || index.data_->strategy != IndexStrategy::scan) return {};
  const ScanBlocks& s = index.data_->scan;
  std::vector<std::uint32_t> out(s.positions);
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = std::uint32_t(k);
  s.triangles_at(out.data(), out.size());
  return out;
}

}  // namespace detail
}  // namespace glint
