// NormalIndex: build (file each triangle under the cube-map cells its proven
// region cap meets), query (one cell plus the overflow list) and query_spot
// (the cells within reach of the spot). Layout and proof: docs/index.md.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "aligned_floats.hpp"
#include "checks.hpp"
#include "cube_map.hpp"
#include "dispatch/kernels.hpp"
#include "glint/index.hpp"
#include "kernels/margins.hpp"
#include "kernels/reference/geometry.hpp"
#include "region_caps.hpp"
#include "spot_limits.hpp"

namespace glint {
namespace {

using detail::AlignedArray;
using detail::AlignedFloats;
using detail::Cap;
using detail::CellBox;
using detail::CubeMap;

constexpr std::uint32_t kMaxResolution = 4096;
// A triangle whose cap meets more cells than this is scanned by every query
// instead (copies in many cells would cost more memory than one scan costs).
constexpr std::uint32_t kMaxCellsPerTriangle = 128;
// The default resolution aims at this many cells per triangle on average: a
// triangle costs 40 bytes in its home cell and 4 in each further cell, so
// 2.5 cells cost 46 bytes per triangle, under twice safe's prepared 26.
constexpr double kTargetCellsPerTriangle = 2.5;
// ... and keeps at least this many triangles at home in a cell on average,
// which bounds the cell offsets (8 bytes a cell) to 2 bytes per triangle.
constexpr double kLeastTrianglesPerCell = 4;
constexpr std::size_t kChunk = 2048;  // triangles per prepare call
constexpr std::size_t kStage = 256;   // triangles per kernel call of a query

constexpr double kPi = 3.14159265358979323846;

TriangleNormalsView slice(const TriangleNormalsView& v, std::size_t first, std::size_t n) {
  return {v.ax + first, v.ay + first, v.az + first, v.bx + first, v.by + first,
          v.bz + first, v.cx + first, v.cy + first, v.cz + first, n};
}

TriangleNormalsView view_of(const AlignedFloats& f, std::size_t n) {
  return {f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8], n};
}

// Where a triangle is filed (filing_of below).
struct Filing {
  std::optional<Cap> cap;
  bool holds_inside = true;       // the caps hold place()'s "inside" region too
  std::optional<Cap> antipodal = std::nullopt;  // a second cap (exact's second piece), filed like the first
};

// A cap kept as floats during the build: the centre rounded (moving it by at
// most 1e-7 rad) and the radius widened by 5e-7 to cover that.
struct StoredCap {
  float centre[3];
  float radius;  // < 0: no cap, the overflow list
  bool holds_inside;
  Cap widened() const {
    const glm::dvec3 c = glm::normalize(glm::dvec3(centre[0], centre[1], centre[2]));
    return {{c.x, c.y, c.z}, double(radius) + 5e-7};
  }
};

StoredCap store(const Filing& filing) {
  const std::optional<Cap>& cap = filing.cap;
  if (!cap) return {{0, 0, 0}, -1.0f, false};
  StoredCap s{{float(cap->centre[0]), float(cap->centre[1]), float(cap->centre[2])}, float(cap->radius),
              filing.holds_inside};
  if (double(s.radius) < cap->radius) s.radius = std::nextafter(s.radius, INFINITY);
  return s;
}

// The prepared forms of one chunk of triangles, as the kernels compute them.
struct ChunkForms {
  AlignedFloats lines{6, kChunk}, planes{12, kChunk}, cones{4, kChunk};
  std::uint16_t flags[kChunk];
  std::uint8_t line_route[kChunk], plane_route[kChunk];

  prepared::ProjectedLines projected() { return {{lines[0], lines[1], lines[2]}, {lines[3], lines[4], lines[5]}, flags}; }
  prepared::ExactPlanes exact() {
    prepared::ExactPlanes p;
    for (int i = 0; i < 9; ++i) p.normal[i] = planes[i];
    for (int i = 0; i < 3; ++i) p.tolerance[i] = planes[9 + i];
    return p;
  }
  prepared::ConeCaps cone() { return {{cones[0], cones[1], cones[2]}, cones[3]}; }
};

// Where triangle i of the chunk is filed: a cap holding everything `method`
// can accept and, when it can be bounded too, everything place() counts as
// "h inside" (detect(exact), or the cone rule for a degenerate triangle).
// exact's region of a sliver can have a second piece near the antipode (its
// tolerances then let -h pass: the pushed planes' apex lies outside the
// sphere); such a triangle is filed by safe's region alone and scanned by
// every query_spot.
Filing filing_of(Method method, ChunkForms& f, std::size_t i) {
  float normal[9], tolerance[3];
  for (int c = 0; c < 9; ++c) normal[c] = f.planes[c][i];
  for (int c = 0; c < 3; ++c) tolerance[c] = f.planes[9 + c][i];
  const float axis[3] = {f.cones[0][i], f.cones[1][i], f.cones[2][i]};
  if (f.plane_route[i] == prepared::to_cone) return {detail::cone_region(axis, f.cones[3][i])};
  std::optional<Cap> exact = detail::exact_region(normal, tolerance), antipodal;
  if (!exact) {
    if (const auto pieces = detail::exact_region_pieces(normal, tolerance)) {
      exact = pieces->front;
      antipodal = pieces->back;
    }
  }
  if (method == Method::exact || f.line_route[i] == prepared::to_exact) return {exact, true, antipodal};
  const float k[3] = {f.lines[0][i], f.lines[1][i], f.lines[2][i]};
  const float b[3] = {f.lines[3][i], f.lines[4][i], f.lines[5][i]};
  const auto lines = detail::projected_region(k, b, f.flags[i]);
  if (!lines) return {std::nullopt};
  if (!exact) return {lines, false};
  // safe's own region is one piece; the second piece is exact's, for query_spot.
  return {detail::enclosing(*lines, *exact), true, antipodal};
}

// The longest chord between the unit corners of triangle i (as place()'s
// arc test measures its edges), rounded up.
double longest_chord(const TriangleNormalsView& v, std::size_t i) {
  const glm::dvec3 a = glm::normalize(glm::dvec3(v.ax[i], v.ay[i], v.az[i]));
  const glm::dvec3 b = glm::normalize(glm::dvec3(v.bx[i], v.by[i], v.bz[i]));
  const glm::dvec3 c = glm::normalize(glm::dvec3(v.cx[i], v.cy[i], v.cz[i]));
  return std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)}) * (1 + 1e-6) + 2e-6;
}

// Cells per triangle for caps of angular radius rho at resolution r: a cell
// spans pi/(2r) of angle at a face's centre line and ~1.3x less at worst,
// so a cap spans about 1 + 2*1.3*rho/(pi/(2r)) cells each way.
double estimated_cells(double rho, std::uint32_t r) {
  const double side = 1 + 2 * 1.3 * rho * r / (kPi / 2);
  return std::min(side * side, double(kMaxCellsPerTriangle + 1));
}

std::uint32_t default_resolution(const std::vector<StoredCap>& caps) {
  const std::size_t n = caps.size();
  const std::size_t stride = std::max<std::size_t>(1, n / 65536);
  std::vector<double> radii;
  std::size_t sampled = 0;
  for (std::size_t i = 0; i < n; i += stride, ++sampled)
    if (caps[i].radius >= 0) radii.push_back(caps[i].radius);
  const auto multiplicity = [&](std::uint32_t r) {
    double cells = double(sampled - radii.size());  // overflow triangles: stored once
    for (double rho : radii) cells += estimated_cells(rho, r);
    return cells / double(std::max<std::size_t>(sampled, 1));
  };
  std::uint32_t lo = 1, hi = kMaxResolution;  // largest r with multiplicity(r) <= target
  while (lo < hi) {
    const std::uint32_t mid = (lo + hi + 1) / 2;
    if (multiplicity(mid) <= kTargetCellsPerTriangle) lo = mid;
    else hi = mid - 1;
  }
  const double by_count = std::floor(std::sqrt(double(n) / (6 * kLeastTrianglesPerCell)));
  return std::max<std::uint32_t>(1, std::min<std::uint32_t>(lo, std::uint32_t(std::min(by_count, 4096.0))));
}

int boxes_of(const CubeMap& map, const StoredCap& cap, CellBox out[6], std::uint32_t& cells) {
  cells = 0;
  if (cap.radius < 0) return 0;
  const int n = map.boxes(cap.widened(), out);
  for (int b = 0; b < n; ++b) cells += out[b].cells();
  return n;
}

template <class F>
void for_each_cell(const CubeMap& map, const CellBox& box, F&& f) {
  for (std::uint32_t j = box.j0; j <= box.j1; ++j)
    for (std::uint32_t i = box.i0; i <= box.i1; ++i) f(map.cell(box.face, i, j));
}

}  // namespace

struct NormalIndex::Data {
  Method method = Method::safe;
  std::size_t count = 0;
  CubeMap map{1};
  // Every filed triangle is stored once, as a record of its nine normal
  // components, in the cell holding its cap's centre (its home); the other
  // cells its cap meets list the record's position (guests). Within a cell
  // both runs ascend in triangle index.
  AlignedArray<float> records;           // 9 floats per filed triangle, in home-cell order
  AlignedArray<std::uint32_t> ids;       // record -> triangle index
  std::vector<std::uint32_t> home_begin; // cell_count + 1 offsets into records
  std::vector<std::uint32_t> guest_begin;  // cell_count + 1 offsets into guests
  AlignedArray<std::uint32_t> guests;      // record positions
  AlignedFloats overflow_normals;          // SoA, scanned by every query_spot
  Prepared overflow_prepared;              // the same triangles prepared: query's scan
  std::vector<std::uint32_t> overflow_ids;  // ascending
  AlignedFloats spot_normals;               // filed, but scanned by every query_spot too
  std::vector<std::uint32_t> spot_ids;      // ascending
  double longest_filed_chord = 0;           // over triangles filed in cells
  std::size_t largest_cell = 0;

  TriangleNormalsView overflow_view() const { return view_of(overflow_normals, overflow_ids.size()); }
  TriangleNormalsView spot_view() const { return view_of(spot_normals, spot_ids.size()); }

  // Runs `run(view, out)` over the triangles of `cell` (home records, then
  // guests), staged kStage at a time into SoA, and appends the triangle
  // index of every one whose output byte passes `keep`.
  template <class Run, class Keep>
  void scan_cell(std::uint32_t cell, Run&& run, Keep&& keep, std::vector<std::uint32_t>& hits) const {
    alignas(64) float stage[9][kStage];
    std::uint32_t where[kStage];
    std::uint8_t out[kStage];
    const TriangleNormalsView v{stage[0], stage[1], stage[2], stage[3], stage[4],
                                stage[5], stage[6], stage[7], stage[8], 0};
    std::size_t staged = 0;
    const auto flush = [&] {
      TriangleNormalsView part = v;
      part.count = staged;
      run(part, out);
      for (std::size_t i = 0; i < staged; ++i)
        if (keep(out[i])) hits.push_back(ids[where[i]]);
      staged = 0;
    };
    const auto add = [&](std::uint32_t record) {
      const float* r = records.data() + std::size_t(record) * 9;
      for (int c = 0; c < 9; ++c) stage[c][staged] = r[c];
      where[staged++] = record;
      if (staged == kStage) flush();
    };
    for (std::uint32_t r = home_begin[cell]; r < home_begin[cell + 1]; ++r) add(r);
    for (std::uint32_t g = guest_begin[cell]; g < guest_begin[cell + 1]; ++g) add(guests[g]);
    if (staged) flush();
  }
};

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
  if (options.resolution > kMaxResolution)
    throw std::invalid_argument(std::string(who) + ": resolution " + std::to_string(options.resolution) +
                                " is above " + std::to_string(kMaxResolution));
  if (tris.count > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error(std::string(who) + ": more than 2^32 - 1 triangles");
  const dispatch::Kernels& k = dispatch::active_kernels();
  const std::size_t n = tris.count;

  NormalIndex index;
  index.data_ = std::make_unique<Data>();
  Data& d = *index.data_;
  d.method = method;
  d.count = n;

  // 1. Each triangle's filing cap, from its prepared forms.
  std::vector<StoredCap> caps(n);
  std::vector<std::pair<std::uint32_t, StoredCap>> antipodal;  // second caps, ascending triangle
  {
    ChunkForms f;
    for (std::size_t first = 0; first < n; first += kChunk) {
      const std::size_t m = std::min(kChunk, n - first);
      const TriangleNormalsView v = slice(tris, first, m);
      if (method == Method::safe) k.prepare_projected(Method::safe, v, f.projected(), f.line_route);
      k.prepare_exact(v, f.exact(), f.plane_route);
      k.prepare_cone(v, f.cone());
      for (std::size_t i = 0; i < m; ++i) {
        const Filing filing = filing_of(method, f, i);
        caps[first + i] = store(filing);
        if (filing.cap && filing.antipodal)
          antipodal.emplace_back(std::uint32_t(first + i), store({filing.antipodal}));
      }
    }
  }

  // 2. The grid.
  d.map = CubeMap(options.resolution ? options.resolution : default_resolution(caps));
  const std::uint32_t cells = d.map.cell_count();

  // 3. Count home records and guests per cell; wide triangles overflow.
  std::vector<std::uint32_t> homes(cells, 0), guests(cells, 0), home_of(n);
  // Each filed triangle's guest cells, in triangle order, so step 4 need not
  // recompute them.
  std::vector<std::uint32_t> guest_cells;
  guest_cells.reserve(n + n / 2);
  std::vector<std::uint8_t> guest_count(n, 0);  // <= kMaxCellsPerTriangle - 1
  std::size_t overflow = 0, filed = 0, spot_only = 0;
  CellBox box[6], second[6];
  std::vector<std::uint32_t> cells_of_t;
  std::size_t next_antipodal = 0;
  for (std::size_t t = 0; t < n; ++t) {
    std::uint32_t touched = 0, touched_second = 0;
    const int boxes = boxes_of(d.map, caps[t], box, touched);
    int boxes_second = 0;
    if (next_antipodal < antipodal.size() && antipodal[next_antipodal].first == t)
      boxes_second = boxes_of(d.map, antipodal[next_antipodal++].second, second, touched_second);
    if (boxes == 0 || touched + touched_second > kMaxCellsPerTriangle) {
      caps[t].radius = -1.0f;
      ++overflow;
      continue;
    }
    const std::uint32_t home = d.map.cell_of(caps[t].centre[0], caps[t].centre[1], caps[t].centre[2]);
    home_of[t] = home;
    ++homes[home];
    spot_only += !caps[t].holds_inside;
    ++filed;
    // One box per face: a cap's boxes never share a cell, two caps' may.
    cells_of_t.clear();
    for (int b = 0; b < boxes; ++b) for_each_cell(d.map, box[b], [&](std::uint32_t c) { cells_of_t.push_back(c); });
    for (int b = 0; b < boxes_second; ++b)
      for_each_cell(d.map, second[b], [&](std::uint32_t c) { cells_of_t.push_back(c); });
    if (boxes_second) {
      std::sort(cells_of_t.begin(), cells_of_t.end());
      cells_of_t.erase(std::unique(cells_of_t.begin(), cells_of_t.end()), cells_of_t.end());
    }
    for (std::uint32_t c : cells_of_t) {
      if (c == home) continue;
      ++guests[c];
      ++guest_count[t];
      guest_cells.push_back(c);
    }
    d.longest_filed_chord = std::max(d.longest_filed_chord, longest_chord(tris, t));
  }
  const std::size_t guest_total = guest_cells.size();
  if (guest_total > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error(std::string(who) + ": more than 2^32 - 1 cell entries");

  // 4. Offsets, then the records and guests, in triangle order so that each
  // cell's runs ascend.
  d.home_begin.assign(cells + 1, 0);
  d.guest_begin.assign(cells + 1, 0);
  for (std::uint32_t c = 0; c < cells; ++c) {
    d.home_begin[c + 1] = d.home_begin[c] + homes[c];
    d.guest_begin[c + 1] = d.guest_begin[c] + guests[c];
    d.largest_cell = std::max<std::size_t>(d.largest_cell, std::size_t(homes[c]) + guests[c]);
  }
  d.records = AlignedArray<float>(filed * 9);
  d.ids = AlignedArray<std::uint32_t>(filed);
  d.guests = AlignedArray<std::uint32_t>(guest_total);
  d.overflow_normals = AlignedFloats(9, overflow);
  d.overflow_ids.reserve(overflow);
  d.spot_normals = AlignedFloats(9, spot_only);
  d.spot_ids.reserve(spot_only);
  const float* src[9] = {tris.ax, tris.ay, tris.az, tris.bx, tris.by, tris.bz, tris.cx, tris.cy, tris.cz};
  std::copy(d.home_begin.begin(), d.home_begin.end() - 1, homes.begin());    // next free record per cell
  std::copy(d.guest_begin.begin(), d.guest_begin.end() - 1, guests.begin());  // next free guest per cell
  std::size_t next_guest = 0;  // into guest_cells
  for (std::size_t t = 0; t < n; ++t) {
    if (caps[t].radius < 0) {
      const std::size_t e = d.overflow_ids.size();
      for (int c = 0; c < 9; ++c) d.overflow_normals[c][e] = src[c][t];
      d.overflow_ids.push_back(std::uint32_t(t));
      continue;
    }
    if (!caps[t].holds_inside) {
      const std::size_t e = d.spot_ids.size();
      for (int c = 0; c < 9; ++c) d.spot_normals[c][e] = src[c][t];
      d.spot_ids.push_back(std::uint32_t(t));
    }
    const std::uint32_t home = home_of[t], record = homes[home]++;
    for (int c = 0; c < 9; ++c) d.records[std::size_t(record) * 9 + std::size_t(c)] = src[c][t];
    d.ids[record] = std::uint32_t(t);
    for (std::uint8_t g = 0; g < guest_count[t]; ++g) d.guests[guests[guest_cells[next_guest++]]++] = record;
  }
  // The overflow list is scanned by every query: in prepared form that costs
  // a tenth of the fused kernels (same bytes out, by construction).
  d.overflow_prepared = prepare(method, d.overflow_view());
  return index;
}

namespace {

// Appends the ids of the triangles of `v` whose kernel output byte passes
// `keep`, calling `run(view, out)` on chunks of at most kChunk triangles.
template <class Run, class Keep>
void scan(const TriangleNormalsView& v, const std::uint32_t* ids, Run&& run, Keep&& keep,
          std::vector<std::uint32_t>& hits) {
  std::uint8_t out[kChunk];
  for (std::size_t first = 0; first < v.count; first += kChunk) {
    const std::size_t m = std::min(kChunk, v.count - first);
    run(slice(v, first, m), out);
    for (std::size_t i = 0; i < m; ++i)
      if (keep(out[i])) hits.push_back(ids[first + i]);
  }
}

void every_index(std::size_t n, std::vector<std::uint32_t>& out) {
  out.resize(n);
  std::iota(out.begin(), out.end(), 0u);
}

}  // namespace

std::size_t NormalIndex::query(const glm::vec3& h, std::vector<std::uint32_t>& hits) const {
  hits.clear();
  if (!data_ || data_->count == 0) return 0;
  const Data& d = *data_;
  const dispatch::Kernels& k = dispatch::active_kernels();
  const reference::Unit unit = reference::normalize(h);
  if (!unit.ok) {  // as detect(): a hostile h rules nothing out
    every_index(d.count, hits);
    return hits.size();
  }
  const float unit_h[3] = {unit.n.x, unit.n.y, unit.n.z};
  const auto run = [&](const TriangleNormalsView& v, std::uint8_t* out) {
    k.detect_uniform(d.method, v, unit_h, out);
  };
  const auto accepted = [](std::uint8_t b) { return b != 0; };
  d.scan_cell(d.map.cell_of(unit.n.x, unit.n.y, unit.n.z), run, accepted, hits);
  if (!d.overflow_ids.empty()) {
    std::vector<std::uint8_t> out(d.overflow_ids.size());
    detect(d.overflow_prepared, h, out);
    for (std::size_t i = 0; i < out.size(); ++i)
      if (out[i]) hits.push_back(d.overflow_ids[i]);
  }
  // Each triangle once (its home, a guest entry or the overflow list): the
  // few hits only need sorting.
  std::sort(hits.begin(), hits.end());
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
  const auto run = [&](const TriangleNormalsView& v, std::uint8_t* out) {
    k.place_uniform(v, unit_h, limits, out);
  };
  const auto lit_class = [](std::uint8_t c) { return c != std::uint8_t(Placement::outside); };

  // place() says something other than `outside` only when h is in the
  // triangle's exact (or cone) region, which the triangle's own cell holds,
  // or when a corner is within the widened chord reach_chord + |edge| +
  // spot_absolute of h (its "near" test; the corner and cover tests need
  // less). Every cell meeting that reach around h is visited.
  const double reach = (double(limits.reach_chord) + d.longest_filed_chord + 2 * double(margins::spot_absolute)) *
                           (1 + 1e-5) + 3e-6;
  const glm::dvec3 c = glm::normalize(glm::dvec3(unit.n.x, unit.n.y, unit.n.z));
  const Cap around{{c.x, c.y, c.z}, reach >= 2 ? kPi : 2 * std::asin(reach / 2) + 2e-6};
  CellBox box[6];
  const int boxes = d.map.boxes(around, box);
  for (int b = 0; b < boxes; ++b) {
    for_each_cell(d.map, box[b], [&](std::uint32_t cell) { d.scan_cell(cell, run, lit_class, lit); });
  }
  scan(d.overflow_view(), d.overflow_ids.data(), run, lit_class, lit);
  scan(d.spot_view(), d.spot_ids.data(), run, lit_class, lit);
  // A triangle filed in several of the visited cells appears once per cell
  // (and once more if it is on the spot list).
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
  return lit.size();
}

std::size_t NormalIndex::memory_bytes() const noexcept {
  if (!data_) return 0;
  const Data& d = *data_;
  const std::size_t words = d.ids.size() + d.home_begin.size() + d.guest_begin.size() + d.guests.size() +
                            d.overflow_ids.size() + d.spot_ids.size();
  return sizeof(Data) + d.records.size() * sizeof(float) + words * sizeof(std::uint32_t) +
         d.overflow_normals.bytes() + d.overflow_prepared.memory_bytes() + d.spot_normals.bytes();
}

Method NormalIndex::method() const noexcept { return data_ ? data_->method : Method::safe; }
std::size_t NormalIndex::size() const noexcept { return data_ ? data_->count : 0; }
std::uint32_t NormalIndex::resolution() const noexcept { return data_ ? data_->map.resolution() : 0; }
std::size_t NormalIndex::filed_entries() const noexcept {
  return data_ ? data_->ids.size() + data_->guests.size() : 0;
}
std::size_t NormalIndex::overflow_count() const noexcept { return data_ ? data_->overflow_ids.size() : 0; }
std::size_t NormalIndex::largest_cell() const noexcept { return data_ ? data_->largest_cell : 0; }

}  // namespace glint
