# The default scene: no dependency beyond GLM.
add_library(glint_scene STATIC default_scene.cpp)
target_include_directories(glint_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(glint_scene PUBLIC glm::glm)
target_compile_features(glint_scene PUBLIC cxx_std_20)

# Mesh import through assimp (Debian's libassimp-dev); GLINT_MESH_IO=OFF where
# the target has no assimp (CMakeLists.txt).
if(GLINT_MESH_IO)
find_package(assimp REQUIRED CONFIG)
# The glTF reference check reads the JSON itself (tools/gltf_check.hpp).
find_package(nlohmann_json REQUIRED CONFIG)
# A static library's private dependency is linked by whoever links it (the
# tests, the fuzzers), in other folders: make the imported targets global.
set_target_properties(assimp::assimp nlohmann_json::nlohmann_json PROPERTIES IMPORTED_GLOBAL TRUE)
add_library(glint_mesh_io STATIC mesh_io.cpp scene_import.cpp import_files.cpp gltf_check.cpp ply_check.cpp obj_check.cpp)
target_link_libraries(glint_mesh_io PUBLIC glint_scene PRIVATE assimp::assimp nlohmann_json::nlohmann_json)
endif()

if(GLINT_BUILD_TOOLS)
  find_package(CLI11 REQUIRED CONFIG)
  find_package(nlohmann_json REQUIRED CONFIG)
  find_package(PNG REQUIRED)
  set_target_properties(PNG::PNG PROPERTIES IMPORTED_GLOBAL TRUE)
  # The render demo (docs/render.md): Embree 3 for visibility (Debian's
  # libembree-dev), oneTBB for threads (libtbb-dev; Embree's tasking system).
  # meshoptimizer (libmeshoptimizer-dev) puts the mesh in locality order. The
  # tests link glint_render from another folder: the imported targets must
  # be global (unless a parent folder found them already).
  find_package(embree 3 REQUIRED CONFIG)
  set_target_properties(embree PROPERTIES IMPORTED_GLOBAL TRUE)
  if(NOT TARGET TBB::tbb)
    find_package(TBB REQUIRED CONFIG)
    set_target_properties(TBB::tbb PROPERTIES IMPORTED_GLOBAL TRUE)
  endif()
  if(NOT TARGET meshoptimizer::meshoptimizer)
    find_package(meshoptimizer REQUIRED CONFIG)
    set_target_properties(meshoptimizer::meshoptimizer PROPERTIES IMPORTED_GLOBAL TRUE)
  endif()
  add_library(glint_render STATIC visibility.cpp lighting.cpp render.cpp render_frame.cpp
              render_images.cpp font.cpp)
  target_link_libraries(glint_render PUBLIC glint::glint glint_scene embree TBB::tbb PRIVATE xsimd meshoptimizer::meshoptimizer)
  # Both shading passes must round alike (docs/render.md §3): no contraction
  # into FMA, on any target.
  set_source_files_properties(render.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
  add_executable(glint_tool main.cpp commands.cpp import_report.cpp cmd_render.cpp render_report.cpp png.cpp
                 truth.cpp cmd_figure.cpp svg.cpp raster.cpp figures/plane.cpp figures/construction.cpp
                 figures/projection.cpp figures/miss.cpp figures/placements.cpp figures/accuracy.cpp)
  # The figures evaluate the reference's inline formulas (kernels/reference)
  # and the oracle: they must round exactly as the library does.
  set_source_files_properties(truth.cpp figures/plane.cpp figures/construction.cpp figures/projection.cpp
                              figures/miss.cpp figures/placements.cpp figures/accuracy.cpp
                              PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
  set_target_properties(glint_tool PROPERTIES OUTPUT_NAME glint)
  target_link_libraries(glint_tool PRIVATE glint::glint glint_render glint_mesh_io CLI11::CLI11 nlohmann_json::nlohmann_json PNG::PNG)
  target_compile_definitions(glint_tool PRIVATE GLINT_TOOL_BUILD_TYPE="$<IF:$<CONFIG:>,unspecified,$<CONFIG>>")
endif()
