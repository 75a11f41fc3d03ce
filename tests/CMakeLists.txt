find_package(doctest REQUIRED CONFIG)

# Unit, guarantee and mesh tests: one doctest binary, one CTest test per file
# so a failure names its file.
set(GLINT_TEST_FILES
  test_formulas test_methods test_contract test_dispatch test_oracle test_guarantees test_bunny
  test_prepared test_placement test_index test_index_scan test_margins test_mesh test_mesh_contract test_mesh_bounds
  test_mesh_threads test_margin_enclosures test_safe_enclosure test_cone_enclosure
  test_spot_enclosure test_beyond_enclosure test_rim_region test_cube_map test_scan_blocks test_spot_reach test_corner_table
  test_mesh_clusters)
add_executable(glint_tests main.cpp)
foreach(t IN LISTS GLINT_TEST_FILES)
  target_sources(glint_tests PRIVATE ${t}.cpp)
endforeach()
# (meshoptimizer: tests/test_mesh_clusters.cpp calls it to check the clusters.)
target_link_libraries(glint_tests PRIVATE glint::glint glint_scene doctest::doctest meshoptimizer::meshoptimizer)
target_include_directories(glint_tests PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
# Expected values computed here must round as the library does: the same
# flags (on AArch64, GCC would otherwise contract a*b+c into FMA).
target_compile_options(glint_tests PRIVATE ${GLINT_NUMERIC_FLAGS})
target_compile_definitions(glint_tests PRIVATE GLINT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
foreach(t IN LISTS GLINT_TEST_FILES)
  add_test(NAME ${t} COMMAND glint_tests --source-file=*${t}.cpp --no-intro=true)
endforeach()
# Run under ThreadSanitizer in CI (the tests whose label is `threads`): the
# Mesh's threads and its threaded build, and the index's threaded build, its corner table's
# segments and its culled scan's plan (oneTBB; one test case each, also part
# of test_index, test_corner_table and test_scan_blocks).
add_test(NAME test_index_threads COMMAND glint_tests "--test-case=index: a threaded build*" --no-intro=true)
add_test(NAME test_corner_table_threads COMMAND glint_tests "--test-case=corner table: segments*" --no-intro=true)
add_test(NAME test_scan_blocks_threads COMMAND glint_tests "--test-case=scan blocks: Threads::all*" --no-intro=true)
set_tests_properties(test_mesh_threads test_mesh_clusters test_index_threads test_corner_table_threads test_scan_blocks_threads
                     PROPERTIES LABELS threads)
# The longest tests first under ctest -j, before ctest has timings of its own
# (a fresh build, as in CI): they bound the wall time, most of all emulated.
set_tests_properties(test_guarantees PROPERTIES COST 100)
set_tests_properties(test_index PROPERTIES COST 90)
# GLINT_SMALL_TESTS (emulated and sanitized runs, 10-50x slower): the index
# test runs a sixteenth of its probes of every kind (tests/test_index.cpp),
# the margins test a tenth of its fresh search and near-boundary corpus, the
# enclosure and oracle tests a fifth or a third of their inputs, the Mesh
# tests smaller meshes; natively, all of them.
if(GLINT_SMALL_TESTS)
  set_property(TEST ${GLINT_TEST_FILES} test_index_threads test_corner_table_threads test_scan_blocks_threads APPEND PROPERTY ENVIRONMENT GLINT_TEST_SMALL=1)
endif()

# Thread safety: concurrent calls and force_isa/reset_isa racing with them.
# Every test labelled `threads` (this one, and any added later, in any
# executable) is what the ThreadSanitizer stage of .ci/run builds and runs.
find_package(Threads REQUIRED)
add_executable(glint_thread_tests test_threads.cpp)
target_link_libraries(glint_thread_tests PRIVATE glint::glint doctest::doctest Threads::Threads)
target_include_directories(glint_thread_tests PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME threads COMMAND glint_thread_tests --no-intro=true)
set_tests_properties(threads PROPERTIES LABELS threads)

# The worst-case search that regenerates tests/data/margins/ (not a test:
# test_margins reads its output and runs a short search of its own).
add_executable(glint_margin_search margin_search.cpp)
target_link_libraries(glint_margin_search PRIVATE glint::glint doctest::doctest)
target_include_directories(glint_margin_search PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(glint_margin_search PRIVATE ${GLINT_NUMERIC_FLAGS})

# Per-ISA conformance: one test per ISA, labelled with it (ctest -L avx2);
# exit code 77 = this CPU lacks the ISA = reported as skipped.
add_executable(glint_conformance conformance.cpp conformance_mesh.cpp conformance_indices.cpp conformance_chords.cpp
                                 conformance_bits.cpp conformance_filing.cpp
                                 conformance_prepared_bytes.cpp)
target_link_libraries(glint_conformance PRIVATE glint::glint glint_scene doctest::doctest)
target_compile_definitions(glint_conformance PRIVATE GLINT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_include_directories(glint_conformance PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
# The corpora are computed: the same on every target only with the same flags.
target_compile_options(glint_conformance PRIVATE ${GLINT_NUMERIC_FLAGS})
set(GLINT_CONFORMANCE_ARGS "" CACHE STRING "extra arguments of the conformance tests")
set(glint_conformance_size)
if(GLINT_SMALL_TESTS)
  set(glint_conformance_size --small)  # 10^5 random triangles, not 10^6; every adversarial case still
endif()
foreach(isa IN LISTS GLINT_ISAS)
  add_test(NAME conformance.${isa} COMMAND glint_conformance ${isa} ${glint_conformance_size} ${GLINT_CONFORMANCE_ARGS})
  set_tests_properties(conformance.${isa} PROPERTIES LABELS "conformance;${isa}" SKIP_RETURN_CODE 77 COST 200)
endforeach()

# GLINT_ISA is honoured, and a bad value is an error naming the choices: an
# unknown name, or an ISA of the other architecture family (absent from this
# build).
add_executable(glint_isa_env isa_env.cpp)
target_link_libraries(glint_isa_env PRIVATE glint::glint)
foreach(isa scalar ${GLINT_ISAS})
  add_test(NAME isa_env.${isa} COMMAND glint_isa_env ${isa})
  set_tests_properties(isa_env.${isa} PROPERTIES ENVIRONMENT GLINT_ISA=${isa} SKIP_RETURN_CODE 77 LABELS ${isa})
endforeach()
add_test(NAME isa_env.unknown COMMAND glint_isa_env error)
set_tests_properties(isa_env.unknown PROPERTIES ENVIRONMENT GLINT_ISA=avx1024)
foreach(isa IN LISTS GLINT_ABSENT_ISAS)
  add_test(NAME isa_env.absent.${isa} COMMAND glint_isa_env error)
  set_tests_properties(isa_env.absent.${isa} PROPERTIES ENVIRONMENT GLINT_ISA=${isa})
endforeach()

# No symbol compiled with one ISA's flags is shared with another ISA object.
list(LENGTH GLINT_ISA_OBJECTS isa_object_count)
if(isa_object_count GREATER 1)
  add_test(NAME isa_symbols
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=${GLINT_ISA_OBJECTS}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_isa_symbols.cmake)
  # ... and the check itself can fail: the same object twice must be reported.
  list(GET GLINT_ISA_OBJECTS 0 first_isa_object)
  add_test(NAME isa_symbols.selftest
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=${first_isa_object};${first_isa_object}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_isa_symbols.cmake)
  set_tests_properties(isa_symbols.selftest PROPERTIES WILL_FAIL TRUE)
else()
  message(STATUS "glint: no isa_symbols test: this build has one SIMD object (${GLINT_ISAS}), compiled "
                 "with the target's baseline flags like the rest of the library, so no copy of a shared "
                 "symbol can carry instructions another path lacks")
endif()

# No fused multiply-add anywhere in the library: the flag that keeps the ISAs
# and the reference rounding alike is in force for every object of it ...
add_test(NAME no_fma
  COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${CMAKE_OBJDUMP} -DFILE=$<TARGET_FILE:glint>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_fma.cmake)
# ... and the check itself can fail: an object built to contract is reported.
add_library(glint_fma_probe OBJECT fma_probe.cpp)
target_compile_options(glint_fma_probe PRIVATE -O2 -ffp-contract=fast)
if("neon" IN_LIST GLINT_ABSENT_ISAS)  # x86-64, where FMA is not baseline
  target_compile_options(glint_fma_probe PRIVATE -mfma)
endif()
add_test(NAME no_fma.selftest
  COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${CMAKE_OBJDUMP} -DFILE=$<TARGET_OBJECTS:glint_fma_probe>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_fma.cmake)
set_tests_properties(no_fma.selftest PROPERTIES PASS_REGULAR_EXPRESSION "[1-9][0-9]* fused multiply-add instructions")

# A double -> float -> double round trip is kept: the bounds the Mesh and the
# index store are measured in double from the floats they store, and the
# oracles round their inputs the same way (docs/xsimd.md §5) ...
add_executable(glint_round_trip_probe round_trip_probe.cpp)
target_compile_options(glint_round_trip_probe PRIVATE ${GLINT_NUMERIC_FLAGS} -O3)
add_test(NAME round_trip COMMAND glint_round_trip_probe)
# ... and the probe can fail: with GCC 12.2's default flags it is folded
# (not under the sanitizers, whose instrumentation keeps the vectorizer off it).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_EQUAL 12.2
   AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_executable(glint_round_trip_folded round_trip_probe.cpp)
  target_compile_options(glint_round_trip_folded PRIVATE -O3)
  add_test(NAME round_trip.selftest COMMAND glint_round_trip_folded)
  set_tests_properties(round_trip.selftest PROPERTIES WILL_FAIL TRUE)
endif()

# The command-line tool, run as a user would.
if(GLINT_BUILD_TOOLS)
  find_package(nlohmann_json REQUIRED CONFIG)
  # test_flatten_scene builds assimp scenes in memory: it needs assimp itself.
  add_executable(glint_tool_tests test_tool.cpp test_scene_import.cpp test_materials.cpp test_flatten_scene.cpp
                 test_gltf_check.cpp test_ply_check.cpp test_obj_check.cpp test_import_files.cpp
                 ${PROJECT_SOURCE_DIR}/tools/png.cpp)
  target_link_libraries(glint_tool_tests PRIVATE glint::glint glint_mesh_io assimp::assimp doctest::doctest
                        nlohmann_json::nlohmann_json PNG::PNG)
  target_include_directories(glint_tool_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(glint_tool_tests PRIVATE GLINT_TOOL="$<TARGET_FILE:glint_tool>"
                             GLINT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_dependencies(glint_tool_tests glint_tool)
  add_test(NAME tool COMMAND glint_tool_tests)

  # The render demo's parts against double-precision oracles (docs/render.md).
  add_executable(glint_render_tests test_render.cpp)
  target_link_libraries(glint_render_tests PRIVATE glint_render doctest::doctest)
  target_include_directories(glint_render_tests PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(glint_render_tests PRIVATE GLINT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_test(NAME render COMMAND glint_render_tests)
endif()

# `glint figure`: every kind in both formats, the accuracy chart against
# `glint detect --truth-samples`, and the committed docs/figures regenerated
# byte for byte (its own test, so a stale figure is named as such).
if(GLINT_BUILD_TOOLS)
  add_executable(glint_figure_tests test_figures.cpp ${PROJECT_SOURCE_DIR}/tools/png.cpp
                 ${PROJECT_SOURCE_DIR}/tools/svg.cpp)
  target_link_libraries(glint_figure_tests PRIVATE glint::glint doctest::doctest nlohmann_json::nlohmann_json PNG::PNG)
  target_include_directories(glint_figure_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(glint_figure_tests PRIVATE GLINT_TOOL="$<TARGET_FILE:glint_tool>"
                             GLINT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data" GLINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(glint_figure_tests glint_tool)
  add_test(NAME figures COMMAND glint_figure_tests --test-case-exclude=regenerate*)
  add_test(NAME figures.regenerate COMMAND glint_figure_tests --test-case=regenerate*)
endif()
