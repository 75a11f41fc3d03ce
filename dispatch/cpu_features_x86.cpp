// glint's own CPU detection for x86-64 builds (xsimd 8.1's has known bugs: the
// AVX bit from the wrong cpuid leaf, no XCR0 check, a linear ranking of a
// feature tree; docs/xsimd.md §2). cpuid says what the CPU
// has, xgetbv what the OS saves on a context switch; a path needs both.
// (dispatch/cpu_features_aarch64.cpp is the AArch64 build's counterpart.)
#include <cpuid.h>

#include "dispatch/kernels.hpp"

namespace glint::dispatch {
namespace {

std::uint64_t read_xcr0() {
  std::uint32_t eax, edx;
  __asm__ volatile("xgetbv" : "=a"(eax), "=d"(edx) : "c"(0));
  return (std::uint64_t{edx} << 32) | eax;
}

}  // namespace

CpuFeatures read_cpu_features() {
  CpuFeatures f;
  unsigned eax, ebx, ecx, edx;
  if (!__get_cpuid(1, &eax, &ebx, &ecx, &edx)) return f;
  f.sse4_1 = ecx & bit_SSE4_1;
  f.avx = ecx & bit_AVX;
  const bool osxsave = ecx & bit_OSXSAVE;
  if (osxsave) {
    const std::uint64_t xcr0 = read_xcr0();
    f.os_avx_state = (xcr0 & 0x6) == 0x6;       // XMM | YMM
    f.os_avx512_state = (xcr0 & 0xe6) == 0xe6;  // | opmask | ZMM_Hi256 | Hi16_ZMM
  }
  if (__get_cpuid_count(7, 0, &eax, &ebx, &ecx, &edx)) {
    f.avx2 = ebx & bit_AVX2;
    f.avx512f = ebx & bit_AVX512F;
    f.avx512dq = ebx & bit_AVX512DQ;
    f.avx512bw = ebx & bit_AVX512BW;
    f.avx512vl = ebx & bit_AVX512VL;
  }
  return f;
}

// f.neon is ignored: an x86-64 build has no neon path.
std::vector<Isa> isas_supported_by(const CpuFeatures& f) {
  std::vector<Isa> isas;
  const bool avx2 = f.avx && f.avx2 && f.os_avx_state;
  // The avx512 objects are compiled with -mavx512f/dq/bw/vl, which also lets
  // the compiler use AVX2: require all of it.
  if (avx2 && f.avx512f && f.avx512dq && f.avx512bw && f.avx512vl && f.os_avx512_state)
    isas.push_back(Isa::avx512);
  if (avx2) isas.push_back(Isa::avx2);
  if (f.sse4_1) isas.push_back(Isa::sse4_1);
  isas.push_back(Isa::scalar);
  return isas;
}

}  // namespace glint::dispatch
