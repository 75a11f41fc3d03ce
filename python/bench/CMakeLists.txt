# The Python call overhead against the C++ call (python/bench/call_overhead.py
# runs both on the same triangles). With the tests, a smoke run: every case
# once on 1024 triangles, nothing timed or asserted about time.
find_package(benchmark REQUIRED CONFIG)
add_executable(glint_py_bench_cpp cpp_calls.cpp)
target_link_libraries(glint_py_bench_cpp PRIVATE glint::glint benchmark::benchmark)
target_compile_options(glint_py_bench_cpp PRIVATE -O3)
if(GLINT_BUILD_TESTS)
  add_test(NAME python.bench_smoke
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/call_overhead.py --smoke --cpp $<TARGET_FILE:glint_py_bench_cpp>)
  set_tests_properties(python.bench_smoke PROPERTIES LABELS python ENVIRONMENT
    "PYTHONPATH=$<TARGET_FILE_DIR:glint_python>;PYTHONDONTWRITEBYTECODE=1")
endif()
