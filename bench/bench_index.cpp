// NormalIndex against the prepared full scan it replaces, on the default
// scene tessellated at three sizes, random h: build time, memory, query time.
//
// Names: index/<method>/build/<triangles> (and build_threads:2/<triangles>:
// IndexOptions::threads = Threads::all on two threads, real time),
// index/<method>/<isa>/query/<triangles>,
// index/<method>/<isa>/scan/<triangles> (detect(Prepared) with uniform h: the
// scan a renderer would otherwise run). Each query and scan iteration takes
// the next of 4096 random unit h.
//
// Real meshes: index/<method>/{build,<isa>/query,<isa>/scan}/mesh:<file name>
// for tests/data/bunny.obj and teapot.obj and every file in the directory
// $GLINT_BENCH_MESHES (bench/report fills it with scans fetched at benchmark
// time; nothing is committed), on the widest ISA only. Their counters add the
// median normal spread (per triangle, the largest angle between two of its
// corner normals, in degrees) and the strategy the index chose.
#include <benchmark/benchmark.h>
#include <oneapi/tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "corpus.hpp"
#include "suite.hpp"
#include "tools/default_scene.hpp"
#include "tools/mesh_io.hpp"

namespace glint::bench {
namespace {

// The default scene (three bumpy spheres) at subdivision level 5 (61,440
// triangles), 7 (983,040) and twice level 8 (7,864,320; the second copy
// repeats the normals, as instanced geometry would).
struct SceneMesh {
  TriangleNormals tris;
  std::vector<glm::vec3> h;  // random unit directions
};

void add_random_h(SceneMesh& s) {
  std::mt19937_64 rng(17);
  for (int i = 0; i < 4096; ++i) s.h.push_back(glm::vec3(random_unit(rng)));
}

void add_triangles(SceneMesh& s, const tools::Mesh& m, int copies) {
  s.tris.reserve(m.indices.size() / 3 * std::size_t(copies));
  for (int copy = 0; copy < copies; ++copy)
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3)
      s.tris.push_back(m.normals[m.indices[t]], m.normals[m.indices[t + 1]], m.normals[m.indices[t + 2]]);
}

// Real meshes are keyed by negative "levels": -1 - their place in meshes().
std::vector<std::string>& meshes() {
  static std::vector<std::string> paths;
  return paths;
}

const SceneMesh& scene(int level) {
  static std::map<int, std::unique_ptr<SceneMesh>> cache;
  auto& s = cache[level];
  if (!s) {
    s = std::make_unique<SceneMesh>();
    if (level < 0)
      add_triangles(*s, tools::load_mesh(meshes()[std::size_t(-1 - level)]).mesh, 1);
    else
      add_triangles(*s, tools::default_scene(level == 9 ? 8 : level), level == 9 ? 2 : 1);
    add_random_h(*s);
  }
  return *s;
}

// Per triangle the largest angle between two corner normals; the median.
double median_spread_degrees(const TriangleNormals& t) {
  const auto v = t.view();
  std::vector<double> spread(v.count);
  const auto angle = [](glm::dvec3 a, glm::dvec3 b) {
    const double la = glm::length(a), lb = glm::length(b);
    if (!(la > 0) || !(lb > 0)) return 180.0;
    return std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0)) * 180.0 / M_PI;
  };
  for (std::size_t i = 0; i < v.count; ++i) {
    const glm::dvec3 a(v.ax[i], v.ay[i], v.az[i]), b(v.bx[i], v.by[i], v.bz[i]), c(v.cx[i], v.cy[i], v.cz[i]);
    spread[i] = std::max({angle(a, b), angle(b, c), angle(c, a)});
  }
  if (spread.empty()) return 0;
  std::nth_element(spread.begin(), spread.begin() + std::ptrdiff_t(spread.size() / 2), spread.end());
  return spread[spread.size() / 2];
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
  state.counters["levels"] = double(index.levels());
  state.counters["scan_strategy"] = index.strategy() == IndexStrategy::scan ? 1.0 : 0.0;
  state.counters["scan_blocks"] = double(index.scan_blocks());
  if (level < 0) state.counters["median_spread_degrees"] = median_spread_degrees(s.tris);
}

// The build on one ISA (the "and say what it is on AVX2"): the
// filing caps, the prepare kernels and the scan blocks all run that ISA's
// kernels. Only the time; build above reports the index's shape.
void build_on(benchmark::State& state, Method m, Isa isa, int level) {
  const auto& s = scene(level);
  (void)prepared_of(m, level);  // cached before timing, on the default ISA
  force_isa(isa);
  for (auto _ : state) {
    NormalIndex index = NormalIndex::build(m, s.tris.view());
    benchmark::DoNotOptimize(index);
  }
  reset_isa();
  state.counters["triangles"] = double(s.tris.size());
}

// The same build with IndexOptions::threads = Threads::all on at most
// `threads` oneTBB threads (the calling one included), against build above.
void build_threaded(benchmark::State& state, Method m, int level, int threads) {
  const auto& s = scene(level);
  reset_isa();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  IndexOptions options;
  options.threads = Threads::all;
  for (auto _ : state) {
    NormalIndex index = NormalIndex::build(m, s.tris.view(), options);
    benchmark::DoNotOptimize(index);
  }
  state.counters["triangles"] = double(s.tris.size());
  state.counters["threads"] = threads;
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
      benchmark::RegisterBenchmark(("index/" + method + "/build_threads:2/" + n).c_str(), build_threaded, m, level, 2)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
      // The build on AVX2 too, where the widest ISA is another (AVX-512).
      const auto isas = supported_isas();
      if (level >= 7 && isas.front() != Isa::avx2 && std::find(isas.begin(), isas.end(), Isa::avx2) != isas.end())
        benchmark::RegisterBenchmark(("index/" + method + "/avx2/build/" + n).c_str(), build_on, m, Isa::avx2, level)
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
  // Real meshes, on the widest ISA.
  std::vector<std::string>& paths = meshes();
  paths = {GLINT_SOURCE_DIR "/tests/data/bunny.obj", GLINT_SOURCE_DIR "/tests/data/teapot.obj"};
  if (const char* dir = std::getenv("GLINT_BENCH_MESHES"); dir && *dir && std::filesystem::is_directory(dir)) {
    std::vector<std::string> found;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.is_regular_file()) found.push_back(e.path().string());
    std::sort(found.begin(), found.end());
    paths.insert(paths.end(), found.begin(), found.end());
  }
  const Isa widest = supported_isas().front();  // best first
  for (Method m : {Method::safe, Method::exact})
    for (std::size_t i = 0; i < paths.size(); ++i) {
      const int key = -1 - int(i);
      const std::string name = "mesh:" + std::filesystem::path(paths[i]).filename().string();
      const std::string method(to_string(m));
      const std::string prefix = "index/" + method + "/" + std::string(to_string(widest)) + "/";
      benchmark::RegisterBenchmark(("index/" + method + "/build/" + name).c_str(), build, m, key)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark((prefix + "query/" + name).c_str(), query, m, widest, key)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark((prefix + "scan/" + name).c_str(), scan, m, widest, key)
          ->Unit(benchmark::kMicrosecond);
    }
}

}  // namespace glint::bench
