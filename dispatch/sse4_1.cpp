// The sse4_1 path: glint's SIMD kernels instantiated for xsimd::sse4_1, compiled
// with this ISA's flags (cmake/GlintKernels.cmake) inside its own namespace.
#define GLINT_ISA_NAMESPACE isa_sse4_1
#include "kernels/simd/chords.hpp"
#include "kernels/simd/filing.hpp"
#include "kernels/simd/indices.hpp"
#include "kernels/simd/mesh.hpp"
#include "kernels/simd/placement.hpp"
#include "kernels/simd/prepared.hpp"
#include "dispatch/kernels.hpp"

namespace glint::dispatch {

const Kernels& sse4_1_kernels() {
  using K = isa_sse4_1::Kernel<xsimd::sse4_1>;
  using P = isa_sse4_1::PreparedKernel<xsimd::sse4_1>;
  using S = isa_sse4_1::PlacementKernel<xsimd::sse4_1>;
  using G = isa_sse4_1::MeshKernel<xsimd::sse4_1>;
  static constexpr Kernels table{Isa::sse4_1,           &K::detect_uniform,    &K::detect_varying,
                                 &P::prepare_projected, &P::prepare_exact,     &P::prepare_cone,
                                 &P::projected_uniform, &P::projected_varying, &P::exact_uniform,
                                 &P::exact_varying,     &P::cone_uniform,      &P::cone_varying,
                                 &P::projected_uniform_bits, &P::exact_uniform_bits, &P::cone_uniform_bits,
                                 &S::place_uniform,     &S::place_varying,
                                 &G::cluster_masks,     &G::place,             &G::masks,
                                 &isa_sse4_1::IndexKernel::nonzero_indices,
                                 &isa_sse4_1::ChordKernel<xsimd::sse4_1>::chord_tests,
                                 &isa_sse4_1::FilingKernel<xsimd::sse4_1>::file_caps};
  return table;
}

}  // namespace glint::dispatch
