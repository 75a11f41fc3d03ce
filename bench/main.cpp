#include <benchmark/benchmark.h>

#include "suite.hpp"

int main(int argc, char** argv) {
  const std::vector<std::size_t> sizes = {1 << 10, 1 << 16, 1 << 20, 1 << 23};
  glint::bench::register_baselines(sizes);
  glint::bench::register_glint(sizes);
  glint::bench::register_index();
  glint::bench::register_mesh();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
