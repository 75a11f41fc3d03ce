#include "visibility.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace glint::tools {

RayDirections::RayDirections(const Camera& camera, int width, int height) : eye_(camera.eye), width_(width), height_(height) {
  forward_ = glm::normalize(camera.target - camera.eye);
  glm::vec3 side = glm::cross(forward_, camera.up);
  // Looking along `up`: any side vector will do.
  if (!(glm::length(side) > 1e-6f)) side = glm::cross(forward_, std::fabs(forward_.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1));
  side_ = glm::normalize(side);
  up_ = glm::cross(side_, forward_);
  tan_y_ = std::tan(glm::radians(camera.fov_y_degrees) * 0.5f);
  tan_x_ = tan_y_ * float(width) / float(height);
  corner = forward_ - tan_x_ * side_ + tan_y_ * up_;
  right = (2.0f * tan_x_ / float(width)) * side_;
  down = (-2.0f * tan_y_ / float(height)) * up_;
}

bool RayDirections::pixel_of(const glm::vec3& q, float& px, float& py) const {
  const glm::vec3 r = q - eye_;
  const float z = glm::dot(r, forward_);
  if (!(z > 0.0f)) return false;
  // at(x, y) = forward + sx side + sy up with sx = -tan_x + (x + 0.5) 2 tan_x / width, sy likewise.
  px = (glm::dot(r, side_) / z + tan_x_) * float(width_) / (2.0f * tan_x_);
  py = (tan_y_ - glm::dot(r, up_) / z) * float(height_) / (2.0f * tan_y_);
  return std::isfinite(px) && std::isfinite(py);
}

Camera framing_camera(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& target, const glm::vec3& direction,
                      int width, int height, float fill) {
  const glm::vec3 towards_eye = glm::normalize(direction);
  const auto fits = [&](float distance) {
    const Camera camera{target + towards_eye * distance, target};
    const RayDirections rays(camera, width, height);
    for (int k = 0; k < 8; ++k) {
      float px = 0, py = 0;
      if (!rays.pixel_of(glm::vec3(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z), px, py)) return false;
      if (std::fabs(px / float(width) - 0.5f) > 0.5f * fill || std::fabs(py / float(height) - 0.5f) > 0.5f * fill) return false;
    }
    return true;
  };
  // The box shrinks on screen as the eye backs away: bisect the distance.
  float near = 0.0f, far = std::max(glm::length(hi - lo), 1e-30f);
  for (int k = 0; k < 64 && !fits(far); ++k) far *= 2.0f;
  for (int k = 0; k < 40; ++k) {
    const float mid = 0.5f * (near + far);
    (fits(mid) ? far : near) = mid;
  }
  return {target + towards_eye * far, target};
}

void VisibilityBuffer::resize(int w, int h) {
  width = w, height = h;
  const std::size_t pixels = std::size_t(w) * std::size_t(h);
  triangle.resize(pixels);
  b1.resize(pixels);
  b2.resize(pixels);
}

struct RayScene::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  const float* vertices = nullptr;  // Embree's own copies (the geometry keeps them)
  const std::uint32_t* indices = nullptr;
  std::vector<std::uint32_t> drawable;  // triangles with finite corners, which Embree can hit
  std::mutex error_mutex;
  std::string error;  // the first error Embree reported

  ~Embree() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  static void record(void* user, RTCError, const char* message) {
    auto* e = static_cast<Embree*>(user);
    const std::lock_guard lock(e->error_mutex);
    if (e->error.empty()) e->error = message ? message : "unknown error";
  }
  void check(const char* what) {
    const std::lock_guard lock(error_mutex);
    if (!error.empty() || rtcGetDeviceError(device) != RTC_ERROR_NONE)
      throw std::runtime_error(std::string("Embree: ") + what + ": " + (error.empty() ? "failed" : error));
  }
};

namespace {

// Embree's packet types and entry points by width, and the pixel block one
// packet covers (coherent rays: a small square of neighbours).
template <int N>
struct Packet;
template <>
struct Packet<16> {
  using RayHit = RTCRayHit16;
  static constexpr int w = 4, h = 4;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect16(valid, s, c, r); }
};
template <>
struct Packet<8> {
  using RayHit = RTCRayHit8;
  static constexpr int w = 4, h = 2;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect8(valid, s, c, r); }
};
template <>
struct Packet<4> {
  using RayHit = RTCRayHit4;
  static constexpr int w = 4, h = 1;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect4(valid, s, c, r); }
};

constexpr int kTile = 16;  // pixels per tile side: a multiple of every packet's block

// The pixel rectangle [x0, x1) x [y0, y1) outside which no ray can hit the
// box [lo, hi]: the bounds of its corners' pixels, one pixel wider for the
// rounding; the whole image if a corner is not in front of the eye.
struct Rectangle {
  int x0, y0, x1, y1;
};
Rectangle screen_bounds(const RayDirections& rays, const glm::vec3& lo, const glm::vec3& hi, int width, int height) {
  float ax = INFINITY, ay = INFINITY, bx = -INFINITY, by = -INFINITY;
  for (int k = 0; k < 8; ++k) {
    const glm::vec3 q(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
    float px = 0, py = 0;
    if (!rays.pixel_of(q, px, py)) return {0, 0, width, height};
    ax = std::min(ax, px), ay = std::min(ay, py), bx = std::max(bx, px), by = std::max(by, py);
  }
  // Pixel x's centre is x + 0.5: it can see the box only if ax <= x + 0.5 <= bx.
  const auto clamp = [](float v, int n) { return int(std::clamp(v, 0.0f, float(n))); };
  return {clamp(std::floor(ax - 1.5f), width), clamp(std::floor(ay - 1.5f), height), clamp(std::ceil(bx + 1.0f), width),
          clamp(std::ceil(by + 1.0f), height)};
}

template <int N>
void trace_packets(RTCScene scene, const Camera& camera, const glm::vec3& lo, const glm::vec3& hi, int width, int height,
                   VisibilityBuffer& out) {
  using P = Packet<N>;
  static_assert(kTile % P::w == 0 && kTile % P::h == 0 && P::w * P::h == N);
  const RayDirections rays(camera, width, height);
  const Rectangle seen = screen_bounds(rays, lo, hi, width, height);
  // Each lane's offset in its block, pixel centres.
  float lane_x[N], lane_y[N];
  for (int k = 0; k < N; ++k) lane_x[k] = float(k % P::w) + 0.5f, lane_y[k] = float(k / P::w) + 0.5f;
  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& range) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    // What Embree does not write (it writes tfar and the hit) is set once.
    alignas(64) typename P::RayHit packet;
    for (int k = 0; k < N; ++k) {
      packet.ray.org_x[k] = camera.eye.x, packet.ray.org_y[k] = camera.eye.y, packet.ray.org_z[k] = camera.eye.z;
      packet.ray.tnear[k] = 0.0f, packet.ray.time[k] = 0.0f;
      packet.ray.mask[k] = ~0u, packet.ray.id[k] = unsigned(k), packet.ray.flags[k] = 0;
    }
    alignas(64) int valid[N];
    for (int tile = range.begin(); tile < range.end(); ++tile) {
      const int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
      const int x1 = std::min(x0 + kTile, width), y1 = std::min(y0 + kTile, height);
      for (int by = y0; by < y1; by += P::h)
        for (int bx = x0; bx < x1; bx += P::w) {
          const bool empty = bx + P::w <= seen.x0 || bx >= seen.x1 || by + P::h <= seen.y0 || by >= seen.y1;
          if (!empty) {
            const glm::vec3 base = rays.corner + float(bx) * rays.right + float(by) * rays.down;
            for (int k = 0; k < N; ++k) {
              packet.ray.dir_x[k] = base.x + lane_x[k] * rays.right.x + lane_y[k] * rays.down.x;
              packet.ray.dir_y[k] = base.y + lane_x[k] * rays.right.y + lane_y[k] * rays.down.y;
              packet.ray.dir_z[k] = base.z + lane_x[k] * rays.right.z + lane_y[k] * rays.down.z;
              packet.ray.tfar[k] = INFINITY;
              packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
              valid[k] = bx + k % P::w < x1 && by + k / P::w < y1 ? -1 : 0;
            }
            P::intersect(valid, scene, &context, &packet);
          }
          for (int k = 0; k < N; ++k) {
            const int x = bx + k % P::w, y = by + k / P::w;
            if (x >= x1 || y >= y1) continue;
            const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
            const bool hit = !empty && packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
            out.triangle[i] = hit ? packet.hit.primID[k] : kNoTriangle;
            out.b1[i] = hit ? packet.hit.u[k] : 0.0f;
            out.b2[i] = hit ? packet.hit.v[k] : 0.0f;
          }
        }
    }
  });
}


double segment_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

// Through the plane when p projects inside the triangle, else the nearest
// edge (which also serves a degenerate triangle).
double triangle_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 n = glm::cross(b - a, c - a);
  const double n2 = glm::dot(n, n);
  if (n2 > 0 && std::isfinite(n2)) {
    const bool inside = glm::dot(glm::cross(b - a, p - a), n) >= 0 && glm::dot(glm::cross(c - b, p - b), n) >= 0 &&
                        glm::dot(glm::cross(a - c, p - c), n) >= 0;
    if (inside) return std::fabs(glm::dot(p - a, n)) / std::sqrt(n2);
  }
  return std::min({segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
}

// Embree's closest-point query: per candidate triangle, the exact distance;
// the query's (float) radius shrinks to just above the nearest so far.
struct NearestQuery {
  const float* vertices;
  const std::uint32_t* indices;
  glm::dvec3 p;
  double best = INFINITY;
};
bool visit_triangle(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<NearestQuery*>(args->userPtr);
  const std::uint32_t* v = q->indices + 3 * std::size_t(args->primID);
  const auto corner = [&](int k) {
    const float* f = q->vertices + 3 * std::size_t(v[k]);
    return glm::dvec3(f[0], f[1], f[2]);
  };
  const double d = triangle_distance(q->p, corner(0), corner(1), corner(2));
  if (!(d < q->best)) return false;
  q->best = d;
  // Never below the double distance (Embree prunes by float bounds).
  const float radius = float(d * (1 + 1e-6)) * (1 + 0x1p-20f);
  if (!(radius < args->query->radius)) return false;
  args->query->radius = radius;
  return true;
}

}  // namespace

RayScene::RayScene(const Mesh& mesh) : embree_(std::make_unique<Embree>()) {
  const auto start = std::chrono::steady_clock::now();
  Embree& e = *embree_;
  e.device = rtcNewDevice(nullptr);
  if (!e.device) throw std::runtime_error("Embree: cannot create a device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(e.device, Embree::record, &e);
  packet_width_ = rtcGetDeviceProperty(e.device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)  ? 16
                  : rtcGetDeviceProperty(e.device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) ? 8
                                                                                              : 4;
  e.scene = rtcNewScene(e.device);
  e.check("creating the scene");
  // Robust: watertight triangle test, no cracks between neighbours
  // (docs/render.md §2). High quality: the scene is static, traced every frame.
  rtcSetSceneFlags(e.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(e.scene, RTC_BUILD_QUALITY_HIGH);

  lo_ = glm::vec3(INFINITY), hi_ = glm::vec3(-INFINITY);
  for (const glm::vec3& p : mesh.positions)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) {
      lo_ = glm::min(lo_, p), hi_ = glm::max(hi_, p);
      for (int k = 0; k < 3; ++k) max_coordinate_ = std::max(max_coordinate_, double(std::fabs(p[k])));
    }
  const std::size_t triangles = mesh.indices.size() / 3;
  RTCGeometry geometry = rtcNewGeometry(e.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  e.check("creating the geometry");
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  // Embree's own buffers (it pads them for its 16-byte loads).
  auto* vertices = static_cast<float*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
  auto* indices = static_cast<std::uint32_t*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t), triangles));
  if (!vertices || !indices) {
    rtcReleaseGeometry(geometry);
    e.check("allocating the mesh buffers");
    throw std::runtime_error("Embree: cannot allocate the mesh buffers");
  }
  std::memcpy(vertices, mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
  std::memcpy(indices, mesh.indices.data(), 3 * triangles * sizeof(std::uint32_t));
  e.vertices = vertices, e.indices = indices;
  for (std::size_t t = 0; t < triangles; ++t) {
    bool finite = true;
    for (int k = 0; k < 3; ++k) {
      const glm::vec3& q = mesh.positions[mesh.indices[3 * t + k]];
      finite = finite && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
    }
    if (finite) e.drawable.push_back(std::uint32_t(t));
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(e.scene, geometry);  // geometry id 0
  rtcReleaseGeometry(geometry);
  rtcCommitScene(e.scene);
  e.check("building the scene");
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

RayScene::~RayScene() = default;

double RayScene::nearest_distance(const glm::vec3& p) const {
  if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) return 0.0;
  NearestQuery q{embree_->vertices, embree_->indices, glm::dvec3(p)};
  // Start from the nearest of a few hundred corners of drawable triangles
  // (an upper bound), so the BVH walk prunes from its first node.
  float start = INFINITY;
  const std::size_t step = std::max<std::size_t>(1, embree_->drawable.size() / 256);
  for (std::size_t k = 0; k < embree_->drawable.size(); k += step) {
    const float* f = embree_->vertices + 3 * std::size_t(embree_->indices[3 * std::size_t(embree_->drawable[k])]);
    start = std::min(start, float(glm::length(glm::dvec3(f[0], f[1], f[2]) - q.p) * (1 + 1e-6)) * (1 + 0x1p-20f));
  }
  alignas(16) RTCPointQuery query{p.x, p.y, p.z, 0.0f, start};
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(embree_->scene, &query, &context, visit_triangle, &q);
  if (!std::isfinite(q.best)) return INFINITY;
  return std::max(0.0, q.best - 1e-12 * (q.best + max_coordinate_ + glm::length(q.p)));
}

void RayScene::trace(const Camera& camera, int width, int height, VisibilityBuffer& out) const {
  out.resize(width, height);
  switch (packet_width_) {
    case 16: trace_packets<16>(embree_->scene, camera, lo_, hi_, width, height, out); break;
    case 8: trace_packets<8>(embree_->scene, camera, lo_, hi_, width, height, out); break;
    default: trace_packets<4>(embree_->scene, camera, lo_, hi_, width, height, out); break;
  }
}

}  // namespace glint::tools
