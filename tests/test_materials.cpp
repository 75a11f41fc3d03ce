// Materials (docs/materials.md): each material's exponent from the file
// (stated, roughness, glossiness, none), the conversion's clamps, and place
// classifying each material with its own spot, and render shading and
// classifying each with its own exponent.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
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
#include "tools/png.hpp"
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

TEST_CASE("render shades and classifies each material with its own exponent; --shininess overrides them all") {
  const Scene& s = scene();
  const auto render = [&](const std::string& name, const std::string& extra) {
    const fs::path dir = scratch() / name;
    const Run r = run("render " + s.gltf.string() + " --out " + dir.string() +
                      " --size 160x120 --frames 2 --lights 3 --json" + extra);
    REQUIRE(r.code == 0);
    return std::pair(nlohmann::json::parse(slurp(dir / "render.json")),
                     glint::tools::read_png((dir / "reference.png").string()));
  };
  const auto [own, own_image] = render("render_own", "");
  const auto [rough, rough_image] = render("render_30", " --shininess 30");
  const auto [glossy, glossy_image] = render("render_1248", " --shininess 1248");
  for (const auto* j : {&own, &rough, &glossy}) CHECK((*j)["max_pixel_difference"].get<int>() <= 1);

  // Each material with its exponent, where it came from, its spots and what glint skipped on it.
  REQUIRE(own["materials"].size() == 2);
  const auto& m0 = own["materials"][0];
  const auto& m1 = own["materials"][1];
  CHECK(m0["name"] == "rough");
  CHECK(m0["shininess"].get<double>() == 30);
  CHECK(m0["shininess_source"] == "roughness");
  CHECK(m1["name"] == "glossy");
  CHECK(m1["shininess"].get<double>() == doctest::Approx(1248).epsilon(1e-6));
  CHECK(m1["shininess_source"] == "glossiness");
  CHECK(own["shininess"] == "per material");
  REQUIRE(own["shininess_groups"].size() == 2);
  REQUIRE(m0["spot_radius_degrees"].size() == 3);
  REQUIRE(m1["spot_radius_degrees"].size() == 3);
  for (int j = 0; j < 3; ++j) CHECK(m1["spot_radius_degrees"][j].get<double>() < m0["spot_radius_degrees"][j].get<double>());
  // Teeth: the glossy material's narrower spots skip more of its specular terms.
  CHECK(m0["specular_evaluations"]["reference"].get<double>() > 0);
  CHECK(m1["specular_evaluations"]["reference"].get<double>() > 0);
  CHECK(m1["specular_evaluations"]["skipped_share"].get<double>() >
        m0["specular_evaluations"]["skipped_share"].get<double>() + 0.1);
  // --shininess overrides: one exponent, one group, every material says so.
  CHECK(rough["shininess"].get<double>() == 30);
  CHECK(rough["shininess_groups"].size() == 1);
  for (const auto& m : rough["materials"]) {
    CHECK(m["shininess_source"] == "--shininess");
    CHECK(m["shininess"].get<double>() == 30);
  }
  // The reference image: where the two exponents shade a pixel differently,
  // it is the rough one's on the rough pixels and the glossy one's on the
  // glossy ones (a few edge pixels may hit a neighbouring triangle: the two
  // renders sort the triangles differently).
  REQUIRE(own_image.rgb.size() == rough_image.rgb.size());
  REQUIRE(own_image.rgb.size() == glossy_image.rgb.size());
  int as_rough = 0, as_glossy = 0, neither = 0;
  for (std::size_t i = 0; i < own_image.rgb.size(); i += 3) {
    const auto pixel = [&](const glint::tools::Image& im) { return std::array{im.rgb[i], im.rgb[i + 1], im.rgb[i + 2]}; };
    if (pixel(rough_image) == pixel(glossy_image)) continue;
    as_rough += pixel(own_image) == pixel(rough_image);
    as_glossy += pixel(own_image) == pixel(glossy_image);
    neither += pixel(own_image) != pixel(rough_image) && pixel(own_image) != pixel(glossy_image);
  }
  MESSAGE("pixels the exponents shade differently: " << as_rough << " as the rough render, " << as_glossy
                                                     << " as the glossy one, " << neither << " neither");
  CHECK(as_rough > 100);
  CHECK(as_glossy > 20);  // the image changes with --shininess 30 on the glossy pixels
  CHECK(neither * 20 < as_rough + as_glossy);
}
