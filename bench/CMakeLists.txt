find_package(benchmark REQUIRED CONFIG)
add_executable(glint_bench main.cpp bench_detect.cpp bench_baselines.cpp bench_index.cpp bench_mesh.cpp flat_culling.cpp
               naive.cpp)
find_package(TBB REQUIRED CONFIG)
target_link_libraries(glint_bench PRIVATE glint::glint glint_scene glint_mesh_io benchmark::benchmark TBB::tbb)
target_compile_definitions(glint_bench PRIVATE GLINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(glint_bench PRIVATE -O3)
# Smoke test: every benchmark once on the smallest size, no timing asserted.
if(GLINT_BUILD_TESTS)
  add_test(NAME bench_smoke COMMAND glint_bench --benchmark_filter=/1024$|index/.*/61440$ --benchmark_min_time=0)
endif()
