// The benchmark suite's parts (bench/main.cpp registers them all).
#pragma once

#include <cstddef>
#include <vector>

#include "corpus.hpp"

namespace glint::bench {

// Inputs are built once per size, outside every timed loop.
const Corpus& corpus(std::size_t n, bool mesh_like);

void register_glint(const std::vector<std::size_t>& sizes);      // bench_detect.cpp
void register_baselines(const std::vector<std::size_t>& sizes);  // bench_baselines.cpp
void register_index();                                           // bench_index.cpp
void register_mesh();                                            // bench_mesh.cpp

}  // namespace glint::bench
