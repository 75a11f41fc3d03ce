// The glint command-line tool, run as a user would: outputs against the
// library's, JSON that parses, PNGs that decode, and every bad input giving
// exit code 2, a one-line message and no output file.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "glint/glint.hpp"
#include "tests/support/run_command.hpp"
#include "tools/mesh_io.hpp"
#include "tools/png.hpp"

namespace fs = std::filesystem;

namespace {

using glint::test::Run;
using glint::test::slurp;

const fs::path& scratch() {
  static const fs::path dir = glint::test::make_scratch("glint_tool_tests");
  return dir;
}

Run run_command(const std::string& command) { return glint::test::run_command(scratch(), command); }
Run run(const std::string& args) { return run_command(std::string(GLINT_TOOL) + " " + args); }

// A small smooth mesh: an octahedron subdivided once, with normals, as OBJ,
// and the same without normals as ASCII PLY.
void write_meshes() {
  std::ofstream obj(scratch() / "octa.obj");
  const float v[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const int f[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (auto& p : v) obj << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
  for (auto& p : v) obj << "vn " << p[0] << " " << p[1] << " " << p[2] << "\n";
  for (auto& t : f) obj << "f " << t[0] + 1 << "//" << t[0] + 1 << " " << t[1] + 1 << "//" << t[1] + 1 << " " << t[2] + 1 << "//" << t[2] + 1 << "\n";
  std::ofstream ply(scratch() / "octa.ply");
  ply << "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 8\nproperty list uchar int vertex_indices\nend_header\n";
  for (auto& p : v) ply << p[0] << " " << p[1] << " " << p[2] << "\n";
  for (auto& t : f) ply << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  std::ofstream(scratch() / "garbage.obj") << "this is not a mesh\n\x01\x02\x03 v v v f 9 9 9\n";
  std::ofstream(scratch() / "points.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
}

std::vector<std::uint8_t> library_detect(const std::string& mesh, glint::Method m, glm::vec3 h) {
  const auto loaded = glint::tools::load_mesh(mesh);
  const auto tris = glint::TriangleNormals::gather(loaded.mesh.normals, loaded.mesh.indices);
  std::vector<std::uint8_t> out(tris.size());
  glint::detect(m, tris.view(), h, out);
  return out;
}

}  // namespace

TEST_CASE("detect --out writes the library's bytes, for OBJ, PLY and the bunny, every method") {
  write_meshes();
  const std::string bunny = std::string(GLINT_TEST_DATA) + "/bunny.obj";
  for (const std::string mesh : {(scratch() / "octa.obj").string(), (scratch() / "octa.ply").string(), bunny}) {
    for (glint::Method m : glint::all_methods) {
      const fs::path out = scratch() / "detect.bin";
      fs::remove(out);
      const Run r = run("detect " + mesh + " --method " + std::string(glint::to_string(m)) + " --h 0.3,0.5,0.8 --out " + out.string());
      CAPTURE(mesh);
      CAPTURE(r.err);
      REQUIRE(r.code == 0);
      const std::string bytes = slurp(out);
      const auto expect = library_detect(mesh, m, glm::normalize(glm::vec3(0.3f, 0.5f, 0.8f)));
      CHECK(std::vector<std::uint8_t>(bytes.begin(), bytes.end()) == expect);
    }
  }
  // The PLY has no normals: said on stderr.
  CHECK(run("detect " + (scratch() / "octa.ply").string()).err.find("no vertex normals") != std::string::npos);
  // --light/--view: h = normalize(L + V).
  const fs::path out = scratch() / "lv.bin";
  REQUIRE(run("detect " + bunny + " --light 0,0,1 --view 1,0,0 --out " + out.string()).code == 0);
  const auto expect = library_detect(bunny, glint::Method::safe, glint::halfway({0, 0, 1}, {1, 0, 0}));
  const std::string bytes = slurp(out);
  CHECK(std::vector<std::uint8_t>(bytes.begin(), bytes.end()) == expect);
}

TEST_CASE("--json prints one object with the summary; --isa is honoured") {
  const std::string bunny = std::string(GLINT_TEST_DATA) + "/bunny.obj";
  const Run r = run("detect " + bunny + " --json --isa scalar");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["triangles"] == 3674);
  CHECK(j["isa"] == "scalar");
  CHECK(j["method"] == "safe");
  CHECK(j["flagged"].get<int>() >= 1);
  const Run p = run("place " + bunny + " --shininess 64 --json");
  REQUIRE(p.code == 0);
  const auto k = nlohmann::json::parse(p.out);
  int total = 0;
  for (auto& [name, count] : k["classes"].items()) total += count.get<int>();
  CHECK(total == 3674);
  const Run info = run("info");
  CHECK(info.code == 0);
  CHECK(info.out.find("supported") != std::string::npos);
}

TEST_CASE("detect --index answers like the scan and reports both timings") {
  const std::string bunny = std::string(GLINT_TEST_DATA) + "/bunny.obj";
  for (const char* method : {"safe", "exact"}) {
    for (const char* h : {"0.3,0.5,0.8", "1,0,0", "-1,1,1"}) {
      const Run r = run(std::string("detect ") + bunny + " --index --json --method " + method + " --h " + h);
      REQUIRE(r.code == 0);
      const auto j = nlohmann::json::parse(r.out);
      const auto& ix = j["index"];
      CHECK(ix["agrees_with_scan"] == true);
      CHECK(ix["hits"] == j["flagged"]);
      CHECK(ix["query_microseconds"].get<double>() > 0);
      CHECK(ix["build_milliseconds"].get<double>() > 0);
      CHECK(ix["prepared_scan_microseconds"].get<double>() > 0);
      CHECK(ix["memory_bytes"].get<double>() > 0);
    }
  }
  const Run text = run("detect " + bunny + " --index");
  CHECK(text.code == 0);
  CHECK(text.out.find("the same as the scan") != std::string::npos);
  const Run wrong = run("detect " + bunny + " --index --method paper");
  CHECK(wrong.code == 2);
  CHECK(wrong.err.find("--index") != std::string::npos);
}

TEST_CASE("place --out writes the library's Placement codes") {
  const std::string bunny = std::string(GLINT_TEST_DATA) + "/bunny.obj";
  const fs::path out = scratch() / "place.bin";
  REQUIRE(run("place " + bunny + " --shininess 200 --cutoff 0.01 --h 0,1,0 --out " + out.string()).code == 0);
  const auto loaded = glint::tools::load_mesh(bunny);
  const auto tris = glint::TriangleNormals::gather(loaded.mesh.normals, loaded.mesh.indices);
  std::vector<glint::Placement> expect(tris.size());
  glint::place(tris.view(), glm::vec3(0, 1, 0), glint::Spot{200, 0.01f}, expect);
  const std::string bytes = slurp(out);
  REQUIRE(bytes.size() == expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) CHECK(std::uint8_t(bytes[i]) == std::uint8_t(expect[i]));
}

TEST_CASE("bad input: exit 2, one line naming the problem, nothing written") {
  write_meshes();
  const std::string octa = (scratch() / "octa.obj").string();
  const fs::path out = scratch() / "never.bin";
  const struct {
    std::string args, message;
  } cases[] = {
      {"detect /nonexistent/mesh.obj", "cannot open"},
      {"detect " + (scratch() / "garbage.obj").string(), "garbage.obj"},
      {"detect " + (scratch() / "points.obj").string(), "no "},  // "no triangles" or assimp's "no faces"
      {"detect " + octa + " --h 1,2", "malformed vector"},
      {"detect " + octa + " --h 1,2,x", "malformed vector"},
      {"detect " + octa + " --h 0,0,0", "zero vector"},
      {"detect " + octa + " --light 0,0,0", "zero vector"},
      {"detect " + octa + " --method bogus", "unknown method"},
      {"detect " + octa + " --isa avx1024", "unknown ISA"},
      {"detect " + octa + " --h 1,0,0 --light 0,0,1", "either --h"},
      {"place " + octa + " --shininess 0", "shininess"},
      {"place " + octa + " --shininess -3", "shininess"},
      {"place " + octa + " --shininess 10 --cutoff 1.5", "cutoff"},
      {"render --size 0x100", "out of range"},
      {"render --size 20000x100", "out of range"},
      {"render --size 100", "malformed size"},
      {"render --shininess nan", "shininess"},
      {"frobnicate", ""},
  };
  for (const auto& c : cases) {
    fs::remove(out);
    const std::string args = c.args.rfind("render", 0) == 0 ? c.args + " --out " + (scratch() / "never_dir").string()
                                                            : c.args + " --out " + out.string();
    const Run r = run(args);
    CAPTURE(args);
    CAPTURE(r.err);
    CHECK(r.code == 2);
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
    CHECK_FALSE(fs::exists(scratch() / "never_dir"));
  }
}

TEST_CASE("render writes three valid PNGs and a JSON whose pixel difference is <= 1") {
  const std::string bunny = std::string(GLINT_TEST_DATA) + "/bunny.obj";
  for (const std::string mesh : {bunny, std::string()}) {
    const fs::path dir = scratch() / (mesh.empty() ? "render_default" : "render_bunny");
    const Run r = run("render " + mesh + " --out " + dir.string() + " --size 320x200 --shininess 96");
    CAPTURE(r.err);
    REQUIRE(r.code == 0);
    for (const char* name : {"reference.png", "glint.png", "classes.png"}) {
      const auto image = glint::tools::read_png((dir / name).string());
      CHECK(image.width == 320);
      CHECK(image.height == 200);
    }
    const auto j = nlohmann::json::parse(slurp(dir / "render.json"));
    CHECK(j["max_pixel_difference"].get<int>() <= 1);
    CHECK(j["skipped_triangle_share"].get<double>() > 0.5);
    MESSAGE(std::string(mesh.empty() ? "default scene" : "bunny") << ": skipped " << j["skipped_triangle_share"]
                                                       << " of triangles, shading speed-up " << j["shading_speedup"]
                                                       << ", max pixel difference " << j["max_pixel_difference"]);
  }
}
