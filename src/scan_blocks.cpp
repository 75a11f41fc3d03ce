// The culled scan of IndexStrategy::scan (src/scan_blocks.hpp;
// docs/index.md §1 "The scan's blocks", docs/index.md §2 "Why skipping a block is
// exact").
#include "scan_blocks.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <glm/geometric.hpp>

#include "cube_map.hpp"
#include "dispatch/kernels.hpp"
#include "prepared_frames.hpp"

namespace glint::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The slack added to a block's radius, as the cells' query adds to a
// level's (src/normal_index.cpp): it covers the doubles' rounding of the
// angles, the normalizations and the query's dot product (~1e-15) with
// room, since every radius is at least 5e-7 (StoredCap::widened), so
// cos(R) - cos(R + 2e-6) > 1e-12.
constexpr double kBlockSlack = 2e-6;
// Positions a kernel call covers (a stack buffer of bytes and indices).
constexpr std::size_t kRun = 4096;
// Blocks tested at a time (a loop the compiler vectorizes).
constexpr std::size_t kTestChunk = 1024;

// Cost model of estimated_cost, in prepared-scan triangles (measured on the
// Stanford dragon at 11K-871K triangles, AVX-512; docs/index.md §1): a
// triangle read in a block run costs about 1.5 (short runs far apart defeat
// the hardware prefetchers), a run about 200 for safe and 100 for exact (its
// kernel calls and first cache misses; exact's triangle costs twice safe's),
// a block's test 2.5 and 1.2, a tail triangle 1.
constexpr double kRunTriangleCost = 1.5;
constexpr double kRunCost[2] = {200.0, 100.0};   // safe, exact
constexpr double kTestCost[2] = {2.5, 1.2};      // safe, exact
constexpr int kCostDirections = 128;

// The scan order's key of a cap centre: its cube face, then a Morton code
// of its face coordinates on a 1024 x 1024 grid, so that neighbours in the
// order are near on the sphere at every scale.
std::uint64_t morton_key(const double c[3]) {
  const double m[3] = {std::fabs(c[0]), std::fabs(c[1]), std::fabs(c[2])};
  int axis = 0;
  if (m[1] > m[0]) axis = 1;
  if (m[2] > m[axis]) axis = 2;
  const std::uint64_t face = std::uint64_t(2 * axis + (c[axis] < 0 ? 1 : 0));
  const auto grid = [&](double coordinate) {  // coordinate / m[axis] is in [-1, 1]
    return std::uint64_t(std::clamp((coordinate / m[axis] + 1) * 512.0, 0.0, 1023.0));
  };
  const std::uint64_t u = grid(c[(axis + 1) % 3]), v = grid(c[(axis + 2) % 3]);
  std::uint64_t key = 0;
  for (int bit = 0; bit < 10; ++bit) key |= ((u >> bit) & 1) << (2 * bit) | ((v >> bit) & 1) << (2 * bit + 1);
  return face << 20 | key;
}

glm::dvec3 centre_of(const Cap& c) { return {c.centre[0], c.centre[1], c.centre[2]}; }

}  // namespace

std::size_t ScanBlocks::bytes() const {
  return (order.size() + first.size() + side_entry.size()) * sizeof(std::uint32_t) + route.size() +
         (x.size() + y.size() + z.size() + cos_limit.size()) * sizeof(double);
}

ScanBlocks ScanBlocks::plain(std::size_t n) {
  ScanBlocks s;
  s.order.resize(n);
  for (std::size_t t = 0; t < n; ++t) s.order[t] = std::uint32_t(t);
  s.first.push_back(0);
  return s;
}

ScanBlocks ScanBlocks::plan(const Filings& filings) {
  const std::size_t n = filings.caps.size();
  std::vector<bool> two_pieces(n, false);
  for (const auto& second : filings.second) two_pieces[second.first] = true;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;  // (key, triangle)
  std::vector<std::uint32_t> tail;
  keyed.reserve(n);
  for (std::size_t t = 0; t < n; ++t) {
    const StoredCap& cap = filings.caps[t];
    if (cap.radius < 0 || two_pieces[t]) {
      tail.push_back(std::uint32_t(t));
      continue;
    }
    const Cap c = cap.widened();
    // Octaves of the radius, 2^-20 rad and below in the first.
    const std::uint64_t octave = std::uint64_t(std::clamp(std::ilogb(c.radius) + 21, 0, 31));
    keyed.emplace_back(std::uint64_t(filings.route[t]) << 40 | octave << 32 | morton_key(c.centre), std::uint32_t(t));
  }
  std::sort(keyed.begin(), keyed.end());

  ScanBlocks s;
  s.blocked = keyed.size();
  s.order.resize(n);
  for (std::size_t k = 0; k < keyed.size(); ++k) s.order[k] = keyed[k].second;
  std::copy(tail.begin(), tail.end(), s.order.begin() + std::ptrdiff_t(s.blocked));
  // Blocks of kScanBlockSize positions, cut where the route changes.
  for (std::size_t k = 0; k < s.blocked;) {
    const std::uint8_t route = filings.route[s.order[k]];
    std::size_t end = k + 1;
    while (end < s.blocked && end - k < kScanBlockSize && filings.route[s.order[end]] == route) ++end;
    s.first.push_back(std::uint32_t(k));
    s.route.push_back(route);
    k = end;
  }
  s.first.push_back(std::uint32_t(s.blocked));
  s.side_entry.assign(s.blocks(), 0);

  // A block's cap: the centre is the normalized sum of its caps' centres,
  // the radius R the largest angle(centre, c_i) + rho_i; docs/index.md §2.
  const std::size_t blocks = s.blocks();
  s.x.resize(blocks), s.y.resize(blocks), s.z.resize(blocks), s.cos_limit.resize(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    glm::dvec3 sum(0.0);
    for (std::size_t k = s.first[b]; k < s.first[b + 1]; ++k) sum += centre_of(filings.caps[s.order[k]].widened());
    double radius = kPi;
    glm::dvec3 centre(1.0, 0.0, 0.0);
    if (glm::length(sum) > 1e-3) {  // else the caps' centres cancel: pass every h
      centre = glm::normalize(sum);
      radius = 0;
      for (std::size_t k = s.first[b]; k < s.first[b + 1]; ++k) {
        const Cap c = filings.caps[s.order[k]].widened();
        const glm::dvec3 ci = centre_of(c);
        const double angle = std::atan2(glm::length(glm::cross(centre, ci)), glm::dot(centre, ci));
        radius = std::max(radius, angle + c.radius);
      }
    }
    const double limit = radius + kBlockSlack;
    s.x[b] = centre.x, s.y[b] = centre.y, s.z[b] = centre.z;
    s.cos_limit[b] = limit >= kPi - 1e-6 ? -2.0 : std::cos(limit);
  }
  return s;
}

void ScanBlocks::bind(const Prepared& prepared) {
  std::size_t side_in_blocks = 0;
  for (const std::uint8_t route : {std::uint8_t(prepared::to_cone), std::uint8_t(prepared::to_exact)}) {
    const std::span<const std::uint32_t> positions = PreparedFrames::side_positions(prepared, route);
    side_in_blocks += std::size_t(std::lower_bound(positions.begin(), positions.end(), std::uint32_t(blocked)) -
                                  positions.begin());
    for (std::size_t b = 0; b < blocks(); ++b) {
      if (this->route[b] != route) continue;
      const auto at = std::lower_bound(positions.begin(), positions.end(), first[b]);
      const std::size_t entry = std::size_t(at - positions.begin()), size = first[b + 1] - first[b];
      if (entry + size > positions.size() || positions[entry] != first[b] ||
          positions[entry + size - 1] != first[b + 1] - 1)
        throw std::logic_error("glint::NormalIndex::build: a scan block's side table entries are not its triangles");
      side_entry[b] = std::uint32_t(entry);
    }
  }
  std::size_t side_blocks = 0;
  for (std::size_t b = 0; b < blocks(); ++b)
    if (route[b] != prepared::main_pass) side_blocks += first[b + 1] - first[b];
  if (side_in_blocks != side_blocks)
    throw std::logic_error("glint::NormalIndex::build: a side-table triangle in a main scan block");
}

double ScanBlocks::least_cost(Method method, std::size_t n) {
  return kTestCost[method == Method::exact] * double(n) / double(kScanBlockSize);
}

double ScanBlocks::estimated_cost(Method method) const {
  const int m = method == Method::exact;
  double scanned = 0, runs = 0;
  for (int i = 0; i < kCostDirections; ++i) {
    // A Fibonacci spiral: directions spread evenly in area.
    const double hz = 1 - (2 * i + 1) / double(kCostDirections), r = std::sqrt(1 - hz * hz);
    const double phi = double(i) * kPi * (3 - std::sqrt(5.0));
    const double h[3] = {r * std::cos(phi), r * std::sin(phi), hz};
    bool previous = false;
    for (std::size_t b = 0; b < blocks(); ++b) {
      const bool pass = x[b] * h[0] + y[b] * h[1] + z[b] * h[2] >= cos_limit[b];
      if (pass) scanned += first[b + 1] - first[b];
      if (pass && (!previous || route[b] != route[b - 1])) runs += 1;
      previous = pass;
    }
  }
  scanned /= kCostDirections, runs /= kCostDirections;
  return kRunTriangleCost * scanned + kRunCost[m] * runs + kTestCost[m] * double(blocks()) +
         double(order.size() - blocked);
}

void scan_blocks(const ScanBlocks& s, const Prepared& prepared, const float unit_h[3],
                 std::vector<std::uint32_t>& hits) {
  hits.clear();
  const dispatch::Kernels& k = dispatch::active_kernels();
  alignas(64) std::uint8_t bytes[kRun];
  std::uint32_t found[kRun + dispatch::kNonzeroIndicesSlack];
  // bytes[0, count) are positions [at, at + count): append their triangles.
  const auto collect = [&](std::size_t at, std::size_t count) {
    const std::size_t kept = k.nonzero_indices(bytes, count, std::uint32_t(at), found);
    for (std::size_t j = 0; j < kept; ++j) found[j] = s.order[found[j]];
    hits.insert(hits.end(), found, found + kept);
  };
  // Blocks [b, e): contiguous positions of one route.
  const auto scan_run = [&](std::size_t b, std::size_t e) {
    const std::size_t begin = s.first[b], end = s.first[e];
    for (std::size_t at = begin; at < end; at += kRun) {
      const std::size_t count = std::min(kRun, end - at);
      if (s.route[b] == prepared::main_pass)
        PreparedFrames::main_range(prepared, unit_h, at, count, bytes);
      else
        PreparedFrames::side_entries(prepared, s.route[b], unit_h, s.side_entry[b] + (at - begin), count, bytes);
      collect(at, count);
    }
  };

  const glm::dvec3 c = glm::normalize(glm::dvec3(unit_h[0], unit_h[1], unit_h[2]));
  std::uint8_t pass[kTestChunk];
  for (std::size_t b0 = 0; b0 < s.blocks(); b0 += kTestChunk) {
    const std::size_t m = std::min(kTestChunk, s.blocks() - b0);
    const double *x = s.x.data() + b0, *y = s.y.data() + b0, *z = s.z.data() + b0, *limit = s.cos_limit.data() + b0;
    for (std::size_t b = 0; b < m; ++b) pass[b] = x[b] * c.x + y[b] * c.y + z[b] * c.z >= limit[b];
    for (std::size_t b = 0; b < m;) {
      if (!pass[b]) {
        ++b;
        continue;
      }
      std::size_t e = b + 1;
      while (e < m && pass[e] && s.route[b0 + e] == s.route[b0 + b]) ++e;
      scan_run(b0 + b, b0 + e);
      b = e;
    }
  }
  const std::size_t from_blocks = hits.size();
  for (std::size_t at = s.blocked; at < s.order.size(); at += kRun) {
    const std::size_t count = std::min(kRun, s.order.size() - at);
    PreparedFrames::detect_range(prepared, unit_h, at, count, bytes);
    collect(at, count);
  }
  if (from_blocks == 0) return;  // the tail alone ascends
  if (hits.size() <= 32)
    std::sort(hits.begin(), hits.end());
  else
    sort_by_bitmap(s.order.size(), hits);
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
  hits.resize(total + 4);  // the walk writes up to 4 past its count
  std::uint32_t* out = hits.data();
  std::size_t k = 0;
  // Four set bits per step whether or not they are there (tzcnt of
  // bits | 1 << 63 stays defined; k advances only past real ones): a word
  // with at most four bits, the common case, costs no mispredicted exit.
  constexpr std::uint64_t top = std::uint64_t{1} << 63;
  for (std::size_t s = 0; s < summary_count; ++s) {
    for (std::uint64_t used = summary[s]; used; used &= used - 1) {
      const std::size_t w = s * 64 + std::size_t(__builtin_ctzll(used));
      const std::uint32_t base = std::uint32_t(w * 64);
      std::uint64_t bits = words[w];
      words[w] = 0;
      do {
        for (int r = 0; r < 4; ++r) {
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
