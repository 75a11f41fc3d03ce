// Materials (docs/materials.md): each material's exponent from the file
// (stated, roughness, glossiness, none), the conversion's clamps, and place
// classifying each material with its own spot.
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

TEST_CASE("place classifies each material with its own spot; --shininess overrides them all") {
  const Scene& s = scene();
  const glm::vec3 h = glm::normalize(glm::vec3(0.3f, 0.5f, 0.8f));
  const auto m = glint::tools::load_mesh(s.gltf.string());
  const auto tris = glint::TriangleNormals::gather(m.mesh.normals, m.mesh.indices);
  auto with = [&](float shininess) {
    std::vector<glint::Placement> out(tris.size());
    glint::place(tris.view(), h, glint::Spot{shininess}, out);
    std::vector<std::uint8_t> bytes(out.size());
    for (std::size_t t = 0; t < out.size(); ++t) bytes[t] = std::uint8_t(out[t]);
    return bytes;
  };
  const auto rough = with(30.0f), glossy = with(1248.0f), override_spot = with(64.0f);
  std::vector<std::uint8_t> expect(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t)
    expect[t] = m.triangle_material[t] == 0 ? rough[t] : glossy[t];
  const fs::path out = scratch() / "place.bin";
  REQUIRE(run("place " + s.gltf.string() + " --h 0.3,0.5,0.8 --out " + out.string()).code == 0);
  CHECK(bytes_of(out) == expect);
  // Teeth: one spot for all would differ.
  CHECK(rough != expect);
  CHECK(glossy != expect);
  const Run j = run("place " + s.gltf.string() + " --h 0.3,0.5,0.8 --json --shininess 64 --out " + out.string());
  REQUIRE(j.code == 0);
  CHECK(bytes_of(out) == override_spot);
  const auto json = nlohmann::json::parse(j.out);
  CHECK(json["materials"][1]["shininess"].get<double>() == 64);
  CHECK(json["materials"][1]["shininess_source"] == "--shininess");
}

TEST_CASE("materials: a stated exponent (OBJ Ns), none (the default), and the conversion's clamps") {
  std::ofstream(scratch() / "two.mtl") << "newmtl shiny\nNs 50\nKd 1 1 1\nnewmtl plain\nKd 1 0 0\n";
  std::ofstream(scratch() / "two.obj") << "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\n"
                                          "usemtl shiny\nf 1//1 2//1 3//1\nusemtl plain\nf 2//1 4//1 3//1\n";
  const Run r = run("detect " + (scratch() / "two.obj").string() + " --json");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["materials"].size() == 2);
  CHECK(j["materials"][0]["name"] == "shiny");
  CHECK(j["materials"][0]["shininess"] == 50);
  CHECK(j["materials"][0]["shininess_source"] == "stated");
  CHECK(j["materials"][1]["name"] == "plain");
  CHECK(j["materials"][1]["shininess"] == 128);
  CHECK(j["materials"][1]["shininess_source"] == "default");

  using glint::tools::shininess_from_roughness;
  CHECK(shininess_from_roughness(1.0) == 1.0);   // 2 - 2 = 0, raised to the floor
  CHECK(shininess_from_roughness(3.0) == 1.0);   // clamped to 1
  CHECK(shininess_from_roughness(0.5) == 30.0);
  CHECK(shininess_from_roughness(0.0) == doctest::Approx(2.0 / std::pow(0.045, 4) - 2.0));
  CHECK(shininess_from_roughness(-1.0) == shininess_from_roughness(0.0));
  CHECK(std::isnan(shininess_from_roughness(NAN)));
  CHECK(glint::tools::shininess_from_glossiness(0.8) == doctest::Approx(1248.0));
  for (double r = 0.05; r < 0.85; r += 0.05) CHECK(shininess_from_roughness(r) > shininess_from_roughness(r + 0.05));
}
