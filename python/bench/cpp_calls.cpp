// glint_py_bench_cpp: the C++ calls that python/bench/call_overhead.py times
// through the module, on the same triangles (read from the files it writes),
// so that the difference is the binding's cost. Google Benchmark; names
// cpp/<entry>/<triangles>.
//
//   glint_py_bench_cpp DIR [--benchmark_... flags]
// DIR: normals.f32 (n x 3 x 3, triangle, corner, xyz), h.f32 (n x 3).
#include <benchmark/benchmark.h>

#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "glint/glint.hpp"

namespace {

std::vector<float> floats(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<float> v(bytes.size() / sizeof(float));
  if (!v.empty()) std::memcpy(v.data(), bytes.data(), v.size() * sizeof(float));
  return v;
}

struct Case {
  glint::TriangleNormals tris;
  std::vector<float> hx, hy, hz;
  glm::vec3 h{0.3f, 0.5f, 0.8f};  // the script's uniform h (it normalizes nothing either)
  glint::Prepared prepared;
  glint::NormalIndex index;
  glint::VectorsView h_view() const { return {hx.data(), hy.data(), hz.data(), hx.size()}; }
};

template <class Call>
void timed(benchmark::State& state, const Call& call) {
  for (auto _ : state) {
    call();
    benchmark::ClobberMemory();
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: glint_py_bench_cpp DIR [benchmark flags]\n";
    return 2;
  }
  const std::string dir = argv[1];
  static Case c;
  const std::vector<float> n9 = floats(dir + "/normals.f32"), h3 = floats(dir + "/h.f32");
  for (std::size_t t = 0; t < n9.size() / 9; ++t) {
    const float* f = &n9[9 * t];
    c.tris.push_back({f[0], f[1], f[2]}, {f[3], f[4], f[5]}, {f[6], f[7], f[8]});
  }
  for (std::size_t i = 0; i < h3.size() / 3; ++i)
    c.hx.push_back(h3[3 * i]), c.hy.push_back(h3[3 * i + 1]), c.hz.push_back(h3[3 * i + 2]);
  const std::size_t n = c.tris.size();
  if (n == 0 || c.hx.size() != n) {
    std::cerr << "glint_py_bench_cpp: " << dir << ": no triangles, or not one h per triangle\n";
    return 2;
  }
  c.prepared = glint::prepare(glint::Method::safe, c.tris.view());
  c.index = glint::NormalIndex::build(glint::Method::safe, c.tris.view());
  static std::vector<std::uint8_t> out(n);
  static std::vector<glint::Placement> codes(n);
  static std::vector<std::uint32_t> hits;
  const std::string size = "/" + std::to_string(n);
  benchmark::RegisterBenchmark(("cpp/detect_safe_uniform" + size).c_str(), [](benchmark::State& s) {
    timed(s, [] { glint::detect(glint::Method::safe, c.tris.view(), c.h, out); });
  });
  benchmark::RegisterBenchmark(("cpp/detect_exact_per_triangle" + size).c_str(), [](benchmark::State& s) {
    timed(s, [] { glint::detect(glint::Method::exact, c.tris.view(), c.h_view(), out); });
  });
  benchmark::RegisterBenchmark(("cpp/prepared_safe_uniform" + size).c_str(), [](benchmark::State& s) {
    timed(s, [] { glint::detect(c.prepared, c.h, out); });
  });
  benchmark::RegisterBenchmark(("cpp/place_uniform" + size).c_str(), [](benchmark::State& s) {
    timed(s, [] { glint::place(c.tris.view(), c.h, glint::Spot{64.0f}, codes); });
  });
  benchmark::RegisterBenchmark(("cpp/index_query_safe" + size).c_str(), [](benchmark::State& s) {
    timed(s, [] { c.index.query(c.h, hits); });
  });
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
