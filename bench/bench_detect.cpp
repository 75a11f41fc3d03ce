// detect() and prepare() throughput per method x ISA x entry point x size,
// with the memory-bandwidth roofline of the same bytes, all in one run.
//
// Names: detect/<method>/<isa>/<entry>/<triangles>, entry one of
// fused_uniform, fused_per_triangle, prepare, prepared_uniform,
// prepared_per_triangle; roofline/read/<bytes per triangle>/<triangles>.
// bytes_per_second counts the input a kernel actually reads.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <set>
#include <string>

#include "corpus.hpp"
#include "suite.hpp"

namespace glint::bench {

const Corpus& corpus(std::size_t n, bool mesh_like) {
  static std::map<std::pair<std::size_t, bool>, std::unique_ptr<Corpus>> cache;
  auto& c = cache[{n, mesh_like}];
  if (!c) c = std::make_unique<Corpus>(make_corpus(n, mesh_like));
  return *c;
}

namespace {

const glint::Prepared& prepared(Method m, std::size_t n) {
  static std::map<std::pair<Method, std::size_t>, glint::Prepared> cache;
  auto it = cache.find({m, n});
  if (it == cache.end()) {
    glint::reset_isa();
    it = cache.emplace(std::pair{m, n}, glint::prepare(m, corpus(n, true).tris.view())).first;
  }
  return it->second;
}

enum class Entry { fused_uniform, fused_per_triangle, prepare, prepared_uniform, prepared_per_triangle, random_per_triangle };
constexpr const char* kEntryNames[] = {"fused_uniform", "fused_per_triangle", "prepare", "prepared_uniform",
                                       "prepared_per_triangle", "random_per_triangle"};

void run(benchmark::State& state, Method m, Isa isa, Entry entry, std::size_t n) {
  const auto& c = corpus(n, entry != Entry::random_per_triangle);
  const glint::Prepared* p =
      entry == Entry::prepared_uniform || entry == Entry::prepared_per_triangle ? &prepared(m, n) : nullptr;
  std::vector<std::uint8_t> out(n);
  glint::force_isa(isa);
  std::size_t bytes_per_triangle = 0;
  for (auto _ : state) {
    switch (entry) {
      case Entry::fused_uniform: glint::detect(m, c.tris.view(), c.h, out); break;
      case Entry::fused_per_triangle:
      case Entry::random_per_triangle: glint::detect(m, c.tris.view(), c.h_view(), out); break;
      case Entry::prepare: {
        glint::Prepared q = glint::prepare(m, c.tris.view());
        benchmark::DoNotOptimize(q);
        break;
      }
      case Entry::prepared_uniform: glint::detect(*p, c.h, out); break;
      case Entry::prepared_per_triangle: glint::detect(*p, c.h_view(), out); break;
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  glint::reset_isa();
  switch (entry) {
    case Entry::fused_uniform: case Entry::prepare: bytes_per_triangle = 36; break;
    case Entry::fused_per_triangle: case Entry::random_per_triangle: bytes_per_triangle = 48; break;
    case Entry::prepared_uniform: bytes_per_triangle = p->bytes_per_triangle(); break;
    case Entry::prepared_per_triangle: bytes_per_triangle = p->bytes_per_triangle() + 12; break;
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * n));
  state.SetBytesProcessed(std::int64_t(state.iterations() * n * bytes_per_triangle));
  state.counters["bytes_per_triangle"] = double(bytes_per_triangle);
  if (entry != Entry::prepare) {
    std::size_t flagged = 0;
    for (auto b : out) flagged += b;
    state.counters["flagged_share"] = double(flagged) / double(n);
  }
}

void place_run(benchmark::State& state, Isa isa, bool uniform, std::size_t n) {
  const auto& c = corpus(n, true);
  std::vector<glint::Placement> out(n);
  glint::force_isa(isa);
  for (auto _ : state) {
    if (uniform)
      glint::place(c.tris.view(), c.h, glint::Spot{128.0f}, out);
    else
      glint::place(c.tris.view(), c.h_view(), glint::Spot{128.0f}, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  glint::reset_isa();
  state.SetItemsProcessed(std::int64_t(state.iterations() * n));
  state.SetBytesProcessed(std::int64_t(state.iterations() * n * (uniform ? 36 : 48)));
}

}  // namespace

void register_glint(const std::vector<std::size_t>& sizes) {
  for (Method m : glint::all_methods)
    for (Isa isa : glint::supported_isas())
      for (int e = 0; e < 6; ++e)
        for (std::size_t n : sizes) {
          const std::string name = "detect/" + std::string(glint::to_string(m)) + "/" +
                                   std::string(glint::to_string(isa)) + "/" + kEntryNames[e] + "/" +
                                   std::to_string(n);
          auto* b = benchmark::RegisterBenchmark(name.c_str(), run, m, isa, Entry(e), n)->Unit(benchmark::kMicrosecond);
          // The prepared frames at 1M and 8M carry the roofline targets: several passes each.
          if (Entry(e) == Entry::prepared_uniform && n >= (1u << 20)) b->MinTime(0.2);
        }
  for (Isa isa : glint::supported_isas())
    for (bool uniform : {true, false})
      for (std::size_t n : sizes)
        benchmark::RegisterBenchmark(("place/" + std::string(glint::to_string(isa)) + (uniform ? "/uniform/" : "/per_triangle/") +
                                      std::to_string(n)).c_str(),
                                     place_run, isa, uniform, n)
            ->Unit(benchmark::kMicrosecond);
}

}  // namespace glint::bench
