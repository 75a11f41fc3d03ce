#include "render.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <xsimd/xsimd.hpp>

namespace glint::tools {
namespace {

// The SIMD batch of the per-pixel set-up and the diffuse loop: the build's
// baseline (SSE2 on x86-64: 4 pixels), one pixel per lane.
using Batch = xsimd::batch<float>;
using Bits = xsimd::batch<std::uint32_t>;
constexpr int kLanes = int(Batch::size);
constexpr int kTile = 16;  // pixels per tile side
static_assert(kTile % kLanes == 0);

Batch normalize_length(const Batch& x, const Batch& y, const Batch& z) { return Batch(1.0f) / xsimd::sqrt(x * x + y * y + z * z); }

}  // namespace

Shader::Shader(const Mesh& mesh, const Lighting& lighting, const glm::vec3& eye, std::span<const float> triangle_shininess)
    : indices_(mesh.indices), eye_(eye), material_(lighting.material),
      inv_falloff2_(1.0f / (lighting.falloff * lighting.falloff)) {
  if (lighting.lights.size() > 64) throw std::invalid_argument("at most 64 lights");
  if (triangle_shininess.empty())
    shininess_.assign(mesh.indices.size() / 3, lighting.material.shininess);
  else if (triangle_shininess.size() == mesh.indices.size() / 3)
    shininess_.assign(triangle_shininess.begin(), triangle_shininess.end());
  else
    throw std::invalid_argument("one shininess per triangle");
  vertices_.reserve(mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) vertices_.push_back({mesh.positions[v], mesh.normals[v]});
  for (const PointLight& l : lighting.lights) {
    position_.push_back(l.position);
    diffuse_.push_back(material_.diffuse * l.intensity * l.colour);
    specular_.push_back(material_.specular * l.intensity * l.colour);
  }
}

void Shader::shade(const VisibilityBuffer& vb, const std::uint64_t* masks, Image& out, std::uint8_t* evaluated) const {
  out.width = vb.width, out.height = vb.height;
  out.rgb.resize(std::size_t(vb.width) * std::size_t(vb.height) * 3);
  const int lights = int(position_.size());
  const glm::vec3 ambient = material_.ambient * material_.albedo, albedo = material_.albedo;
  const int tiles_x = (vb.width + kTile - 1) / kTile, tiles_y = (vb.height + kTile - 1) / kTile;

  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& tiles) {
    // One batch of pixels: its corners gathered lane by lane; per light and
    // lane, what the specular terms reuse from the diffuse loop.
    alignas(64) float corner[18][kLanes], b1[kLanes], b2[kLanes];
    alignas(64) float nx[kLanes], ny[kLanes], nz[kLanes], vx[kLanes], vy[kLanes], vz[kLanes];
    alignas(64) float spec_r[kLanes], spec_g[kLanes], spec_b[kLanes];
    alignas(64) std::int32_t byte_r[kLanes], byte_g[kLanes], byte_b[kLanes];
    alignas(64) float lx[64][kLanes], ly[64][kLanes], lz[64][kLanes], falloff[64][kLanes];
    alignas(64) std::uint32_t lit_low[kLanes], lit_high[kLanes];
    std::uint32_t triangle[kLanes];
    for (int tile = tiles.begin(); tile < tiles.end(); ++tile) {
      const int x0 = tile % tiles_x * kTile, y0 = tile / tiles_x * kTile;
      const int x1 = std::min(x0 + kTile, vb.width), y1 = std::min(y0 + kTile, vb.height);
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; x += kLanes) {
          const std::size_t first = std::size_t(y) * std::size_t(vb.width) + std::size_t(x);
          const int lanes = std::min(kLanes, x1 - x);
          int some = -1;  // a covered lane: the uncovered ones compute its pixel, then drop it
          for (int k = 0; k < kLanes; ++k) {
            triangle[k] = k < lanes ? vb.triangle[first + std::size_t(k)] : kNoTriangle;
            if (some < 0 && triangle[k] != kNoTriangle) some = k;
          }
          if (some < 0) {
            for (int k = 0; k < lanes; ++k) {
              std::copy(kBackground, kBackground + 3, out.rgb.data() + 3 * (first + std::size_t(k)));
              if (evaluated) evaluated[first + std::size_t(k)] = 0;
            }
            continue;
          }
          for (int k = 0; k < kLanes; ++k) {
            const int from = triangle[k] != kNoTriangle ? k : some;
            const std::uint32_t* v = indices_.data() + 3 * std::size_t(triangle[from]);
            for (int c = 0; c < 3; ++c) {
              const ShadingVertex& sv = vertices_[v[c]];
              for (int a = 0; a < 3; ++a) corner[3 * c + a][k] = sv.position[a], corner[9 + 3 * c + a][k] = sv.normal[a];
            }
            b1[k] = vb.b1[first + std::size_t(from)], b2[k] = vb.b2[first + std::size_t(from)];
          }
          // The hit point and the blended normal (surface_at, lane-wise).
          const auto load = [](const float* f) { return Batch::load_aligned(f); };
          const Batch w1 = load(b1), w2 = load(b2), w0 = Batch(1.0f) - w1 - w2;
          const auto blend = [&](int row) { return w0 * load(corner[row]) + w1 * load(corner[row + 3]) + w2 * load(corner[row + 6]); };
          const Batch px = blend(0), py = blend(1), pz = blend(2);
          Batch mx = blend(9), my = blend(10), mz = blend(11);
          const Batch inv_m = normalize_length(mx, my, mz);
          mx *= inv_m, my *= inv_m, mz *= inv_m;
          Batch ex = Batch(eye_.x) - px, ey = Batch(eye_.y) - py, ez = Batch(eye_.z) - pz;
          const Batch inv_e = normalize_length(ex, ey, ez);
          ex *= inv_e, ey *= inv_e, ez *= inv_e;

          // Diffuse: every light, for the whole batch.
          const Batch zero(0.0f), one(1.0f), k(inv_falloff2_);
          Batch r(0.0f), g(0.0f), b(0.0f), low(0.0f), high(0.0f);
          for (int j = 0; j < lights; ++j) {
            const Batch dx = Batch(position_[j].x) - px, dy = Batch(position_[j].y) - py, dz = Batch(position_[j].z) - pz;
            const Batch d2 = dx * dx + dy * dy + dz * dz;
            const Batch inv_d = one / xsimd::sqrt(d2);
            const Batch cosine = (mx * dx + my * dy + mz * dz) * inv_d;
            const Batch a = one / (one + d2 * k);
            const auto in_front = cosine > zero;
            const Batch w = xsimd::select(in_front, a * cosine, zero);
            r += w * Batch(diffuse_[j].r), g += w * Batch(diffuse_[j].g), b += w * Batch(diffuse_[j].b);
            (dx * inv_d).store_aligned(lx[j]), (dy * inv_d).store_aligned(ly[j]), (dz * inv_d).store_aligned(lz[j]);
            a.store_aligned(falloff[j]);
            // Bit j of the lit mask, lane-wise (bit patterns moved, not computed).
            const Batch bit = xsimd::bitwise_cast<Batch>(Bits(std::uint32_t(1) << (j & 31)));
            (j < 32 ? low : high) |= xsimd::select(in_front, bit, zero);
          }
          mx.store_aligned(nx), my.store_aligned(ny), mz.store_aligned(nz);
          ex.store_aligned(vx), ey.store_aligned(vy), ez.store_aligned(vz);
          xsimd::bitwise_cast<Bits>(low).store_aligned(lit_low), xsimd::bitwise_cast<Bits>(high).store_aligned(lit_high);

          // Specular, pixel by pixel: the lit lights whose bit is set, one by
          // one; all of them for the reference, glint's survivors for glint.
          for (int q = 0; q < kLanes; ++q) {
            spec_r[q] = spec_g[q] = spec_b[q] = 0.0f;
            const std::uint32_t t = triangle[q];
            if (t == kNoTriangle) continue;
            const std::uint64_t lit = std::uint64_t(lit_low[q]) | std::uint64_t(lit_high[q]) << 32;
            std::uint64_t todo = masks ? lit & masks[t] : lit;
            const float shininess = shininess_[t];  // the triangle's material's (docs/render.md §3)
            if (evaluated) evaluated[first + std::size_t(q)] = std::uint8_t(std::popcount(todo));
            glm::vec3 specular(0.0f);
            for (; todo; todo &= todo - 1) {
              const int j = std::countr_zero(todo);
              const float hx = lx[j][q] + vx[q], hy = ly[j][q] + vy[q], hz = lz[j][q] + vz[q];
              const float n_dot_h = (nx[q] * hx + ny[q] * hy + nz[q] * hz) / std::sqrt(hx * hx + hy * hy + hz * hz);
              if (n_dot_h > 0.0f) specular += specular_[std::size_t(j)] * (falloff[j][q] * std::pow(n_dot_h, shininess));
            }
            spec_r[q] = specular.r, spec_g[q] = specular.g, spec_b[q] = specular.b;
          }
          // The colour, lane-wise: clamped to [0, 1] (max first: NaN gives 0)
          // and rounded to the nearest byte, halves up (docs/render.md §3).
          const auto to_bytes = [&](float ambient_c, float albedo_c, const Batch& diffuse, const float* spec, std::int32_t* out_c) {
            Batch c = (Batch(ambient_c) + Batch(albedo_c) * diffuse) + load(spec);
            c = xsimd::min(xsimd::max(c, zero), one);
            xsimd::batch_cast<std::int32_t>(c * Batch(255.0f) + Batch(0.5f)).store_aligned(out_c);
          };
          to_bytes(ambient.r, albedo.r, r, spec_r, byte_r), to_bytes(ambient.g, albedo.g, g, spec_g, byte_g);
          to_bytes(ambient.b, albedo.b, b, spec_b, byte_b);
          for (int q = 0; q < lanes; ++q) {
            std::uint8_t* rgb = out.rgb.data() + 3 * (first + std::size_t(q));
            if (triangle[q] == kNoTriangle) {
              std::copy(kBackground, kBackground + 3, rgb);
              if (evaluated) evaluated[first + std::size_t(q)] = 0;
            } else {
              rgb[0] = std::uint8_t(byte_r[q]), rgb[1] = std::uint8_t(byte_g[q]), rgb[2] = std::uint8_t(byte_b[q]);
            }
          }
        }
    }
  });
}

int max_channel_difference(const Image& a, const Image& b) {
  if (a.rgb.size() != b.rgb.size()) return 255;
  int worst = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) worst = std::max(worst, std::abs(int(a.rgb[i]) - int(b.rgb[i])));
  return worst;
}

}  // namespace glint::tools
