// The culled scan of IndexStrategy::scan (src/scan_blocks.hpp;
// docs/index.md §1 "The scan's blocks", docs/index.md §2 "Why skipping a block is
// exact").
#include "scan_blocks.hpp"

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include <glm/geometric.hpp>

#include "cube_map.hpp"
#include "dispatch/kernels.hpp"
#include "hit_bits.hpp"
#include "kernels/reference/reference.hpp"
#include "parallel_ranges.hpp"
#include "prepared_frames.hpp"

namespace glint::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;
// A block's chord limit over its radius's chord k = 2 sin(R/2): the float
// test sees the kernels' unit h within 3.5 units of 2^-24 of dir(h) (its
// length; counted as 5.5, 3.3e-7) and the centre within 6e-8 of its double
// one, and rounds the chord by a factor below 1 + 1.8e-7, so it computes at
// most k + 3.9e-7 + 1.8e-7 k (docs/index.md §2, "Why skipping a block is
// exact"). The limit is k + 4.5e-7 + 2e-7 k. Adversarial h reach 1.4e-7
// over k (tests/test_index_scan.cpp): a quarter of kChordPad fails there.
constexpr double kChordPad = 4.5e-7, kChordSlope = 2e-7;
// Positions a kernel call covers (a stack buffer of bytes and indices).
constexpr std::size_t kRun = 4096;
// Positions of the tail (all of the plain scan) a frame call covers, its
// bits on the stack and its indices in a per-thread buffer. Each call costs
// the main frame's and both side tables' setup, their partial last blocks
// and a search of each side index: on the 11K dragon (a plain scan of three
// 4096-position calls) about 0.35 µs a call, a quarter of the query, which
// one call of up to 16384 takes back (AVX-512 `safe`, 4.07 -> 3.38 µs).
constexpr std::size_t kTailRun = 16384;
// Blocks tested at a time (a word of bits per 64).
constexpr std::size_t kTestChunk = 4096;
// The culled scan asks for the data of the run kPrefetchRuns ahead of the
// one it scans, its first kPrefetchBlocks blocks (for safe's main pass, 26
// cache lines a block).
constexpr std::size_t kPrefetchRuns = 2, kPrefetchBlocks = 2;

// Cost model of estimated_cost, in prepared-scan triangles (measured on the
// Stanford dragon at 11K-871K triangles, AVX-512; docs/index.md §1): a
// triangle read in a block run costs about 1.5 (short runs far apart defeat
// the hardware prefetchers), a run about 200 for safe and 100 for exact (its
// kernel calls and first cache misses; exact's triangle costs twice safe's),
// a block's test 0.2 and 0.1 (the dispatched chord_tests), a tail triangle 1.
constexpr double kRunTriangleCost = 1.5;
constexpr double kRunCost[2] = {200.0, 100.0};   // safe, exact
constexpr double kTestCost[2] = {0.2, 0.1};      // safe, exact
constexpr int kCostDirections = 128;

// The scan order's key of a cap centre: its cube face, then the index of its
// face coordinates along a Hilbert curve on a 1024 x 1024 grid, so that
// neighbours in the order are near on the sphere at every scale. Consecutive
// Hilbert cells always share a side; a Morton order (tried first) jumps
// across the face at its power-of-two borders, and the 64 positions of a
// block straddled those jumps: on the 202K-triangle dragon a random h
// scanned 10.7K triangles of its blocks, against 7.1K in Hilbert order (and
// 6.3K with block_centre's steps, all before the radius classes below;
// docs/index.md §1).
std::uint64_t curve_key(const double c[3]) {
  const double m[3] = {std::fabs(c[0]), std::fabs(c[1]), std::fabs(c[2])};
  int axis = 0;
  if (m[1] > m[0]) axis = 1;
  if (m[2] > m[axis]) axis = 2;
  const std::uint64_t face = std::uint64_t(2 * axis + (c[axis] < 0 ? 1 : 0));
  const auto grid = [&](double coordinate) {  // coordinate / m[axis] is in [-1, 1]
    return std::uint32_t(std::clamp((coordinate / m[axis] + 1) * 512.0, 0.0, 1023.0));
  };
  std::uint32_t u = grid(c[(axis + 1) % 3]), v = grid(c[(axis + 2) % 3]);
  // The classic quadrant walk: at each scale, the quadrant's place along
  // the curve, then the coordinates turned into that quadrant's frame.
  std::uint64_t key = 0;
  for (std::uint32_t side = 512; side > 0; side /= 2) {
    const std::uint32_t ru = (u & side) ? 1 : 0, rv = (v & side) ? 1 : 0;
    key += std::uint64_t(side) * side * ((3 * ru) ^ rv);
    if (rv == 0) {
      if (ru == 1) u = side - 1 - (u & (side - 1)), v = side - 1 - (v & (side - 1));
      std::swap(u, v);
    }
  }
  return face << 20 | key;
}

// Radius classes. Sorting by radius first keeps a block's members alike in
// width, but an octave with few members spreads its blocks over the sphere:
// the 202K dragon's 64 narrowest caps (under 0.45 degrees) made one block of
// radius 2.5 rad, scanned by most h. Neighbouring octaves are merged
// into one class where that narrows the blocks more than it widens their
// members, by the estimate below: a block of a class of `count` members,
// whose centres occupy `cells` of the 96 coarse cells (cube face and a 4 x 4
// Hilbert cell), covers about 64 / count of that area, so its centres lie
// within the cap of that area, and its radius is that cap's plus the widest
// member's; a uniform h scans it with the chance (1 - cos R) / 2. The
// classes minimize the sum of count times that chance (a partition of the
// octaves into runs, by dynamic programming). The spread counts twice:
// Hilbert blocks are not discs. On the 202K dragon a random h scanned 8.2K
// triangles of blocks before, 7.6K after, 7.1K with blocks also cut at each
// face's end (plan); on 2CylinderEngine 4.6K, 3.3K, 2.9K (docs/index.md §1,
// "The scan's blocks").
constexpr std::size_t kOctaves = 32, kCoarseCells = 96;
struct OctaveStats {
  std::size_t count = 0;
  double widest = 0;  // the largest widened radius
  std::bitset<kCoarseCells> cells;
};
std::size_t coarse_cell(std::uint64_t curve) {  // curve_key's face and top four bits
  return std::size_t(curve >> 20) * 16 + std::size_t(curve >> 16 & 15);
}
double class_cost(std::size_t count, double widest, std::size_t cells) {
  // (A class of fewer than 64 is one block over all its cells, or since
  // blocks are cut at cube faces one per face: an overestimate of its
  // spread, which only leans the choice towards merging it.)
  const double share = double(cells) / kCoarseCells * std::min(1.0, double(kScanBlockSize) / double(count));
  const double radius = std::min(kPi, 2 * std::acos(1 - 2 * share) + widest);
  return double(count) * (1 - std::cos(radius)) / 2;
}
// class_of[o]: the class of octave o (its lowest octave), for the octaves in use.
std::array<std::uint8_t, kOctaves> radius_classes(const std::array<OctaveStats, kOctaves>& octaves) {
  std::vector<std::size_t> used;
  for (std::size_t o = 0; o < kOctaves; ++o)
    if (octaves[o].count > 0) used.push_back(o);
  const std::size_t m = used.size();
  std::vector<double> best(m + 1, 0);
  std::vector<std::size_t> start(m + 1, 0);  // the best partition of used[0, j) ends with used[start[j], j)
  for (std::size_t j = 1; j <= m; ++j) {
    best[j] = INFINITY;
    std::bitset<kCoarseCells> cells;
    std::size_t count = 0;
    for (std::size_t i = j; i-- > 0;) {
      cells |= octaves[used[i]].cells, count += octaves[used[i]].count;
      const double cost = best[i] + class_cost(count, octaves[used[j - 1]].widest, cells.count());
      if (cost < best[j]) best[j] = cost, start[j] = i;
    }
  }
  std::array<std::uint8_t, kOctaves> class_of{};
  for (std::size_t j = m; j > 0; j = start[j])
    for (std::size_t k = start[j]; k < j; ++k) class_of[used[k]] = std::uint8_t(used[start[j]]);
  return class_of;
}

glm::dvec3 centre_of(const Cap& c) { return {c.centre[0], c.centre[1], c.centre[2]}; }

// A unit centre for a block's cap that makes its radius max angle(C, c_i) +
// rho_i small, or none where the members' centres cancel (|sum c_i| <=
// 1e-3). Any unit C is sound (the radius is computed for it afterwards), so
// this is a heuristic: the normalized sum of the centres, then
// kCentreSteps steps of Badoiu and Clarkson's minimax iteration (move 1/(k +
// 2) of the way towards the centre of the member cap reaching farthest),
// keeping the best; the angles it compares are 2 asin(d/2) ~ d + d^3/24 of
// the chords d. On the 202K dragon (Hilbert order) the steps cut the
// triangles a random h scans in blocks from 7.1K to 6.3K; four steps gave
// 6.4K, 24 steps 6.2K.
constexpr int kCentreSteps = 8;
std::optional<glm::dvec3> block_centre(const std::vector<Cap>& members) {
  glm::dvec3 sum(0.0);
  for (const Cap& c : members) sum += centre_of(c);
  if (!(glm::length(sum) > 1e-3)) return std::nullopt;
  // The member reaching farthest from C, and its approximate reach.
  const auto farthest = [&](const glm::dvec3& C, const Cap*& worst) {
    double reach = -1;
    for (const Cap& c : members) {
      const double d = glm::length(C - centre_of(c)), r = d + d * d * d / 24 + c.radius;
      if (r > reach) reach = r, worst = &c;
    }
    return reach;
  };
  glm::dvec3 best = glm::normalize(sum), at = best;
  const Cap* worst = nullptr;
  double best_reach = farthest(best, worst);
  for (int step = 0; step < kCentreSteps; ++step) {
    const glm::dvec3 next = at + (centre_of(*worst) - at) / double(step + 2);
    if (!(glm::length(next) > 1e-3)) break;  // the worst member is antipodal to C
    at = glm::normalize(next);
    const double reach = farthest(at, worst);
    if (reach < best_reach) best_reach = reach, best = at;
  }
  return best;
}

}  // namespace

std::size_t ScanBlocks::bytes() const {
  return (order.size() + first.size()) * sizeof(std::uint32_t) + narrow_order.size() * sizeof(std::uint16_t) +
         always.bytes() + groups.size() * sizeof(Group) + (x.size() + y.size() + z.size() + limit2.size()) * sizeof(float);
}

void ScanBlocks::narrow() {
  if (order.empty() || triangles() > std::size_t{1} << 16) return;
  narrow_order.assign(order.begin(), order.end());  // every id below 2^16
  std::vector<std::uint32_t>().swap(order);
}

ScanBlocks ScanBlocks::plain(std::size_t n) {
  ScanBlocks s;
  s.positions = n;  // (no order: the positions are the triangles)
  s.first.push_back(0);
  return s;
}

// reference::normalize(v).ok: every component finite, not all zero.
static bool normalizable(float x, float y, float z) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && (x != 0 || y != 0 || z != 0);
}

bool always_hit(const TriangleNormalsView& tris, std::size_t t) {
  return !normalizable(tris.ax[t], tris.ay[t], tris.az[t]) || !normalizable(tris.bx[t], tris.by[t], tris.bz[t]) ||
         !normalizable(tris.cx[t], tris.cy[t], tris.cz[t]);
}

// Sorts v ascending; with Threads::all, pieces on oneTBB's workers merged
// in rounds. The elements are distinct, so the order is the one std::sort
// gives, whoever sorts.
template <class T>
void sort_distinct(std::vector<T>& v, Threads threads) {
  constexpr std::size_t kMinPiece = std::size_t{1} << 16;
  std::size_t pieces = 1;
  if (threads != Threads::calling)
    while (pieces < 8 && v.size() / (2 * pieces) >= kMinPiece) pieces *= 2;
  if (pieces == 1) return std::sort(v.begin(), v.end());
  const auto at = [&](std::size_t p) { return v.size() * p / pieces; };
  parallel_ranges(pieces, 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t p = b; p < e; ++p) std::sort(v.begin() + std::ptrdiff_t(at(p)), v.begin() + std::ptrdiff_t(at(p + 1)));
  });
  std::vector<T> other(v.size());
  for (std::size_t width = 1; width < pieces; width *= 2) {  // runs of `width` pieces, merged in pairs
    parallel_ranges(pieces / (2 * width), 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t m = b; m < e; ++m) {
        const std::size_t lo = at(2 * m * width), mid = at((2 * m + 1) * width), hi = at((2 * m + 2) * width);
        std::merge(v.begin() + std::ptrdiff_t(lo), v.begin() + std::ptrdiff_t(mid), v.begin() + std::ptrdiff_t(mid),
                   v.begin() + std::ptrdiff_t(hi), other.begin() + std::ptrdiff_t(lo));
      }
    });
    v.swap(other);
  }
}

ScanBlocks ScanBlocks::plan(Method method, const Filings& filings, const TriangleNormalsView& tris, Threads threads) {
  const std::size_t n = filings.caps.size();
  if (tris.count != n) throw std::logic_error("glint::NormalIndex::build: filings and triangles differ in count");
  // A second cap matters to query when it is exact's second piece of the
  // region its kernel tests: method exact, or safe's exact side table. For
  // safe's main pass, safe's own region is one piece, which the first cap
  // holds (the second serves query_spot alone, which does not use blocks).
  std::vector<bool> two_pieces(n, false);
  for (const auto& second : filings.second)
    two_pieces[second.first] = method == Method::exact || filings.route[second.first] != prepared::main_pass;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;  // (key, triangle)
  std::vector<std::uint32_t> tail, always;
  keyed.reserve(n);
  constexpr std::size_t kRoutes = 3;  // prepared::Route: main_pass, to_cone, to_exact
  static_assert(prepared::to_exact + 1 == kRoutes);
  std::array<std::array<OctaveStats, kOctaves>, kRoutes> stats{};
  for (std::size_t t = 0; t < n; ++t) {
    if (always_hit(tris, t)) {
      always.push_back(std::uint32_t(t));
      continue;
    }
    const StoredCap& cap = filings.caps[t];
    if (cap.radius < 0 || two_pieces[t]) {
      tail.push_back(std::uint32_t(t));
      continue;
    }
    const Cap c = cap.widened();
    // Octaves of the radius, 2^-20 rad and below in the first.
    // (A stored cap's radius is finite and at least the slack's 1e-6.)
    const std::uint64_t octave = std::uint64_t(std::clamp(c.radius > 0 ? std::ilogb(c.radius) + 21 : 0, 0, 31));
    const std::uint64_t curve = curve_key(c.centre);
    OctaveStats& o = stats[filings.route[t]][octave];
    ++o.count, o.widest = std::max(o.widest, c.radius), o.cells.set(coarse_cell(curve));
    keyed.emplace_back(std::uint64_t(filings.route[t]) << 40 | octave << 32 | curve, std::uint32_t(t));
  }
  // No block to make (every triangle without one cap, or always hit): the
  // plain scan, whose positions are the triangles (scan_blocks() == 0 says
  // so; the always-hit ones are scanned with the rest).
  if (keyed.empty()) return plain(n);
  // Each octave's key becomes its radius class's (above).
  std::array<std::array<std::uint8_t, kOctaves>, kRoutes> class_of;
  for (std::size_t r = 0; r < kRoutes; ++r) class_of[r] = radius_classes(stats[r]);
  for (auto& [key, t] : keyed) {
    const std::uint64_t route = key >> 40, octave = key >> 32 & 255;
    key = route << 40 | std::uint64_t(class_of[route][octave]) << 32 | (key & 0xffffffff);
  }
  sort_distinct(keyed, threads);  // (distinct: each triangle once)

  ScanBlocks s;
  s.blocked = keyed.size();
  s.positions = n - always.size();
  s.order.resize(s.positions);
  s.always = RankedIds(always, n);
  for (std::size_t k = 0; k < keyed.size(); ++k) s.order[k] = keyed[k].second;
  std::copy(tail.begin(), tail.end(), s.order.begin() + std::ptrdiff_t(s.blocked));
  // Blocks of up to kScanBlockSize positions of one radius class and cube
  // face, in groups of one route.
  for (std::size_t k = 0; k < s.blocked;) {
    const std::uint8_t route = filings.route[s.order[k]];
    if (s.groups.empty() || s.groups.back().route != route)
      s.groups.push_back({route, std::uint32_t(s.first.size()), std::uint32_t(s.first.size()), 0});
    std::size_t end = k + 1;
    // (Cut where the class or the cube face changes too: the curve jumps
    // there, from the end of one face's walk to the start of the next,
    // which for +x to -x is the far side of the sphere; a block across the
    // jump had a radius over a radian.)
    const std::uint64_t kind = keyed[k].first >> 20;  // route, radius class, face
    while (end < s.blocked && end - k < kScanBlockSize && keyed[end].first >> 20 == kind) ++end;
    s.first.push_back(std::uint32_t(k));
    s.groups.back().end_block = std::uint32_t(s.first.size());
    k = end;
  }
  s.first.push_back(std::uint32_t(s.blocked));

  // A block's cap (docs/index.md §1, §2): the radius R = max angle(C, c_i)
  // + rho_i holds every member's cap whatever the unit centre C, so C only
  // decides how wide R is; it is kept as the chord limit 2 sin(R/2) padded,
  // squared.
  const std::size_t blocks = s.first.size() - 1;
  s.x.resize(blocks), s.y.resize(blocks), s.z.resize(blocks), s.limit2.resize(blocks);
  // Each block on its own (on oneTBB's workers with Threads::all).
  const auto block_caps = [&](std::size_t first_block, std::size_t end_block) {
    std::vector<Cap> members;
    for (std::size_t b = first_block; b < end_block; ++b) {
      members.clear();
      for (std::size_t k = s.first[b]; k < s.first[b + 1]; ++k) members.push_back(filings.caps[s.order[k]].widened());
      glm::dvec3 centre(1.0, 0.0, 0.0);
      double radius = kPi;
      if (const auto found = block_centre(members)) {  // else the caps' centres cancel: pass every h
        centre = *found;
        radius = 0;
        for (const Cap& c : members) {
          const glm::dvec3 ci = centre_of(c);
          radius = std::max(radius, std::atan2(glm::length(glm::cross(centre, ci)), glm::dot(centre, ci)) + c.radius);
        }
      }
      s.x[b] = float(centre.x), s.y[b] = float(centre.y), s.z[b] = float(centre.z);
      s.limit2[b] = block_limit2(radius);
    }
  };
  for_ranges(blocks, threads, 32, block_caps);
  if (s.in_order()) std::vector<std::uint32_t>().swap(s.order);  // the identity: positions are triangles
  return s;
}

float block_limit2(double radius) {
  if (!(radius < kPi - 1e-6)) return INFINITY;
  const double k = 2 * std::sin(radius / 2), chord = k + kChordPad + kChordSlope * k, limit2 = chord * chord;
  float f = float(limit2);
  if (double(f) < limit2) f = std::nextafter(f, INFINITY);
  return f;
}

void ScanBlocks::bind(const Prepared& prepared) {
  std::size_t side_in_blocks = 0, side_blocked = 0;
  for (const std::uint8_t route : {std::uint8_t(prepared::to_cone), std::uint8_t(prepared::to_exact)}) {
    const std::span<const std::uint32_t> positions = PreparedFrames::side_positions(prepared, route);
    side_in_blocks += std::size_t(std::lower_bound(positions.begin(), positions.end(), std::uint32_t(blocked)) -
                                  positions.begin());
    for (Group& g : groups) {
      if (g.route != route) continue;
      const std::uint32_t begin = first[g.first_block], end = first[g.end_block];
      const auto at = std::lower_bound(positions.begin(), positions.end(), begin);
      const std::size_t entry = std::size_t(at - positions.begin()), size = end - begin;
      if (entry + size > positions.size() || positions[entry] != begin || positions[entry + size - 1] != end - 1)
        throw std::logic_error("glint::NormalIndex::build: a scan group's side table entries are not its triangles");
      g.entry = std::uint32_t(entry);
      side_blocked += size;
    }
  }
  if (side_in_blocks != side_blocked)
    throw std::logic_error("glint::NormalIndex::build: a side-table triangle in a main scan block");
}

double ScanBlocks::estimated_cost(Method method) const {
  const int m = method == Method::exact;
  double scanned = 0, runs = 0;
  std::vector<std::uint64_t> bits((blocks() + 63) / 64);
  for (int i = 0; i < kCostDirections; ++i) {
    // A Fibonacci spiral: directions spread evenly in area.
    const double hz = 1 - (2 * i + 1) / double(kCostDirections), r = std::sqrt(1 - hz * hz);
    const double phi = double(i) * kPi * (3 - std::sqrt(5.0));
    const float h[3] = {float(r * std::cos(phi)), float(r * std::sin(phi)), float(hz)};
    reference::chord_tests(x.data(), y.data(), z.data(), limit2.data(), blocks(), h, bits.data());
    for (const Group& g : groups) {
      bool previous = false;
      for (std::size_t b = g.first_block; b < g.end_block; ++b) {
        const bool pass = bits[b / 64] >> (b % 64) & 1;
        if (pass) scanned += first[b + 1] - first[b];
        runs += pass && !previous;
        previous = pass;
      }
    }
  }
  scanned /= kCostDirections, runs /= kCostDirections;
  return kRunTriangleCost * scanned + kRunCost[m] * runs + kTestCost[m] * double(blocks()) +
         double(positions - blocked);
}

void scan_blocks(const ScanBlocks& s, const Prepared& prepared, const float unit_h[3],
                 std::vector<std::uint32_t>& hits) {
  hits.clear();
  const dispatch::Kernels& k = dispatch::active_kernels();
  alignas(64) std::uint8_t bytes[kRun];
  std::uint64_t words[kRun / 64];
  static_assert(dispatch::kNonzeroIndicesSlack >= kSetBitIndicesSlack);
  std::uint32_t found[kRun + dispatch::kNonzeroIndicesSlack];
  // found[0, kept) are positions: append their triangles (the plain scan's
  // positions are its triangles).
  const auto append = [&](std::size_t kept) {
    s.triangles_at(found, kept);
    hits.insert(hits.end(), found, found + kept);
  };
  // bytes[0, count) or the bits of words are positions [at, at + count).
  const auto collect = [&](std::size_t at, std::size_t count) {
    append(k.nonzero_indices(bytes, count, std::uint32_t(at), found));
  };
  const auto collect_bits = [&](std::size_t at, std::size_t count) {
    append(set_bit_indices(words, count, std::uint32_t(at), found));
  };
  // Blocks [b, e) of group g: its consecutive positions.
  const auto scan_run = [&](const ScanBlocks::Group& g, std::size_t b, std::size_t e) {
    const std::size_t begin = s.first[b], end = s.first[e], group_begin = s.first[g.first_block];
    for (std::size_t at = begin; at < end; at += kRun) {
      const std::size_t count = std::min(kRun, end - at);
      if (g.route == prepared::main_pass) {
        PreparedFrames::main_range_bits(prepared, unit_h, at, count, words);
        collect_bits(at, count);
      } else {
        PreparedFrames::side_entries(prepared, g.route, unit_h, g.entry + (at - group_begin), count, bytes);
        collect(at, count);
      }
    }
  };

  // Runs of passing blocks within each group, from the test bits: a run
  // starts at a set bit and ends at the next clear one, across words. All
  // runs are found first, so that while one is scanned the data of the ones
  // after it is already on its way (PreparedFrames::prefetch): a run is a
  // few blocks somewhere in the mesh, and waiting for its first cache lines
  // was most of its cost (docs/index.md §1, "The scan's blocks").
  struct Run {
    const ScanBlocks::Group* group;
    std::uint32_t begin, end;  // blocks
  };
  thread_local std::vector<Run> runs;
  runs.clear();
  std::uint64_t bits[kTestChunk / 64];
  for (const ScanBlocks::Group& g : s.groups) {
    std::size_t run = 0, run_end = 0;  // the pending run [run, run_end)
    for (std::size_t b0 = g.first_block; b0 < g.end_block; b0 += kTestChunk) {
      const std::size_t m = std::min<std::size_t>(kTestChunk, g.end_block - b0);
      k.chord_tests(s.x.data() + b0, s.y.data() + b0, s.z.data() + b0, s.limit2.data() + b0, m, unit_h, bits);
      for (std::size_t w = 0; 64 * w < m; ++w)
        for (std::uint64_t word = bits[w]; word;) {
          const int begin = __builtin_ctzll(word);
          const std::uint64_t rest = ~(word >> begin);  // zero bits where the run continues
          const int length = rest ? __builtin_ctzll(rest) : 64 - begin;
          const std::size_t from = b0 + 64 * w + std::size_t(begin), to = from + std::size_t(length);
          if (from != run_end) {
            if (run_end > run) runs.push_back({&g, std::uint32_t(run), std::uint32_t(run_end)});
            run = from;
          }
          run_end = to;
          word = begin + length >= 64 ? 0 : word & (~std::uint64_t{0} << (begin + length));
        }
    }
    if (run_end > run) runs.push_back({&g, std::uint32_t(run), std::uint32_t(run_end)});
  }
  // The first kPrefetchBlocks blocks of a run (a run longer than that
  // streams, and the hardware prefetchers take over).
  const auto prefetch = [&](const Run& r) {
    const ScanBlocks::Group& g = *r.group;
    const std::size_t begin = s.first[r.begin];
    const std::size_t count = s.first[std::min<std::size_t>(r.end, r.begin + kPrefetchBlocks)] - begin;
    const std::size_t at = g.route == prepared::main_pass ? begin : g.entry + (begin - s.first[g.first_block]);
    PreparedFrames::prefetch(prepared, g.route, at, count);
  };
  for (std::size_t r = 0; r < runs.size() && r < kPrefetchRuns; ++r) prefetch(runs[r]);
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (r + kPrefetchRuns < runs.size()) prefetch(runs[r + kPrefetchRuns]);
    scan_run(*runs[r].group, runs[r].begin, runs[r].end);
  }
  const std::size_t from_blocks = hits.size();
  if (s.blocked < s.positions) {
    std::uint64_t tail_words[kTailRun / 64];
    thread_local std::vector<std::uint32_t> tail_found;
    if (tail_found.size() < kTailRun + kSetBitIndicesSlack) tail_found.resize(kTailRun + kSetBitIndicesSlack);
    for (std::size_t at = s.blocked; at < s.positions; at += kTailRun) {
      const std::size_t count = std::min(kTailRun, s.positions - at);
      PreparedFrames::detect_range_bits(prepared, unit_h, at, count, tail_words);
      std::uint32_t* const out = tail_found.data();
      const std::size_t kept = set_bit_indices(tail_words, count, std::uint32_t(at), out);
      s.triangles_at(out, kept);
      hits.insert(hits.end(), out, out + kept);
    }
  }
  if (from_blocks > 0) {  // (else the tail alone, ascending)
    if (hits.size() <= 32)
      std::sort(hits.begin(), hits.end());
    else
      sort_by_bitmap(s.triangles(), hits);
  }
  s.always.merge_into(hits);
}

// A word per 64 indices and a summary bit per word, so that the walk costs
// the words that hold hits, not n / 64 of them. Per thread, and all zero
// between calls (the walk clears what it reads): no allocation or clearing
// of n / 8 bytes per query, and concurrent queries share nothing.
void sort_by_bitmap(std::size_t n, std::vector<std::uint32_t>& hits) {
  thread_local std::vector<std::uint64_t> words, summary;
  const std::size_t word_count = (n + 63) / 64, summary_count = (word_count + 63) / 64;
  if (words.size() < word_count) words.resize(word_count, 0);
  if (summary.size() < summary_count) summary.resize(summary_count, 0);
  for (const std::uint32_t i : hits) {
    words[i >> 6] |= std::uint64_t{1} << (i & 63);
    summary[i >> 12] |= std::uint64_t{1} << ((i >> 6) & 63);
  }
  const std::size_t total = hits.size();
  hits.resize(total + 2);  // the walk writes up to 2 past its count
  std::uint32_t* out = hits.data();
  std::size_t k = 0;
  // Two set bits per step whether or not they are there (tzcnt of
  // bits | 1 << 63 stays defined; k advances only past real ones): a word
  // with at most two bits, the common case, costs no mispredicted exit.
  // The hits' ids are spread over the mesh (their positions, not their ids,
  // are neighbours), about 1.2 to a used word on the scanned dragons and
  // the engine: four steps (set_bit_indices' count, for scans' denser
  // words) cost an eighth to a quarter more here (the pre-sort hits of 200
  // queries, dumped: 4.5 against 4.0 ns a hit on the 202K dragon, 3.3
  // against 2.6 on the engine; 5.0 and 3.7 with the steps' loop rolled, as
  // -O2 had left it).
  constexpr std::uint64_t top = std::uint64_t{1} << 63;
  for (std::size_t s = 0; s < summary_count; ++s) {
    for (std::uint64_t used = summary[s]; used; used &= used - 1) {
      const std::size_t w = s * 64 + std::size_t(__builtin_ctzll(used));
      const std::uint32_t base = std::uint32_t(w * 64);
      std::uint64_t bits = words[w];
      words[w] = 0;
      do {
#pragma GCC unroll 2  // -O2 keeps loops rolled
        for (int r = 0; r < 2; ++r) {
          out[k] = base + std::uint32_t(__builtin_ctzll(bits | top));
          k += bits != 0;
          bits &= bits - 1;
        }
      } while (bits);
    }
    summary[s] = 0;
  }
  hits.resize(total);
}

}  // namespace glint::detail
