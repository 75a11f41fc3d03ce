// Mesh import for the glint tool: any format assimp reads (OBJ, PLY, OFF,
// STL, glTF, Collada, FBX, ...), its scene graph flattened into world-space
// triangles, with each triangle's material (docs/import.md).
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "default_scene.hpp"
#include "shininess.hpp"

namespace glint::tools {

// A file that is missing, unreadable, unparsable or holds no triangles.
struct MeshError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A material some imported triangle uses, and the Blinn-Phong exponent the
// file gives it (docs/materials.md).
struct Material {
  std::string name;
  std::uint32_t file_index = 0;  // its index in the file's material list (assimp's)
  ShininessSource source = ShininessSource::none;
  float parameter = 0;  // what the file states: the exponent, the roughness or the glossiness factor
  float shininess = 0;  // the exponent derived from it (> 0, finite); 0 when source is none
};

// One mesh drawn by one node: triangles [first_triangle, first_triangle + triangles).
struct Instance {
  std::string node, mesh;  // their names in the file
  std::uint32_t mesh_index = 0;  // in the file's mesh list (assimp's, after splitting by primitive type)
  std::uint32_t material = 0;    // index into LoadedMesh::materials
  std::uint32_t first_triangle = 0, triangles = 0;
  bool mirrored = false;  // the world matrix has a negative determinant: winding reversed
};

// A (node, mesh) pair whose world matrix cannot place triangles: a zero or
// near-zero scale, a non-finite or projective matrix, or positions beyond
// float range (docs/import.md §2). Its triangles are not imported.
struct DroppedInstance {
  std::string node, mesh;
  std::uint32_t triangles = 0;
  std::string reason;
};

struct LoadedMesh {
  Mesh mesh;  // every instance's triangles in world space (see load_mesh)
  std::vector<std::uint32_t> triangle_material;  // per triangle: its index into `materials`
  std::vector<Material> materials;               // the materials imported triangles use, in file order
  std::vector<Instance> instances;               // in triangle order; they tile the triangles
  std::vector<DroppedInstance> dropped;
  std::uint32_t meshes = 0;               // distinct meshes that instances draw
  std::uint32_t unreferenced_meshes = 0;  // meshes with triangles that no node draws (not imported)
  // Vertices without a usable normal in the file (none, zero or not
  // finite), which got area-weighted smooth ones; normals_generated when any.
  std::size_t generated_normals = 0;
  bool normals_generated = false;
};

// The scene's triangles in world space (docs/import.md §1): the node tree
// walked from the root depth first (children, and each node's meshes, in file
// order), every mesh a node references transformed by the node's world matrix
// (the product of its ancestors' matrices and its own): positions by the
// matrix, normals by the inverse transpose of its 3x3 part, unit length (a
// normal already unit to float precision is kept as rounded; a zero or
// non-finite one counts as missing); a mirroring matrix (negative determinant)
// reverses each triangle's winding so it stays front-facing; a mesh k nodes
// reference appears k times. Meshes no node references are not imported
// (counted in unreferenced_meshes); degenerate matrices drop their instance
// (listed in `dropped`, docs/import.md §2). Each mesh's faces in order,
// polygons fan-triangulated by assimp, points and lines dropped.
// assimp runs in a child process, so a file that makes it abort, crash or
// hang (stopped after GLINT_IMPORT_TIMEOUT seconds, default 120) or run out
// of its address space (GLINT_IMPORT_MAX_MEMORY_MB, default half the
// physical memory; docs/import.md) is reported as a MeshError, never a
// crash, a hang or the machine's memory taken. Only a regular file is
// opened (a FIFO would block). The caller must not
// hold locks another thread needs across the call (fork).
// Vertex normals come from the file; vertices without a usable one get
// area-weighted smooth normals computed in world space (smooth_normals()). Throws
// MeshError, also when no triangle is left or instancing expands past
// GLINT_IMPORT_MAX_TRIANGLES (default 10^8).
LoadedMesh load_mesh(const std::string& path);
// The same from bytes in memory; `extension` (e.g. "obj", "ply", "stl",
// "gltf", "dae") tells assimp the format. Files the bytes refer to (a glTF's
// external buffers) cannot be read: data: URIs and .glb work.
LoadedMesh load_mesh_from_memory(std::span<const std::uint8_t> bytes, const std::string& extension);

// A mesh built in code as a LoadedMesh: one mesh, one instance (node and mesh
// named `name`), one material of that name stating no shininess.
LoadedMesh single_mesh(Mesh mesh, const std::string& name);

}  // namespace glint::tools
