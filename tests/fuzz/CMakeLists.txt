# Fuzzing (tests/fuzz/README.md, scripts/fuzz).
#
# GLINT_FUZZ=ON with Clang: the libFuzzer targets glint_fuzz_kernels,
# glint_fuzz_mesh and glint_fuzz_checks (the last two need mesh import),
# linked with -fsanitize=fuzzer,address,undefined. For useful
# coverage the library (and glint_mesh_io) must be instrumented too: configure
# with CMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined
# -fno-sanitize-recover=all" (scripts/fuzz does).
#
# GLINT_BUILD_TESTS=ON, any compiler: glint_fuzz_replay runs the seed corpora
# and every saved regression input through the same two sources without
# libFuzzer (CTest: fuzz_replay.kernels, fuzz_replay.mesh, fuzz_replay.checks, and .open variants
# that track known, unfixed findings: files named open-*).

set(GLINT_FUZZ_SOURCES_DIR ${CMAKE_CURRENT_SOURCE_DIR})

function(glint_fuzz_setup target)
  target_link_libraries(${target} PRIVATE glint::glint)
  if(TARGET glint_mesh_io)
    target_link_libraries(${target} PRIVATE glint_mesh_io)
  endif()
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  # The oracle (tests/support/oracle.hpp) needs IEEE arithmetic, uncontracted.
  target_compile_options(${target} PRIVATE -ffp-contract=off)
  target_compile_features(${target} PRIVATE cxx_std_20)
endfunction()

if(GLINT_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(GLINT_FUZZ_SANITIZE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
    set(fuzz_targets kernels)
    if(TARGET glint_mesh_io)
      list(APPEND fuzz_targets mesh checks)
    endif()
    foreach(t IN LISTS fuzz_targets)
      add_executable(glint_fuzz_${t} fuzz_${t}.cpp)
      glint_fuzz_setup(glint_fuzz_${t})
      target_compile_options(glint_fuzz_${t} PRIVATE ${GLINT_FUZZ_SANITIZE})
      target_link_options(glint_fuzz_${t} PRIVATE ${GLINT_FUZZ_SANITIZE})
    endforeach()
    if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
      message(STATUS "glint fuzz: CMAKE_CXX_FLAGS lacks -fsanitize=fuzzer-no-link,address,undefined: "
                     "the library will not be instrumented (use scripts/fuzz)")
    endif()
  else()
    message(WARNING "GLINT_FUZZ needs Clang (libFuzzer); ${CMAKE_CXX_COMPILER_ID} found: "
                    "the fuzz targets are not built (scripts/fuzz uses clang++-14)")
  endif()
endif()

if(GLINT_BUILD_TESTS)
  # Without mesh import (GLINT_MESH_IO=OFF) the replay has the kernels target only.
  set(replay_targets kernels)
  if(TARGET glint_mesh_io)
    list(APPEND replay_targets mesh checks)
  endif()
  list(TRANSFORM replay_targets PREPEND fuzz_ OUTPUT_VARIABLE replay_sources)
  list(TRANSFORM replay_sources APPEND .cpp)
  add_executable(glint_fuzz_replay replay_main.cpp ${replay_sources})
  glint_fuzz_setup(glint_fuzz_replay)
  target_compile_definitions(glint_fuzz_replay PRIVATE GLINT_FUZZ_REPLAY
                             $<$<TARGET_EXISTS:glint_mesh_io>:GLINT_FUZZ_REPLAY_MESH>)
  foreach(t IN LISTS replay_targets)
    set(inputs ${GLINT_FUZZ_SOURCES_DIR}/corpus/${t} ${GLINT_FUZZ_SOURCES_DIR}/regressions/${t})
    # Every seed and regression input must pass (open-* ones are skipped) ...
    add_test(NAME fuzz_replay.${t} COMMAND glint_fuzz_replay ${t} ${inputs})
    # ... and every open-* input (a known, unfixed finding) must still fail:
    # this test fails once one passes, so that it is renamed into a regression.
    add_test(NAME fuzz_replay.${t}.open COMMAND glint_fuzz_replay --open ${t} ${inputs})
    # Each input has its own limit (GLINT_FUZZ_REPLAY_TIMEOUT, 60 s); this one bounds the whole run.
    # GLINT_IMPORT_TIMEOUT: the mesh importer's child is stopped after 5 s.
    set_tests_properties(fuzz_replay.${t} fuzz_replay.${t}.open PROPERTIES LABELS fuzz TIMEOUT 900
                         ENVIRONMENT GLINT_IMPORT_TIMEOUT=5)
  endforeach()
endif()
