// The avx512 path: glint's SIMD kernels instantiated for xsimd::avx512bw, compiled
// with this ISA's flags (cmake/GlintKernels.cmake) inside its own namespace.
#define GLINT_ISA_NAMESPACE isa_avx512
#include "kernels/simd/chords.hpp"
#include "kernels/simd/filing.hpp"
#include "kernels/simd/indices.hpp"
#include "kernels/simd/mesh.hpp"
#include "kernels/simd/placement.hpp"
#include "kernels/simd/prepared.hpp"
#include "dispatch/kernels.hpp"

namespace glint::dispatch {

const Kernels& avx512_kernels() {
  using K = isa_avx512::Kernel<xsimd::avx512bw>;
  using P = isa_avx512::PreparedKernel<xsimd::avx512bw>;
  using S = isa_avx512::PlacementKernel<xsimd::avx512bw>;
  using G = isa_avx512::MeshKernel<xsimd::avx512bw>;
  static constexpr Kernels table{Isa::avx512,           &K::detect_uniform,    &K::detect_varying,
                                 &P::prepare_projected, &P::prepare_exact,     &P::prepare_cone,
                                 &P::projected_uniform, &P::projected_varying, &P::exact_uniform,
                                 &P::exact_varying,     &P::cone_uniform,      &P::cone_varying,
                                 &P::projected_uniform_bits, &P::exact_uniform_bits, &P::cone_uniform_bits,
                                 &S::place_uniform,     &S::place_varying,
                                 &G::cluster_masks,     &G::place,             &G::masks,
                                 &isa_avx512::IndexKernel::nonzero_indices,
                                 &isa_avx512::ChordKernel<xsimd::avx512bw>::chord_tests,
                                 &isa_avx512::FilingKernel<xsimd::avx512bw>::file_caps};
  return table;
}

}  // namespace glint::dispatch
