// Baselines measured in the same binary and run as glint's kernels:
// - roofline/read/<bytes per triangle>/<n>: a streaming read of as many bytes
//   as a kernel reads, and roofline/copy/...: a read plus a write of them;
// - naive/paper/<n>: the paper's method written the obvious way (naive.cpp);
// - threads/safe/<isa>/prepared_uniform/<n>: the batch split over threads.
#include <benchmark/benchmark.h>

#include <cstring>
#include <map>
#include <mutex>
#include <tuple>
#include <string>
#include <vector>

#include "naive.hpp"
#include "suite.hpp"

namespace glint::bench {
namespace {

std::vector<float>& buffer(std::size_t floats, int which) {
  static std::map<std::pair<std::size_t, int>, std::vector<float>> buffers;
  auto& b = buffers[{floats, which}];
  if (b.size() != floats) b.assign(floats, 1.0f);
  return b;
}

void roofline_read(benchmark::State& state, std::size_t bytes_per_triangle, std::size_t n) {
  const std::size_t floats = n * bytes_per_triangle / sizeof(float);
  const float* a = buffer(floats, 0).data();
  for (auto _ : state) {
    float s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, s6 = 0, s7 = 0;
    std::size_t i = 0;
    for (; i + 8 <= floats; i += 8) {
      s0 += a[i], s1 += a[i + 1], s2 += a[i + 2], s3 += a[i + 3];
      s4 += a[i + 4], s5 += a[i + 5], s6 += a[i + 6], s7 += a[i + 7];
    }
    for (; i < floats; ++i) s0 += a[i];
    float sum = ((s0 + s1) + (s2 + s3)) + ((s4 + s5) + (s6 + s7));
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * n));
  state.SetBytesProcessed(std::int64_t(state.iterations() * floats * sizeof(float)));
}

void roofline_copy(benchmark::State& state, std::size_t bytes_per_triangle, std::size_t n) {
  const std::size_t floats = n * bytes_per_triangle / sizeof(float);
  const float* a = buffer(floats, 0).data();
  float* b = buffer(floats, 1).data();
  for (auto _ : state) {
    std::memcpy(b, a, floats * sizeof(float));
    benchmark::DoNotOptimize(b);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * n));
  state.SetBytesProcessed(std::int64_t(state.iterations() * floats * sizeof(float)));
}

void naive(benchmark::State& state, std::size_t n) {
  const Corpus& c = corpus(n, true);
  const auto v = c.tris.view();
  std::vector<NaiveTriangle> aos(n);
  for (std::size_t i = 0; i < n; ++i)
    aos[i] = {{v.ax[i], v.ay[i], v.az[i]}, {v.bx[i], v.by[i], v.bz[i]}, {v.cx[i], v.cy[i], v.cz[i]}};
  std::vector<std::uint8_t> out(n);
  for (auto _ : state) {
    naive_detect(aos, c.h, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * n));
  state.SetBytesProcessed(std::int64_t(state.iterations() * n * 36));
}

// Each thread runs prepared safe frames on its own contiguous slice of the
// batch (prepared once per slice, outside the timed loop).
void threads(benchmark::State& state, Isa isa, std::size_t n) {
  static std::mutex m;
  static std::map<std::tuple<std::size_t, int, int>, Prepared> parts;
  const int count = state.threads(), index = state.thread_index();
  const std::size_t first = n * std::size_t(index) / std::size_t(count);
  const std::size_t last = n * std::size_t(index + 1) / std::size_t(count);
  const Prepared* part;
  {
    std::lock_guard lock(m);
    Prepared& p = parts[{n, count, index}];
    if (p.size() != last - first) {
      const auto v = corpus(n, true).tris.view();
      const TriangleNormalsView slice{v.ax + first, v.ay + first, v.az + first, v.bx + first, v.by + first,
                                      v.bz + first, v.cx + first, v.cy + first, v.cz + first, last - first};
      p = prepare(Method::safe, slice);
    }
    part = &p;
  }
  force_isa(isa);  // process-wide and idempotent: every thread may set it
  std::vector<std::uint8_t> out(last - first);
  const glm::vec3 h = corpus(n, true).h;
  for (auto _ : state) {
    detect(*part, h, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * (last - first)));
  state.SetBytesProcessed(std::int64_t(state.iterations() * (last - first) * part->bytes_per_triangle()));
}

}  // namespace

void register_baselines(const std::vector<std::size_t>& sizes) {
  for (std::size_t n : sizes) {
    for (std::size_t bpt : {16, 26, 36, 48, 60}) {
      // The roofline the targets divide by: long enough to be more than one
      // pass over memory (one pass also pays the buffer's first touch).
      auto* read = benchmark::RegisterBenchmark(("roofline/read/" + std::to_string(bpt) + "/" + std::to_string(n)).c_str(),
                                                roofline_read, bpt, n)->Unit(benchmark::kMicrosecond);
      if (n >= (1u << 20)) read->MinTime(0.25);
      benchmark::RegisterBenchmark(("roofline/copy/" + std::to_string(bpt) + "/" + std::to_string(n)).c_str(),
                                   roofline_copy, bpt, n)->Unit(benchmark::kMicrosecond);
    }
    benchmark::RegisterBenchmark(("naive/paper/" + std::to_string(n)).c_str(), naive, n)->Unit(benchmark::kMicrosecond);
    for (Isa isa : supported_isas())
      benchmark::RegisterBenchmark(("threads/safe/" + std::string(to_string(isa)) + "/prepared_uniform/" +
                                    std::to_string(n)).c_str(), threads, isa, n)
          ->Unit(benchmark::kMicrosecond)->UseRealTime()->ThreadRange(1, 2);
  }
}

}  // namespace glint::bench
