// libFuzzer target: the checks load_mesh runs before assimp reads a file
// (tools/gltf_check.hpp, tools/ply_check.hpp; docs/import.md §4), in-process
// and without assimp, so that the sanitizers see every read they make and
// the fuzzer runs at their speed (the mesh target forks an importer per
// input).
//
// Input: byte 0 picks the check ('g' or byte % 3 == 0: glTF JSON, 'b' or 1:
// the glTF check on bytes that may be a GLB, 'p' or 2: the PLY body), the
// rest is the file.
//
// Expected outcomes: the check returns, or throws glint::tools::MeshError
// whose message names the source and is one line of printable text.
// Anything else is a finding.
//
// Built with -DGLINT_FUZZ_REPLAY the entry point is named
// glint_fuzz_checks_one_input instead (tests/fuzz/replay_main.cpp).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <span>
#include <string>

#include "tools/gltf_check.hpp"
#include "tools/mesh_io.hpp"
#include "tools/ply_check.hpp"

namespace {

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz_checks: %s\n", what.c_str());
  std::abort();
}

}  // namespace

#ifdef GLINT_FUZZ_REPLAY
extern "C" int glint_fuzz_checks_one_input(const std::uint8_t* data, std::size_t size) {
#else
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
#endif
  if (size < 1) return 0;
  const int pick = data[0] == 'g' ? 0 : data[0] == 'b' ? 1 : data[0] == 'p' ? 2 : data[0] % 3;
  const std::span<const std::uint8_t> file(data + 1, size - 1);
  const std::string what = pick == 2 ? "<memory>.ply" : "<memory>.gltf";
  try {
    if (pick == 2)
      glint::tools::check_ply_body(file, what);
    else
      glint::tools::check_gltf_memory(file, pick == 0 ? "gltf" : "glb", what);
  } catch (const glint::tools::MeshError& e) {
    const std::string m = e.what();
    if (m.rfind(what + ": cannot parse: ", 0) != 0) fail("a MeshError not naming its source: " + m);
    for (const char c : m)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) fail("a MeshError that is not one printable line: " + m);
  } catch (const std::exception& e) {
    fail(std::string("a check threw something other than MeshError: ") + e.what());
  }
  return 0;
}
