// The scalar path: the reference itself.
#include "dispatch/kernels.hpp"
#include "kernels/reference/mesh.hpp"
#include "kernels/reference/reference.hpp"

namespace glint::dispatch {
namespace {

void detect_uniform(Method m, const TriangleNormalsView& v, const float unit_h[3], std::uint8_t* out) {
  reference::detect(m, v, reference::Unit{glm::vec3(unit_h[0], unit_h[1], unit_h[2]), true}, out);
}
void place_uniform(const TriangleNormalsView& v, const float unit_h[3], const placement::SpotLimits& s,
                   std::uint8_t* out) {
  reference::place(v, reference::Unit{glm::vec3(unit_h[0], unit_h[1], unit_h[2]), true}, s,
                   reinterpret_cast<Placement*>(out));
}
void place_varying(const TriangleNormalsView& v, const VectorsView& h, const placement::SpotLimits& s,
                   std::uint8_t* out) {
  reference::place(v, h, s, reinterpret_cast<Placement*>(out));
}
void detect_varying(Method m, const TriangleNormalsView& v, const VectorsView& h, std::uint8_t* out) {
  reference::detect(m, v, h, out);
}

}  // namespace

const Kernels& scalar_kernels() {
  namespace r = reference;
  static constexpr Kernels table{Isa::scalar,           &detect_uniform,       &detect_varying,
                                 &r::prepare_projected, &r::prepare_exact,     &r::prepare_cone,
                                 &r::projected_uniform, &r::projected_varying, &r::exact_uniform,
                                 &r::exact_varying,     &r::cone_uniform,      &r::cone_varying,
                                 &r::projected_uniform_bits, &r::exact_uniform_bits, &r::cone_uniform_bits,
                                 &place_uniform,        &place_varying,
                                 &r::mesh_cluster_masks, &r::mesh_place,       &r::mesh_masks,
                                 &r::nonzero_indices,
                                 &r::chord_tests,
                                 nullptr};  // file_caps: src/index_filing.cpp's own scalar code
  return table;
}

}  // namespace glint::dispatch
