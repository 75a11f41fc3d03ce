// flatten_scene (tools/scene_import.hpp) on assimp scenes built in memory:
// the structures no file reader of ours produces but a hostile or buggy one
// could (a node reached twice, null children, indices out of range, NaN
// matrices, meshes no node draws), the instancing limit, and which material
// key wins (docs/materials.md §1).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include <assimp/material.h>
#include <assimp/scene.h>

#include "tools/scene_import.hpp"

namespace {

using glint::tools::flatten_scene;
using glint::tools::Imported;
using glint::tools::MeshError;
using glint::tools::ShininessSource;

aiMesh* triangle_mesh(unsigned material = 0) {
  auto* m = new aiMesh();
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = 3;
  m->mVertices = new aiVector3D[3]{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m->mNormals = new aiVector3D[3]{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  m->mNumFaces = 1;
  m->mFaces = new aiFace[1];
  m->mFaces[0].mNumIndices = 3;
  m->mFaces[0].mIndices = new unsigned[3]{0, 1, 2};
  m->mMaterialIndex = material;
  return m;
}

// A scene with `meshes` one-triangle meshes, one material, and a root node.
std::unique_ptr<aiScene> scene_with(unsigned meshes) {
  auto s = std::make_unique<aiScene>();
  s->mRootNode = new aiNode("root");
  s->mNumMeshes = meshes;
  s->mMeshes = new aiMesh*[meshes];
  for (unsigned k = 0; k < meshes; ++k) s->mMeshes[k] = triangle_mesh();
  s->mNumMaterials = 1;
  s->mMaterials = new aiMaterial*[1]{new aiMaterial()};
  return s;
}

void draw(aiNode* node, std::initializer_list<unsigned> meshes) {
  node->mNumMeshes = unsigned(meshes.size());
  node->mMeshes = new unsigned[meshes.size()];
  std::copy(meshes.begin(), meshes.end(), node->mMeshes);
}

aiNode* add_child(aiNode* parent, const char* name) {
  aiNode* child = new aiNode(name);
  aiNode** children = new aiNode*[parent->mNumChildren + 1];
  std::copy(parent->mChildren, parent->mChildren + parent->mNumChildren, children);
  children[parent->mNumChildren] = child;
  delete[] parent->mChildren;
  parent->mChildren = children;
  parent->mNumChildren += 1;
  child->mParent = parent;
  return child;
}

std::string error_of(const aiScene* s) {
  try {
    flatten_scene(s, "test", nullptr);
  } catch (const MeshError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("flatten_scene: a mesh no node draws is counted, not imported") {
  auto s = scene_with(2);
  draw(s->mRootNode, {1});
  const Imported r = flatten_scene(s.get(), "test", nullptr);
  CHECK(r.indices.size() == 3);
  CHECK(r.meshes == 1);
  CHECK(r.unreferenced_meshes == 1);
  REQUIRE(r.instances.size() == 1);
  CHECK(r.instances[0].mesh_index == 1);
}

TEST_CASE("flatten_scene: hostile node structures are errors, not crashes or hangs") {
  {
    auto s = scene_with(1);
    aiNode* a = add_child(s->mRootNode, "a");
    draw(a, {0});
    add_child(s->mRootNode, "placeholder");
    delete s->mRootNode->mChildren[1];
    s->mRootNode->mChildren[1] = a;  // reached twice
    CHECK(error_of(s.get()).find("reaches a node twice") != std::string::npos);
    s->mRootNode->mNumChildren = 1;  // one owner for the destructor
  }
  {
    auto s = scene_with(1);
    add_child(s->mRootNode, "a");
    delete s->mRootNode->mChildren[0];
    s->mRootNode->mChildren[0] = nullptr;
    CHECK(error_of(s.get()).find("null child") != std::string::npos);
  }
  {
    auto s = scene_with(1);
    draw(s->mRootNode, {0, 7});
    CHECK(error_of(s.get()).find("missing mesh") != std::string::npos);
  }
  {
    auto s = scene_with(1);
    s->mMeshes[0]->mMaterialIndex = 3;
    draw(s->mRootNode, {0});
    CHECK(error_of(s.get()).find("missing material") != std::string::npos);
  }
  {
    auto s = scene_with(1);
    s->mMeshes[0]->mFaces[0].mIndices[2] = 3;
    draw(s->mRootNode, {0});
    CHECK(error_of(s.get()).find("out of range") != std::string::npos);
  }
  CHECK(error_of(nullptr).find("cannot parse") != std::string::npos);
}

TEST_CASE("flatten_scene: NaN and zero matrices drop their instance; deep nesting; the instancing limit") {
  auto s = scene_with(1);
  aiNode* bad = add_child(s->mRootNode, "nan");
  bad->mTransformation.a2 = NAN;
  draw(bad, {0});
  aiNode* zero = add_child(s->mRootNode, "zero");
  zero->mTransformation.b2 = 0;
  draw(zero, {0});
  aiNode* deep = s->mRootNode;
  for (int level = 0; level < 5000; ++level) {
    deep = add_child(deep, "level");
    deep->mTransformation.a4 = 0.001f;  // translate x by 1/1000 per level
  }
  draw(deep, {0});
  const Imported r = flatten_scene(s.get(), "test", nullptr);
  REQUIRE(r.dropped.size() == 2);
  CHECK(r.dropped[0].reason.find("not finite") != std::string::npos);
  CHECK(r.dropped[1].reason.find("singular") != std::string::npos);
  // A zero-length axis is a volume ratio of 0, not 0/0 (it printed "-nan").
  CHECK(r.dropped[1].reason.find("volume ratio 0)") != std::string::npos);
  REQUIRE(r.instances.size() == 1);
  CHECK(r.positions[0].x == doctest::Approx(5.0).epsilon(1e-4));
  for (const auto& n : r.normals) CHECK(n == glm::vec3(0, 0, 1));

  auto many = scene_with(1);
  for (int k = 0; k < 5; ++k) draw(add_child(many->mRootNode, "copy"), {0});
  CHECK(flatten_scene(many.get(), "test", nullptr).indices.size() == 15);
  ::setenv("GLINT_IMPORT_MAX_TRIANGLES", "4", 1);
  const std::string e = error_of(many.get());
  ::unsetenv("GLINT_IMPORT_MAX_TRIANGLES");
  CHECK(e.find("expand to 5 triangles") != std::string::npos);
}

// docs/import.md §2: a bottom row other than 0 0 0 1 is projective, and a
// homogeneous scale (d4 != 1) is as projective as a perspective row: the
// affine transform of the vertices would ignore it. A finite matrix that
// sends a finite vertex beyond float range drops its instance; a vertex the
// file itself gives as non-finite passes through (as without a scene graph),
// under any matrix.
TEST_CASE("flatten_scene: a homogeneous scale is projective; only the matrix's own overflow drops an instance") {
  auto s = scene_with(2);
  s->mMeshes[1]->mVertices[2] = aiVector3D(NAN, 0, 0);  // the file's own NaN vertex
  aiNode* scaled = add_child(s->mRootNode, "homogeneous");
  scaled->mTransformation.d4 = 2;
  draw(scaled, {0});
  aiNode* huge = add_child(s->mRootNode, "huge");
  huge->mTransformation.a1 = 1e38f, huge->mTransformation.b2 = 1e38f, huge->mTransformation.c3 = 1e38f;
  huge->mTransformation.a4 = 1e38f;  // with grow's 10: (1, 0, 0) goes to 1.1e39, past float range
  aiNode* grow = add_child(huge, "grow");
  grow->mTransformation.a1 = 10, grow->mTransformation.b2 = 10, grow->mTransformation.c3 = 10;
  draw(grow, {0});
  aiNode* plain = add_child(s->mRootNode, "plain");
  draw(plain, {1});
  const Imported r = flatten_scene(s.get(), "test", nullptr);
  REQUIRE(r.dropped.size() == 2);
  CHECK(r.dropped[0].node == "homogeneous");
  CHECK(r.dropped[0].reason.find("projective") != std::string::npos);
  CHECK(r.dropped[1].node == "grow");
  CHECK(r.dropped[1].reason.find("beyond float range") != std::string::npos);
  REQUIRE(r.instances.size() == 1);
  CHECK(r.instances[0].node == "plain");
  REQUIRE(r.positions.size() == 3);
  CHECK(std::isnan(r.positions[2].x));
}

// The instancing limit counts the triangles that would be imported: a
// dropped instance's do not count.
TEST_CASE("flatten_scene: dropped instances do not count towards the instancing limit") {
  auto s = scene_with(1);
  aiNode* zero = add_child(s->mRootNode, "zero");
  zero->mTransformation.b2 = 0;  // singular: dropped
  draw(zero, {0});
  draw(add_child(s->mRootNode, "kept"), {0});
  ::setenv("GLINT_IMPORT_MAX_TRIANGLES", "1", 1);
  const std::string e = error_of(s.get());
  ::unsetenv("GLINT_IMPORT_MAX_TRIANGLES");
  CHECK(e == "");
}

TEST_CASE("flatten_scene: glossiness, then roughness, then a stated exponent > 0, else none") {
  auto s = scene_with(4);
  delete s->mMaterials[0];
  delete[] s->mMaterials;
  s->mNumMaterials = 5;
  s->mMaterials = new aiMaterial*[5];
  for (unsigned k = 0; k < 5; ++k) {
    s->mMaterials[k] = new aiMaterial();
    if (k < 4) s->mMeshes[k]->mMaterialIndex = k;
  }
  const float shininess = 20, zero = 0, roughness = 0.5f, nan = NAN, glossiness = 0.8f;
  s->mMaterials[0]->AddProperty(&shininess, 1, AI_MATKEY_SHININESS);
  s->mMaterials[0]->AddProperty(&roughness, 1, AI_MATKEY_ROUGHNESS_FACTOR);
  s->mMaterials[0]->AddProperty(&glossiness, 1, AI_MATKEY_GLOSSINESS_FACTOR);
  s->mMaterials[1]->AddProperty(&shininess, 1, AI_MATKEY_SHININESS);
  s->mMaterials[1]->AddProperty(&roughness, 1, AI_MATKEY_ROUGHNESS_FACTOR);
  s->mMaterials[2]->AddProperty(&shininess, 1, AI_MATKEY_SHININESS);
  s->mMaterials[2]->AddProperty(&nan, 1, AI_MATKEY_ROUGHNESS_FACTOR);
  s->mMaterials[3]->AddProperty(&zero, 1, AI_MATKEY_SHININESS);
  draw(s->mRootNode, {3, 2, 1, 0});
  const Imported r = flatten_scene(s.get(), "test", nullptr);
  REQUIRE(r.materials.size() == 4);  // material 4 is used by no mesh
  CHECK(r.materials[0].source == ShininessSource::glossiness);
  CHECK(r.materials[0].shininess == doctest::Approx(1248));
  CHECK(r.materials[1].source == ShininessSource::roughness);
  CHECK(r.materials[1].shininess == doctest::Approx(30));
  CHECK(r.materials[2].source == ShininessSource::stated);
  CHECK(r.materials[2].shininess == 20);
  CHECK(r.materials[3].source == ShininessSource::none);
  CHECK(r.materials[3].name == "material 3");
  // Triangles in the node's mesh order (3, 2, 1, 0), materials in file order.
  CHECK(r.triangle_material == std::vector<std::uint32_t>{3, 2, 1, 0});
}

TEST_CASE("flatten_scene: a mesh of more than three vertices a triangle keeps only the vertices its triangles use") {
  // A sparse accessor of 2^22 zero vertices, one triangle in it, drawn by
  // ten nodes, made 42M vertices (gigabytes) for 10 triangles. Here: 1000
  // vertices, two triangles sharing a corner, drawn twice, once mirrored.
  auto s = scene_with(1);
  aiMesh* m = s->mMeshes[0];
  delete[] m->mVertices, delete[] m->mNormals;
  m->mNumVertices = 1000;
  m->mVertices = new aiVector3D[1000];
  m->mNormals = new aiVector3D[1000];
  for (unsigned v = 0; v < 1000; ++v) m->mVertices[v] = aiVector3D(float(v), float(v % 7), 1.0f), m->mNormals[v] = aiVector3D(0, 0, 1);
  delete[] m->mFaces;
  m->mNumFaces = 2;
  m->mFaces = new aiFace[2];
  const unsigned corners[2][3] = {{900, 5, 17}, {17, 5, 999}};
  for (int f = 0; f < 2; ++f) {
    m->mFaces[f].mNumIndices = 3;
    m->mFaces[f].mIndices = new unsigned[3]{corners[f][0], corners[f][1], corners[f][2]};
  }
  draw(add_child(s->mRootNode, "plain"), {0});
  aiNode* mirror = add_child(s->mRootNode, "mirror");
  mirror->mTransformation = aiMatrix4x4(-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1);
  draw(mirror, {0});
  const Imported out = flatten_scene(s.get(), "test", nullptr);
  REQUIRE(out.positions.size() == 8);  // 4 used vertices, twice
  REQUIRE(out.indices.size() == 12);
  for (int instance = 0; instance < 2; ++instance)
    for (int f = 0; f < 2; ++f)
      for (int k = 0; k < 3; ++k) {
        // The mirrored instance's winding is reversed (corners 0, 2, 1).
        const int from = instance == 0 || k == 0 ? k : 3 - k;
        const aiVector3D want = m->mVertices[corners[f][from]];
        const glm::vec3 got = out.positions[out.indices[std::size_t(6 * instance + 3 * f + k)]];
        CHECK(got.x == (instance ? -want.x : want.x));
        CHECK(got.y == want.y);
        CHECK(got.z == want.z);
      }
  // Three vertices a triangle or fewer: every vertex, as the file has them.
  auto t = scene_with(1);
  draw(t->mRootNode, {0});
  CHECK(flatten_scene(t.get(), "test", nullptr).positions.size() == 3);
  // An index past the vertices is refused here as in the copy.
  m->mFaces[1].mIndices[2] = 1000;
  CHECK(error_of(s.get()) == "test: face index out of range");
}

TEST_CASE("flatten_scene: a vertex the file gives as non-finite passes through as it is") {
  // Through the matrix, even the identity, 0 x inf made the other
  // coordinates NaN; a scaled node must not move it either.
  for (const float scale : {1.0f, 2.0f}) {
    CAPTURE(scale);
    auto s = scene_with(1);
    s->mMeshes[0]->mVertices[1] = aiVector3D(INFINITY, 0.5f, -0.0f);
    s->mMeshes[0]->mVertices[2] = aiVector3D(0.0f, NAN, 3.0f);
    aiNode* n = add_child(s->mRootNode, "scaled");
    n->mTransformation = aiMatrix4x4(scale, 0, 0, 0, 0, scale, 0, 0, 0, 0, scale, 0, 0, 0, 0, 1);
    draw(n, {0});
    const Imported out = flatten_scene(s.get(), "test", nullptr);
    REQUIRE(out.positions.size() == 3);
    CHECK(out.positions[0] == glm::vec3(0.0f));
    CHECK(std::isinf(out.positions[1].x));
    CHECK(out.positions[1].y == 0.5f);
    CHECK(std::signbit(out.positions[1].z));
    CHECK(out.positions[2].x == 0.0f);
    CHECK(std::isnan(out.positions[2].y));
    CHECK(out.positions[2].z == 3.0f);
  }
}
