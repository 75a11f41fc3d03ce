// CPU detection for AArch64 builds. Advanced SIMD (NEON) is part of the
// AArch64 base architecture: the Linux AArch64 ABI requires it and GCC's
// default -march=armv8-a already uses it for ordinary code, so the whole
// library (not only the neon path) needs it and there is nothing to ask the
// CPU. (dispatch/cpu_features_x86.cpp is the x86-64 build's counterpart.)
#ifndef __ARM_NEON
#error "dispatch/cpu_features_aarch64.cpp: this AArch64 compiler does not target Advanced SIMD"
#endif

#include "dispatch/kernels.hpp"

namespace glint::dispatch {

CpuFeatures read_cpu_features() {
  CpuFeatures f;
  f.neon = true;
  return f;
}

// The x86 flags are ignored: an AArch64 build has no x86 path.
std::vector<Isa> isas_supported_by(const CpuFeatures& f) {
  std::vector<Isa> isas;
  if (f.neon) isas.push_back(Isa::neon);
  isas.push_back(Isa::scalar);
  return isas;
}

}  // namespace glint::dispatch
