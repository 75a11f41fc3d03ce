// The ISA choice as a pure function of made-up CPUs, and the run-time switch.
#include <doctest/doctest.h>

#include <algorithm>
#include <stdexcept>

#include "dispatch/kernels.hpp"
#include "glint/glint.hpp"

using glint::Isa;
using glint::dispatch::CpuFeatures;
using glint::dispatch::isas_supported_by;

// Made-up CPUs: what each build may choose from their features. A build has
// only its own architecture's paths: the other family's flags choose nothing.
#if defined(__x86_64__)
TEST_CASE("choice from made-up feature sets") {
  CpuFeatures none;
  CHECK(isas_supported_by(none) == std::vector<Isa>{Isa::scalar});

  CpuFeatures sse_only;
  sse_only.sse4_1 = true;
  CHECK(isas_supported_by(sse_only) == std::vector<Isa>{Isa::sse4_1, Isa::scalar});

  CpuFeatures avx2 = sse_only;
  avx2.avx = avx2.avx2 = avx2.os_avx_state = true;
  CHECK(isas_supported_by(avx2) == std::vector<Isa>{Isa::avx2, Isa::sse4_1, Isa::scalar});

  // The CPU has AVX2 but the OS does not save YMM state: no AVX path.
  CpuFeatures no_os_ymm = avx2;
  no_os_ymm.os_avx_state = false;
  CHECK(isas_supported_by(no_os_ymm) == std::vector<Isa>{Isa::sse4_1, Isa::scalar});

  CpuFeatures avx512 = avx2;
  avx512.avx512f = avx512.avx512dq = avx512.avx512bw = avx512.avx512vl = true;
  avx512.os_avx512_state = true;
  CHECK(isas_supported_by(avx512) ==
        std::vector<Isa>{Isa::avx512, Isa::avx2, Isa::sse4_1, Isa::scalar});

  // AVX-512 in the CPU but the OS disabled its state (XCR0): AVX2 at most.
  CpuFeatures no_os_zmm = avx512;
  no_os_zmm.os_avx512_state = false;
  CHECK(isas_supported_by(no_os_zmm) == std::vector<Isa>{Isa::avx2, Isa::sse4_1, Isa::scalar});

  // AVX-512F without BW/VL (Xeon Phi): not our avx512 path.
  CpuFeatures knl = avx512;
  knl.avx512bw = knl.avx512vl = false;
  CHECK(isas_supported_by(knl) == std::vector<Isa>{Isa::avx2, Isa::sse4_1, Isa::scalar});

  // AVX2 without the AVX bit (a broken report): not trusted.
  CpuFeatures odd = avx2;
  odd.avx = false;
  CHECK(isas_supported_by(odd) == std::vector<Isa>{Isa::sse4_1, Isa::scalar});

  // A neon flag means nothing to an x86-64 build: it has no neon path.
  CpuFeatures with_neon = avx2;
  with_neon.neon = true;
  CHECK(isas_supported_by(with_neon) == std::vector<Isa>{Isa::avx2, Isa::sse4_1, Isa::scalar});
}
#elif defined(__aarch64__)
TEST_CASE("choice from made-up feature sets") {
  CpuFeatures none;
  CHECK(isas_supported_by(none) == std::vector<Isa>{Isa::scalar});

  CpuFeatures neon;
  neon.neon = true;
  CHECK(isas_supported_by(neon) == std::vector<Isa>{Isa::neon, Isa::scalar});

  // x86 flags mean nothing to an AArch64 build: it has no x86 path.
  CpuFeatures x86 = neon;
  x86.sse4_1 = x86.avx = x86.avx2 = x86.os_avx_state = true;
  x86.avx512f = x86.avx512dq = x86.avx512bw = x86.avx512vl = x86.os_avx512_state = true;
  CHECK(isas_supported_by(x86) == std::vector<Isa>{Isa::neon, Isa::scalar});
  x86.neon = false;
  CHECK(isas_supported_by(x86) == std::vector<Isa>{Isa::scalar});
}

TEST_CASE("this CPU's features as an AArch64 build reads them") {
  // NEON is baseline on AArch64; nothing x86 is ever reported.
  const CpuFeatures f = glint::dispatch::read_cpu_features();
  CHECK(f.neon);
  CHECK_FALSE((f.sse4_1 || f.avx || f.avx2 || f.avx512f || f.os_avx_state));
  CHECK(glint::supported_isas() == std::vector<Isa>{Isa::neon, Isa::scalar});
}
#endif

TEST_CASE("supported_isas ends with scalar; force and reset") {
  const auto isas = glint::supported_isas();
  REQUIRE(!isas.empty());
  CHECK(isas.back() == Isa::scalar);
  for (Isa isa : isas) {
    glint::force_isa(isa);
    CHECK(glint::active_isa() == isa);
  }
  glint::reset_isa();
  CHECK(glint::active_isa() == isas.front());
  for (Isa isa : {Isa::sse4_1, Isa::avx2, Isa::avx512, Isa::neon})
    if (std::find(isas.begin(), isas.end(), isa) == isas.end())
      CHECK_THROWS_AS(glint::force_isa(isa), std::invalid_argument);
  // The other architecture family's ISAs are absent from the build, whatever the CPU.
#if defined(__x86_64__)
  for (Isa absent : {Isa::neon})
#else
  for (Isa absent : {Isa::sse4_1, Isa::avx2, Isa::avx512})
#endif
  {
    CHECK(std::find(isas.begin(), isas.end(), absent) == isas.end());
    CHECK_THROWS_WITH_AS(glint::force_isa(absent), doctest::Contains("not part of this"), std::invalid_argument);
  }
  CHECK_THROWS_AS(glint::force_isa(static_cast<Isa>(9)), std::invalid_argument);
  MESSAGE("this CPU: " << glint::to_string(glint::active_isa()));
}
