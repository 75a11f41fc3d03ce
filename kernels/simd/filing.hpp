// The normal index's filing caps, a register of triangles at a time
// (kernels/filing_layout.hpp; src/index_filing.cpp calls it). The arithmetic
// is src/region_caps.cpp's, in double, lane by lane and operation by
// operation in the same order (glm's dot is (x + y) + z, its cross
// x.y*y.z - y.y*x.z, ...), so every lane's cap is bit for bit the scalar
// build's: the proofs of docs/index.md §2 hold unchanged. Division and
// square root are IEEE's on every ISA for double (xsimd's neon64 uses FDIV
// and FSQRT for double: docs/xsimd.md §6); min and max are written as
// selects, since xsimd's treat NaN differently per ISA, and -x as negated()
// (kernels/simd/ieee_ops.hpp: xsimd's AVX-512 minus is 0 - x).
//
// The scalar build spends its time in chains of square roots and divisions
// that wait on each other; here each chain runs for 2 to 8 triangles at once.
// What the scalar code does only for rare triangles (the cone route, exact's
// region in two pieces near the antipode, an enclosing cap whose arc needs
// asin, a `safe` region that reaches the hemisphere's rim or has two nearly
// parallel lines) a lane leaves to it (Verdict::scalar).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <xsimd/xsimd.hpp>

#include "glint/glint.hpp"
#include "kernels/filing_layout.hpp"
#include "kernels/prepared_layout.hpp"
#include "kernels/simd/ieee_ops.hpp"

#ifndef GLINT_ISA_NAMESPACE
#error "kernels/simd is compiled per ISA: define GLINT_ISA_NAMESPACE before including it"
#endif

namespace glint::GLINT_ISA_NAMESPACE {

template <class Arch>
struct FilingKernel {
  using D = xsimd::batch<double, Arch>;
  using M = xsimd::batch_bool<double, Arch>;
  static constexpr std::size_t width = D::size;

  struct V3 {
    D x, y, z;
  };
  struct CapLanes {
    V3 centre;
    D radius;
    M ok;
  };

  static V3 add(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  static V3 sub(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  static V3 times(const D& s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
  static D dot(const V3& a, const V3& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
  static V3 cross(const V3& a, const V3& b) {
    return {a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y};
  }
  static D length(const V3& a) { return xsimd::sqrt(dot(a, a)); }
  // std::max(a, b): (a < b) ? b : a.
  static D larger(const D& a, const D& b) { return xsimd::select(a < b, b, a); }
  static M finite(const D& x) { return xsimd::abs(x) <= D(std::numeric_limits<double>::max()); }

  // arc_bound's series (src/region_caps.cpp), and whether it applies (y <=
  // 0.75; beyond, the scalar code takes asin).
  static D arc_bound(const D& chord, M& series) {
    const D y = chord / D(2.0);
    series = y <= D(0.75);
    const D y2 = y * y;
    return D(2.0) * (y + y * y2 * (D(1.0 / 6.0) + D(3.0 / 40.0) * y2 / (D(1.0) - y2)));
  }
  static D with_slack(const D& radius) {
    return radius * D(1 + detail::filing::slack) + D(detail::filing::slack);
  }

  // cap_through: the cap centred on normalize(p0 + p1 + p2) through the
  // farthest point, its radius the arc bound of the longest chord plus
  // ||p|^2 - 1|. Wherever ok holds, so does the series (the chord is at most
  // sqrt(longest_chord2) < 1.29, y < 0.65): the scalar code's asin branch is
  // never taken for a cap it keeps.
  static CapLanes cap_through(const V3 p[3]) {
    const D zero(0.0);
    const V3 sum = add(add(add(V3{zero, zero, zero}, p[0]), p[1]), p[2]);
    const D length_ = length(sum);
    CapLanes cap;
    cap.ok = length_ > zero;
    cap.centre = times(D(1.0) / length_, sum);
    D longest2 = zero, off_unit = zero;
    for (int i = 0; i < 3; ++i) {
      const V3 d = sub(cap.centre, p[i]);
      longest2 = larger(longest2, dot(d, d));
      off_unit = larger(off_unit, xsimd::abs(dot(p[i], p[i]) - D(1.0)));
    }
    const D longest = xsimd::sqrt(longest2) + off_unit;
    cap.ok = cap.ok & (longest * longest <= D(detail::filing::longest_chord2));
    M series;
    cap.radius = with_slack(arc_bound(longest, series));
    return cap;
  }

  // exact_region with pushed_cone (src/region_caps.cpp).
  static CapLanes exact_region(const V3 n[3], const D tau[3]) {
    M ok = finite(tau[0]) & finite(tau[1]) & finite(tau[2]);
    D delta[3];
    for (int e = 0; e < 3; ++e) {
      ok = ok & finite(n[e].x) & finite(n[e].y) & finite(n[e].z);
      delta[e] = tau[e] * D(1 + detail::filing::tau_relative) +
                 D(detail::filing::dot_rounding) * ((xsimd::abs(n[e].x) + xsimd::abs(n[e].y)) + xsimd::abs(n[e].z));
    }
    const V3 w[3] = {cross(n[1], n[2]), cross(n[2], n[0]), cross(n[0], n[1])};
    const D det = dot(n[0], w[0]);
    const D scale = length(n[0]) * length(n[1]) * length(n[2]);
    ok = ok & (scale > D(0.0)) & (xsimd::abs(det) >= D(1e-9) * scale);
    const D sign = xsimd::select(det > D(0.0), D(1.0), D(-1.0));
    const V3 pushed = add(add(times(delta[0], w[0]), times(delta[1], w[1])), times(delta[2], w[2]));
    const V3 x0 = {negated(pushed.x) / det, negated(pushed.y) / det, negated(pushed.z) / det};
    const D x0_2 = dot(x0, x0);
    ok = ok & (x0_2 < D(0.81));
    V3 corner[3];
    D s(0.0);
    const D inverse_det = D(1.0) / xsimd::abs(det);
    for (int e = 0; e < 3; ++e) {
      const D wl = length(w[e]);
      const V3 unit = times(sign / wl, w[e]);
      const D b = dot(x0, unit);
      const D t = negated(b) + xsimd::sqrt(b * b - x0_2 + D(1.0));
      corner[e] = add(x0, times(t, unit));
      s = s + delta[e] * wl * inverse_det / t;
    }
    ok = ok & (s < D(0.9));
    CapLanes cap = cap_through(corner);
    cap.ok = cap.ok & ok;
    return cap;
  }

  // projected_region (src/region_caps.cpp), the code's bits already split
  // into lanes: steep[l] and the one-hot axis as masks, sigma[l] and side as
  // +-1, usable false for accept_all or an axis code of 3.
  // Lanes whose pushed triangle reaches past the unit circle (all else
  // usable) are `scalar_only`: the scalar code bounds them (rim_region). So
  // are lanes with two nearly parallel lines (relative determinant below
  // 1e-4), whose vertices' lifts the scalar code checks (lift_holds).
  static CapLanes projected_region(const D k[3], const D b[3], const M steep[3], const D sigma[3],
                                   const D& side, const M axis[3], const M& usable, M& scalar_only) {
    M ok = usable, inside_rim = M(true), conditioned = M(true);
    D gx[3], gy[3], c[3], g_length[3];
    for (int l = 0; l < 3; ++l) {
      ok = ok & finite(k[l]) & finite(b[l]);
      const D delta = D(detail::filing::line_rounding) * (xsimd::abs(k[l]) + D(4.0) * xsimd::abs(b[l]));
      gx[l] = xsimd::select(steep[l], sigma[l], negated(k[l]));
      gy[l] = xsimd::select(steep[l], negated(k[l]), sigma[l]);
      c[l] = b[l] - delta;
      g_length[l] = xsimd::sqrt(gx[l] * gx[l] + gy[l] * gy[l]);
    }
    V3 lifted[3];
    for (int l = 0; l < 3; ++l) {
      const int i = (l + 1) % 3, j = (l + 2) % 3;  // where lines i and j meet
      const D det = gx[i] * gy[j] - gy[i] * gx[j];
      ok = ok & (xsimd::abs(det) >= D(1e-9) * g_length[i] * g_length[j]);
      conditioned = conditioned & (xsimd::abs(det) >= D(1e-4) * g_length[i] * g_length[j]);
      const D inverse = D(1.0) / det;
      const D qx = (c[i] * gy[j] - c[j] * gy[i]) * inverse, qy = (gx[i] * c[j] - gx[j] * c[i]) * inverse;
      const D q2 = qx * qx + qy * qy;
      const D inside = (gx[l] * qx + gy[l] * qy) - c[l];
      ok = ok & (inside > D(1e-12) * (g_length[l] * xsimd::sqrt(q2) + xsimd::abs(c[l])));
      inside_rim = inside_rim & (q2 <= D((1 - 1e-6) * (1 - 1e-6)));
      // x[axis] = side sqrt(1 - |q|^2), x[axis + 1] = qx, x[axis + 2] = qy.
      const D up = side * xsimd::sqrt(D(1.0) - q2);
      lifted[l] = {xsimd::select(axis[0], up, xsimd::select(axis[1], qy, qx)),
                   xsimd::select(axis[0], qx, xsimd::select(axis[1], up, qy)),
                   xsimd::select(axis[0], qy, xsimd::select(axis[1], qx, up))};
    }
    scalar_only = ok & !(inside_rim & conditioned);
    CapLanes cap = cap_through(lifted);
    cap.ok = cap.ok & ok & inside_rim & conditioned;
    return cap;
  }

  // Lanes [i, i + m) of an array through an aligned register-sized buffer
  // (zero past m: those lanes' results are discarded).
  template <class T>
  static D lanes_of(const T* p, std::size_t i, std::size_t m) {
    alignas(64) double buffer[width];
    for (std::size_t j = 0; j < width; ++j) buffer[j] = j < m ? double(p[i + j]) : 0.0;
    return D::load_aligned(buffer);
  }
  static M lanes_where(const bool* p) {
    alignas(64) double buffer[width];
    for (std::size_t j = 0; j < width; ++j) buffer[j] = p[j] ? 1.0 : 0.0;
    return D::load_aligned(buffer) != D(0.0);
  }

  // filing_of (src/index_filing.cpp) for triangles [0, n) of a chunk.
  static void file_caps(Method method, const detail::filing::Forms& f, std::size_t n, const detail::filing::Caps& out) {
    using namespace detail::filing;
    const bool safe = method == Method::safe;
    for (std::size_t i = 0; i < n; i += width) {
      const std::size_t m = n - i < width ? n - i : width;
      V3 normal[3];
      D tau[3];
      for (int e = 0; e < 3; ++e) {
        normal[e] = {lanes_of(f.normal[3 * e], i, m), lanes_of(f.normal[3 * e + 1], i, m),
                     lanes_of(f.normal[3 * e + 2], i, m)};
        tau[e] = lanes_of(f.tolerance[e], i, m);
      }
      const CapLanes exact = exact_region(normal, tau);
      bool to_cone[width], to_exact[width];
      for (std::size_t j = 0; j < width; ++j) {
        to_cone[j] = j < m && f.plane_route[i + j] == prepared::to_cone;
        to_exact[j] = !safe || (j < m && f.line_route[i + j] == prepared::to_exact);
      }
      // Left to the scalar filing: the cone route, and exact's region when
      // one cap cannot bound it (its two pieces).
      M scalar_lane = lanes_where(to_cone) | !exact.ok;
      const M use_exact = lanes_where(to_exact);
      CapLanes cap = exact;
      M has = M(true);
      if (safe && !xsimd::all(use_exact)) {
        D k[3], b[3], sigma[3];
        M steep[3], axis[3];
        bool usable[width], steep_of[3][width], axis_of[3][width];
        double sigma_of[3][width], side_of[width];
        for (std::size_t j = 0; j < width; ++j) {
          const std::uint16_t code = j < m ? f.flags[i + j] : std::uint16_t(prepared::accept_all);
          const int a = prepared::axis_of(code);
          usable[j] = !(code & prepared::accept_all) && a <= 2;
          side_of[j] = (code & prepared::hemisphere_negative) ? -1.0 : 1.0;
          for (int l = 0; l < 3; ++l) {
            steep_of[l][j] = !(code & prepared::line_not_steep(l));
            sigma_of[l][j] = (code & prepared::line_negative(l)) ? -1.0 : 1.0;
            axis_of[l][j] = a == l;
          }
        }
        for (int l = 0; l < 3; ++l) {
          k[l] = lanes_of(f.k[l], i, m);
          b[l] = lanes_of(f.b[l], i, m);
          sigma[l] = D::load_unaligned(sigma_of[l]);
          steep[l] = lanes_where(steep_of[l]);
          axis[l] = lanes_where(axis_of[l]);
        }
        M scalar_only;
        const CapLanes lines =
            projected_region(k, b, steep, sigma, D::load_unaligned(side_of), axis, lanes_where(usable), scalar_only);
        // enclosing(lines, exact): centred on the lines' cap, wide enough for
        // exact's too (src/region_caps.cpp).
        M series;
        const D between = arc_bound(length(sub(lines.centre, exact.centre)), series);
        const D radius = with_slack(larger(lines.radius, between + exact.radius));
        const M enclose = !use_exact;
        cap.centre = {xsimd::select(enclose, lines.centre.x, exact.centre.x),
                      xsimd::select(enclose, lines.centre.y, exact.centre.y),
                      xsimd::select(enclose, lines.centre.z, exact.centre.z)};
        cap.radius = xsimd::select(enclose, radius, exact.radius);
        has = use_exact | lines.ok;
        scalar_lane = scalar_lane | (enclose & lines.ok & !series) | (enclose & scalar_only);
      }
      const D verdict = xsimd::select(scalar_lane, D(double(Verdict::scalar)),
                                      xsimd::select(has, D(double(Verdict::has_cap)), D(double(Verdict::no_cap))));
      alignas(64) double cx[width], cy[width], cz[width], r[width], v[width];
      cap.centre.x.store_aligned(cx);
      cap.centre.y.store_aligned(cy);
      cap.centre.z.store_aligned(cz);
      cap.radius.store_aligned(r);
      verdict.store_aligned(v);
      for (std::size_t j = 0; j < m; ++j) {
        out.centre[0][i + j] = cx[j];
        out.centre[1][i + j] = cy[j];
        out.centre[2][i + j] = cz[j];
        out.radius[i + j] = r[j];
        out.verdict[i + j] = std::uint8_t(v[j]);
      }
    }
  }
};

}  // namespace glint::GLINT_ISA_NAMESPACE
