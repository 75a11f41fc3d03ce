// The prepared (two-phase) form, one triangle at a time (docs/method.md §8;
// layout in kernels/prepared_layout.hpp). prepare stores what the fused
// reference computes before it looks at h; a frame reads it back and does
// only the h-dependent half: per line one multiply, two subtractions and a
// sign test.
#include <algorithm>
#include <cmath>

#include "../prepared_layout.hpp"
#include "reference.hpp"

namespace glint::reference {
namespace {

SphericalTriangle triangle_at(const TriangleNormalsView& v, std::size_t i) {
  return analyse({v.ax[i], v.ay[i], v.az[i]}, {v.bx[i], v.by[i], v.bz[i]}, {v.cx[i], v.cy[i], v.cz[i]});
}

std::uint16_t bit_if(bool b, unsigned bit) { return b ? std::uint16_t(bit) : std::uint16_t(0); }

// h for triangle i: the caller's unit h, or h[i] normalized.
struct UniformH {
  Unit h;
  Unit at(std::size_t) const { return h; }
};
struct VaryingH {
  VectorsView v;
  Unit at(std::size_t i) const { return normalize({v.x[i], v.y[i], v.z[i]}); }
};

// The projected frame from the folded code (kernels/prepared_layout.hpp):
// sigma_h * h_a >= 0 and, per line, (sigma*p - k'*s) - b' >= 0, which is
// the fused test on_kept_side(side_value(project(h), line), keep) exactly.
// sigma*p, s and sigma_h * h_a are looked up in the layout's tables T1, T2.
template <class H>
void frame_projected(const prepared::ProjectedLines& d, std::size_t count, const H& hs, std::uint8_t* out) {
  for (std::size_t i = 0; i < count; ++i) {
    const Unit h = hs.at(i);
    const vec3 n = h.n;
    const float t1[8] = {n.x, -n.x, n.y, -n.y, n.z, -n.z, 1.0f, 1.0f};
    const float t2[8] = {n.y, n.z, n.x, 0.0f, n.z, n.x, n.y, 0.0f};
    const unsigned code = d.flags[i];
    bool accept = t1[code & 7] >= 0.0f;
    for (int l = 0; l < 3; ++l) {
      const unsigned field = code >> (prepared::line_shift0 + 4 * l);
      accept = accept && (t1[field & 7] - d.k[l][i] * t2[(field >> 1) & 7]) - d.b[l][i] >= 0.0f;
    }
    out[i] = accept || (code & prepared::accept_all) || !h.ok ? 1 : 0;
  }
}

template <class H>
void frame_exact(const prepared::ExactPlanes& d, std::size_t count, const H& hs, std::uint8_t* out) {
  for (std::size_t i = 0; i < count; ++i) {
    const Unit h = hs.at(i);
    EdgePlanes e;
    for (int l = 0; l < 3; ++l) {
      e.normal[l] = {d.normal[3 * l][i], d.normal[3 * l + 1][i], d.normal[3 * l + 2][i]};
      e.tolerance[l] = d.tolerance[l][i];
    }
    out[i] = exact_test(e, h.n) || !h.ok ? 1 : 0;
  }
}

template <class H>
void frame_cone(const prepared::ConeCaps& d, std::size_t count, const H& hs, std::uint8_t* out) {
  for (std::size_t i = 0; i < count; ++i) {
    const Unit h = hs.at(i);
    const ConeCap c{{d.axis[0][i], d.axis[1][i], d.axis[2][i]}, d.limit2[i]};
    out[i] = cone_test(c, h.n) || !h.ok ? 1 : 0;
  }
}

UniformH uniform(const float h[3]) { return {{vec3(h[0], h[1], h[2]), true}}; }

}  // namespace

void prepare_projected(Method method, const TriangleNormalsView& v, const prepared::ProjectedLines& out,
                       std::uint8_t* route) {
  for (std::size_t i = 0; i < v.count; ++i) {
    const SphericalTriangle t = triangle_at(v, i);
    const Projection p = method == Method::paper_xoy ? xoy_projection(t) : dominant_projection(t);
    const BoundingLines lines = method == Method::safe ? safe_lines(t, p) : paper_lines(t, p);
    route[i] = !t.valid ? prepared::main_pass
               : t.degenerate ? prepared::to_cone
               : method == Method::safe && !safe_decidable(t, p) ? prepared::to_exact
                                                                  : prepared::main_pass;
    const bool side = route[i] != prepared::main_pass;
    bool steep[3], keep[3];
    for (int l = 0; l < 3; ++l) {
      steep[l] = lines.line[l].steep;
      keep[l] = lines.keep_positive[l];
      // Folded by the kept side's sign (kernels/prepared_layout.hpp); a
      // side-table triangle's lines reject every h (k' = 0, b' = +inf).
      out.k[l][i] = side ? 0.0f : keep[l] ? lines.line[l].k : -lines.line[l].k;
      out.b[l][i] = side ? INFINITY : keep[l] ? lines.line[l].b : -lines.line[l].b;
    }
    out.flags[i] = std::uint16_t(prepared::code_of(p.axis, p.positive, steep, keep) |
                                 bit_if(!t.valid, prepared::accept_all));
  }
}

void prepare_exact(const TriangleNormalsView& v, const prepared::ExactPlanes& out, std::uint8_t* route) {
  for (std::size_t i = 0; i < v.count; ++i) {
    const SphericalTriangle t = triangle_at(v, i);
    // A degenerate triangle goes to the cone table; its planes here reject
    // every h (zero normals, tolerance -inf: 0 >= +inf fails).
    const bool side = t.valid && t.degenerate;
    const EdgePlanes e = exact_planes(t);
    for (int l = 0; l < 3; ++l) {
      out.normal[3 * l][i] = side ? 0.0f : e.normal[l].x;
      out.normal[3 * l + 1][i] = side ? 0.0f : e.normal[l].y;
      out.normal[3 * l + 2][i] = side ? 0.0f : e.normal[l].z;
      out.tolerance[l][i] = side ? -INFINITY : e.tolerance[l];
    }
    if (route) route[i] = side ? prepared::to_cone : prepared::main_pass;
  }
}

void prepare_cone(const TriangleNormalsView& v, const prepared::ConeCaps& out) {
  for (std::size_t i = 0; i < v.count; ++i) {
    const ConeCap c = cone_cap(triangle_at(v, i));
    out.axis[0][i] = c.axis.x;
    out.axis[1][i] = c.axis.y;
    out.axis[2][i] = c.axis.z;
    out.limit2[i] = c.limit2;
  }
}

void projected_uniform(const prepared::ProjectedLines& d, std::size_t n, const float h[3], std::uint8_t* o) {
  frame_projected(d, n, uniform(h), o);
}
void projected_varying(const prepared::ProjectedLines& d, std::size_t n, const VectorsView& h, std::uint8_t* o) {
  frame_projected(d, n, VaryingH{h}, o);
}
void exact_uniform(const prepared::ExactPlanes& d, std::size_t n, const float h[3], std::uint8_t* o) {
  frame_exact(d, n, uniform(h), o);
}
void exact_varying(const prepared::ExactPlanes& d, std::size_t n, const VectorsView& h, std::uint8_t* o) {
  frame_exact(d, n, VaryingH{h}, o);
}
void cone_uniform(const prepared::ConeCaps& d, std::size_t n, const float h[3], std::uint8_t* o) {
  frame_cone(d, n, uniform(h), o);
}
void cone_varying(const prepared::ConeCaps& d, std::size_t n, const VectorsView& h, std::uint8_t* o) {
  frame_cone(d, n, VaryingH{h}, o);
}

namespace {

// The layouts' arrays from entry `first` on.
prepared::ProjectedLines from(prepared::ProjectedLines d, std::size_t first) {
  for (int l = 0; l < 3; ++l) d.k[l] += first, d.b[l] += first;
  d.flags += first;
  return d;
}
prepared::ExactPlanes from(prepared::ExactPlanes d, std::size_t first) {
  for (float*& a : d.normal) a += first;
  for (float*& a : d.tolerance) a += first;
  return d;
}
prepared::ConeCaps from(prepared::ConeCaps d, std::size_t first) {
  for (float*& a : d.axis) a += first;
  d.limit2 += first;
  return d;
}

// Bit j of word w is the frame's byte for triangle 64 w + j: the byte form,
// 64 triangles at a time, packed.
template <class Layout, class Frame>
void packed(const Layout& d, std::size_t n, const float h[3], std::uint64_t* words, Frame frame) {
  std::uint8_t bytes[64];
  for (std::size_t w = 0; 64 * w < n; ++w) {
    const std::size_t m = std::min<std::size_t>(64, n - 64 * w);
    frame(from(d, 64 * w), m, h, bytes);
    std::uint64_t word = 0;
    for (std::size_t j = 0; j < m; ++j) word |= std::uint64_t(bytes[j] != 0) << j;
    words[w] = word;
  }
}

}  // namespace

void projected_uniform_bits(const prepared::ProjectedLines& d, std::size_t n, const float h[3], std::uint64_t* w) {
  packed(d, n, h, w, projected_uniform);
}
void exact_uniform_bits(const prepared::ExactPlanes& d, std::size_t n, const float h[3], std::uint64_t* w) {
  packed(d, n, h, w, exact_uniform);
}
void cone_uniform_bits(const prepared::ConeCaps& d, std::size_t n, const float h[3], std::uint64_t* w) {
  packed(d, n, h, w, cone_uniform);
}

void chord_tests(const float* x, const float* y, const float* z, const float* limit2, std::size_t n,
                 const float h[3], std::uint64_t* bits) {
  for (std::size_t w = 0; 64 * w < n; ++w) bits[w] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // The chord from the cap's centre to h, squared, in float, in this order.
    const float dx = x[i] - h[0], dy = y[i] - h[1], dz = z[i] - h[2];
    if ((dx * dx + dy * dy) + dz * dz <= limit2[i]) bits[i / 64] |= std::uint64_t{1} << (i % 64);
  }
}

std::size_t nonzero_indices(const std::uint8_t* bytes, std::size_t n, std::uint32_t first, std::uint32_t* out) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (bytes[i] != 0) out[kept++] = first + std::uint32_t(i);
  return kept;
}

}  // namespace glint::reference
