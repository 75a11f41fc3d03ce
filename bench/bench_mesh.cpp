// glint::Mesh against the flat pipeline it replaced (bench/flat_culling.hpp),
// on the default scene (245,760 triangles) and its tessellations to 983,040
// and 7,864,320 (twice level 8, the second copy moved aside), a point light
// and a local eye as the render tool places them.
//
// Names: mesh/flat/<isa>/<triangles> (the baseline), mesh/place/<isa>/<n>,
// mesh/masks/<lights>/<isa>/<n>, mesh/threads/<1|2>/{place,masks8,build}/<n>
// (the widest ISA, wall-clock time), mesh/build/<n> (the calling thread).
// Counters: triangle_lights (per second: work rate), pairs_decided (share of
// (cluster, light) pairs the cones decide), kept (share of (triangle, light)
// bits set), bytes_per_triangle.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>
#include <string>

#include <glm/geometric.hpp>
#include <oneapi/tbb/global_control.h>

#include "corpus.hpp"
#include "flat_culling.hpp"
#include "suite.hpp"
#include "tools/default_scene.hpp"
#include "tools/scene_defaults.hpp"

namespace glint::bench {
namespace {

struct MeshScene {
  tools::Mesh mesh;
  TriangleNormals tris;
  Mesh clustered;
  Eye eye;
  std::vector<Light> lights;  // 64: light 0 where the tool puts its one light
};

const MeshScene& mesh_scene(int level) {
  static std::map<int, std::unique_ptr<MeshScene>> cache;
  auto& s = cache[level];
  if (!s) {
    s = std::make_unique<MeshScene>();
    s->mesh = tools::default_scene(level == 9 ? 8 : level);
    if (level == 9) {
      tools::Mesh copy = s->mesh;
      for (auto& p : copy.positions) p.x += 7.0f;
      tools::append(s->mesh, copy);
    }
    s->tris = TriangleNormals::gather(s->mesh.normals, s->mesh.indices);
    reset_isa();
    s->clustered = Mesh::build(s->mesh.positions, s->mesh.normals, s->mesh.indices);
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const auto& p : s->mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const glm::vec3 centre = (lo + hi) * 0.5f;
    const float radius = glm::length(hi - lo) * 0.5f;
    s->eye = Eye::at(centre + tools::default_view_offset() * radius);
    s->lights.push_back(Light::point(centre + tools::default_light_offset() * radius));
    std::mt19937_64 rng(64);
    while (s->lights.size() < 64) {
      const double distance = 1.5 + 4.5 * std::uniform_real_distribution<double>(0, 1)(rng);
      s->lights.push_back(Light::point(centre + glm::vec3(random_unit(rng) * distance) * radius));
    }
  }
  return *s;
}

const char* size_name(int level) { return level == 6 ? "245760" : level == 7 ? "983040" : "7864320"; }

void flat(benchmark::State& state, Isa isa, int level) {
  const MeshScene& s = mesh_scene(level);
  force_isa(isa);
  FlatCulling work;
  flat_classify(s.mesh, s.tris, s.lights[0].xyz, s.eye.xyz, Spot{64.0f}, work);
  for (auto _ : state) {
    flat_classify(s.mesh, s.tris, s.lights[0].xyz, s.eye.xyz, Spot{64.0f}, work);
    benchmark::DoNotOptimize(work.classes.data());
  }
  state.counters["triangles"] = double(s.tris.size());
}

void place(benchmark::State& state, Isa isa, int level, Threads threads) {
  const MeshScene& s = mesh_scene(level);
  force_isa(isa);
  std::vector<Placement> out(s.tris.size());
  std::size_t kept = 0;
  s.clustered.place(s.lights[0], s.eye, Spot{64.0f}, out, threads);
  for (Placement p : out) kept += p != Placement::outside;
  for (auto _ : state) {
    s.clustered.place(s.lights[0], s.eye, Spot{64.0f}, out, threads);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["triangles"] = double(s.tris.size());
  state.counters["kept"] = double(kept) / double(s.tris.size());
}

void masks(benchmark::State& state, Isa isa, int level, std::size_t lights, Threads threads) {
  const MeshScene& s = mesh_scene(level);
  force_isa(isa);
  const std::span<const Light> used(s.lights.data(), lights);
  std::vector<std::uint64_t> out(s.tris.size()), clusters(s.clustered.cluster_count());
  s.clustered.cluster_masks(used, s.eye, Spot{64.0f}, clusters);
  s.clustered.specular_masks(used, s.eye, Spot{64.0f}, out, threads);
  std::size_t pairs_open = 0, bits = 0;
  for (std::uint64_t m : clusters) pairs_open += std::size_t(std::popcount(m));
  for (std::uint64_t m : out) bits += std::size_t(std::popcount(m));
  for (auto _ : state) {
    s.clustered.specular_masks(used, s.eye, Spot{64.0f}, out, threads);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["triangles"] = double(s.tris.size());
  state.counters["triangle_lights"] = benchmark::Counter(double(s.tris.size() * lights) * double(state.iterations()),
                                                         benchmark::Counter::kIsRate);
  state.counters["pairs_decided"] = 1.0 - double(pairs_open) / double(clusters.size() * lights);
  state.counters["kept"] = double(bits) / double(s.tris.size() * lights);
}

void build(benchmark::State& state, int level, Threads threads) {
  const MeshScene& s = mesh_scene(level);
  reset_isa();
  for (auto _ : state) {
    Mesh m = Mesh::build(s.mesh.positions, s.mesh.normals, s.mesh.indices, threads);
    benchmark::DoNotOptimize(m);
  }
  state.counters["triangles"] = double(s.tris.size());
  state.counters["clusters"] = double(s.clustered.cluster_count());
  state.counters["bytes_per_triangle"] = double(s.clustered.memory_bytes()) / double(s.tris.size());
  state.counters["ns_per_triangle"] =
      benchmark::Counter(double(s.tris.size()) * double(state.iterations()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Threads::all on exactly `threads` worker threads (oneTBB's global cap).
template <class F>
void with_threads(benchmark::State& state, int threads, F&& f) {
  tbb::global_control cap(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  f(state);
}

}  // namespace

void register_mesh() {
  for (int level : {6, 7, 9}) {
    const std::string n = size_name(level);
    benchmark::RegisterBenchmark(("mesh/build/" + n).c_str(), build, level, Threads::calling)
        ->Unit(benchmark::kMillisecond);
    for (Isa isa : supported_isas()) {
      if (isa == Isa::scalar && level != 6) continue;
      const std::string i(to_string(isa));
      benchmark::RegisterBenchmark(("mesh/flat/" + i + "/" + n).c_str(), flat, isa, level)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("mesh/place/" + i + "/" + n).c_str(), place, isa, level, Threads::calling)
          ->Unit(benchmark::kMillisecond);
      for (std::size_t lights : {1, 8, 32, 64})
        benchmark::RegisterBenchmark(("mesh/masks/" + std::to_string(lights) + "/" + i + "/" + n).c_str(), masks, isa,
                                     level, lights, Threads::calling)
            ->Unit(benchmark::kMillisecond);
    }
    const Isa widest = supported_isas().front();
    for (int threads : {1, 2}) {
      const std::string prefix = "mesh/threads/" + std::to_string(threads) + "/";
      benchmark::RegisterBenchmark((prefix + "place/" + n).c_str(),
                                   [=](benchmark::State& st) {
                                     with_threads(st, threads, [&](auto& s) { place(s, widest, level, Threads::all); });
                                   })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
      benchmark::RegisterBenchmark((prefix + "masks8/" + n).c_str(),
                                   [=](benchmark::State& st) {
                                     with_threads(st, threads, [&](auto& s) { masks(s, widest, level, 8, Threads::all); });
                                   })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
      benchmark::RegisterBenchmark((prefix + "build/" + n).c_str(),
                                   [=](benchmark::State& st) {
                                     with_threads(st, threads, [&](auto& s) { build(s, level, Threads::all); });
                                   })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
}

}  // namespace glint::bench
