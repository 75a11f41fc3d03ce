// tools/obj_check.hpp: an OBJ's material libraries must be regular files
// (docs/import.md §4). A FIFO named by `mtllib` blocked the importer until
// its time limit.
#include <doctest/doctest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tools/mesh_io.hpp"
#include "tools/obj_check.hpp"

namespace {

namespace fs = std::filesystem;

std::string refusal(const fs::path& obj) {
  try {
    glint::tools::check_obj_file(obj);
    return "";
  } catch (const glint::tools::MeshError& e) {
    return e.what();
  }
}

}  // namespace

TEST_CASE("obj_check: mtllib names a regular file, a missing one, or nothing else") {
  const fs::path dir = fs::temp_directory_path() / ("glint_obj_check_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "lib dir");
  REQUIRE(::mkfifo((dir / "fifo.mtl").c_str(), 0600) == 0);
  std::ofstream(dir / "ok.mtl") << "newmtl shiny\nNs 200\n";
  std::ofstream(dir / "lib dir" / "spaced name.mtl") << "newmtl shiny\nNs 200\n";
  const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nusemtl shiny\nf 1//1 2//1 3//1\n";
  const struct {
    const char* file;
    std::string lines;
    const char* refused;  // nullptr: accepted
  } cases[] = {
      {"ok.obj", "mtllib ok.mtl\n", nullptr},
      {"missing.obj", "mtllib nowhere.mtl\n", nullptr},  // assimp warns, default materials
      {"spaced.obj", "mtllib lib dir/spaced name.mtl  \r\n", nullptr},
      {"fifo.obj", "mtllib fifo.mtl\n", "its material library 'mtllib fifo.mtl' is not a regular file"},
      {"fifo_crlf.obj", "  mtllib\tfifo.mtl\r\n", "'mtllib fifo.mtl' is not a regular file"},
      {"second.obj", "mtllib ok.mtl\nmtllib fifo.mtl\n", "'mtllib fifo.mtl'"},
      {"folder.obj", "mtllib lib dir\n", "'mtllib lib dir' is not a regular file"},
      {"device.obj", "mtllib ../../../../../../../../dev/zero\n", "is not a regular file"},
      {"not_a_directive.obj", "mtllibfifo.mtl\n# mtllib fifo.mtl\n", nullptr},
      {"UPPER.OBJ", "mtllib fifo.mtl\n", "is not a regular file"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.file);
    std::ofstream(dir / c.file) << c.lines << triangle;
    const std::string r = refusal(dir / c.file);
    if (!c.refused) {
      CHECK(r == "");
    } else {
      CHECK(r.find((dir / c.file).string() + ": cannot parse: ") == 0);
      CHECK(r.find(c.refused) != std::string::npos);
    }
  }
  // Not an OBJ by its extension: not read.
  std::ofstream(dir / "fifo.txt") << "mtllib fifo.mtl\n" << triangle;
  CHECK(refusal(dir / "fifo.txt") == "");
  // Through load_mesh: the check's error, not the time limit's (bounded here
  // to 30 s, so that a regression fails with "did not finish" instead of
  // waiting the default 120 s).
  ::setenv("GLINT_IMPORT_TIMEOUT", "30", 1);
  try {
    static_cast<void>(glint::tools::load_mesh((dir / "fifo.obj").string()));
    FAIL("the FIFO was opened");
  } catch (const glint::tools::MeshError& e) {
    CHECK(std::string(e.what()).find("'mtllib fifo.mtl' is not a regular file") != std::string::npos);
  }
  ::unsetenv("GLINT_IMPORT_TIMEOUT");
  const auto loaded = glint::tools::load_mesh((dir / "ok.obj").string());
  REQUIRE(loaded.materials.size() == 1);
  CHECK(loaded.materials[0].name == "shiny");
  fs::remove_all(dir);
}
