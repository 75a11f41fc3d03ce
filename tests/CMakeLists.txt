find_package(doctest REQUIRED CONFIG)

# Unit, guarantee and mesh tests: one doctest binary, one CTest test per file
# so a failure names its file.
set(GLINT_TEST_FILES
  test_formulas test_methods test_contract test_dispatch test_oracle test_guarantees test_bunny
  test_prepared test_placement test_index)
add_executable(glint_tests main.cpp)
foreach(t IN LISTS GLINT_TEST_FILES)
  target_sources(glint_tests PRIVATE ${t}.cpp)
endforeach()
target_link_libraries(glint_tests PRIVATE glint::glint glint_scene doctest::doctest)
target_include_directories(glint_tests PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(glint_tests PRIVATE -ffp-contract=off)
target_compile_definitions(glint_tests PRIVATE GLINT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
foreach(t IN LISTS GLINT_TEST_FILES)
  add_test(NAME ${t} COMMAND glint_tests --source-file=*${t}.cpp --no-intro=true)
endforeach()

# Per-ISA conformance: one test per ISA, labelled with it (ctest -L avx2);
# exit code 77 = this CPU lacks the ISA = reported as skipped.
add_executable(glint_conformance conformance.cpp)
target_link_libraries(glint_conformance PRIVATE glint::glint doctest::doctest)
target_include_directories(glint_conformance PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
set(GLINT_CONFORMANCE_ARGS "" CACHE STRING "extra arguments of the conformance tests (e.g. --small)")
foreach(isa sse4_1 avx2 avx512)
  add_test(NAME conformance.${isa} COMMAND glint_conformance ${isa} ${GLINT_CONFORMANCE_ARGS})
  set_tests_properties(conformance.${isa} PROPERTIES LABELS "conformance;${isa}" SKIP_RETURN_CODE 77)
endforeach()

# GLINT_ISA is honoured, and a bad value is an error naming the choices.
add_executable(glint_isa_env isa_env.cpp)
target_link_libraries(glint_isa_env PRIVATE glint::glint)
foreach(isa scalar sse4_1 avx2 avx512)
  add_test(NAME isa_env.${isa} COMMAND glint_isa_env ${isa})
  set_tests_properties(isa_env.${isa} PROPERTIES ENVIRONMENT GLINT_ISA=${isa} SKIP_RETURN_CODE 77 LABELS ${isa})
endforeach()
add_test(NAME isa_env.unknown COMMAND glint_isa_env error)
set_tests_properties(isa_env.unknown PROPERTIES ENVIRONMENT GLINT_ISA=avx1024)

# No symbol compiled with one ISA's flags is shared with another ISA object.
add_test(NAME isa_symbols
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=${GLINT_ISA_OBJECTS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_isa_symbols.cmake)
# ... and the check itself can fail: the same object twice must be reported.
list(GET GLINT_ISA_OBJECTS 0 first_isa_object)
add_test(NAME isa_symbols.selftest
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=${first_isa_object};${first_isa_object}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_isa_symbols.cmake)
set_tests_properties(isa_symbols.selftest PROPERTIES WILL_FAIL TRUE)

# The command-line tool, run as a user would.
if(GLINT_BUILD_TOOLS)
  find_package(nlohmann_json REQUIRED CONFIG)
  add_executable(glint_tool_tests test_tool.cpp ${PROJECT_SOURCE_DIR}/tools/png.cpp)
  target_link_libraries(glint_tool_tests PRIVATE glint::glint glint_mesh_io doctest::doctest
                        nlohmann_json::nlohmann_json PNG::PNG)
  target_include_directories(glint_tool_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(glint_tool_tests PRIVATE GLINT_TOOL="$<TARGET_FILE:glint_tool>"
                             GLINT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_dependencies(glint_tool_tests glint_tool)
  add_test(NAME tool COMMAND glint_tool_tests)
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
