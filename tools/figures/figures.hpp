// The figures of docs/method.md, each built from glint's own computations:
// the scalar reference's construction (kernels/reference) for what the
// methods draw in the projection plane, the public detect() and place() for
// every verdict shown, and the exact oracle for the truth. The library itself
// has no drawing code; these functions only lay out what it computed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "tools/drawing.hpp"
#include "tools/truth.hpp"

namespace glint::tools::figures {

// A triangle's three vertex normals and a halfway vector.
struct Configuration {
  glm::vec3 a, b, c, h;
};

// The projection (the paper's Fig. 2): the unit circle, the projected arcs,
// chords, bisector points, the paper's lines a, b, c with their k and b,
// safe's lines and nine points, H' and every method's verdict.
// Throws std::invalid_argument for a triangle glint treats as degenerate or
// hostile (nothing to draw in projection).
Configuration projection_example();
draw::Drawing projection_figure(const Configuration&);

// The miss: a triangle whose paper line cuts into the projected region, the
// cut-off sliver shaded, and an h in it that paper rejects, safe accepts and
// the oracle puts inside. find_miss() searches seeded random triangles for the
// one with the most such h and returns its deepest one (deterministic).
// miss_figure() throws std::invalid_argument for a configuration that is not
// such a miss.
Configuration find_miss(std::uint64_t seed);
draw::Drawing miss_figure(const Configuration&);

// The five placement classes, one panel each, every class as place() returns
// it for that panel's triangle, h and spot. Throws std::logic_error if a
// panel's configuration no longer gives its class.
draw::Drawing placements_figure();

// Accepted / truly inside and miss rate per method on each mesh, as
// tally_against_truth() (the code behind `glint detect --truth-samples`)
// counted them; per_method follows glint::all_methods.
struct MeshAccuracy {
  std::string name;
  std::size_t triangles;
  std::vector<TruthTally> per_method;
};
draw::Drawing accuracy_figure(const std::vector<MeshAccuracy>&, const TruthSampling&);

}  // namespace glint::tools::figures
