// What glint_conformance's main() sets for every conformance test file.
#pragma once

#include <cstddef>

#include "glint/glint.hpp"

namespace glint::test {

extern Isa g_isa;                  // the ISA under test, checked against Isa::scalar
extern std::size_t g_random_count; // random triangles per corpus (10^6; 10^5 with --small)

}  // namespace glint::test
