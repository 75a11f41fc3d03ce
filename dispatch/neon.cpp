// The neon path (AArch64 builds only): glint's SIMD kernels instantiated for
// xsimd::neon64, compiled inside its own namespace. NEON is baseline on
// AArch64, so this TU needs no -m flags (cmake/GlintKernels.cmake).
#define GLINT_ISA_NAMESPACE isa_neon
#include "kernels/simd/chords.hpp"
#include "kernels/simd/filing.hpp"
#include "kernels/simd/indices.hpp"
#include "kernels/simd/mesh.hpp"
#include "kernels/simd/placement.hpp"
#include "kernels/simd/prepared.hpp"
#include "dispatch/kernels.hpp"

namespace glint::dispatch {

const Kernels& neon_kernels() {
  using K = isa_neon::Kernel<xsimd::neon64>;
  using P = isa_neon::PreparedKernel<xsimd::neon64>;
  using S = isa_neon::PlacementKernel<xsimd::neon64>;
  using G = isa_neon::MeshKernel<xsimd::neon64>;
  static constexpr Kernels table{Isa::neon,             &K::detect_uniform,    &K::detect_varying,
                                 &P::prepare_projected, &P::prepare_exact,     &P::prepare_cone,
                                 &P::projected_uniform, &P::projected_varying, &P::exact_uniform,
                                 &P::exact_varying,     &P::cone_uniform,      &P::cone_varying,
                                 &P::projected_uniform_bits, &P::exact_uniform_bits, &P::cone_uniform_bits,
                                 &S::place_uniform,     &S::place_varying,
                                 &G::cluster_masks,     &G::place,             &G::masks,
                                 &isa_neon::IndexKernel::nonzero_indices,
                                 &isa_neon::ChordKernel<xsimd::neon64>::chord_tests,
                                 &isa_neon::FilingKernel<xsimd::neon64>::file_caps};
  return table;
}

}  // namespace glint::dispatch
