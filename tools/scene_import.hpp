// The scene graph of an assimp scene flattened into world-space triangles
// (docs/import.md §1 and §2): the half of mesh import that runs in the importer's
// child process (tools/mesh_io.cpp), before normal generation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "mesh_io.hpp"

struct aiScene;

namespace glint::tools {

// What the importer child sends back: LoadedMesh's fields, normals as the
// file gave them (transformed), with a flag per vertex saying whether it had one.
struct Imported {
  std::vector<glm::vec3> positions, normals;
  std::vector<std::uint8_t> has_normal;
  std::vector<std::uint32_t> indices;
  std::vector<std::uint32_t> triangle_material;
  std::vector<Material> materials;
  std::vector<Instance> instances;
  std::vector<DroppedInstance> dropped;
  std::uint32_t meshes = 0, unreferenced_meshes = 0;
};

// Walks the node tree from the root, depth first, children and each node's
// meshes in file order, accumulating world matrices in double precision;
// every (node, mesh with triangles) pair becomes one Instance. Throws
// MeshError for a scene assimp could not read, one without triangles, a node
// "tree" that reaches a node twice, or more triangles than
// max_import_triangles() after instancing.
Imported flatten_scene(const aiScene* scene, const std::string& what, const char* assimp_error);

// GLINT_IMPORT_MAX_TRIANGLES, default 100,000,000: instancing multiplies a
// small file's triangles, and the import refuses to expand past this.
std::uint64_t max_import_triangles();

}  // namespace glint::tools
