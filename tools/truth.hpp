// How right a method is on a mesh: `glint detect --truth-samples N` and the
// accuracy figure (one code path, so the chart shows what detect prints).
//
// Each of N rounds gives every triangle its own h, drawn uniformly in the cap
// around the centre of its normals (normalize(Na+Nb+Nc)) whose angular
// radius is 1.5x the triangle's (the angle to its farthest corner): the h a
// triangle's decision actually depends on, inside it and all around its
// edges (docs/method.md §7 measures the same way). The method runs through the
// public per-triangle-h detect(); the exact oracle (tests/support/oracle.hpp:
// exact signs of triple products on the float inputs) says which h are truly
// inside. Triangles the oracle cannot decide (non-finite or zero normals,
// det(Na,Nb,Nc) == 0) are not counted.
//
// Deterministic: h depends only on (seed, round, triangle index, normals),
// through SplitMix64 and double arithmetic, never on the ISA or batch size.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "glint/glint.hpp"

namespace glint::tools {

struct TruthSampling {
  int rounds = 0;          // h per triangle
  std::uint64_t seed = 1;
};

struct TruthTally {
  std::size_t decided = 0;       // (triangle, h) pairs the oracle decides
  std::size_t truly_inside = 0;  // of those, h truly in the spherical triangle
  std::size_t accepted = 0;      // of the decided, the method's 1s
  std::size_t missed = 0;        // truly inside, but the method said 0
  double accepted_per_true() const { return truly_inside ? double(accepted) / double(truly_inside) : 0.0; }
  double miss_rate() const { return truly_inside ? double(missed) / double(truly_inside) : 0.0; }
};

// One tally per method, in the order given. Throws std::invalid_argument for
// rounds < 1.
std::vector<TruthTally> tally_against_truth(std::span<const Method>, const TriangleNormals&, const TruthSampling&);

// The tally as `glint detect --json` prints it under "truth" (and the
// accuracy figure's --data file per method): the counts, both ratios, and
// the sampling that produced them.
nlohmann::json truth_json(const TruthTally&, int samples, std::uint64_t seed);

}  // namespace glint::tools
