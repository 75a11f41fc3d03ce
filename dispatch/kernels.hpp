// The dispatch table: one entry per ISA, each filled by that ISA's
// translation unit (dispatch/<isa>.cpp), and the choice among them.
// Arguments reaching a table entry are already validated by src/api.cpp.
#pragma once

#include <cstdint>
#include <vector>

#include "glint/glint.hpp"
#include "kernels/filing_layout.hpp"
#include "kernels/mesh_layout.hpp"
#include "kernels/placement_limits.hpp"
#include "kernels/prepared_layout.hpp"

namespace glint::dispatch {

struct Kernels {
  Isa isa;
  // h is unit length (normalized by the caller, who handles a hostile h).
  void (*detect_uniform)(Method, const TriangleNormalsView&, const float unit_h[3], std::uint8_t* out);
  void (*detect_varying)(Method, const TriangleNormalsView&, const VectorsView& h, std::uint8_t* out);

  // Prepared mode (kernels/prepared_layout.hpp). prepare_projected serves
  // paper_xoy, paper and safe; route[i] says where triangle i is decided.
  void (*prepare_projected)(Method, const TriangleNormalsView&, const prepared::ProjectedLines&,
                            std::uint8_t* route);
  void (*prepare_exact)(const TriangleNormalsView&, const prepared::ExactPlanes&, std::uint8_t* route);
  void (*prepare_cone)(const TriangleNormalsView&, const prepared::ConeCaps&);
  void (*projected_uniform)(const prepared::ProjectedLines&, std::size_t, const float unit_h[3], std::uint8_t*);
  void (*projected_varying)(const prepared::ProjectedLines&, std::size_t, const VectorsView&, std::uint8_t*);
  void (*exact_uniform)(const prepared::ExactPlanes&, std::size_t, const float unit_h[3], std::uint8_t*);
  void (*exact_varying)(const prepared::ExactPlanes&, std::size_t, const VectorsView&, std::uint8_t*);
  void (*cone_uniform)(const prepared::ConeCaps&, std::size_t, const float unit_h[3], std::uint8_t*);
  void (*cone_varying)(const prepared::ConeCaps&, std::size_t, const VectorsView&, std::uint8_t*);
  // The uniform frames' verdicts packed for the index's scans: bit i % 64 of
  // words[i / 64] is the byte the entry above writes for triangle i; the
  // (n + 63) / 64 words are written whole, bits past n zero.
  void (*projected_uniform_bits)(const prepared::ProjectedLines&, std::size_t, const float unit_h[3],
                                 std::uint64_t* words);
  void (*exact_uniform_bits)(const prepared::ExactPlanes&, std::size_t, const float unit_h[3], std::uint64_t* words);
  void (*cone_uniform_bits)(const prepared::ConeCaps&, std::size_t, const float unit_h[3], std::uint64_t* words);

  // Spot placement: one Placement code per triangle.
  void (*place_uniform)(const TriangleNormalsView&, const float unit_h[3], const placement::SpotLimits&,
                        std::uint8_t* out);
  void (*place_varying)(const TriangleNormalsView&, const VectorsView&, const placement::SpotLimits&,
                        std::uint8_t* out);

  // glint::Mesh (kernels/mesh_layout.hpp): `first` and `count` are whole
  // padded blocks; out receives `count` entries.
  void (*mesh_cluster_masks)(const mesh::Clusters&, std::size_t first, std::size_t count, const mesh::Frame&,
                             std::uint64_t* out);
  void (*mesh_place)(const mesh::Triangles&, std::size_t first, std::size_t count, const mesh::Frame&,
                     std::uint8_t* out);
  void (*mesh_masks)(const mesh::Triangles&, std::size_t first, std::size_t count, const mesh::Frame&,
                     std::uint64_t lights, std::uint64_t* out);

  // The index's scan (src/normal_index.cpp): writes first + i, ascending, for
  // every i < n with bytes[i] != 0; returns how many. out has room for
  // n + kNonzeroIndicesSlack entries: the SIMD paths write indices eight at a
  // time, and entries past the returned count are scratch.
  std::size_t (*nonzero_indices)(const std::uint8_t* bytes, std::size_t n, std::uint32_t first,
                                 std::uint32_t* out);
  // The culled scan's block tests (src/scan_blocks.cpp): bits[i / 64] bit
  // i % 64 set when (x[i] - h[0])^2 + (y[i] - h[1])^2 + (z[i] - h[2])^2,
  // summed in that order in float, is <= limit2[i], for i < n; the last
  // word's bits past n are zero. bits has (n + 63) / 64 words.
  void (*chord_tests)(const float* x, const float* y, const float* z, const float* limit2, std::size_t n,
                      const float h[3], std::uint64_t* bits);
  // The index's filing caps of a chunk's n triangles (kernels/simd/filing.hpp):
  // for each, the cap src/index_filing.cpp's scalar filing would compute, bit
  // for bit, or Verdict::scalar where that code must decide. nullptr in the
  // scalar table: the scalar filing decides every triangle.
  void (*file_caps)(Method, const detail::filing::Forms&, std::size_t n, const detail::filing::Caps& out);
};
inline constexpr std::size_t kNonzeroIndicesSlack = 8;

// Each build has the tables of its target's ISAs only (cmake/GlintKernels.cmake
// compiles their translation units by target processor): asking for another
// ISA's table is a compile or link error, not a run-time surprise.
const Kernels& scalar_kernels();
#if defined(__x86_64__)
const Kernels& sse4_1_kernels();
const Kernels& avx2_kernels();
const Kernels& avx512_kernels();
#elif defined(__aarch64__)
const Kernels& neon_kernels();
#else
#error "glint builds for x86-64 or AArch64"
#endif
// The table of an ISA in supported_isas(); scalar's for any other.
const Kernels& kernels_for(Isa);

// What the CPU and the OS offer. The OS flags say whether XCR0 enables the
// register state (an OS may disable AVX-512 state while the CPU has it).
// Filled by dispatch/cpu_features_x86.cpp or _aarch64.cpp, whichever the
// build has; the other family's flags stay false.
struct CpuFeatures {
  bool sse4_1 = false;
  bool avx = false, avx2 = false;
  bool avx512f = false, avx512dq = false, avx512bw = false, avx512vl = false;
  bool os_avx_state = false;     // XCR0: XMM and YMM state
  bool os_avx512_state = false;  // XCR0: opmask, ZMM_Hi256, Hi16_ZMM state too
  bool neon = false;             // AArch64 Advanced SIMD (baseline there)
};
CpuFeatures read_cpu_features();
// Pure: the ISAs of this build that a CPU with these features can run, best
// first, ending with scalar. Flags of the other architecture family choose
// nothing (an x86-64 build has no neon path, an AArch64 build no x86 path).
std::vector<Isa> isas_supported_by(const CpuFeatures&);

// The kernels detect() uses now; resolves the automatic choice once.
// Throws std::runtime_error when GLINT_ISA is set to an unknown or
// unsupported name (until force_isa() overrides it).
const Kernels& active_kernels();

}  // namespace glint::dispatch
