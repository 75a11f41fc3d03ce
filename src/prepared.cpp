// Prepared: storage, the prepare() step and the per-frame detect() passes.
#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "aligned_floats.hpp"
#include "checks.hpp"
#include "dispatch/kernels.hpp"
#include "kernels/reference/geometry.hpp"
#include "prepared_frames.hpp"

namespace glint {

namespace {

using detail::AlignedFloats;

bool projected(Method m) { return m == Method::paper_xoy || m == Method::paper || m == Method::safe; }

prepared::ProjectedLines lines_of(const AlignedFloats& f, std::uint16_t* flags) {
  return {{f[0], f[1], f[2]}, {f[3], f[4], f[5]}, flags};
}
prepared::ExactPlanes planes_of(const AlignedFloats& f) {
  return {{f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8]}, {f[9], f[10], f[11]}};
}
prepared::ConeCaps caps_of(const AlignedFloats& f) { return {{f[0], f[1], f[2]}, f[3]}; }

// The normals of the triangles listed in `index`, as their own SoA batch.
struct Gathered {
  AlignedFloats f;
  TriangleNormalsView view;
  Gathered(const TriangleNormalsView& v, const std::vector<std::uint32_t>& index) : f(9, index.size()) {
    const float* src[9] = {v.ax, v.ay, v.az, v.bx, v.by, v.bz, v.cx, v.cy, v.cz};
    for (int c = 0; c < 9; ++c)
      for (std::size_t j = 0; j < index.size(); ++j) f[c][j] = src[c][index[j]];
    view = {f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8], index.size()};
  }
};

}  // namespace

struct Prepared::Data {
  std::size_t count = 0;
  AlignedFloats main;                // 6 (projected), 12 (exact) or 4 (cone) arrays
  std::vector<std::uint16_t> flags;  // projected methods only
  std::vector<std::uint32_t> cone_index, exact_index;
  AlignedFloats cone, exact;  // side tables: 4 and 12 arrays

  std::size_t bytes() const {
    return main.bytes() + flags.size() * sizeof(std::uint16_t) +
           (cone_index.size() + exact_index.size()) * sizeof(std::uint32_t) + cone.bytes() + exact.bytes();
  }
};

Prepared::Prepared() noexcept = default;
Prepared::Prepared(Prepared&& o) noexcept : method_(o.method_), data_(std::move(o.data_)) {}
Prepared& Prepared::operator=(Prepared&& o) noexcept {
  method_ = o.method_;
  data_ = std::move(o.data_);
  return *this;
}
Prepared::~Prepared() = default;

Prepared Prepared::clone() const {
  Prepared p;
  p.method_ = method_;
  if (data_) {
    p.data_ = std::make_unique<Data>();
    Data& d = *p.data_;
    d.count = data_->count;
    d.main = data_->main.clone();
    d.flags = data_->flags;
    d.cone_index = data_->cone_index;
    d.exact_index = data_->exact_index;
    d.cone = data_->cone.clone();
    d.exact = data_->exact.clone();
  }
  return p;
}

std::size_t Prepared::size() const noexcept { return data_ ? data_->count : 0; }
std::size_t Prepared::memory_bytes() const noexcept { return data_ ? data_->bytes() : 0; }
std::size_t Prepared::bytes_per_triangle() const noexcept {
  const std::size_t n = size();
  return n ? (memory_bytes() + n - 1) / n : 0;
}
std::size_t Prepared::cone_side_count() const noexcept { return data_ ? data_->cone_index.size() : 0; }
std::size_t Prepared::exact_side_count() const noexcept { return data_ ? data_->exact_index.size() : 0; }

Prepared prepare(Method method, const TriangleNormalsView& tris) {
  constexpr const char* who = "glint::prepare";
  checks::method(method, who);
  checks::triangles(tris, who);
  if (tris.count > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("glint::prepare: more than 2^32 - 1 triangles");
  const dispatch::Kernels& k = dispatch::active_kernels();

  Prepared p;
  p.method_ = method;
  p.data_ = std::make_unique<Prepared::Data>();
  Prepared::Data& d = *p.data_;
  d.count = tris.count;
  std::vector<std::uint8_t> route(tris.count, prepared::main_pass);
  if (projected(method)) {
    d.main = AlignedFloats(6, tris.count);
    d.flags.assign(tris.count, 0);
    if (tris.count) k.prepare_projected(method, tris, lines_of(d.main, d.flags.data()), route.data());
  } else if (method == Method::exact) {
    d.main = AlignedFloats(12, tris.count);
    if (tris.count) k.prepare_exact(tris, planes_of(d.main), route.data());
  } else {
    d.main = AlignedFloats(4, tris.count);
    if (tris.count) k.prepare_cone(tris, caps_of(d.main));
  }
  for (std::size_t i = 0; i < route.size(); ++i) {
    if (route[i] == prepared::to_cone) d.cone_index.push_back(std::uint32_t(i));
    if (route[i] == prepared::to_exact) d.exact_index.push_back(std::uint32_t(i));
  }
  if (!d.cone_index.empty()) {
    const Gathered g(tris, d.cone_index);
    d.cone = AlignedFloats(4, g.view.count);
    k.prepare_cone(g.view, caps_of(d.cone));
  }
  if (!d.exact_index.empty()) {
    const Gathered g(tris, d.exact_index);
    d.exact = AlignedFloats(12, g.view.count);
    k.prepare_exact(g.view, planes_of(d.exact), nullptr);
  }
  return p;
}

namespace {

void scatter(const std::vector<std::uint8_t>& bytes, const std::vector<std::uint32_t>& index, std::uint8_t* out) {
  for (std::size_t j = 0; j < index.size(); ++j) out[index[j]] = bytes[j];
}

// h of the listed triangles, as their own VectorsView.
struct GatheredH {
  std::vector<float> x, y, z;
  GatheredH(const VectorsView& h, const std::vector<std::uint32_t>& index)
      : x(index.size()), y(index.size()), z(index.size()) {
    for (std::size_t j = 0; j < index.size(); ++j)
      x[j] = h.x[index[j]], y[j] = h.y[index[j]], z[j] = h.z[index[j]];
  }
  VectorsView view() const { return {x.data(), y.data(), z.data(), x.size()}; }
};

constexpr std::size_t kSideRun = 4096;

// The side table entries of triangles [first, first + count) of one form,
// evaluated in runs of up to kSideRun (a stack buffer, no allocation; one run
// per block of the index's scan, as a kernel call's partial last block
// costs a copy of each array); each run's verdicts (Verdict: a byte per
// entry, or a bit per entry in 64-bit words) and their triangles' positions
// go to replace(positions, verdicts, m), to replace the main frame's.
template <class Verdict, class Run, class Replace>
void side_range(const std::vector<std::uint32_t>& index, std::size_t first, std::size_t count, Run&& run,
                Replace&& replace) {
  const auto begin = std::lower_bound(index.begin(), index.end(), std::uint32_t(first));
  const auto end = std::lower_bound(begin, index.end(), std::uint32_t(first + count));
  constexpr std::size_t run_length = kSideRun;
  static_assert(run_length % 64 == 0);
  Verdict side[std::is_same_v<Verdict, std::uint64_t> ? run_length / 64 : run_length];
  for (auto at = begin; at < end; at += std::ptrdiff_t(std::min<std::size_t>(run_length, std::size_t(end - at)))) {
    const std::size_t j = std::size_t(at - index.begin()), m = std::min<std::size_t>(run_length, std::size_t(end - at));
    run(j, m, side);
    replace(index.data() + j, side, m);
  }
}

// Side verdicts into the bits of triangles from `first` on: a side run's
// verdicts as bits (the side frames' bit form), each set bit OR'd into its
// triangle's word. A side-table triangle's main form rejects every h
// (prepare stores lines or planes that no h passes:
// kernels/prepared_layout.hpp), so its main bit is already 0 and only the
// side table's hits are set. Clearing and setting every entry's bit cost
// the scan of a mesh with many side entries (the spider: an eighth of its
// triangles) a sixth of its time; bytes and a dispatched nonzero_indices over
// them cost the spider's query 6% more than these bits (docs/index.md §1,
// "The scan's hits").
void set_side_hits(std::uint64_t* words, std::size_t first, const std::uint32_t* positions,
                   const std::uint64_t* side, std::size_t m) {
  for (std::size_t w = 0; 64 * w < m; ++w)
    for (std::uint64_t bits = side[w]; bits; bits &= bits - 1) {
      const std::size_t at = positions[64 * w + std::size_t(__builtin_ctzll(bits))] - first;
      words[at / 64] |= std::uint64_t{1} << (at % 64);
    }
}

// The main frame over triangles [first, first + count): the method's
// uniform kernel on its arrays from `first` on, `out` its bytes or bits.
template <class Out, class Projected, class Exact, class Cone>
void main_frame(const Prepared& p, const Prepared::Data& d, const float u[3], std::size_t first, std::size_t count,
                Out* out, Projected projected_kernel, Exact exact_kernel, Cone cone_kernel) {
  if (projected(p.method())) {
    prepared::ProjectedLines lines = lines_of(d.main, const_cast<std::uint16_t*>(d.flags.data()));
    for (int l = 0; l < 3; ++l) lines.k[l] += first, lines.b[l] += first;
    lines.flags += first;
    projected_kernel(lines, count, u, out);
  } else if (p.method() == Method::exact) {
    prepared::ExactPlanes planes = planes_of(d.main);
    for (float*& a : planes.normal) a += first;
    for (float*& a : planes.tolerance) a += first;
    exact_kernel(planes, count, u, out);
  } else {
    prepared::ConeCaps caps = caps_of(d.main);
    for (float*& a : caps.axis) a += first;
    caps.limit2 += first;
    cone_kernel(caps, count, u, out);
  }
}

}  // namespace

void detail::PreparedFrames::main_range(const Prepared& p, const float u[3], std::size_t first, std::size_t count,
                                        std::uint8_t* out) {
  const dispatch::Kernels& k = dispatch::active_kernels();
  main_frame(p, *p.data_, u, first, count, out, k.projected_uniform, k.exact_uniform, k.cone_uniform);
}

void detail::PreparedFrames::main_range_bits(const Prepared& p, const float u[3], std::size_t first,
                                             std::size_t count, std::uint64_t* words) {
  const dispatch::Kernels& k = dispatch::active_kernels();
  main_frame(p, *p.data_, u, first, count, words, k.projected_uniform_bits, k.exact_uniform_bits,
             k.cone_uniform_bits);
}

namespace {

// Entries [entry, entry + count) of side table `route`: its cone or exact
// kernel on its arrays from `entry` on, `out` their bytes or bits.
template <class Out, class Exact, class Cone>
void side_frame(const Prepared::Data& d, std::uint8_t route, const float u[3], std::size_t entry, std::size_t count,
                Out* out, Exact exact_kernel, Cone cone_kernel) {
  if (route == prepared::to_cone) {
    prepared::ConeCaps caps = caps_of(d.cone);
    for (float*& a : caps.axis) a += entry;
    caps.limit2 += entry;
    cone_kernel(caps, count, u, out);
  } else {
    prepared::ExactPlanes planes = planes_of(d.exact);
    for (float*& a : planes.normal) a += entry;
    for (float*& a : planes.tolerance) a += entry;
    exact_kernel(planes, count, u, out);
  }
}

}  // namespace

void detail::PreparedFrames::side_entries(const Prepared& p, std::uint8_t route, const float u[3], std::size_t entry,
                                          std::size_t count, std::uint8_t* out) {
  const dispatch::Kernels& k = dispatch::active_kernels();
  side_frame(*p.data_, route, u, entry, count, out, k.exact_uniform, k.cone_uniform);
}

void detail::PreparedFrames::side_entries_bits(const Prepared& p, std::uint8_t route, const float u[3],
                                               std::size_t entry, std::size_t count, std::uint64_t* words) {
  const dispatch::Kernels& k = dispatch::active_kernels();
  side_frame(*p.data_, route, u, entry, count, words, k.exact_uniform_bits, k.cone_uniform_bits);
}

namespace {

// Every cache line of a[first, first + count).
template <class T>
void prefetch_lines(const T* a, std::size_t first, std::size_t count) {
  constexpr std::size_t line = 64;
  const char* begin = reinterpret_cast<const char*>(a + first);
  const char* end = reinterpret_cast<const char*>(a + first + count);
  for (const char* at = begin; at < end; at += line) __builtin_prefetch(at);
  __builtin_prefetch(end - 1);  // the last line, when begin is not line-aligned
}

}  // namespace

void detail::PreparedFrames::prefetch(const Prepared& p, std::uint8_t route, std::size_t at, std::size_t count) {
  if (count == 0) return;
  const Prepared::Data& d = *p.data_;
  const bool main = route == prepared::main_pass;
  const AlignedFloats& f = main ? d.main : route == prepared::to_cone ? d.cone : d.exact;
  for (std::size_t c = 0; c < f.arrays(); ++c) prefetch_lines(f[c], at, count);
  if (main && projected(p.method())) prefetch_lines(d.flags.data(), at, count);
}

std::span<const std::uint32_t> detail::PreparedFrames::side_positions(const Prepared& p, std::uint8_t route) {
  const Prepared::Data& d = *p.data_;
  return route == prepared::to_cone ? std::span<const std::uint32_t>(d.cone_index)
                                    : std::span<const std::uint32_t>(d.exact_index);
}

namespace {

// Both side tables' verdicts for triangles [first, first + count), handed to
// replace (side_range) after the main frame has written its own.
template <class Replace>
void replace_side_verdicts(const Prepared& p, const Prepared::Data& d, const float u[3], std::size_t first,
                           std::size_t count, Replace&& replace) {
  for (const auto route : {prepared::to_cone, prepared::to_exact}) {
    side_range<std::uint8_t>(route == prepared::to_cone ? d.cone_index : d.exact_index, first, count,
                             [&](std::size_t j, std::size_t m, std::uint8_t* side) {
                               detail::PreparedFrames::side_entries(p, route, u, j, m, side);
                             }, replace);
  }
}

// The same as bits (side_entries_bits), each run's set bits OR'd into words.
void set_side_verdict_bits(const Prepared& p, const Prepared::Data& d, const float u[3], std::size_t first,
                           std::size_t count, std::uint64_t* words) {
  for (const auto route : {prepared::to_cone, prepared::to_exact}) {
    side_range<std::uint64_t>(route == prepared::to_cone ? d.cone_index : d.exact_index, first, count,
                              [&](std::size_t j, std::size_t m, std::uint64_t* side) {
                                detail::PreparedFrames::side_entries_bits(p, route, u, j, m, side);
                              }, [&](const std::uint32_t* positions, const std::uint64_t* side, std::size_t m) {
                                set_side_hits(words, first, positions, side, m);
                              });
  }
}

}  // namespace

void detail::PreparedFrames::detect_range(const Prepared& p, const float u[3], std::size_t first, std::size_t count,
                                          std::uint8_t* out) {
  main_range(p, u, first, count, out);
  replace_side_verdicts(p, *p.data_, u, first, count, [out, first](const std::uint32_t* positions, const std::uint8_t* side,
                                                         std::size_t m) {
    for (std::size_t e = 0; e < m; ++e) out[positions[e] - first] = side[e];
  });
}

void detail::PreparedFrames::detect_range_bits(const Prepared& p, const float u[3], std::size_t first,
                                               std::size_t count, std::uint64_t* words) {
  main_range_bits(p, u, first, count, words);
  set_side_verdict_bits(p, *p.data_, u, first, count, words);
}

void detect(const Prepared& p, const glm::vec3& h, std::span<std::uint8_t> out) {
  constexpr const char* who = "glint::detect(Prepared)";
  checks::output(out.size(), p.size(), who);
  dispatch::active_kernels();  // throws for a bad GLINT_ISA, as every entry point
  if (p.size() == 0) return;
  const reference::Unit unit = reference::normalize(h);
  if (!unit.ok) {
    std::memset(out.data(), 1, p.size());
    return;
  }
  const float u[3] = {unit.n.x, unit.n.y, unit.n.z};
  detail::PreparedFrames::detect_range(p, u, 0, p.size(), out.data());
}

void detect(const Prepared& p, const VectorsView& h, std::span<std::uint8_t> out) {
  constexpr const char* who = "glint::detect(Prepared)";
  checks::output(out.size(), p.size(), who);
  checks::vectors(h, p.size(), who);
  const dispatch::Kernels& k = dispatch::active_kernels();
  if (p.size() == 0) return;
  const Prepared::Data& d = *p.data_;
  if (projected(p.method()))
    k.projected_varying(lines_of(d.main, const_cast<std::uint16_t*>(d.flags.data())), d.count, h, out.data());
  else if (p.method() == Method::exact)
    k.exact_varying(planes_of(d.main), d.count, h, out.data());
  else
    k.cone_varying(caps_of(d.main), d.count, h, out.data());
  if (!d.cone_index.empty()) {
    const GatheredH g(h, d.cone_index);
    std::vector<std::uint8_t> side(d.cone_index.size());
    k.cone_varying(caps_of(d.cone), side.size(), g.view(), side.data());
    scatter(side, d.cone_index, out.data());
  }
  if (!d.exact_index.empty()) {
    const GatheredH g(h, d.exact_index);
    std::vector<std::uint8_t> side(d.exact_index.size());
    k.exact_varying(planes_of(d.exact), side.size(), g.view(), side.data());
    scatter(side, d.exact_index, out.data());
  }
}

}  // namespace glint
