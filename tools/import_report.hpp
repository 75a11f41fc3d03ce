// How the tool speaks about an imported scene: its notes on stderr, the
// counts and the material list in JSON and text, `glint info MESH`, and which
// exponent each material gets (docs/materials.md §4).
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "mesh_io.hpp"

namespace glint::tools {

// main.cpp's --shininess default (render, and place without --shininess).
inline constexpr double kDefaultShininess = 128.0;

// The exponent the tool uses for a material: --shininess when the user gave
// it (it overrides every material), else the one the file gives the material,
// else `fallback`.
struct ShininessChoice {
  std::optional<double> given;
  double fallback = kDefaultShininess;
  double of(const Material&) const;
  // "--shininess", "default", or the material's ShininessSource.
  std::string source_of(const Material&) const;
};

// load_mesh for the tool: a MeshError becomes a UsageError; what the import
// changed or left out is said on stderr, one line each (generated normals,
// each dropped instance with its reason, meshes no node draws).
LoadedMesh load_for_tool(const std::string& path);

// "3 meshes, 7 instances, 2 materials" (and the dropped instances, if any).
std::string scene_summary(const LoadedMesh&);

// Adds "meshes", "instances", "dropped_instances", "unreferenced_meshes"
// (counts) and "materials" (one object per material: name, triangles,
// shininess, shininess_source, and the file's parameter) to `j`.
void add_scene_json(nlohmann::json& j, const LoadedMesh&, const ShininessChoice&);

// Triangles per material (index: LoadedMesh::materials).
std::vector<std::size_t> triangles_per_material(const LoadedMesh&);

// `glint info MESH`: the counts, the materials and every instance, as text.
void print_scene(const std::string& path, const LoadedMesh&, const ShininessChoice&);

}  // namespace glint::tools
