// libFuzzer target: every detect()/prepare()/place() entry point, every
// method, every ISA this CPU has, on hostile float bit patterns.
//
// Input layout (little-endian; missing bytes read as 0):
//   byte 0   count = byte % 65 (0..64 triangles)
//   byte 1   bits 0-3: offset (0..15 floats) of every array from a 64-byte
//            boundary; bit 4: with count 0, pass null pointers
//   byte 2   Spot shininess = 2^((byte - 32) / 16)  (0.25 .. ~15000)
//   byte 3   split point k = byte % (count + 1) for the batch-split check
//   byte 4   Spot cutoff: 0 -> 1/255, else byte / 256
//   then     uniform h: 3 floats (x, y, z)
//   then     per triangle: 12 floats a.xyz b.xyz c.xyz h.xyz
//   then     glint::Mesh (tests/fuzz/check_mesh.hpp): per triangle 9 floats
//            (its corner positions), the eye's 3 floats, a byte of kinds
// Each of the 12 per-triangle component arrays is copied into its own heap
// buffer of exactly offset + count floats, so AddressSanitizer reports any
// read past `count`. Outputs get guard bytes after `count`.
//
// Checks (abort() with a message on failure):
// - every ISA writes the bytes Isa::scalar writes, for every entry point;
// - detect(prepare(m, t), h) == detect(m, t, h), clone() included, either h;
// - detect()/place() on a batch split at k == on the whole batch;
// - outputs are 0/1 (detect) or a Placement (place); guard bytes untouched;
// - a non-finite or zero corner or h gives 1 (every method) and
//   outside_crossing (place);
// - safe, exact, cone: 1 wherever the exact oracle puts h inside;
// - place: never `outside` where the oracle puts h inside or where the spot
//   clearly (by a double-precision margin) reaches the triangle; `inside` and
//   `inside_crossing` only where detect(exact) gives 1.
//
// - NormalIndex (safe, exact; resolution from layout bits 5-7): query(h)
//   lists exactly the triangles detect() gives 1, for the uniform h and
//   every per-triangle h, and query_spot(h, spot) exactly those place()
//   does not class `outside`, on scalar and the widest ISA.
// - glint::Mesh on the same triangles: tests/fuzz/check_mesh.hpp.
//
// Built with -DGLINT_FUZZ_REPLAY the entry point is named
// glint_fuzz_kernels_one_input instead (tests/fuzz/replay_main.cpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <span>
#include <string>
#include <vector>

#include "glint/glint.hpp"
#include "support/oracle.hpp"
#include "support/spot_oracle.hpp"

#ifdef GLINT_FUZZ_REPLAY
#define GLINT_FUZZ_KERNELS_ENTRY glint_fuzz_kernels_one_input
#else
#define GLINT_FUZZ_KERNELS_ENTRY LLVMFuzzerTestOneInput
#endif

extern "C" int GLINT_FUZZ_KERNELS_ENTRY(const std::uint8_t* data, std::size_t size);

namespace {

using glint::Isa;
using glint::Method;
using glint::Placement;
using glm::vec3;

constexpr std::size_t kMaxCount = 64;
constexpr std::size_t kGuard = 32;
constexpr std::uint8_t kGuardByte = 0xA5;
constexpr std::uint8_t kUnwritten = 0x5A;  // neither 0/1 nor a Placement

struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t byte() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  float f32() {
    std::uint8_t b[4] = {byte(), byte(), byte(), byte()};
    std::uint32_t u = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
                      std::uint32_t(b[3]) << 24;
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
};

// offset + count floats, 64-byte aligned at the start of the allocation.
class FloatBuffer {
 public:
  FloatBuffer(std::size_t offset, std::size_t count)
      : base_(static_cast<float*>(::operator new((offset + count) * sizeof(float), std::align_val_t(64)))),
        offset_(offset) {
    for (std::size_t i = 0; i < offset + count; ++i) base_[i] = -7.5f;  // poison the offset floats
  }
  ~FloatBuffer() { ::operator delete(base_, std::align_val_t(64)); }
  FloatBuffer(const FloatBuffer&) = delete;
  FloatBuffer& operator=(const FloatBuffer&) = delete;
  float* data() const { return base_ + offset_; }

 private:
  float* base_;
  std::size_t offset_;
};

std::string hexf(float f) {
  char buf[64];
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  std::snprintf(buf, sizeof buf, "%a (0x%08x)", double(f), unsigned(u));
  return buf;
}

std::string describe(vec3 v) { return "(" + hexf(v.x) + ", " + hexf(v.y) + ", " + hexf(v.z) + ")"; }

struct Case {
  std::size_t count = 0;
  std::size_t split = 0;
  bool null_when_empty = false;
  vec3 h_uniform{0.0f};
  glint::Spot spot{1.0f};
  glint::TriangleNormalsView tris{};
  glint::VectorsView hv{};

  vec3 corner(std::size_t i, int k) const {
    const float* const a[9] = {tris.ax, tris.ay, tris.az, tris.bx, tris.by, tris.bz, tris.cx, tris.cy, tris.cz};
    return {a[3 * k][i], a[3 * k + 1][i], a[3 * k + 2][i]};
  }
  vec3 h_of(std::size_t i) const { return {hv.x[i], hv.y[i], hv.z[i]}; }
};

[[noreturn]] void fail(const Case& c, const std::string& what, std::size_t tri = SIZE_MAX) {
  std::fprintf(stderr, "glint fuzz_kernels: FAILED: %s\n", what.c_str());
  std::fprintf(stderr, "  count %zu, split %zu, spot {shininess %s, cutoff %s}, uniform h %s\n", c.count,
               c.split, hexf(c.spot.shininess).c_str(), hexf(c.spot.cutoff).c_str(),
               describe(c.h_uniform).c_str());
  if (tri < c.count) {
    std::fprintf(stderr, "  triangle %zu: a %s\n               b %s\n               c %s\n    per-triangle h %s\n",
                 tri, describe(c.corner(tri, 0)).c_str(), describe(c.corner(tri, 1)).c_str(),
                 describe(c.corner(tri, 2)).c_str(), describe(c.h_of(tri)).c_str());
  }
  std::fflush(stderr);
  std::abort();
}

// Runs `call` on a fresh output buffer of count + kGuard bytes and checks the
// guard and that every output byte was written with a valid value.
template <class Out, class Call>
std::vector<std::uint8_t> run(const Case& c, const std::string& what, std::size_t count, unsigned max_value,
                              Call&& call) {
  std::vector<Out> buf(count + kGuard, Out(kGuardByte));
  std::fill_n(buf.begin(), count, Out(kUnwritten));
  try {
    call(std::span<Out>(count == 0 && c.null_when_empty ? nullptr : buf.data(), count));
  } catch (const std::exception& e) {
    fail(c, what + ": threw on valid arguments: " + e.what());
  }
  for (std::size_t i = count; i < buf.size(); ++i)
    if (static_cast<std::uint8_t>(buf[i]) != kGuardByte)
      fail(c, what + ": wrote guard byte " + std::to_string(i - count) + " past count");
  std::vector<std::uint8_t> bytes(count);
  for (std::size_t i = 0; i < count; ++i) {
    bytes[i] = static_cast<std::uint8_t>(buf[i]);
    if (bytes[i] > max_value)
      fail(c, what + ": output byte " + std::to_string(bytes[i]) + " (unwritten or invalid)", i);
  }
  return bytes;
}

glint::TriangleNormalsView sub(const glint::TriangleNormalsView& t, std::size_t from, std::size_t n) {
  return {t.ax + from, t.ay + from, t.az + from, t.bx + from, t.by + from, t.bz + from,
          t.cx + from, t.cy + from, t.cz + from, n};
}
glint::VectorsView sub(const glint::VectorsView& h, std::size_t from, std::size_t n) {
  return {h.x + from, h.y + from, h.z + from, n};
}

// All results of one ISA.
struct Results {
  std::vector<std::uint8_t> detect[std::size(glint::all_methods)][2];  // [method][uniform, per-triangle]
  std::vector<std::uint8_t> place[2];
};

constexpr const char* kHName[2] = {"uniform h", "per-triangle h"};

Results run_isa(const Case& c, Isa isa) {
  glint::force_isa(isa);
  const std::string on = std::string(" on ") + std::string(glint::to_string(isa));
  const std::size_t n = c.count, k = c.split;
  Results r;
  for (Method m : glint::all_methods) {
    const std::string ms = std::string(glint::to_string(m));
    auto& out = r.detect[static_cast<int>(m)];
    out[0] = run<std::uint8_t>(c, "detect(" + ms + ", uniform h)" + on, n, 1,
                               [&](std::span<std::uint8_t> o) { glint::detect(m, c.tris, c.h_uniform, o); });
    out[1] = run<std::uint8_t>(c, "detect(" + ms + ", per-triangle h)" + on, n, 1,
                               [&](std::span<std::uint8_t> o) { glint::detect(m, c.tris, c.hv, o); });

    glint::Prepared p;
    try {
      p = glint::prepare(m, c.tris);
    } catch (const std::exception& e) {
      fail(c, "prepare(" + ms + ")" + on + " threw on valid arguments: " + e.what());
    }
    if (p.size() != n || p.method() != m) fail(c, "prepare(" + ms + ")" + on + ": wrong size() or method()");
    const glint::Prepared q = p.clone();
    for (int hk = 0; hk < 2; ++hk) {
      const std::string tag = ms + ", " + kHName[hk] + ")" + on;
      for (int which = 0; which < 2; ++which) {
        const glint::Prepared& pp = which == 0 ? p : q;
        const auto got = run<std::uint8_t>(c, std::string(which ? "detect(clone of prepared " : "detect(prepared ") + tag,
                                           n, 1, [&](std::span<std::uint8_t> o) {
                                             if (hk == 0)
                                               glint::detect(pp, c.h_uniform, o);
                                             else
                                               glint::detect(pp, c.hv, o);
                                           });
        for (std::size_t i = 0; i < n; ++i)
          if (got[i] != out[hk][i])
            fail(c, std::string(which ? "detect(clone of prepared " : "detect(prepared ") + tag + " gives " +
                        std::to_string(got[i]) + ", the fused detect() " + std::to_string(out[hk][i]), i);
      }
      // The same batch split at k: [0, k) and [k, n) separately.
      std::vector<std::uint8_t> split(n);
      const auto lo = run<std::uint8_t>(c, "detect(" + tag + " first part", k, 1, [&](std::span<std::uint8_t> o) {
        if (hk == 0)
          glint::detect(m, sub(c.tris, 0, k), c.h_uniform, o);
        else
          glint::detect(m, sub(c.tris, 0, k), sub(c.hv, 0, k), o);
      });
      const auto hi = run<std::uint8_t>(c, "detect(" + tag + " second part", n - k, 1,
                                        [&](std::span<std::uint8_t> o) {
                                          if (hk == 0)
                                            glint::detect(m, sub(c.tris, k, n - k), c.h_uniform, o);
                                          else
                                            glint::detect(m, sub(c.tris, k, n - k), sub(c.hv, k, n - k), o);
                                        });
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint8_t s = i < k ? lo[i] : hi[i - k];
        if (s != out[hk][i])
          fail(c, "detect(" + tag + " split at " + std::to_string(k) + " gives " + std::to_string(s) +
                      ", the whole batch " + std::to_string(out[hk][i]), i);
      }
    }
  }

  for (int hk = 0; hk < 2; ++hk) {
    const std::string tag = std::string("place(") + kHName[hk] + ")" + on;
    auto call = [&](std::size_t from, std::size_t cnt) {
      return [&c, hk, from, cnt](std::span<Placement> o) {
        if (hk == 0)
          glint::place(sub(c.tris, from, cnt), c.h_uniform, c.spot, o);
        else
          glint::place(sub(c.tris, from, cnt), sub(c.hv, from, cnt), c.spot, o);
      };
    };
    r.place[hk] = run<Placement>(c, tag, n, 4, call(0, n));
    const auto lo = run<Placement>(c, tag + " first part", k, 4, call(0, k));
    const auto hi = run<Placement>(c, tag + " second part", n - k, 4, call(k, n - k));
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t s = i < k ? lo[i] : hi[i - k];
      if (s != r.place[hk][i])
        fail(c, tag + " split at " + std::to_string(k) + " gives " + std::to_string(s) + ", the whole batch " +
                    std::to_string(r.place[hk][i]), i);
    }
  }
  return r;
}

void compare(const Case& c, const Results& scalar, const Results& other, Isa isa) {
  const std::string on = std::string(" on ") + std::string(glint::to_string(isa));
  for (Method m : glint::all_methods)
    for (int hk = 0; hk < 2; ++hk)
      for (std::size_t i = 0; i < c.count; ++i) {
        const auto s = scalar.detect[static_cast<int>(m)][hk][i], o = other.detect[static_cast<int>(m)][hk][i];
        if (s != o)
          fail(c, "detect(" + std::string(glint::to_string(m)) + ", " + kHName[hk] + ")" + on + " gives " +
                      std::to_string(o) + ", scalar " + std::to_string(s), i);
      }
  for (int hk = 0; hk < 2; ++hk)
    for (std::size_t i = 0; i < c.count; ++i)
      if (scalar.place[hk][i] != other.place[hk][i])
        fail(c, std::string("place(") + kHName[hk] + ")" + on + " gives " + std::to_string(other.place[hk][i]) +
                    ", scalar " + std::to_string(scalar.place[hk][i]), i);
}

bool hostile(vec3 v) {
  return !std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) ||
         (v.x == 0.0f && v.y == 0.0f && v.z == 0.0f);
}

double angle_between(vec3 u, vec3 v) {
  return glint::test::angle_d(glm::normalize(glm::dvec3(u)), glm::normalize(glm::dvec3(v)));
}

// The documented guarantees, on the scalar results (every ISA equals them).
void check_guarantees(const Case& c, const Results& r, double rho) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const int exact = static_cast<int>(Method::exact);
  for (std::size_t i = 0; i < c.count; ++i) {
    const vec3 a = c.corner(i, 0), b = c.corner(i, 1), cc = c.corner(i, 2);
    const bool bad_tri = hostile(a) || hostile(b) || hostile(cc);
    for (int hk = 0; hk < 2; ++hk) {
      const vec3 h = hk == 0 ? c.h_uniform : c.h_of(i);
      const std::string hs = std::string(", ") + kHName[hk] + ")";
      const auto place = Placement(r.place[hk][i]);
      if (bad_tri || hostile(h)) {
        for (Method m : glint::all_methods)
          if (r.detect[static_cast<int>(m)][hk][i] != 1)
            fail(c, "detect(" + std::string(glint::to_string(m)) + hs +
                        " rules out a triangle with a non-finite or zero input", i);
        if (place != Placement::outside_crossing)
          fail(c, "place(" + std::string(kHName[hk]) + ") gives " + std::string(glint::to_string(place)) +
                      " for a non-finite or zero input, not outside_crossing", i);
        continue;
      }
      const std::optional<bool> inside = glint::test::inside_double(a, b, cc, h);
      if (inside.value_or(false)) {
        for (Method m : {Method::safe, Method::exact, Method::cone})
          if (r.detect[static_cast<int>(m)][hk][i] != 1)
            fail(c, "detect(" + std::string(glint::to_string(m)) + hs + " misses: the oracle puts h inside", i);
        if (place == Placement::outside)
          fail(c, "place(" + std::string(kHName[hk]) + ") gives outside: the oracle puts h inside", i);
      }
      if ((place == Placement::inside || place == Placement::inside_crossing) && r.detect[exact][hk][i] != 1)
        fail(c, "place(" + std::string(kHName[hk]) + ") gives " + std::string(glint::to_string(place)) +
                    " where detect(exact) gives 0", i);
      // `outside` means no point of the spot is on the triangle. Checked in
      // double with a margin, only where double's geometry is well
      // conditioned: a non-degenerate triangle with no near-antipodal corners.
      if (place == Placement::outside && inside.has_value() && !*inside) {
        const double ab = angle_between(a, b), bc = angle_between(b, cc), ca = angle_between(cc, a);
        // Non-degenerate as well: two corners apart by more than 1e-6 rad
        // each (a corner pair 1e-57 rad apart once gave spot_geometry an
        // arbitrary side, and a distance of 0.955 rad to an arc 2.2 rad away:
        // regressions/kernels/degenerate-pair-distance).
        if (std::max({ab, bc, ca}) < 170.0 * kDeg && std::min({ab, bc, ca}) > 1e-6) {
          const auto g = glint::test::spot_geometry(a, b, cc, h);
          if (g.to_triangle < rho * (1.0 - 1e-5) - 1e-6)
            fail(c, "place(" + std::string(kHName[hk]) + ") gives outside, but the spot (radius " +
                        std::to_string(rho) + " rad) reaches the triangle (distance " +
                        std::to_string(g.to_triangle) + " rad)", i);
        }
      }
    }
  }
}

void check_index(const Case& c, std::uint32_t resolution) {
  const std::vector<Isa> isas = glint::supported_isas();
  for (Method m : {Method::safe, Method::exact}) {
    const glint::NormalIndex index = glint::NormalIndex::build(m, c.tris, {resolution});
    for (Isa isa : {isas.front(), Isa::scalar}) {
      glint::force_isa(isa);
      std::vector<std::uint32_t> hits, expected;
      std::vector<std::uint8_t> out(c.count);
      for (std::size_t probe = 0; probe <= c.count; ++probe) {
        const vec3 h = probe == c.count ? c.h_uniform : c.h_of(probe);
        glint::detect(m, c.tris, h, out);
        expected.clear();
        for (std::size_t i = 0; i < c.count; ++i)
          if (out[i]) expected.push_back(std::uint32_t(i));
        if (index.query(h, hits) != hits.size() || hits != expected)
          fail(c, "NormalIndex(" + std::string(glint::to_string(m)) + ")::query(" + describe(h) + ") on " +
                      std::string(glint::to_string(isa)) + " differs from detect()");
      }
      std::vector<Placement> placed(c.count);
      glint::place(c.tris, c.h_uniform, c.spot, placed);
      expected.clear();
      for (std::size_t i = 0; i < c.count; ++i)
        if (placed[i] != Placement::outside) expected.push_back(std::uint32_t(i));
      if (index.query_spot(c.h_uniform, c.spot, hits) != hits.size() || hits != expected)
        fail(c, "NormalIndex(" + std::string(glint::to_string(m)) + ")::query_spot on " +
                    std::string(glint::to_string(isa)) + " differs from place()");
    }
  }
  glint::reset_isa();
}

}  // namespace

// glint::Mesh's checks (reopen this file's anonymous namespace).
#include "check_mesh.hpp"

extern "C" int GLINT_FUZZ_KERNELS_ENTRY(const std::uint8_t* data, std::size_t size) {
  Reader in{data, size};
  Case c;
  c.count = in.byte() % (kMaxCount + 1);
  const std::uint8_t layout = in.byte();
  const std::size_t offset = layout & 15u;
  c.null_when_empty = (layout & 16u) != 0;
  c.spot.shininess = float(std::exp2((double(in.byte()) - 32.0) / 16.0));
  c.split = in.byte() % (c.count + 1);
  const std::uint8_t cutoff = in.byte();
  c.spot.cutoff = cutoff == 0 ? 1.0f / 255.0f : float(cutoff) / 256.0f;
  c.h_uniform.x = in.f32();
  c.h_uniform.y = in.f32();
  c.h_uniform.z = in.f32();

  std::vector<std::unique_ptr<FloatBuffer>> bufs;
  float* arr[12];
  for (int k = 0; k < 12; ++k) {
    bufs.push_back(std::make_unique<FloatBuffer>(offset, c.count));
    arr[k] = bufs.back()->data();
  }
  for (std::size_t i = 0; i < c.count; ++i)
    for (int k = 0; k < 12; ++k) arr[k][i] = in.f32();
  if (c.count == 0 && c.null_when_empty) std::fill(std::begin(arr), std::end(arr), nullptr);
  c.tris = {arr[0], arr[1], arr[2], arr[3], arr[4], arr[5], arr[6], arr[7], arr[8], c.count};
  c.hv = {arr[9], arr[10], arr[11], c.count};

  double rho = 0.0;
  try {
    rho = glint::spot_radius(c.spot);
  } catch (const std::exception& e) {
    fail(c, std::string("spot_radius threw for a valid Spot: ") + e.what());
  }

  const std::vector<Isa> isas = glint::supported_isas();
  if (isas.empty() || isas.back() != Isa::scalar) fail(c, "supported_isas() does not end with scalar");
  const Results scalar = run_isa(c, Isa::scalar);
  for (Isa isa : isas)
    if (isa != Isa::scalar) compare(c, scalar, run_isa(c, isa), isa);
  glint::reset_isa();
  check_guarantees(c, scalar, rho);
  check_index(c, std::uint32_t(layout >> 5) * 7);
  check_mesh(c, in, rho);
  return 0;
}
