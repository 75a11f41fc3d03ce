// The node tree flattened into world space (docs/import.md §1 and §2).
//
// Not aiProcess_PreTransformVertices: assimp 5.2's step does transform
// positions, normals by the inverse transpose and flip the winding of
// mirrored meshes, but (1) a singular node matrix gives NaN normals (its
// aiMatrix4x4::Inverse() fills a singular matrix with NaN), where glint must
// drop the instance and say so; (2) it accumulates the world matrices in
// float; (3) it merges meshes by material, losing the instances and meshes
// that the tool reports. This walk does all of it in one pass, in double.
#include "scene_import.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <unordered_set>

#include <assimp/material.h>
#include <assimp/scene.h>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "printable.hpp"

namespace glint::tools {

std::uint64_t max_import_triangles() {
  const char* v = std::getenv("GLINT_IMPORT_MAX_TRIANGLES");
  const unsigned long long n = v && *v ? std::strtoull(v, nullptr, 10) : 0;
  return n > 0 ? n : 100'000'000ull;
}

namespace {

std::string name_of(const aiString& s, const char* unnamed) { return s.length ? std::string(s.C_Str()) : unnamed; }

// assimp's matrices are row-major (a1..a4 the first row); glm's column-major.
glm::dmat4 to_double(const aiMatrix4x4& a) {
  glm::dmat4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[c][r] = a[r][c];
  return m;
}

// A node's world matrix, checked, with what transforms its normals: the
// columns of the inverse transpose of the 3x3 part A times det(A), which are
// the cross products of A's columns (no division), and the sign of det(A).
struct WorldTransform {
  glm::dmat4 m;
  glm::dvec3 normal_columns[3];
  bool mirrored = false;
  std::string unusable;  // why it cannot place triangles; empty when it can
};

// docs/import.md §2: A's columns must span a volume larger than this fraction
// of the box their lengths span, |det A| / (|a0| |a1| |a2|) (1 for any
// rotation and scale, 0 for a zero scale): below float epsilon the matrix is
// singular to the precision of the floats it came from.
constexpr double kMinVolumeRatio = 0x1p-24;

WorldTransform check(const glm::dmat4& m) {
  WorldTransform p;
  p.m = m;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) {
        p.unusable = "its world matrix is not finite";
        return p;
      }
  if (std::abs(m[0][3]) + std::abs(m[1][3]) + std::abs(m[2][3]) + std::abs(m[3][3] - 1.0) > 1e-6) {
    p.unusable = "its world matrix is projective (bottom row not 0 0 0 1)";
    return p;
  }
  const glm::dvec3 a0(m[0]), a1(m[1]), a2(m[2]);
  p.normal_columns[0] = glm::cross(a1, a2);
  p.normal_columns[1] = glm::cross(a2, a0);
  p.normal_columns[2] = glm::cross(a0, a1);
  const double det = glm::dot(a0, p.normal_columns[0]);
  const double box = glm::length(a0) * glm::length(a1) * glm::length(a2);
  const double ratio = box > 0.0 ? std::abs(det) / box : 0.0;  // (a zero-length axis: 0, not 0/0)
  if (!(ratio > kMinVolumeRatio) || !std::isfinite(det)) {
    char shown[32];
    std::snprintf(shown, sizeof shown, "%.3g", ratio);
    p.unusable = std::string("its world matrix is singular (a zero or near-zero scale: volume ratio ") + shown + ")";
    return p;
  }
  p.mirrored = det < 0;
  return p;
}

// docs/import.md §1: unit length; a normal unit to float precision (as
// rounded) is kept, so that importing a flattened file again changes no bit.
glm::vec3 unit_normal(const glm::dvec3& v) {
  const glm::vec3 rounded(v);
  const double rounded_squared = glm::dot(glm::dvec3(rounded), glm::dvec3(rounded));
  if (std::abs(rounded_squared - 1.0) <= 0x1p-21) return rounded;
  const double length = glm::length(v);
  if (!std::isfinite(length) || !(length > 0.0)) return glm::vec3(0.0f);
  return glm::vec3(v / length);
}

// docs/materials.md §1: the first of glossiness, roughness, a stated
// exponent > 0 that the material has and that is usable.
Material read_material(const aiMaterial* mat, std::uint32_t index) {
  Material out;
  out.file_index = index;
  aiString name;
  out.name = mat && mat->Get(AI_MATKEY_NAME, name) == AI_SUCCESS ? name_of(name, "") : "";
  if (out.name.empty()) out.name = "material " + std::to_string(index);
  if (!mat) return out;
  float value = 0;
  if (mat->Get(AI_MATKEY_GLOSSINESS_FACTOR, value) == AI_SUCCESS && std::isfinite(value)) {
    out.source = ShininessSource::glossiness;
    out.parameter = value;
    out.shininess = float(shininess_from_glossiness(value));
  } else if (mat->Get(AI_MATKEY_ROUGHNESS_FACTOR, value) == AI_SUCCESS && std::isfinite(value)) {
    out.source = ShininessSource::roughness;
    out.parameter = value;
    out.shininess = float(shininess_from_roughness(value));
  } else if (mat->Get(AI_MATKEY_SHININESS, value) == AI_SUCCESS && std::isfinite(value) && value > 0) {
    out.source = ShininessSource::stated;
    out.parameter = out.shininess = value;
  }
  return out;
}

// A face that is a triangle (points and lines of a mixed mesh are not).
bool is_triangle(const aiFace& face) { return face.mNumIndices == 3 && face.mIndices; }

std::uint32_t triangle_count(const aiMesh* mesh) {
  if (!mesh || !(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || mesh->mNumVertices == 0 || !mesh->mVertices ||
      !mesh->mFaces)
    return 0;
  std::uint32_t n = 0;
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) n += is_triangle(mesh->mFaces[f]);
  return n;
}

struct PendingInstance {
  const aiNode* node;
  std::uint32_t mesh;
  WorldTransform placement;
};

// Pass 1: every (node, mesh) pair with its checked world matrix, in walk order.
std::vector<PendingInstance> walk(const aiScene* scene, const std::vector<std::uint32_t>& triangles,
                                  const std::string& what) {
  std::vector<PendingInstance> out;
  std::unordered_set<const aiNode*> seen;
  // Explicit stack, children pushed in reverse: depth first in file order
  // without recursion (a hostile file may nest deeply).
  std::vector<std::pair<const aiNode*, glm::dmat4>> stack{{scene->mRootNode, glm::dmat4(1.0)}};
  while (!stack.empty()) {
    const auto [node, parent] = stack.back();
    stack.pop_back();
    if (!seen.insert(node).second) throw MeshError(what + ": cannot parse: the node tree reaches a node twice");
    const glm::dmat4 world = parent * to_double(node->mTransformation);
    const WorldTransform placement = check(world);
    if (node->mNumMeshes && !node->mMeshes) throw MeshError(what + ": cannot parse: a node without its mesh list");
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      const std::uint32_t m = node->mMeshes[k];
      if (m >= scene->mNumMeshes) throw MeshError(what + ": cannot parse: a node references a missing mesh");
      if (triangles[m] > 0) out.push_back({node, m, placement});
    }
    if (node->mNumChildren && !node->mChildren) throw MeshError(what + ": cannot parse: a node without its children");
    for (unsigned c = node->mNumChildren; c-- > 0;) {
      if (!node->mChildren[c]) throw MeshError(what + ": cannot parse: a null child node");
      stack.emplace_back(node->mChildren[c], world);
    }
  }
  return out;
}

// The vertices a mesh's triangles use, ascending, when it has more than
// three a triangle; empty (every vertex) otherwise. Each instance copies
// its mesh's vertices, so a 1 KB glTF whose one triangle sits in a sparse
// accessor of 2^22 zero vertices, drawn by ten nodes, made 42M vertices
// (gigabytes in both processes) for 10 triangles; a mesh of at most three
// vertices a triangle keeps them all, in order, as before.
std::vector<std::uint32_t> used_vertices(const aiMesh* mesh, std::uint32_t triangles, const std::string& what) {
  if (std::uint64_t(mesh->mNumVertices) <= 3 * std::uint64_t(triangles)) return {};
  std::vector<std::uint32_t> used;
  used.reserve(3 * std::size_t(triangles));
  for (unsigned f = 0; f < mesh->mNumFaces; ++f)
    if (is_triangle(mesh->mFaces[f]))
      for (int k = 0; k < 3; ++k) {
        if (mesh->mFaces[f].mIndices[k] >= mesh->mNumVertices) throw MeshError(what + ": face index out of range");
        used.push_back(mesh->mFaces[f].mIndices[k]);
      }
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  return used;
}

// Pass 2: one instance's triangles, appended in world space: the vertices
// `used` lists (all of them when it is empty), in order.
bool append_instance(Imported& out, const aiMesh* mesh, const std::vector<std::uint32_t>& used,
                     const WorldTransform& p, std::uint32_t material, const std::string& what) {
  const std::size_t base = out.positions.size();
  const std::size_t count = used.empty() ? mesh->mNumVertices : used.size();
  for (std::size_t u = 0; u < count; ++u) {
    const unsigned v = used.empty() ? unsigned(u) : used[u];
    const aiVector3D& q = mesh->mVertices[v];
    // A finite vertex the matrix sends beyond float range drops the
    // instance; a vertex the file itself gives as non-finite passes through
    // as the file gives it, as without a scene graph (through the matrix,
    // even the identity, 0 x inf made its other coordinates NaN).
    const bool finite_in = std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
    const glm::vec3 position = finite_in ? glm::vec3(p.m * glm::dvec4(q.x, q.y, q.z, 1.0)) : glm::vec3(q.x, q.y, q.z);
    if (finite_in && !(std::isfinite(position.x) && std::isfinite(position.y) && std::isfinite(position.z))) {
      out.positions.resize(base), out.normals.resize(base), out.has_normal.resize(base);
      return false;
    }
    out.positions.push_back(position);
    // A normal that is zero or not finite is no normal: assimp fills zeros
    // for the faces of an OBJ that give none when others do, and shading
    // with (0,0,0) renders the triangle black (docs/import.md §1, "Missing
    // normals").
    const aiVector3D* n = mesh->mNormals ? &mesh->mNormals[v] : nullptr;
    const bool usable = n && std::isfinite(n->x) && std::isfinite(n->y) && std::isfinite(n->z) &&
                        (n->x != 0 || n->y != 0 || n->z != 0);
    if (usable) {
      const glm::dvec3 turned = double(n->x) * p.normal_columns[0] + double(n->y) * p.normal_columns[1] +
                                double(n->z) * p.normal_columns[2];
      out.normals.push_back(unit_normal(p.mirrored ? -turned : turned));
    } else {
      out.normals.emplace_back(0.0f);
    }
    out.has_normal.push_back(usable);
  }
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    const aiFace& face = mesh->mFaces[f];
    if (!is_triangle(face)) continue;
    for (int k : {0, p.mirrored ? 2 : 1, p.mirrored ? 1 : 2}) {
      const std::uint32_t v = face.mIndices[k];
      if (v >= mesh->mNumVertices) throw MeshError(what + ": face index out of range");
      const std::size_t at = used.empty() ? v : std::size_t(std::lower_bound(used.begin(), used.end(), v) - used.begin());
      out.indices.push_back(std::uint32_t(base + at));
    }
    out.triangle_material.push_back(material);
  }
  return true;
}

}  // namespace

Imported flatten_scene(const aiScene* scene, const std::string& what, const char* assimp_error) {
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw MeshError(what + ": cannot parse: " + (assimp_error && *assimp_error ? assimp_error : "unknown format"));
  std::vector<std::uint32_t> triangles(scene->mNumMeshes);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) triangles[m] = triangle_count(scene->mMeshes[m]);
  const std::vector<PendingInstance> pending = walk(scene, triangles, what);

  Imported out;
  std::vector<std::vector<std::uint32_t>> used(scene->mNumMeshes);
  std::vector<std::uint8_t> used_known(scene->mNumMeshes, 0);
  std::uint64_t total = 0, vertices = 0;
  for (const PendingInstance& i : pending) {
    if (!i.placement.unusable.empty()) continue;
    if (!used_known[i.mesh]) used[i.mesh] = used_vertices(scene->mMeshes[i.mesh], triangles[i.mesh], what), used_known[i.mesh] = 1;
    total += triangles[i.mesh];
    vertices += used[i.mesh].empty() ? scene->mMeshes[i.mesh]->mNumVertices : used[i.mesh].size();
  }
  if (total > max_import_triangles())
    throw MeshError(what + ": its instances expand to " + std::to_string(total) + " triangles, more than " +
                    std::to_string(max_import_triangles()) + " (GLINT_IMPORT_MAX_TRIANGLES)");
  if (vertices > std::numeric_limits<std::uint32_t>::max()) throw MeshError(what + ": too many vertices");

  // Triangles first labelled with the file's material index; the table
  // (the materials some imported triangle uses, in file order) comes after.
  out.positions.reserve(vertices), out.normals.reserve(vertices), out.has_normal.reserve(vertices);
  out.indices.reserve(3 * total), out.triangle_material.reserve(total);
  std::vector<std::uint8_t> referenced(scene->mNumMeshes, 0), drawn(scene->mNumMeshes, 0);
  for (const PendingInstance& i : pending) {
    const aiMesh* mesh = scene->mMeshes[i.mesh];
    referenced[i.mesh] = 1;
    if (mesh->mMaterialIndex >= scene->mNumMaterials)
      throw MeshError(what + ": cannot parse: a mesh references a missing material");
    const std::string node = name_of(i.node->mName, "(unnamed node)");
    const std::string mesh_name = name_of(mesh->mName, "(unnamed mesh)");
    std::string unusable = i.placement.unusable;
    const std::uint32_t first = std::uint32_t(out.triangle_material.size());
    if (unusable.empty() && !append_instance(out, mesh, used[i.mesh], i.placement, mesh->mMaterialIndex, what))
      unusable = "it places vertices beyond float range";
    if (!unusable.empty()) {
      out.dropped.push_back({node, mesh_name, triangles[i.mesh], unusable});
      continue;
    }
    drawn[i.mesh] = 1;
    out.instances.push_back(
        {node, mesh_name, i.mesh, mesh->mMaterialIndex, first, triangles[i.mesh], i.placement.mirrored});
  }
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    out.meshes += drawn[m];
    out.unreferenced_meshes += !referenced[m] && triangles[m] > 0;
  }
  std::vector<std::uint32_t> slot(scene->mNumMaterials, UINT32_MAX);
  for (const Instance& i : out.instances) slot[i.material] = 0;
  for (std::uint32_t m = 0; m < scene->mNumMaterials; ++m)
    if (slot[m] == 0) {
      slot[m] = std::uint32_t(out.materials.size());
      out.materials.push_back(read_material(scene->mMaterials ? scene->mMaterials[m] : nullptr, m));
    }
  for (std::uint32_t& m : out.triangle_material) m = slot[m];
  for (Instance& i : out.instances) i.material = slot[i.material];
  if (out.indices.empty()) {
    if (!out.dropped.empty())
      throw MeshError(what + ": no triangles: every instance was dropped (node '" + printable(out.dropped[0].node) + "': " +
                      out.dropped[0].reason + ")");
    throw MeshError(what + ": no triangles");
  }
  return out;
}

}  // namespace glint::tools
