// The glint command-line tool, run as a user would: outputs against the
// library's, JSON that parses, PNGs that decode, and every bad input giving
// exit code 2, a one-line message and no output file.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <sys/stat.h>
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
#include "tests/support/one_triangle_gltf.hpp"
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
  // Hostile files: a PLY whose end_header is only a comment's word (assimp
  // loops on it until the import's time limit), a mesh beyond the ray
  // tracer's range, and a material name that is not UTF-8.
  std::ofstream(scratch() / "comment_end.ply") << "ply\nformat ascii 1.0\ncomment end_header\nelement vertex 3\n"
                                                  "property float x\n";
  std::ofstream(scratch() / "far.obj") << "v 1e18 0 0\nv -1e18 0 0\nv 0 1e18 0\nv 0 0 1e18\nvn 0 0 1\n"
                                          "f 1//1 2//1 3//1\nf 1//1 3//1 4//1\nf 2//1 4//1 3//1\nf 1//1 4//1 2//1\n";
  std::ofstream(scratch() / "farther.obj") << "v 3e18 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nf 1//1 2//1 3//1\n";
  // A 1e-30 triangle: its float lengths underflowed to "no extent".
  std::ofstream(scratch() / "tiny.obj") << "v 0 0 0\nv 1e-30 0 0\nv 0 1e-30 0\nvn 0 0 1\nf 1//1 2//1 3//1\n";
  std::ofstream(scratch() / "flat_point.obj") << "v 1 1 1\nv 1 1 1\nv 1 1 1\nvn 0 0 1\nf 1//1 2//1 3//1\n";
  std::ofstream(scratch() / "latin1.mtl") << "newmtl caf\xe9\nNs 50\n";
  std::ofstream(scratch() / "latin1.obj") << "mtllib latin1.mtl\nusemtl caf\xe9\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                             "vn 0 0 1\nf 1//1 2//1 3//1\n";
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
      const std::string strategy = ix["strategy"];
      CHECK((strategy == "cells" || strategy == "culled scan" || strategy == "plain scan"));
      CHECK((ix["scan_blocks"].get<std::size_t>() > 0) == (strategy == "culled scan"));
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
      {"render --shininess 1e39", "--shininess"},
      {"render --shininess 1e-50", "--shininess"},
      {"render --lights 65", "--lights: 65 is out of range (1 to 64)"},
      {"render --lights 0", "--lights: 0 is out of range"},
      {"render --lights eight", "--lights: 'eight' is not a whole number"},
      {"render --lights 3.5", "not a whole number"},
      {"render --lights ''", "not a whole number"},
      {"render --threads 0", "--threads: 0 is out of range"},
      {"render --threads two", "--threads: 'two' is not a whole number"},
      {"render --threads -1", "out of range"},
      {"render --frames 1", "--frames: 1 is out of range"},
      {"render --light 1,2,3 --lights 3", "--light places one light"},
      {"render --light 1,2", "malformed vector"},
      {"render --eye 0,0,x", "malformed vector"},
      {"render " + (scratch() / "garbage.obj").string(), "garbage.obj"},
      // sscanf's %d wrapped 4294967297 to 1 (a 1x1 render, exit 0).
      {"render --size 4294967297x1", "out of range"},
      {"render --size 100x-5", "malformed size"},
      {"render --size 100x100junk", "malformed size"},
      // Embree asserts on a ray origin past +-1.844e18 (SIGABRT before).
      {"render --eye 2e18,0,0", "--eye"},
      {"render " + (scratch() / "far.obj").string(), "camera that frames this mesh is beyond"},
      {"render " + (scratch() / "farther.obj").string(), "the mesh has a coordinate beyond"},
      {"render " + (scratch() / "tiny.obj").string(), "the mesh's radius is 7.07e-31, below 1e-15"},
      {"render " + (scratch() / "flat_point.obj").string(), "the mesh has no extent"},
      {"detect " + (scratch() / "comment_end.ply").string(), "end_header"},
      {"detect " + scratch().string(), "directory"},
      {"detect /dev/null", "not a regular file"},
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

TEST_CASE("hostile but valid input: a FIFO is refused at once, any finite --h, names that are not UTF-8") {
  write_meshes();
  const std::string octa = (scratch() / "octa.obj").string();
  // Opening a FIFO blocked in the probe before the import's time limit.
  const fs::path fifo = scratch() / "fifo.obj";
  fs::remove(fifo);
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const Run f = run_command("timeout 20 " + std::string(GLINT_TOOL) + " detect " + fifo.string());
  CAPTURE(f.err);
  CHECK(f.code == 2);
  CHECK(f.err.find("not a regular file") != std::string::npos);
  fs::remove(fifo);
  // h is normalized in double: float's squared length overflowed at 2e19
  // (h printed as 0, every triangle flagged) and underflowed at 1e-30.
  const Run unit = run("detect " + octa + " --h 1,2,3 --json");
  REQUIRE(unit.code == 0);
  for (const char* h : {"2e19,4e19,6e19", "1e-30,2e-30,3e-30", "3e38,6e37,9e37"}) {
    CAPTURE(h);
    const Run r = run("detect " + octa + " --h " + h + " --json");
    CAPTURE(r.err);
    REQUIRE(r.code == 0);
    const auto a = nlohmann::json::parse(unit.out), b = nlohmann::json::parse(r.out);
    if (std::string(h).rfind("3e38", 0) != 0) {
      CHECK(a["h"] == b["h"]);
      CHECK(a["flagged"] == b["flagged"]);
    }
    for (const auto& c : b["h"]) CHECK(c.is_number());
  }
  // A mesh 1e-13 across renders as the same mesh at its own scale does (its
  // float lengths underflowed to "no extent" before; docs/render.md §2): the
  // same pixels covered, to a few along the silhouette.
  {
    std::ifstream in(octa);
    std::ofstream tiny(scratch() / "octa_tiny.obj");
    for (std::string line; std::getline(in, line);) {
      float x, y, z;
      if (line.rfind("v ", 0) == 0 && std::sscanf(line.c_str(), "v %f %f %f", &x, &y, &z) == 3) {
        char scaled[128];
        std::snprintf(scaled, sizeof scaled, "v %.9g %.9g %.9g", x * 1e-13, y * 1e-13, z * 1e-13);
        line = scaled;
      }
      tiny << line << "\n";
    }
  }
  std::size_t covered[2] = {};
  for (int k = 0; k < 2; ++k) {
    const fs::path dir = scratch() / (k ? "render_tiny" : "render_octa");
    const Run r = run("render " + (k ? (scratch() / "octa_tiny.obj").string() : octa) + " --out " + dir.string() +
                      " --size 64x64 --frames 2 --lights 1");
    CAPTURE(r.err);
    REQUIRE(r.code == 0);
    const auto image = glint::tools::read_png((dir / "reference.png").string());
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) covered[k] += !std::equal(image.at(x, y), image.at(x, y) + 3, image.at(0, 0));
  }
  CHECK(covered[0] > 500);
  CHECK(std::abs(double(covered[1]) - double(covered[0])) <= 0.05 * double(covered[0]));
  // info's bounds name the vertices they leave out (a NaN one was skipped silently).
  std::ofstream(scratch() / "nan_vertex.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 0\nvn 0 0 1\n"
                                                 "f 1//1 2//1 3//1\nf 1//1 2//1 4//1\n";
  std::ofstream(scratch() / "nan_all.obj") << "v nan 0 0\nv 0 nan 0\nv 0 0 inf\nvn 0 0 1\nf 1//1 2//1 3//1\n";
  const Run nan_info = run("info " + (scratch() / "nan_vertex.obj").string());
  REQUIRE(nan_info.code == 0);
  CHECK(nan_info.out.find("bounds     (0, 0, 0) to (1, 1, 0), world space; 1 vertex not finite, left out\n") !=
        std::string::npos);
  const Run nan_all = run("info " + (scratch() / "nan_all.obj").string());
  REQUIRE(nan_all.code == 0);
  CHECK(nan_all.out.find("bounds     none (no finite vertex)\n") != std::string::npos);
  // A node name holding a newline and a terminal escape, in the note that its
  // zero scale drops it: escaped, so the note stays one line.
  {
    using nlohmann::json;
    std::ofstream g(scratch() / "evil_name.gltf");
    g << glint::test::one_triangle_gltf(json::array({{{"name", "root"}, {"children", {1, 2}}},
                                              {{"name", "ok"}, {"mesh", 0}},
                                              {{"name", "evil\nglint: fake\x1b[31m"}, {"mesh", 0}, {"scale", {0, 0, 0}}}}))
              .dump();
  }
  const Run e = run("detect " + (scratch() / "evil_name.gltf").string());
  CAPTURE(e.err);
  CHECK(e.code == 0);
  CHECK(e.err.find("node 'evil\\x0aglint: fake\\x1b[31m'") != std::string::npos);
  CHECK(std::count(e.err.begin(), e.err.end(), '\n') == 1);
  CHECK(e.err.find('\x1b') == std::string::npos);
  // A 2 KB glTF whose every node draws the next twice: assimp expands the
  // 2^20 instances (about 3 GB) before glint can count them; the child's
  // address-space limit stops it (not under the sanitizers, which reserve
  // terabytes of address space and so run the importer without a limit).
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  {
    nlohmann::json nodes = nlohmann::json::array();
    for (int i = 0; i < 20; ++i) nodes.push_back({{"children", {i + 1, i + 1}}});
    nodes.push_back({{"mesh", 0}});
    std::ofstream(scratch() / "dag.gltf") << glint::test::one_triangle_gltf(nodes).dump();
  }
  const Run dag = run_command("GLINT_IMPORT_MAX_MEMORY_MB=400 " + std::string(GLINT_TOOL) + " detect " +
                              (scratch() / "dag.gltf").string());
  CAPTURE(dag.err);
  CHECK(dag.code == 2);
  CHECK(dag.err.find("GLINT_IMPORT_MAX_MEMORY_MB") != std::string::npos);
#endif
  // A Latin-1 material name: the JSON replaces the byte (it threw, after
  // --out was written, and every render of such a file failed).
  const fs::path out = scratch() / "latin1.bin";
  fs::remove(out);
  const Run l = run("detect " + (scratch() / "latin1.obj").string() + " --json --out " + out.string());
  CAPTURE(l.err);
  CHECK(l.code == 0);
  CHECK(fs::exists(out));
  CHECK_NOTHROW(static_cast<void>(nlohmann::json::parse(l.out).size()));
}

TEST_CASE("render: 1, 3 and 64 lights, near and far: four valid PNGs, the numbers in JSON, difference <= 1") {
  const std::string bunny = std::string(GLINT_TEST_DATA) + "/bunny.obj";
  const std::string teapot = std::string(GLINT_TEST_DATA) + "/teapot.obj";
  const struct {
    std::string name, args;
    int lights;
  } cases[] = {
      {"bunny_1", bunny + " --lights 1", 1},
      {"bunny_3", bunny + " --lights 3 --threads 1", 3},
      {"bunny_8", bunny, 8},
      {"teapot_64", teapot + " --lights 64 --shininess 40", 64},
      {"teapot_3", teapot + " --lights 3 --shininess 500", 3},
      // One light 0.05 above the bunny's chest (it is 9.7 tall), one far away.
      {"bunny_close", bunny + " --light -2.3744,3.6632,3.0031", 1},
      {"bunny_far", bunny + " --light 50,80,100", 1},
  };
  for (const auto& c : cases) {
    const fs::path dir = scratch() / ("render_" + c.name);
    const Run r = run("render " + c.args + " --out " + dir.string() + " --size 160x90 --frames 3 --json");
    CAPTURE(c.name);
    CAPTURE(r.err);
    REQUIRE(r.code == 0);
    for (const char* name : {"reference.png", "glint.png", "classes.png", "lights.png"}) {
      const auto image = glint::tools::read_png((dir / name).string());
      CHECK(image.width == 160);
      CHECK(image.height == 90);
    }
    // stdout (--json) and render.json hold the same object.
    const auto j = nlohmann::json::parse(slurp(dir / "render.json"));
    CHECK(nlohmann::json::parse(r.out) == j);
    CHECK(j["light_count"] == c.lights);
    CHECK(j["lights"].size() == std::size_t(c.lights));
    for (const auto& l : j["lights"]) {
      CHECK(l["share"].get<double>() == doctest::Approx(0.95 / 255 / c.lights));
      if (!l["always_evaluated"].get<bool>()) {
        CHECK(l["cutoff"].get<double>() > 0);
        CHECK(l["cutoff"].get<double>() < 1);
      }
    }
    CHECK(j["error_bound"]["sum_of_light_shares"].get<double>() <= 0.95 / 255 + 1e-12);
    CHECK(j["max_pixel_difference"].get<int>() <= 1);
    CHECK(j["error_bound"]["holds"] == true);
    CHECK(j["frames"] == 3);
    for (const char* stage : {"visibility", "classification", "reference_shading", "glint_shading", "no_specular_shading"}) {
      CHECK(j["frames_ms"][stage].size() == 3);
      CHECK(j["median_ms"][stage].get<double>() > 0);
      CHECK(j["first_frame_ms"][stage].get<double>() > 0);
    }
    CHECK(j["median_ms"]["reference_frame"].get<double>() > j["median_ms"]["reference_shading"].get<double>());
    for (const char* ratio : {"shading", "classification_and_shading", "frame", "shading_limit", "frame_limit"})
      CHECK(j["speedup"][ratio].get<double>() > 0);
    const auto& e = j["specular_evaluations"];
    CHECK(e["glint"].get<double>() <= e["reference"].get<double>());
    CHECK(e["skipped_share"].get<double>() >= 0);
    CHECK(e["skipped_share"].get<double>() <= 1);
    CHECK(j["covered_pixels"].get<int>() > 0);
    MESSAGE(c.name << ": " << 100 * e["skipped_share"].get<double>() << "% of specular terms skipped, max difference "
                   << j["max_pixel_difference"] << ", speed-ups (noisy, small) " << j["speedup"].dump());
  }
  // Most specular terms are skipped (the demo's point); --threads is honoured.
  const auto skipped = [&](const char* name) {
    const auto j = nlohmann::json::parse(slurp(scratch() / ("render_" + std::string(name)) / "render.json"));
    return j["specular_evaluations"]["skipped_share"].get<double>();
  };
  CHECK(skipped("bunny_1") > 0.5);
  CHECK(skipped("bunny_8") > 0.5);
  CHECK(skipped("teapot_64") > 0.25);  // shininess 40: wide spots
  CHECK(nlohmann::json::parse(slurp(scratch() / "render_bunny_3" / "render.json"))["threads"] == 1);
  // The close light is close, the far one far.
  const auto near = nlohmann::json::parse(slurp(scratch() / "render_bunny_close" / "render.json"))["lights"][0];
  CHECK(near["nearest_distance"].get<double>() < 0.06);
  CHECK(near["always_evaluated"] == false);
}

TEST_CASE("render: the embedded scene; without --json, the stages, the speed-ups and the bound on stdout") {
  const fs::path dir = scratch() / "render_text";
  const Run r = run("render --out " + dir.string() + " --size 96x64 --frames 2");
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(slurp(dir / "render.json"));
  CHECK(j["triangles"] == 245760);
  CHECK(j["light_count"] == 8);
  CHECK(j["max_pixel_difference"].get<int>() <= 1);
  for (const char* text : {"visibility", "classification", "shading", "speed-up", "whole frame", "limits", "skipped",
                           "largest pixel difference", "lights.png", "render.json"})
    CHECK(r.out.find(text) != std::string::npos);
}
