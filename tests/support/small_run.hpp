// GLINT_TEST_SMALL: the shortened run. CTest sets it (to 1) for the emulated
// AArch64 suite and the sanitized builds, where every case still runs but
// on fewer random inputs or a smaller mesh (README.md, "Instruction sets").
// Test support only.
#pragma once

#include <cstdlib>
#include <string_view>

namespace glint::test {

// GLINT_TEST_SMALL is set to anything but "" or "0".
inline bool small_run() {
  static const bool small = [] {
    const char* e = std::getenv("GLINT_TEST_SMALL");
    return e && *e && std::string_view(e) != "0";
  }();
  return small;
}

}  // namespace glint::test
