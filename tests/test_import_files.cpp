// tools/import_files.hpp: the files assimp may open while it imports a model
// are the model and regular files inside its folder, after symbolic links
// resolve (docs/import.md §4, "Files the importer opens"). The checks before
// assimp know a few formats by their extension; assimp knows them by their
// content, and builds names the checks never see (an OBJ's `mtllib \` joined
// to the next line, glTF 1.0's buffers). Each case here got past those checks
// and opened /etc/passwd, a symbolic link out of the folder or a FIFO (which
// blocked until the importer's time limit) before the guard.
#include <doctest/doctest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <assimp/IOStream.hpp>

#include "tests/support/one_triangle_gltf.hpp"
#include "tools/import_files.hpp"
#include "tools/mesh_io.hpp"

namespace {

namespace fs = std::filesystem;

// load_mesh's error, or "" when it imports.
std::string refusal(const fs::path& model) {
  try {
    static_cast<void>(glint::tools::load_mesh(model.string()));
    return "";
  } catch (const glint::tools::MeshError& e) {
    return e.what();
  }
}

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("glint_import_files_" + std::to_string(::getpid()));
  Scratch() {
    fs::remove_all(dir);
    fs::create_directories(dir / "model" / "sub");
    fs::create_directories(dir / "elsewhere");
    // Bounded, so that a regression fails with "did not finish" in 20 s
    // rather than the default 120 s.
    ::setenv("GLINT_IMPORT_TIMEOUT", "20", 1);
  }
  ~Scratch() {
    ::unsetenv("GLINT_IMPORT_TIMEOUT");
    fs::remove_all(dir);
  }
};

void write_bytes(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// The one-triangle glTF with its buffer in the file `uri`.
std::string gltf_with_buffer(const std::string& uri) {
  nlohmann::json doc = glint::test::one_triangle_gltf();
  doc["buffers"][0]["uri"] = uri;
  return doc.dump();
}

const std::string kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n";

}  // namespace

TEST_CASE("import files: regular files inside the model's folder are opened, whatever the format") {
  Scratch s;
  const fs::path m = s.dir / "model";
  write_bytes(m / "sub" / "tri.bin", glint::test::one_triangle_bytes());
  std::ofstream(m / "a.gltf") << gltf_with_buffer("sub/tri.bin");
  CHECK(refusal(m / "a.gltf") == "");
  // A link inside the folder to a file inside it, and the model reached
  // through a link to its folder: both resolve inside.
  fs::create_symlink("sub/tri.bin", m / "link.bin");
  std::ofstream(m / "b.gltf") << gltf_with_buffer("link.bin");
  CHECK(refusal(m / "b.gltf") == "");
  fs::create_directory_symlink(m, s.dir / "model_link");
  CHECK(refusal(s.dir / "model_link" / "a.gltf") == "");
  // An OBJ with its material library.
  std::ofstream(m / "shiny.mtl") << "newmtl shiny\nNs 200\n";
  std::ofstream(m / "lit.obj") << "mtllib shiny.mtl\nusemtl shiny\n" << kTriangleObj;
  CHECK(refusal(m / "lit.obj") == "");
  // A reference that does not exist stays assimp's: an OBJ imports with
  // default materials.
  std::ofstream(m / "missing.obj") << "mtllib nowhere.mtl\n" << kTriangleObj;
  CHECK(refusal(m / "missing.obj") == "");
}

TEST_CASE("import files: outside the folder, through a link out of it, or not a regular file: refused") {
  Scratch s;
  const fs::path m = s.dir / "model";
  write_bytes(s.dir / "elsewhere" / "tri.bin", glint::test::one_triangle_bytes());
  fs::create_symlink(s.dir / "elsewhere" / "tri.bin", m / "out.bin");
  REQUIRE(::mkfifo((m / "fifo").c_str(), 0600) == 0);
  REQUIRE(::mkfifo((m / "fifo.mtl").c_str(), 0600) == 0);
  const std::string outside = "lies outside the model's folder", fifo = "which is not a regular file";
  const struct {
    const char* file;
    std::string text;
    std::string refused;
  } cases[] = {
      // assimp reads a glTF by its content under any name; the glTF check
      // now does too (and refuses these first), but a link is a regular
      // file to it.
      {"tri.json", gltf_with_buffer("../elsewhere/tri.bin"), "leaves the glTF's folder"},
      {"tri_noext", gltf_with_buffer("../elsewhere/tri.bin"), "leaves the glTF's folder"},
      {"link.txt", gltf_with_buffer("out.bin"), outside},
      {"link.gltf", gltf_with_buffer("out.bin"), outside},
      {"fifo.dat", gltf_with_buffer("fifo"), "is not a regular file"},
      // glTF 1.0 (dictionaries) is assimp's alone.
      {"v1.gltf",
       R"({"asset":{"version":"1.0"},"buffers":{"b":{"byteLength":44,"uri":"fifo","type":"arraybuffer"}},)"
       R"("bufferViews":{"pv":{"buffer":"b","byteOffset":0,"byteLength":36,"target":34962},)"
       R"("iv":{"buffer":"b","byteOffset":36,"byteLength":6,"target":34963}},)"
       R"("accessors":{"pa":{"bufferView":"pv","byteOffset":0,"componentType":5126,"count":3,"type":"VEC3"},)"
       R"("ia":{"bufferView":"iv","byteOffset":0,"componentType":5123,"count":3,"type":"SCALAR"}},)"
       R"("meshes":{"m":{"primitives":[{"attributes":{"POSITION":"pa"},"indices":"ia","mode":4}]}},)"
       R"("nodes":{"n":{"meshes":["m"]}},"scenes":{"s":{"nodes":["n"]}},"scene":"s"})",
       fifo},
      // OBJ's check reads a `.obj`; assimp reads an OBJ by its content, and
      // joins a line ending in a backslash to the next.
      {"obj.txt", "mtllib fifo.mtl\n" + kTriangleObj, fifo},
      {"continued.obj", "mtllib \\\nfifo.mtl\n" + kTriangleObj, fifo},
      {"outside.obj", "mtllib ../elsewhere/x.mtl\n" + kTriangleObj, outside},
  };
  std::ofstream(s.dir / "elsewhere" / "x.mtl") << "newmtl shiny\nNs 200\n";
  for (const auto& c : cases) {
    const std::string file = c.file;
    CAPTURE(file);
    std::ofstream(m / c.file) << c.text;
    const std::string r = refusal(m / c.file);
    CAPTURE(r);
    CHECK(r.find((m / c.file).string() + ": cannot parse: ") == 0);
    CHECK(r.find(c.refused) != std::string::npos);
    CHECK(r.find("did not finish") == std::string::npos);
  }
}

TEST_CASE("import files: the guard itself") {
  Scratch s;
  const fs::path m = s.dir / "model";
  std::ofstream(m / "a.obj") << kTriangleObj;
  std::ofstream(s.dir / "elsewhere" / "b.obj") << kTriangleObj;
  {
    glint::tools::ImportFiles files(m / "a.obj");
    CHECK(files.Exists((m / "a.obj").c_str()));
    CHECK_FALSE(files.Exists((m / "none.obj").c_str()));  // absent, and no refusal
    CHECK(files.refusal() == "");
    CHECK_FALSE(files.Exists((s.dir / "elsewhere" / "b.obj").c_str()));
    CHECK(files.refusal().find("lies outside the model's folder") != std::string::npos);
    CHECK(files.Open((s.dir / "elsewhere" / "b.obj").c_str()) == nullptr);
  }
  {
    glint::tools::ImportFiles files(m / "a.obj");
    CHECK(files.Open((m / "a.obj").c_str(), "wb") == nullptr);  // reading only
    CHECK(files.refusal().find("asked to write") != std::string::npos);
    Assimp::IOStream* const read = files.Open((m / "a.obj").c_str());
    REQUIRE(read != nullptr);
    CHECK(read->FileSize() == kTriangleObj.size());
    files.Close(read);
  }
  {
    // assimp tries a relative name against the working directory first and
    // the model's folder after: a refusal is forgotten once a file of that
    // name is found inside (a copy of an LWS scene's object in the working
    // directory failed the import), and kept for any other name.
    std::ofstream(m / "part.lwo") << "x";
    std::ofstream(s.dir / "elsewhere" / "part.lwo") << "x";
    glint::tools::ImportFiles files(m / "a.obj");
    CHECK_FALSE(files.Exists((s.dir / "elsewhere" / "part.lwo").c_str()));
    CHECK_FALSE(files.Exists((s.dir / "elsewhere" / "b.obj").c_str()));
    CHECK(files.refusal().find("part.lwo") != std::string::npos);
    CHECK(files.Exists((m / "part.lwo").c_str()));
    CHECK(files.refusal().find("elsewhere/b.obj', which lies outside") != std::string::npos);
    CHECK(files.Exists((m / "a.obj").c_str()));  // (another name: b.obj's refusal stays)
    CHECK(files.refusal().find("b.obj") != std::string::npos);
  }
  {
    // A model from memory opens no file at all.
    glint::tools::ImportFiles files(std::nullopt);
    CHECK_FALSE(files.Exists((m / "a.obj").c_str()));
    CHECK(files.refusal().find("a model read from memory may not open") != std::string::npos);
  }
  // Through load_mesh_from_memory: an OBJ naming an existing library.
  std::ofstream(m / "shiny.mtl") << "newmtl shiny\nNs 200\n";
  const std::string obj = "mtllib " + (m / "shiny.mtl").string() + "\n" + kTriangleObj;
  try {
    static_cast<void>(glint::tools::load_mesh_from_memory(
        std::span(reinterpret_cast<const std::uint8_t*>(obj.data()), obj.size()), "obj"));
    FAIL("the memory import opened a file");
  } catch (const glint::tools::MeshError& e) {
    CHECK(std::string(e.what()).find("a model read from memory may not open") != std::string::npos);
  }
}
