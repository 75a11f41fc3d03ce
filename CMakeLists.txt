cmake_minimum_required(VERSION 3.25)
project(glint VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(GLINT_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(GLINT_BUILD_TESTS "Build glint's tests" ${GLINT_TOP_LEVEL})
option(GLINT_BUILD_BENCH "Build glint's benchmarks" ${GLINT_TOP_LEVEL})
option(GLINT_BUILD_EXAMPLES "Build glint's examples" ${GLINT_TOP_LEVEL})
option(GLINT_BUILD_TOOLS "Build the glint command-line tool" ${GLINT_TOP_LEVEL})
option(GLINT_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
# The Python module `glint` (python/, pybind11 + numpy, for Debian's
# /usr/bin/python3 unless Python_EXECUTABLE says otherwise) and, with the
# tests, its pytest suite (ctest -L python).
option(GLINT_BUILD_PYTHON "Build the Python bindings (needs pybind11, Python headers, numpy)" ${GLINT_TOP_LEVEL})
# Mesh import (tools/mesh_io.cpp, through assimp): the tool, its tests, the
# benchmarks' real meshes and the mesh fuzz targets need it. OFF where there is no assimp for the target (the
# AArch64 cross build, scripts/cross-test): the rest of the suite still builds.
option(GLINT_MESH_IO "Build mesh import (needs assimp)" ON)
# Smaller inputs in the tests, for runs 10-50x slower than native: emulated
# (the AArch64 cross build under qemu) or sanitized. Every test case, code
# path, adversarial input and ISA is still run; only the counts of random
# triangles, probes and search steps shrink (GLINT_TEST_SMALL=1 in every
# test's environment, --small for the conformance tests).
if(CMAKE_CROSSCOMPILING OR CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(GLINT_SMALL_TESTS_DEFAULT ON)
else()
  set(GLINT_SMALL_TESTS_DEFAULT OFF)
endif()
option(GLINT_SMALL_TESTS "Smaller test inputs (default ON when cross-compiling or sanitizing)" ${GLINT_SMALL_TESTS_DEFAULT})
if(NOT GLINT_MESH_IO AND (GLINT_BUILD_TOOLS OR GLINT_FUZZ OR GLINT_BUILD_BENCH))
  message(FATAL_ERROR "GLINT_BUILD_TOOLS, GLINT_BUILD_BENCH (its real meshes) and GLINT_FUZZ need GLINT_MESH_IO=ON (mesh import)")
endif()

# Debian's xsimdTargets.cmake names `xtl` as a link dependency without finding
# it; without a target of that name CMake would pass -lxtl to the linker
# (docs/xsimd.md §1, with the other xsimd 8.1 facts the build relies on).
if(NOT TARGET xtl)
  add_library(xtl INTERFACE IMPORTED)
endif()
find_package(xsimd 8.1 REQUIRED CONFIG)
find_package(glm REQUIRED CONFIG)

include(cmake/GlintKernels.cmake)

# The embedded default scene and mesh import (tools/), used by the tool, the
# demo, tests and benchmarks.
if(GLINT_BUILD_TESTS OR GLINT_BUILD_EXAMPLES OR GLINT_BUILD_BENCH OR GLINT_BUILD_TOOLS OR GLINT_FUZZ)
  add_subdirectory(tools)
endif()

if(GLINT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(tests/docs)
endif()
if(GLINT_BUILD_TESTS OR GLINT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(GLINT_BUILD_EXAMPLES)
  add_executable(glint_demo examples/demo.cpp)
  target_link_libraries(glint_demo PRIVATE glint::glint glint_scene)
endif()

if(GLINT_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Install rules, CMake package, pkg-config (cmake/GlintInstall.cmake).
include(cmake/GlintInstall.cmake OPTIONAL)

# After the install rules: python/ installs its module when GLINT_INSTALL is on.
if(GLINT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
