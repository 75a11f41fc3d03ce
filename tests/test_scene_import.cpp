// Scene-graph import (docs/import.md): the glTF scene of
// tests/support/scene_graph.hpp (one mesh, two primitives, drawn by nodes with
// translation, rotation, non-uniform scale, a mirror, a nested hierarchy, TRS
// nodes, a zero and an overflowing scale) against its independent
// flattening; normals' rounding; a Collada scene.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "glint/glint.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scene_graph.hpp"
#include "tools/mesh_io.hpp"
#include "tools/shininess.hpp"

namespace fs = std::filesystem;
using namespace glint::test::scene_graph;  // scratch(), run(), scene(), bytes_of()

using glint::test::Run;
using glint::test::slurp;

TEST_CASE("scene graph: triangles, bounds, unit outward normals, instances, materials") {
  const Scene& s = scene();
  const std::size_t per_instance = s.parts[0].indices.size() / 3 + s.parts[1].indices.size() / 3;
  REQUIRE(per_instance == 128);
  REQUIRE(s.flat.centres.size() == 2 * kDrawn);
  const glint::tools::LoadedMesh m = glint::tools::load_mesh(s.gltf.string());
  const auto& mesh = m.mesh;
  const std::size_t n = mesh.indices.size() / 3;
  CHECK(n == kDrawn * per_instance);
  CHECK(m.triangle_material.size() == n);
  CHECK_FALSE(m.normals_generated);
  CHECK(m.meshes == 2);  // the ellipsoid's two primitives; "lone" is drawn by no node
  CHECK(m.unreferenced_meshes == 0);  // assimp's glTF reader loads only what the nodes reference
  REQUIRE(m.instances.size() == 2 * kDrawn);
  REQUIRE(m.dropped.size() == 2 * kDropped);
  CHECK(m.dropped[0].node == "flat");
  CHECK(m.dropped[0].reason.find("singular") != std::string::npos);
  CHECK(m.dropped[2].node == "huger");
  CHECK(m.dropped[2].reason.find("float range") != std::string::npos);

  // Materials: the two the drawn triangles use, shininess by docs/materials.md §2.
  REQUIRE(m.materials.size() == 2);
  CHECK(m.materials[0].name == "rough");
  CHECK(m.materials[0].source == glint::tools::ShininessSource::roughness);
  CHECK(m.materials[0].shininess == doctest::Approx(2.0 / std::pow(0.5, 4) - 2.0));  // 30
  CHECK(m.materials[1].name == "glossy");
  CHECK(m.materials[1].source == glint::tools::ShininessSource::glossiness);
  CHECK(m.materials[1].shininess == doctest::Approx(2.0 / std::pow(0.2, 4) - 2.0));  // 1248

  // Instances tile the triangles in walk order, parts alternating, mirrors marked.
  std::size_t next = 0;
  for (std::size_t i = 0; i < m.instances.size(); ++i) {
    const auto& inst = m.instances[i];
    CAPTURE(i);
    CHECK(inst.first_triangle == next);
    CHECK(inst.triangles == s.parts[i % 2].indices.size() / 3);
    CHECK(inst.material == i % 2);
    CHECK(inst.mirrored == s.flat.mirrored[i]);
    for (std::uint32_t t = inst.first_triangle; t < inst.first_triangle + inst.triangles; ++t)
      CHECK(m.triangle_material[t] == i % 2);
    next += inst.triangles;
  }
  CHECK(next == n);
  CHECK(m.instances[6].node == "mirror");
  CHECK(m.instances[8].node == "nested");  // mirror's child: mirrored through its parent
  CHECK(std::count(s.flat.mirrored.begin(), s.flat.mirrored.end(), true) == 4);

  // The same triangles as the independent flattening, within float rounding.
  REQUIRE(mesh.positions.size() == s.flat.all.positions.size());
  REQUIRE(mesh.indices == s.flat.all.indices);
  glm::vec3 lo(INFINITY), hi(-INFINITY), flo(INFINITY), fhi(-INFINITY);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    lo = glm::min(lo, mesh.positions[v]), hi = glm::max(hi, mesh.positions[v]);
    flo = glm::min(flo, s.flat.all.positions[v]), fhi = glm::max(fhi, s.flat.all.positions[v]);
    CHECK(glm::length(mesh.positions[v] - s.flat.all.positions[v]) < 1e-5f);
    CHECK(glm::length(mesh.normals[v] - s.flat.all.normals[v]) < 1e-6f);
    CHECK(std::abs(glm::length(mesh.normals[v]) - 1.0f) < 1e-6f);
  }
  for (int k = 0; k < 3; ++k) {
    CHECK(lo[k] == doctest::Approx(flo[k]).epsilon(1e-6));
    CHECK(hi[k] == doctest::Approx(fhi[k]).epsilon(1e-6));
  }
  // Hand-computed corners of the bounds: "plain" reaches x = 4 + 0.5 + 1 at its far right.
  CHECK(hi.x == doctest::Approx(5.5).epsilon(1e-6));

  // Outward: each face's winding and each vertex normal point away from its
  // instance's centre, and each vertex's tangent plane supports its part.
  for (std::size_t i = 0; i < m.instances.size(); ++i) {
    const auto& inst = m.instances[i];
    const glm::vec3 centre(s.flat.centres[i]);
    const auto first = mesh.indices.begin() + 3 * inst.first_triangle, last = first + 3 * inst.triangles;
    const std::uint32_t vmin = *std::min_element(first, last), vmax = *std::max_element(first, last);
    int inward_faces = 0, inward_normals = 0, unsupported = 0;
    for (std::uint32_t t = inst.first_triangle; t < inst.first_triangle + inst.triangles; ++t) {
      const glm::vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
                      c = mesh.positions[mesh.indices[3 * t + 2]];
      inward_faces += !(glm::dot(glm::cross(b - a, c - a), (a + b + c) / 3.0f - centre) > 0.0f);
    }
    for (std::uint32_t v = vmin; v <= vmax; ++v) {
      inward_normals += !(glm::dot(mesh.normals[v], mesh.positions[v] - centre) > 0.0f);
      for (std::uint32_t u = vmin; u <= vmax; ++u)
        unsupported += !(glm::dot(mesh.normals[v], mesh.positions[u] - mesh.positions[v]) < 1e-4f);
    }
    CAPTURE(i);
    CHECK(vmax - vmin + 1 == s.parts[i % 2].positions.size());
    CHECK(inward_faces == 0);
    CHECK(inward_normals == 0);
    CHECK(unsupported == 0);
  }
}

TEST_CASE("scene graph: glint detect on the scene equals detect on it flattened by hand") {
  const Scene& s = scene();
  std::size_t flagged = 0, total = 0;
  for (const char* method : {"safe", "exact", "cone"}) {
    for (const char* h : {"0.3,0.5,0.8", "1,0,0", "-1,1,1", "0.2,-0.9,0.1", "0,0,-1", "-0.6,-0.3,0.7"}) {
      const fs::path a = scratch() / "scene.bin", b = scratch() / "flat.bin";
      const std::string tail = std::string(" --method ") + method + " --h " + h + " --out ";
      const Run ra = run("detect " + s.gltf.string() + tail + a.string());
      const Run rb = run("detect " + s.ply.string() + tail + b.string());
      CAPTURE(method);
      CAPTURE(h);
      REQUIRE(ra.code == 0);
      REQUIRE(rb.code == 0);
      const auto got = bytes_of(a), expect = bytes_of(b);
      CHECK(got == expect);
      for (auto x : got) flagged += x;
      total += got.size();
    }
  }
  // Teeth: some flagged, most not.
  CHECK(flagged > 18);
  CHECK(flagged < total / 2);
}

TEST_CASE("scene graph: the notes on stderr, the counts in JSON and text, info MESH") {
  const Scene& s = scene();
  const Run r = run("detect " + s.gltf.string() + " --json");
  REQUIRE(r.code == 0);
  // Four dropped instances (flat and huger, two parts each), one line each.
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 4);
  CHECK(r.err.find("node 'flat'") != std::string::npos);
  CHECK(r.err.find("node 'huger'") != std::string::npos);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["triangles"] == kDrawn * 128);
  CHECK(j["meshes"] == 2);
  CHECK(j["instances"] == 2 * kDrawn);
  CHECK(j["dropped_instances"] == 2 * kDropped);
  CHECK(j["unreferenced_meshes"] == 0);
  REQUIRE(j["materials"].size() == 2);
  CHECK(j["materials"][0]["name"] == "rough");
  CHECK(j["materials"][0]["shininess_source"] == "roughness");
  CHECK(j["materials"][0]["file_roughness"].get<double>() == doctest::Approx(0.5));
  CHECK(j["materials"][1]["shininess"].get<double>() == doctest::Approx(1248));
  CHECK(j["materials"][0]["triangles"].get<int>() + j["materials"][1]["triangles"].get<int>() == kDrawn * 128);

  const Run text = run("detect " + s.gltf.string());
  CHECK(text.out.find("2 meshes, 12 instances, 2 materials (4 instances dropped)") != std::string::npos);
  const Run info = run("info " + s.gltf.string());
  REQUIRE(info.code == 0);
  CHECK(info.out.find("supported") != std::string::npos);
  CHECK(info.out.find("2 meshes, 12 instances, 2 materials") != std::string::npos);
  CHECK(info.out.find("glossy") != std::string::npos);
  CHECK(info.out.find("mirrored") != std::string::npos);
  CHECK(info.out.find("DROPPED") != std::string::npos);
  const Run missing = run("info /nonexistent.gltf");
  CHECK(missing.code == 2);
  CHECK(missing.err.find("cannot open") != std::string::npos);

  const fs::path dir = scratch() / "render_scene";
  const Run rendered = run("render " + s.gltf.string() + " --out " + dir.string() + " --size 96x64 --json");
  REQUIRE(rendered.code == 0);
  const auto rj = nlohmann::json::parse(slurp(dir / "render.json"));
  CHECK(rj["instances"] == 2 * kDrawn);
  CHECK(rj["materials"].size() == 2);
}

TEST_CASE("normals: unit to float precision kept bit for bit, others normalized, zero and NaN generated") {
  // Unit float vectors that normalizing in double and rounding would move by
  // an ulp (about 1% of them are such): kept, so a flattened export imports
  // to the same bits.
  const glm::vec3 kept[3] = {{-0.79057115f, 0.54924166f, 0.27079684f},
                             {-0.6452446f, 0.5966199f, -0.47718343f},
                             {0.27149016f, -0.8141194f, 0.5133252f}};
  for (const glm::vec3& n : kept) {
    const glm::dvec3 d(n);
    REQUIRE(glm::vec3(d / glm::length(d)) != n);  // the case that needs the rule
  }
  Part p;
  p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 0, 0}, {2, 1, 0}};
  p.normals = {kept[0], kept[1], kept[2], {0, 0, 2}, {0, 0, 0}, {NAN, 0, 1}};
  p.indices = {0, 1, 2, 1, 3, 2, 1, 4, 3, 4, 5, 3};
  write_ply(scratch() / "normals.ply", p);
  const auto m = glint::tools::load_mesh((scratch() / "normals.ply").string());
  REQUIRE(m.mesh.normals.size() == 6);
  for (int k = 0; k < 3; ++k) CHECK(m.mesh.normals[k] == kept[k]);
  CHECK(m.mesh.normals[3] == glm::vec3(0, 0, 1));
  // The zero and the NaN normal are no normals: smooth ones from the faces
  // around them (all in z = 0, counter-clockwise from +z).
  CHECK(m.generated_normals == 2);
  CHECK(m.normals_generated);
  CHECK(m.mesh.normals[4] == glm::vec3(0, 0, 1));
  CHECK(m.mesh.normals[5] == glm::vec3(0, 0, 1));
}

TEST_CASE("normals: an OBJ object whose faces give vn for some faces only: the others get generated ones") {
  // assimp fills (0,0,0) for the faces without `vn`; shading those renders
  // black, and the kernels accept every h for a zero corner. The file's
  // normal is tilted so that a generated one cannot pass for it.
  {
    std::ofstream f(scratch() / "partial_normals.obj");
    f << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 0 0\nvn 0.6 0 0.8\n"
         "f 1//1 2//1 3//1\nf 2 4 3\nf 2 5 4\n";
  }
  const auto m = glint::tools::load_mesh((scratch() / "partial_normals.obj").string());
  REQUIRE(m.mesh.indices.size() == 9);
  CHECK(m.normals_generated);
  CHECK(m.generated_normals == m.mesh.positions.size() - 3);  // assimp gives each face its own vertices
  for (std::size_t i = 0; i < m.mesh.indices.size(); ++i) {
    CAPTURE(i);
    const glm::vec3 n = m.mesh.normals[m.mesh.indices[i]];
    CHECK(glm::length(n - (i < 3 ? glm::vec3(0.6f, 0, 0.8f) : glm::vec3(0, 0, 1))) < 1e-6f);
  }
  // The CLI says how many, not "has no vertex normals".
  const Run info = run("info " + (scratch() / "partial_normals.obj").string());
  CHECK(info.code == 0);
  CHECK(info.err.find("6 of 9 vertices have no usable normal") != std::string::npos);
  CHECK(info.err.find("has no vertex normals") == std::string::npos);
}

TEST_CASE("normals: a scene where one mesh has normals and one has none keeps the file's, smooths the other's") {
  // Two OBJ objects: `a` with normals tilted off its faces, `b` with none.
  // Only b's vertices get generated normals; a's stay the file's.
  {
    std::ofstream f(scratch() / "half_normals.obj");
    f << "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0.6 0 0.8\nf 1//1 2//1 3//1\n"
         "o b\nv 10 0 0\nv 11 0 0\nv 10 1 0\nf 4 5 6\n";
  }
  const auto m = glint::tools::load_mesh((scratch() / "half_normals.obj").string());
  REQUIRE(m.mesh.positions.size() == 6);
  CHECK(m.normals_generated);
  int file = 0, generated = 0;
  for (std::size_t v = 0; v < m.mesh.positions.size(); ++v) {
    CAPTURE(v);
    if (m.mesh.positions[v].x < 5) {
      CHECK(glm::length(m.mesh.normals[v] - glm::vec3(0.6f, 0, 0.8f)) < 1e-6f);
      ++file;
    } else {
      CHECK(glm::length(m.mesh.normals[v] - glm::vec3(0, 0, 1)) < 1e-6f);
      ++generated;
    }
  }
  CHECK(file == 3);
  CHECK(generated == 3);
}

TEST_CASE("Collada: instancing, a mirrored node, a projective matrix, <shininess>; generated normals face out") {
  // Node a draws the triangle, its child b mirrors it in x (and moves it),
  // its child c has a projective bottom row.
  std::ofstream(scratch() / "scene.dae") << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_effects><effect id="fx"><profile_COMMON><technique sid="t"><phong>
    <shininess><float>42</float></shininess></phong></technique></profile_COMMON></effect></library_effects>
  <library_materials><material id="mat" name="phong42"><instance_effect url="#fx"/></material></library_materials>
  <library_geometries><geometry id="tri" name="tri"><mesh>
    <source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
      <technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/>
        <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="1" material="m"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s">
    <node id="a" name="a"><matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix>
      <instance_geometry url="#tri"><bind_material><technique_common>
        <instance_material symbol="m" target="#mat"/></technique_common></bind_material></instance_geometry>
      <node id="b" name="b"><matrix>-1 0 0 2 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url="#tri"/></node>
      <node id="c" name="c"><matrix>1 0 0 0 0 1 0 0 0 0 1 0 0.5 0 0 1</matrix><instance_geometry url="#tri"/></node>
    </node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
  const auto m = glint::tools::load_mesh((scratch() / "scene.dae").string());
  REQUIRE(m.mesh.indices.size() == 6);
  CHECK(m.normals_generated);
  REQUIRE(m.instances.size() == 2);
  CHECK_FALSE(m.instances[0].mirrored);
  CHECK(m.instances[1].mirrored);
  CHECK(m.instances[1].node == "b");
  REQUIRE(m.dropped.size() == 1);
  CHECK(m.dropped[0].node == "c");
  CHECK(m.dropped[0].reason.find("projective") != std::string::npos);
  REQUIRE(m.materials.size() == 1);
  CHECK(m.materials[0].name == "phong42");
  CHECK(m.materials[0].source == glint::tools::ShininessSource::stated);
  CHECK(m.materials[0].shininess == 42);
  // The mirrored copy lands at x in [1, 2] and still faces +z, winding and normals.
  for (int t = 0; t < 2; ++t) {
    const glm::vec3 a = m.mesh.positions[m.mesh.indices[3 * t]], b = m.mesh.positions[m.mesh.indices[3 * t + 1]],
                    c = m.mesh.positions[m.mesh.indices[3 * t + 2]];
    CHECK(glm::cross(b - a, c - a).z > 0.0f);
    for (int k = 0; k < 3; ++k) CHECK(m.mesh.normals[m.mesh.indices[3 * t + k]] == glm::vec3(0, 0, 1));
  }
  CHECK(std::min({m.mesh.positions[3].x, m.mesh.positions[4].x, m.mesh.positions[5].x}) == 1.0f);
  CHECK(std::max({m.mesh.positions[3].x, m.mesh.positions[4].x, m.mesh.positions[5].x}) == 2.0f);
}
