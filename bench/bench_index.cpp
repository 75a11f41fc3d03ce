// NormalIndex against the prepared full scan it replaces, on the default
// scene tessellated at three sizes, random h: build time, memory, query time.
//
// Names: index/<method>/build/<triangles>, index/<method>/<isa>/query/<triangles>,
// index/<method>/<isa>/scan/<triangles> (detect(Prepared) with uniform h: the
// scan a renderer would otherwise run). Each query and scan iteration takes
// the next of 4096 random unit h.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>
#include <string>

#include "corpus.hpp"
#include "suite.hpp"
#include "tools/default_scene.hpp"

namespace glint::bench {
namespace {

// The default scene (three bumpy spheres) at subdivision level 5 (61,440
// triangles), 7 (983,040) and twice level 8 (7,864,320; the second copy
// repeats the normals, as instanced geometry would).
struct SceneMesh {
  TriangleNormals tris;
  std::vector<glm::vec3> h;  // random unit directions
};

const SceneMesh& scene(int level) {
  static std::map<int, std::unique_ptr<SceneMesh>> cache;
  auto& s = cache[level];
  if (!s) {
    s = std::make_unique<SceneMesh>();
    const tools::Mesh m = tools::default_scene(level == 9 ? 8 : level);
    const int copies = level == 9 ? 2 : 1;
    s->tris.reserve(m.indices.size() / 3 * copies);
    for (int copy = 0; copy < copies; ++copy)
      for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3)
        s->tris.push_back(m.normals[m.indices[t]], m.normals[m.indices[t + 1]], m.normals[m.indices[t + 2]]);
    std::mt19937_64 rng(17);
    for (int i = 0; i < 4096; ++i) s->h.push_back(glm::vec3(random_unit(rng)));
  }
  return *s;
}

const NormalIndex& index_of(Method m, int level) {
  static std::map<std::pair<Method, int>, NormalIndex> cache;
  auto it = cache.find({m, level});
  if (it == cache.end()) {
    reset_isa();
    it = cache.emplace(std::pair{m, level}, NormalIndex::build(m, scene(level).tris.view())).first;
  }
  return it->second;
}

const Prepared& prepared_of(Method m, int level) {
  static std::map<std::pair<Method, int>, Prepared> cache;
  auto it = cache.find({m, level});
  if (it == cache.end()) {
    reset_isa();
    it = cache.emplace(std::pair{m, level}, prepare(m, scene(level).tris.view())).first;
  }
  return it->second;
}

void build(benchmark::State& state, Method m, int level) {
  const auto& s = scene(level);
  reset_isa();
  std::size_t bytes = 0;
  for (auto _ : state) {
    NormalIndex index = NormalIndex::build(m, s.tris.view());
    bytes = index.memory_bytes();
    benchmark::DoNotOptimize(index);
  }
  const NormalIndex& index = index_of(m, level);
  const Prepared& p = prepared_of(m, level);
  state.counters["triangles"] = double(s.tris.size());
  state.counters["memory_bytes"] = double(bytes);
  state.counters["prepared_bytes"] = double(p.memory_bytes());
  state.counters["memory_ratio"] = double(bytes) / double(p.memory_bytes());
  state.counters["resolution"] = index.resolution();
  state.counters["entries_per_triangle"] = double(index.filed_entries()) / double(s.tris.size());
  state.counters["overflow"] = double(index.overflow_count());
  state.counters["largest_cell"] = double(index.largest_cell());
}

void query(benchmark::State& state, Method m, Isa isa, int level) {
  const auto& s = scene(level);
  const NormalIndex& index = index_of(m, level);
  force_isa(isa);
  std::vector<std::uint32_t> hits;
  hits.reserve(1 << 16);
  std::size_t i = 0, total = 0;
  for (auto _ : state) {
    total += index.query(s.h[i++ & 4095], hits);
    benchmark::DoNotOptimize(hits.data());
  }
  state.counters["hits_per_query"] = double(total) / double(state.iterations());
  state.counters["triangles"] = double(s.tris.size());
}

void scan(benchmark::State& state, Method m, Isa isa, int level) {
  const auto& s = scene(level);
  const Prepared& p = prepared_of(m, level);
  std::vector<std::uint8_t> out(s.tris.size());
  force_isa(isa);
  std::size_t i = 0;
  for (auto _ : state) {
    detect(p, s.h[i++ & 4095], out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["triangles"] = double(s.tris.size());
}

}  // namespace

void register_index() {
  // Level -> the size in the benchmark names.
  const std::pair<int, const char*> sizes[] = {{5, "61440"}, {7, "983040"}, {9, "7864320"}};
  for (Method m : {Method::safe, Method::exact}) {
    const std::string method(to_string(m));
    for (auto [level, n] : sizes) {
      benchmark::RegisterBenchmark(("index/" + method + "/build/" + n).c_str(), build, m, level)
          ->Unit(benchmark::kMillisecond);
      for (Isa isa : supported_isas()) {
        const std::string prefix = "index/" + method + "/" + std::string(to_string(isa)) + "/";
        benchmark::RegisterBenchmark((prefix + "query/" + n).c_str(), query, m, isa, level)
            ->Unit(benchmark::kMicrosecond);
        benchmark::RegisterBenchmark((prefix + "scan/" + n).c_str(), scan, m, isa, level)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
}

}  // namespace glint::bench
