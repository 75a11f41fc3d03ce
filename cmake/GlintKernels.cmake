# The glint static library: public API, scalar reference, and one object per
# SIMD instruction set.

# Every kernel and the reference must round identically: no FMA contraction
# (docs/xsimd.md §5). And a float rounding must stay a rounding: GCC 12's SLP
# vectorizer folds double -> float -> double pairs away (docs/xsimd.md §5, the
# round_trip test), so GCC builds go without it; the kernels are explicit
# xsimd and lose nothing.
set(GLINT_NUMERIC_FLAGS -ffp-contract=off -fno-fast-math)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND GLINT_NUMERIC_FLAGS -fno-tree-slp-vectorize)
endif()

add_library(glint STATIC
  src/api.cpp
  src/names.cpp
  src/triangle_normals.cpp
  kernels/reference/triangle.cpp
  kernels/reference/cone.cpp
  kernels/reference/exact.cpp
  kernels/reference/projection.cpp
  kernels/reference/detect.cpp
  kernels/reference/prepared.cpp
  kernels/reference/placement.cpp
  src/placement.cpp
  src/prepared.cpp
  src/halfway.cpp
  src/cube_map.cpp
  src/region_caps.cpp
  src/normal_index.cpp
  src/corner_table.cpp
  src/index_filing.cpp
  src/ranked_ids.cpp
  src/scan_blocks.cpp
  kernels/reference/mesh.cpp
  src/mesh_clusters.cpp
  src/mesh_build.cpp
  src/mesh_query.cpp
  dispatch/select.cpp
  dispatch/scalar.cpp
  dispatch/byte_of_bit.cpp
)
add_library(glint::glint ALIAS glint)
target_compile_features(glint PUBLIC cxx_std_20)
target_include_directories(glint
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR})
# The version lives in one place, project() in CMakeLists.txt: glint/version.hpp
# is generated from it.
configure_file(${PROJECT_SOURCE_DIR}/include/glint/version.hpp.in ${PROJECT_BINARY_DIR}/include/glint/version.hpp @ONLY)
target_include_directories(glint PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
target_sources(glint PRIVATE src/version.cpp)
# xsimd is used only inside the library: BUILD_INTERFACE keeps it (and xtl) out
# of the exported link interface, where a static library's PRIVATE deps would
# otherwise appear as $<LINK_ONLY:xsimd>.
target_link_libraries(glint PUBLIC glm::glm PRIVATE $<BUILD_INTERFACE:xsimd>)
# glint::Mesh: meshoptimizer clusters the triangles, oneTBB runs Threads::all.
# Private to the library's sources, but a static library's consumers link
# them: cmake/GlintInstall.cmake finds them again for find_package(glint).
find_package(meshoptimizer REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)
target_link_libraries(glint PRIVATE meshoptimizer::meshoptimizer TBB::tbb)
target_compile_options(glint PRIVATE ${GLINT_NUMERIC_FLAGS} -Wall -Wextra)

# The kernels' entry points are [[gnu::flatten]] (docs/xsimd.md §4), except in
# sanitized builds: there GCC's instrumentation of the flattened functions took
# 50x a Release build's compile time (5.5 min for the AVX-512 object alone
# under ASan + UBSan, against 7 s), and the bytes do not depend on it.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(GLINT_FLATTEN_DEFAULT OFF)
else()
  set(GLINT_FLATTEN_DEFAULT ON)
endif()
option(GLINT_FLATTEN_KERNELS "inline everything into the SIMD kernels' entry points (off by default when sanitizing)"
       ${GLINT_FLATTEN_DEFAULT})

# One translation unit per ISA, each with its own flags and namespace. They are
# built at -O2 in every build type: at -O0 the ISA objects would each emit
# out-of-line copies of the same inline functions (xsimd's, the standard
# library's) and the linker would keep one, possibly an AVX-512 copy called
# from the SSE path. tests/check_isa_symbols.cmake verifies none is shared
# (docs/xsimd.md §3, §4).
#
# Which ISAs: those of the target processor. x86-64 has three, each needing
# its -m flags and the CPU check of cpu_features_x86.cpp; on AArch64, NEON is
# baseline (no flags, no check). The other family's ISAs are absent from the
# build (GLINT_ABSENT_ISAS): the tests check that they are refused.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(GLINT_ISA_SOURCES
    sse4_1 dispatch/sse4_1.cpp "-msse4.1"
    avx2 dispatch/avx2.cpp "-mavx2"
    avx512 dispatch/avx512.cpp "-mavx512f|-mavx512dq|-mavx512bw|-mavx512vl"
  )
  set(GLINT_ABSENT_ISAS neon)
  target_sources(glint PRIVATE dispatch/cpu_features_x86.cpp)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(GLINT_ISA_SOURCES
    neon dispatch/neon.cpp ""
  )
  set(GLINT_ABSENT_ISAS sse4_1 avx2 avx512)
  target_sources(glint PRIVATE dispatch/cpu_features_aarch64.cpp)
else()
  message(FATAL_ERROR "glint builds for x86-64 or AArch64, not ${CMAKE_SYSTEM_PROCESSOR}")
endif()
set(GLINT_ISAS "")  # the SIMD ISAs of this build, for the tests
set(GLINT_ISA_OBJECTS "")
while(GLINT_ISA_SOURCES)
  list(POP_FRONT GLINT_ISA_SOURCES isa source)
  list(POP_FRONT GLINT_ISA_SOURCES flags)
  list(APPEND GLINT_ISAS ${isa})
  string(REPLACE "|" ";" flags "${flags}")
  add_library(glint_isa_${isa} OBJECT ${source})
  target_include_directories(glint_isa_${isa} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include
                            ${PROJECT_BINARY_DIR}/include)
  target_link_libraries(glint_isa_${isa} PRIVATE xsimd glm::glm)
  target_compile_features(glint_isa_${isa} PRIVATE cxx_std_20)
  # -Wno-(maybe-)uninitialized: GCC 12 warns inside avx512fintrin.h through xsimd's select.
  target_compile_options(glint_isa_${isa} PRIVATE ${GLINT_NUMERIC_FLAGS} ${flags} -O2
                         -Wall -Wextra -Wno-maybe-uninitialized -Wno-uninitialized)
  target_compile_definitions(glint_isa_${isa} PRIVATE GLINT_FLATTEN_KERNELS=$<BOOL:${GLINT_FLATTEN_KERNELS}>)
  set_target_properties(glint_isa_${isa} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_sources(glint PRIVATE $<TARGET_OBJECTS:glint_isa_${isa}>)
  list(APPEND GLINT_ISA_OBJECTS $<TARGET_OBJECTS:glint_isa_${isa}>)
endwhile()
set_target_properties(glint PROPERTIES POSITION_INDEPENDENT_CODE ON)
