// The prepared (two-phase) kernels: prepare = the fused kernel's first half,
// stored; frame = its second half, read back. Both halves call the same
// functions as the fused kernels (kernels/simd/methods.hpp), so prepared and
// fused results are equal by construction, and the conformance tests check it.
#pragma once

#include <algorithm>
#include <limits>
#include <cmath>

#include "../prepared_layout.hpp"
#include "detect.hpp"

namespace glint::GLINT_ISA_NAMESPACE {

template <class Arch>
struct PreparedKernel {
  using K = Kernel<Arch>;
  using L = Lanes<Arch>;
  using F = typename L::F;
  using I = typename L::I;
  using M = typename L::M;
  static constexpr std::size_t width = L::width;

  static void store_route(std::uint8_t* route, const M& to_cone, const M& to_exact, std::size_t n) {
    std::uint8_t cone[16], exact[16];
    L::store_bytes(cone, to_cone, n);
    L::store_bytes(exact, to_exact, n);
    for (std::size_t i = 0; i < n; ++i)
      route[i] = std::uint8_t(cone[i] * prepared::to_cone + exact[i] * prepared::to_exact);
  }

  // ---- prepare ----------------------------------------------------------

  GLINT_FLATTEN static void prepare_projected(Method method, const TriangleNormalsView& v,
                                const prepared::ProjectedLines& out, std::uint8_t* route) {
    for (std::size_t i = 0; i < v.count; i += width) {
      const std::size_t n = std::min(width, v.count - i);
      const SphericalTriangle<F> t = K::load_triangle(v, i, n);
      const Projection<F> p = method == Method::paper_xoy ? xoy_projection(t) : dominant_projection(t);
      const BoundingLines<F> lines = method == Method::safe ? safe_lines(t, p) : paper_lines(t, p);
      // The folded code of kernels/prepared_layout.hpp, summed as small
      // integers in float (exact) and converted once.
      const F one(1.0f), zero(0.0f);
      const F axis = xsimd::select(p.axis_z, F(2.0f), xsimd::select(p.axis_y, one, zero));
      const F u = xsimd::select(p.axis_z, zero, xsimd::select(p.axis_y, F(2.0f), one));  // (axis + 1) % 3
      const F v = xsimd::select(p.axis_z, one, xsimd::select(p.axis_y, zero, F(2.0f)));  // (axis + 2) % 3
      F code = (axis + axis) + xsimd::select(p.positive, zero, one) +
               xsimd::select(t.valid, zero, F(float(prepared::accept_all)));
      const M to_cone = t.valid & t.degenerate;
      const M undecidable = method == Method::safe ? !safe_decidable(t, p) : !(F(0.0f) == F(0.0f));
      const M to_exact = t.valid & (!t.degenerate) & undecidable;
      // A side-table triangle's lines reject every h (k' = 0, b' = +inf).
      const M side = to_cone | to_exact;
      const F rejects(std::numeric_limits<float>::infinity());
      for (int l = 0; l < 3; ++l) {
        const auto steep = lines.line[l].steep, keep = lines.keep_positive[l];
        const F primary = xsimd::select(steep, u, v);
        const F field = (xsimd::select(keep, zero, one) + (primary + primary)) + xsimd::select(steep, zero, F(8.0f));
        code = code + field * F(float(1u << (prepared::line_shift0 + 4 * l)));
        const F k = xsimd::select(keep, lines.line[l].k, negated(lines.line[l].k));
        const F b = xsimd::select(keep, lines.line[l].b, negated(lines.line[l].b));
        L::store(out.k[l] + i, xsimd::select(side, zero, k), n);
        L::store(out.b[l] + i, xsimd::select(side, rejects, b), n);
      }
      const I flags = xsimd::batch_cast<std::int32_t>(code);
      L::store_flags(out.flags + i, flags, n);
      store_route(route + i, to_cone, to_exact, n);
    }
  }

  GLINT_FLATTEN static void prepare_exact(const TriangleNormalsView& v, const prepared::ExactPlanes& out,
                            std::uint8_t* route) {
    for (std::size_t i = 0; i < v.count; i += width) {
      const std::size_t n = std::min(width, v.count - i);
      const SphericalTriangle<F> t = K::load_triangle(v, i, n);
      const EdgePlanes<F> e = exact_planes(t);
      // A degenerate triangle goes to the cone table; its planes here reject
      // every h (zero normals, tolerance -inf).
      const M side = t.valid & t.degenerate;
      const F zero(0.0f), rejects(-std::numeric_limits<float>::infinity());
      for (int l = 0; l < 3; ++l) {
        L::store(out.normal[3 * l] + i, xsimd::select(side, zero, e.normal[l].x), n);
        L::store(out.normal[3 * l + 1] + i, xsimd::select(side, zero, e.normal[l].y), n);
        L::store(out.normal[3 * l + 2] + i, xsimd::select(side, zero, e.normal[l].z), n);
        L::store(out.tolerance[l] + i, xsimd::select(side, rejects, e.tolerance[l]), n);
      }
      if (route) store_route(route + i, side, !(F(0.0f) == F(0.0f)), n);
    }
  }

  GLINT_FLATTEN static void prepare_cone(const TriangleNormalsView& v, const prepared::ConeCaps& out) {
    for (std::size_t i = 0; i < v.count; i += width) {
      const std::size_t n = std::min(width, v.count - i);
      const ConeCap<F> c = cone_cap(K::load_triangle(v, i, n));
      L::store(out.axis[0] + i, c.axis.x, n);
      L::store(out.axis[1] + i, c.axis.y, n);
      L::store(out.axis[2] + i, c.axis.z, n);
      L::store(out.limit2 + i, c.limit2, n);
    }
  }

  // ---- frame --------------------------------------------------------------

  // The blocks of [0, count): full ones, then the tail. The full blocks get
  // n as a constant (width), so their loads and stores are one instruction
  // each with no test of n left in the loop. Callers pass a block that
  // captures local copies of its arrays and h: the output is bytes, whose
  // stores may alias any memory the compiler cannot prove local, so
  // anything read through a caller's reference would be reloaded per block.
  template <class Block>
  [[gnu::always_inline]] static void for_each_block(std::size_t count, const Block& block) {
    std::size_t i = 0;
    for (; i + width <= count; i += width) block(i, std::integral_constant<std::size_t, width>{});
    if (i < count) block(i, count - i);
  }

  // Where a frame's verdicts go. Bytes: detect()'s output, one per
  // triangle. Bits: bit i % 64 of words[i / 64] for triangle i (the index's
  // scans turn them into indices: no byte to write, none to read back and
  // test). A block's lanes are width consecutive bits of one word, as
  // width divides 64; a word is stored once, when its last block is in or
  // the frame ends (its bits past count are zero).
  struct ByteSink {
    std::uint8_t* out;
    [[gnu::always_inline]] void put(std::size_t i, const M& m, std::size_t n) { L::store_bytes(out + i, m, n); }
  };
  struct BitSink {
    std::uint64_t* words;
    std::size_t count;
    std::uint64_t word = 0;
    [[gnu::always_inline]] void put(std::size_t i, const M& m, std::size_t n) {
      static_assert(64 % width == 0);
      const std::uint64_t lanes = n == width ? std::uint64_t(L::bits(m)) : L::bits(m) & ((1u << n) - 1u);
      word |= lanes << (i % 64);
      if ((i + n) % 64 == 0 || i + n == count) words[i / 64] = word, word = 0;
    }
  };

  // h for lanes [i, i+n): a uniform unit h, or loaded and normalized.
  struct UniformH {
    static constexpr bool uniform = true;
    V3<F> h;
    float unit[3];  // h's components, for tables built once per frame
    void at(std::size_t, std::size_t, V3<F>& out, M& ok) const { out = h, ok = F(0.0f) == F(0.0f); }
  };
  struct VaryingH {
    static constexpr bool uniform = false;
    VectorsView v;
    void at(std::size_t i, std::size_t n, V3<F>& out, M& ok) const {
      const Unit<F> u = normalize(K::load3(v.x, v.y, v.z, i, n));
      out = u.n, ok = u.ok;
    }
  };

  // The projected frame on the folded code (kernels/prepared_layout.hpp).
  // With one h for all lanes and a per-lane float lookup (AVX2, AVX-512),
  // sigma*p, s and sigma_h*h_a are looked up in T1 and T2
  // (frame_projected_lookup). Otherwise (frame_projected) X = h_u and Y = h_v
  // come by the axis bits: from 4-float pshufb tables when h is one and the
  // ISA has a byte lookup (SSE4.1), else by masks. Per line, p is X or Y by
  // its steepness, s the other one (p ^ X ^ Y, bit for bit), sigma*p is p
  // with its sign bit flipped (an xor); the hemisphere test is a pshufb
  // table of its 8 outcomes (SSE4.1, one h) or sigma_h*h_a >= 0 with h_a by
  // masks. Every operand is a copy of one of h's components or its negation,
  // the same float T1 or T2 holds, and the table of outcomes holds T1's own
  // comparisons, so all paths write the same bytes; the arithmetic after the
  // operands is one expression.
  static M line_passes(const F& signed_primary, const F& secondary, const prepared::ProjectedLines& d, int l,
                       std::size_t i, std::size_t n) {
    return (signed_primary - L::load(d.k[l] + i, n) * secondary) - L::load(d.b[l] + i, n) >= F(0.0f);
  }

  // The mask path with one h (SSE4.1) waits on memory at 8M triangles with
  // the hardware prefetchers alone, though it reads far below the streaming
  // roofline: asking for each array's line 256 triangles ahead (1 KiB of a
  // float array), once per line, took it from about 55% to about 80% of the
  // roofline there (interleaved benchmark runs; distances 128-1024 tried,
  // 256 the best). The tail block
  // and the last 256 triangles need none: no address past an array.
  // Inlined always: as a function GCC finds it free of side effects (it
  // models none for a prefetch) and drops the calls.
  static constexpr std::size_t kPrefetchAhead = 256;
  [[gnu::always_inline]] static void prefetch_ahead(const prepared::ProjectedLines& d, std::size_t i, std::size_t count) {
    const std::size_t at = i + kPrefetchAhead;
    if (i % 16 != 0 || at >= count) return;  // 16 floats: one 64-byte line
#pragma GCC unroll 3  // the pointers stay in registers
    for (int l = 0; l < 3; ++l) __builtin_prefetch(d.k[l] + at), __builtin_prefetch(d.b[l] + at);
    if (i % 32 == 0) __builtin_prefetch(d.flags + at);  // 32 codes per line
  }

  // T1 of kernels/prepared_layout.hpp: sigma*p and sigma_h*h_a by index.
  static void signed_components(const float h[3], float (&t1)[8]) {
    const float t[8] = {h[0], -h[0], h[1], -h[1], h[2], -h[2], 1.0f, 1.0f};
    std::copy(t, t + 8, t1);
  }

  template <class Sink>
  static void frame_projected_lookup(const prepared::ProjectedLines& lines, std::size_t count, const float h[3],
                                     Sink out) {
    const prepared::ProjectedLines d = lines;
    float t1v[8];
    signed_components(h, t1v);
    const float t2v[8] = {h[1], h[2], h[0], 0.0f, h[2], h[0], h[1], 0.0f};
    const F t1 = L::table8(t1v), t2 = L::table8(t2v);
    for_each_block(count, [&](std::size_t i, auto n) __attribute__((always_inline)) {
      const I code = L::load_flags(d.flags + i, n);
      M accept = L::lookup8(t1, code) >= F(0.0f);
#pragma GCC unroll 3  // -O2 keeps loops rolled; the shifts must be constants
      for (int l = 0; l < 3; ++l) {
        const I field = code >> (prepared::line_shift0 + 4 * l);
        accept = accept & line_passes(L::lookup8(t1, field), L::lookup8(t2, field >> 1), d, l, i, n);
      }
      out.put(i, accept | L::flag(code, prepared::accept_all), n);
    });
  }

  template <class H, class Sink>
  static void frame_projected(const prepared::ProjectedLines& lines, std::size_t count, const H& h_source,
                              Sink out) {
    const prepared::ProjectedLines d = lines;
    const H hs = h_source;
    // With one h and a byte lookup (SSE4.1), tables of it by the code's
    // fields: h_u and h_v by the axis a (h[(a + 1) % 3], h[(a + 2) % 3]),
    // and the hemisphere test's outcome for each index code & 7, T1's entry
    // >= 0: the comparison the lanes would make.
    constexpr bool tables = H::uniform && kHasByteLookup;
    [[maybe_unused]] F u_of_axis, v_of_axis;
    [[maybe_unused]] I hemisphere_passes;
    if constexpr (tables) {
      const float* h = hs.unit;
      const float u[4] = {h[1], h[2], h[0], 0.0f}, v[4] = {h[2], h[0], h[1], 0.0f};
      u_of_axis = L::table4(u), v_of_axis = L::table4(v);
      float t1[8];
      signed_components(h, t1);
      bool passes[8];
      for (int j = 0; j < 8; ++j) passes[j] = t1[j] >= 0.0f;
      hemisphere_passes = L::sign_table8(passes);
    }
    for_each_block(count, [&](std::size_t i, auto n) __attribute__((always_inline)) {
      if constexpr (H::uniform) prefetch_ahead(d, i, count);
      V3<F> h;
      M h_ok;
      hs.at(i, n, h, h_ok);
      const I code = L::load_flags(d.flags + i, n);
      F x, y;  // h_u, h_v
      M accept;
      if constexpr (tables) {
        x = L::entry_lookup4(u_of_axis, code), y = L::entry_lookup4(v_of_axis, code);
        accept = L::sign_lookup8(hemisphere_passes, code);
      } else {
        const M axis_1 = L::select_flag(code, 2), axis_2 = L::select_flag(code, 4);
        x = xsimd::select(axis_2, h.x, xsimd::select(axis_1, h.z, h.y));
        y = xsimd::select(axis_2, h.y, xsimd::select(axis_1, h.x, h.z));
        const F w = xsimd::select(axis_2, h.z, xsimd::select(axis_1, h.y, h.x));  // h_a
        accept = (w ^ L::sign_where(code, prepared::hemisphere_negative)) >= F(0.0f);
      }
      const F x_xor_y = x ^ y;
#pragma GCC unroll 3  // -O2 keeps loops rolled; the shifts must be constants
      for (int l = 0; l < 3; ++l) {
        const F primary = xsimd::select(L::select_flag(code, prepared::line_not_steep(l)), y, x);
        const F secondary = primary ^ x_xor_y;
        const F signed_primary = primary ^ L::sign_where(code, prepared::line_negative(l));
        accept = accept & line_passes(signed_primary, secondary, d, l, i, n);
      }
      accept = accept | L::select_flag(code, prepared::accept_all);
      if constexpr (!H::uniform) accept = accept | !h_ok;
      out.put(i, accept, n);
    });
  }

  // exact's and cone's frames in the projected frame's shape: local copies
  // of the arrays and of h, for_each_block's constant full-block width, the
  // fused kernels' own tests (always inlined). Written as plain loops calling
  // an out-of-line exact_test(), GCC kept the planes and h in stack slots and
  // reloaded them per block: on the teapot's 53-entry exact side table, 3 ns
  // an entry, a fifth of its safe scan.
  template <class H, class Sink>
  static void frame_exact(const prepared::ExactPlanes& planes, std::size_t count, const H& h_source, Sink out) {
    const prepared::ExactPlanes d = planes;
    const H hs = h_source;
    for_each_block(count, [&](std::size_t i, auto n) __attribute__((always_inline)) {
      V3<F> h;
      M h_ok;
      hs.at(i, n, h, h_ok);
      EdgePlanes<F> e;
#pragma GCC unroll 3
      for (int l = 0; l < 3; ++l) {
        e.normal[l] = {L::load(d.normal[3 * l] + i, n), L::load(d.normal[3 * l + 1] + i, n),
                       L::load(d.normal[3 * l + 2] + i, n)};
        e.tolerance[l] = L::load(d.tolerance[l] + i, n);
      }
      out.put(i, exact_test(e, h) | (!h_ok), n);
    });
  }

  template <class H, class Sink>
  static void frame_cone(const prepared::ConeCaps& caps, std::size_t count, const H& h_source, Sink out) {
    const prepared::ConeCaps d = caps;
    const H hs = h_source;
    for_each_block(count, [&](std::size_t i, auto n) __attribute__((always_inline)) {
      V3<F> h;
      M h_ok;
      hs.at(i, n, h, h_ok);
      const ConeCap<F> c{{L::load(d.axis[0] + i, n), L::load(d.axis[1] + i, n), L::load(d.axis[2] + i, n)},
                         L::load(d.limit2 + i, n)};
      out.put(i, cone_test(c, h) | (!h_ok), n);
    });
  }

  static UniformH uniform(const float unit_h[3]) {
    return {{F(unit_h[0]), F(unit_h[1]), F(unit_h[2])}, {unit_h[0], unit_h[1], unit_h[2]}};
  }

  static void projected_uniform(const prepared::ProjectedLines& d, std::size_t n, const float h[3], std::uint8_t* o) {
    if constexpr (kHasLookup)
      frame_projected_lookup(d, n, h, ByteSink{o});
    else
      frame_projected(d, n, uniform(h), ByteSink{o});
  }
  static void projected_varying(const prepared::ProjectedLines& d, std::size_t n, const VectorsView& h, std::uint8_t* o) {
    frame_projected(d, n, VaryingH{h}, ByteSink{o});
  }
  static void exact_uniform(const prepared::ExactPlanes& d, std::size_t n, const float h[3], std::uint8_t* o) {
    frame_exact(d, n, uniform(h), ByteSink{o});
  }
  static void exact_varying(const prepared::ExactPlanes& d, std::size_t n, const VectorsView& h, std::uint8_t* o) {
    frame_exact(d, n, VaryingH{h}, ByteSink{o});
  }
  static void cone_uniform(const prepared::ConeCaps& d, std::size_t n, const float h[3], std::uint8_t* o) {
    frame_cone(d, n, uniform(h), ByteSink{o});
  }
  static void cone_varying(const prepared::ConeCaps& d, std::size_t n, const VectorsView& h, std::uint8_t* o) {
    frame_cone(d, n, VaryingH{h}, ByteSink{o});
  }
  // The uniform frames' verdicts as bits (BitSink): (n + 63) / 64 words.
  static void projected_uniform_bits(const prepared::ProjectedLines& d, std::size_t n, const float h[3],
                                     std::uint64_t* w) {
    if constexpr (kHasLookup)
      frame_projected_lookup(d, n, h, BitSink{w, n});
    else
      frame_projected(d, n, uniform(h), BitSink{w, n});
  }
  static void exact_uniform_bits(const prepared::ExactPlanes& d, std::size_t n, const float h[3], std::uint64_t* w) {
    frame_exact(d, n, uniform(h), BitSink{w, n});
  }
  static void cone_uniform_bits(const prepared::ConeCaps& d, std::size_t n, const float h[3], std::uint64_t* w) {
    frame_cone(d, n, uniform(h), BitSink{w, n});
  }
};

}  // namespace glint::GLINT_ISA_NAMESPACE
