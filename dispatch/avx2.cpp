// The avx2 path: glint's SIMD kernels instantiated for xsimd::avx2, compiled
// with this ISA's flags (cmake/GlintKernels.cmake) inside its own namespace.
#define GLINT_ISA_NAMESPACE isa_avx2
#include "kernels/simd/chords.hpp"
#include "kernels/simd/filing.hpp"
#include "kernels/simd/indices.hpp"
#include "kernels/simd/mesh.hpp"
#include "kernels/simd/placement.hpp"
#include "kernels/simd/prepared.hpp"
#include "dispatch/kernels.hpp"

namespace glint::dispatch {

const Kernels& avx2_kernels() {
  using K = isa_avx2::Kernel<xsimd::avx2>;
  using P = isa_avx2::PreparedKernel<xsimd::avx2>;
  using S = isa_avx2::PlacementKernel<xsimd::avx2>;
  using G = isa_avx2::MeshKernel<xsimd::avx2>;
  static constexpr Kernels table{Isa::avx2,           &K::detect_uniform,    &K::detect_varying,
                                 &P::prepare_projected, &P::prepare_exact,     &P::prepare_cone,
                                 &P::projected_uniform, &P::projected_varying, &P::exact_uniform,
                                 &P::exact_varying,     &P::cone_uniform,      &P::cone_varying,
                                 &P::projected_uniform_bits, &P::exact_uniform_bits, &P::cone_uniform_bits,
                                 &S::place_uniform,     &S::place_varying,
                                 &G::cluster_masks,     &G::place,             &G::masks,
                                 &isa_avx2::IndexKernel::nonzero_indices,
                                 &isa_avx2::ChordKernel<xsimd::avx2>::chord_tests,
                                 &isa_avx2::FilingKernel<xsimd::avx2>::file_caps};
  return table;
}

}  // namespace glint::dispatch
