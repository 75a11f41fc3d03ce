# The pytest suite of the Python module: one CTest test per test file (so a
# failure names its file), all labelled `python` (ctest -L python).
#
# glint_py_reference answers the same inputs through the C++ API, for the
# byte-for-byte comparisons of test_agreement.py.
add_executable(glint_py_reference reference.cpp reference_mesh.cpp)
target_link_libraries(glint_py_reference PRIVATE glint::glint)

# Under the sanitizers (CI's ASan + UBSan build) the interpreter is not
# instrumented: the ASan runtime must be loaded first (LD_PRELOAD), and
# libstdc++ with it, or ASan's __cxa_throw interceptor finds no real one and
# aborts at the first C++ exception. No leak check (the interpreter does not
# free everything at exit); allocator_may_return_null: an allocation too large
# must still be numpy's MemoryError, as it is unsanitized. GLINT_PY_SANITIZED:
# test_agreement.py compares two ISAs there, not all (docs/python.md §6).
set(glint_pytest_sanitizer_env "")
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    message(FATAL_ERROR "glint: the sanitized Python tests preload GCC's libasan; configure with "
                        "-DGLINT_BUILD_PYTHON=OFF for ${CMAKE_CXX_COMPILER_ID}")
  endif()
  foreach(lib libasan.so libstdc++.so)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${lib} OUTPUT_VARIABLE path
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND glint_preload ${path})
  endforeach()
  list(JOIN glint_preload ":" glint_preload)
  set(glint_pytest_sanitizer_env "LD_PRELOAD=${glint_preload}"
      "ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1:abort_on_error=1" "UBSAN_OPTIONS=print_stacktrace=1"
      GLINT_PY_SANITIZED=1)
endif()

set(glint_pytest_files test_agreement test_mesh test_mesh_hostile test_layouts test_hostile test_threads test_api test_example test_install)
foreach(t IN LISTS glint_pytest_files)
  # -p no:cacheprovider and PYTHONDONTWRITEBYTECODE: nothing written into the
  # source tree.
  add_test(NAME python.${t}
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${t}.py)
  set_tests_properties(python.${t} PROPERTIES LABELS python ENVIRONMENT
    "PYTHONPATH=$<TARGET_FILE_DIR:glint_python>;PYTHONDONTWRITEBYTECODE=1;GLINT_PY_MODULE=$<TARGET_FILE:glint_python>;GLINT_PY_REFERENCE=$<TARGET_FILE:glint_py_reference>;GLINT_VERSION=${glint_VERSION};GLINT_SOURCE_DIR=${PROJECT_SOURCE_DIR};GLINT_BUILD_DIR=${PROJECT_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND};${glint_pytest_sanitizer_env}")
endforeach()
set_tests_properties(python.test_agreement python.test_mesh PROPERTIES COST 60)
