// Filing caps of the normal index (src/index_filing.hpp).
#include "index_filing.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <glm/geometric.hpp>

#include "aligned_floats.hpp"
#include "dispatch/kernels.hpp"
#include "parallel_ranges.hpp"
#include "region_caps.hpp"

namespace glint::detail {
namespace {

constexpr std::size_t kChunk = 2048;  // triangles per prepare call

// Where a triangle is filed (filing_of below).
struct Filing {
  std::optional<Cap> cap;
  bool holds_inside = true;                     // the caps hold place()'s "inside" region too
  std::optional<Cap> antipodal = std::nullopt;  // a second cap (exact's second piece), filed like the first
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
  filing::Forms forms() {
    return {{planes[0], planes[1], planes[2], planes[3], planes[4], planes[5], planes[6], planes[7], planes[8]},
            {planes[9], planes[10], planes[11]},
            {lines[0], lines[1], lines[2]},
            {lines[3], lines[4], lines[5]},
            flags,
            line_route,
            plane_route};
  }
};

// A chunk's caps as the active ISA's file_caps writes them.
struct ChunkCaps {
  std::vector<double> centre[3], radius;
  std::vector<std::uint8_t> verdict;
  ChunkCaps() {
    for (auto& c : centre) c.resize(kChunk);
    radius.resize(kChunk);
    verdict.resize(kChunk);
  }
  filing::Caps caps() { return {{centre[0].data(), centre[1].data(), centre[2].data()}, radius.data(), verdict.data()}; }
};

// Where triangle i of the chunk is filed: a cap holding everything `method`
// can accept and, when it can be bounded too, everything place() counts as
// "h inside" (detect(exact), or the cone rule for a degenerate triangle).
// exact's region of a sliver can have a second piece near the antipode (its
// tolerances then let -h pass: the pushed planes' apex lies outside the
// sphere): a second cap.
Filing filing_of(Method method, ChunkForms& f, std::size_t i) {
  float normal[9], tolerance[3];
  for (int c = 0; c < 9; ++c) normal[c] = f.planes[c][i];
  for (int c = 0; c < 3; ++c) tolerance[c] = f.planes[9 + c][i];
  const float axis[3] = {f.cones[0][i], f.cones[1][i], f.cones[2][i]};
  if (f.plane_route[i] == prepared::to_cone) return {cone_region(axis, f.cones[3][i])};
  std::optional<Cap> exact = exact_region(normal, tolerance), antipodal;
  if (!exact) {
    if (const auto pieces = exact_region_pieces(normal, tolerance)) {
      exact = pieces->front;
      antipodal = pieces->back;
    }
  }
  if (method == Method::exact || f.line_route[i] == prepared::to_exact) return {exact, true, antipodal};
  const float k[3] = {f.lines[0][i], f.lines[1][i], f.lines[2][i]};
  const float b[3] = {f.lines[3][i], f.lines[4][i], f.lines[5][i]};
  const auto lines = projected_region(k, b, f.flags[i]);
  if (!lines) return {std::nullopt};
  if (!exact) return {lines, false};
  // safe's own region is one piece; the second piece is exact's, for query_spot.
  return {enclosing(*lines, *exact), true, antipodal};
}

TriangleNormalsView slice(const TriangleNormalsView& v, std::size_t first, std::size_t n) {
  return {v.ax + first, v.ay + first, v.az + first, v.bx + first, v.by + first,
          v.bz + first, v.cx + first, v.cy + first, v.cz + first, n};
}

}  // namespace

Filings file_triangles(Method method, const TriangleNormalsView& tris, Threads threads) {
  const dispatch::Kernels& k = dispatch::active_kernels();
  const std::size_t n = tris.count;
  Filings out;
  out.caps = AlignedArray<StoredCap>(n);
  out.route = AlignedArray<std::uint8_t>(n);
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  // Second caps per chunk, joined in chunk order (they are rare).
  std::vector<std::vector<std::pair<std::uint32_t, StoredCap>>> seconds(chunks);
  std::vector<std::uint32_t> scalar_filed(chunks, 0);
  const auto file_chunks = [&](std::size_t begin, std::size_t end) {
    ChunkForms f;
    ChunkCaps simd;
    for (std::size_t chunk = begin; chunk < end; ++chunk) {
      const std::size_t first = chunk * kChunk, m = std::min(kChunk, n - first);
      const TriangleNormalsView v = slice(tris, first, m);
      if (method == Method::safe) k.prepare_projected(Method::safe, v, f.projected(), f.line_route);
      k.prepare_exact(v, f.exact(), f.plane_route);
      k.prepare_cone(v, f.cone());
      // The SIMD caps where the ISA has them (bit for bit filing_of's), the
      // scalar filing for the lanes they leave to it.
      if (k.file_caps) k.file_caps(method, f.forms(), m, simd.caps());
      for (std::size_t i = 0; i < m; ++i) {
        out.route[first + i] = method == Method::safe ? f.line_route[i] : f.plane_route[i];
        if (k.file_caps && simd.verdict[i] != filing::scalar) {
          out.caps[first + i] = simd.verdict[i] == filing::has_cap
                                    ? store({Cap{{simd.centre[0][i], simd.centre[1][i], simd.centre[2][i]}, simd.radius[i]}})
                                    : store({std::nullopt});
          continue;
        }
        ++scalar_filed[chunk];
        const Filing filing = filing_of(method, f, i);
        out.caps[first + i] = store(filing);
        if (filing.cap && filing.antipodal)
          seconds[chunk].emplace_back(std::uint32_t(first + i), store({filing.antipodal, filing.holds_inside}));
      }
    }
  };
  if (threads == Threads::calling || chunks < 2) {
    file_chunks(0, chunks);
  } else {
    parallel_ranges(chunks, 4, file_chunks);
  }
  for (auto& s : seconds) out.second.insert(out.second.end(), s.begin(), s.end());
  for (const std::uint32_t c : scalar_filed) out.scalar_filed += c;
  return out;
}

}  // namespace glint::detail
