// tools/gltf_check.hpp: a glTF's references are checked before assimp reads
// them (docs/import.md §4). Every rule is tested at its boundary from both
// sides: the last byte that fits is accepted and one more is refused, so a
// check that is off by one, or that wraps in 64 bits, fails here.
#include <doctest/doctest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/one_triangle_gltf.hpp"
#include "tools/gltf_check.hpp"
#include "tools/mesh_io.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using glint::test::one_triangle_gltf;

const fs::path& folder() {
  static const fs::path f = [] {
    const fs::path p = fs::temp_directory_path() / ("glint_gltf_check_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p / "sub");
    const auto bytes = glint::test::one_triangle_bytes();
    for (const char* name : {"tri.bin", "sub/tri.bin", "my tri.bin"})
      std::ofstream(p / name, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), 80);
    ::mkfifo((p / "fifo.bin").c_str(), 0600);
    // The uri "tri%2ebin" decodes to tri.bin (a regular file) and is opened
    // by assimp as written: a FIFO under that name.
    ::mkfifo((p / "tri%2ebin").c_str(), 0600);
    return p;
  }();
  return f;
}

// "" when the file is accepted, else the MeshError's message.
std::string refusal_of_file(const fs::path& path) {
  try {
    glint::tools::check_gltf_file(path);
    return "";
  } catch (const glint::tools::MeshError& e) {
    return e.what();
  }
}

std::string refusal(const json& doc, const std::string& name = "t.gltf") {
  std::ofstream(folder() / name) << doc.dump();
  return refusal_of_file(folder() / name);
}

std::string refusal_in_memory(std::span<const std::uint8_t> bytes, const std::string& extension) {
  try {
    glint::tools::check_gltf_memory(bytes, extension, "<memory>." + extension);
    return "";
  } catch (const glint::tools::MeshError& e) {
    return e.what();
  }
}

json with(const std::function<void(json&)>& change) {
  json doc = one_triangle_gltf();
  change(doc);
  return doc;
}

struct Case {
  const char* what;
  std::function<void(json&)> change;
  const char* refused;  // a piece of the message; nullptr: accepted
};

void check_cases(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    CAPTURE(c.what);
    const std::string r = refusal(with(c.change));
    if (!c.refused) {
      CHECK(r == "");
    } else {
      CHECK(r.find(c.refused) != std::string::npos);
      CHECK(r.find((folder() / "t.gltf").string() + ": cannot parse: ") == 0);  // names the file, one line
      CHECK(r.find('\n') == std::string::npos);
    }
  }
}

// A GLB of `doc` with buffer 0 as its BIN chunk; `patch` edits the bytes.
std::vector<std::uint8_t> glb_of(json doc, std::uint32_t bin_length = 80) {
  doc["buffers"][0].erase("uri");
  std::string text = doc.dump();
  while (text.size() % 4) text += ' ';
  auto bin = glint::test::one_triangle_bytes();
  bin.resize(bin_length);
  std::vector<std::uint8_t> out;
  const auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> 8 * i));
  };
  u32(0x46546C67), u32(2), u32(std::uint32_t(12 + 8 + text.size() + 8 + bin.size()));
  u32(std::uint32_t(text.size())), u32(0x4E4F534A);
  out.insert(out.end(), text.begin(), text.end());
  u32(std::uint32_t(bin.size())), u32(0x004E4942);
  out.insert(out.end(), bin.begin(), bin.end());
  return out;
}

void set_u32(std::vector<std::uint8_t>& bytes, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes.at(at + i) = std::uint8_t(v >> 8 * i);
}

std::string refusal_of_glb(const std::vector<std::uint8_t>& bytes) {
  std::ofstream(folder() / "t.glb", std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  const std::string from_file = refusal_of_file(folder() / "t.glb");
  // The same bytes in memory get the same verdict (the message names the source).
  const std::string from_memory = refusal_in_memory(bytes, "glb");
  CHECK(from_file.empty() == from_memory.empty());
  return from_file;
}

}  // namespace

TEST_CASE("gltf_check: the one-triangle file and its valid variants are accepted") {
  CHECK(refusal(one_triangle_gltf()) == "");
  const auto bytes = one_triangle_gltf().dump();
  CHECK(refusal_in_memory({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, "gltf") == "");
  // A JSON object is checked whatever the file's name (assimp reads a glTF
  // by its content); other bytes are not read at all.
  std::ofstream(folder() / "t.obj") << "\xEF\xBB\xBF \r\n{\"asset\": {\"version\": \"2.0\"}, \"buffers\": 7}";
  CHECK(refusal_of_file(folder() / "t.obj").find("glTF buffers: is not an array") != std::string::npos);
  std::ofstream(folder() / "t.json") << "{\"asset\": {\"version\": \"2.0\"}, \"buffers\": 7}";
  CHECK(refusal_of_file(folder() / "t.json").find("glTF buffers: is not an array") != std::string::npos);
  std::ofstream(folder() / "u.json") << "{\"not\": \"a glTF\"}";
  CHECK(refusal_of_file(folder() / "u.json") == "");
  std::ofstream(folder() / "t2.obj") << "v 0 0 0 {\"asset\": {\"version\": \"2.0\"}, \"buffers\": 7}";
  CHECK(refusal_of_file(folder() / "t2.obj") == "");
  const std::string garbage = "not json";
  const std::span<const std::uint8_t> g{reinterpret_cast<const std::uint8_t*>(garbage.data()), garbage.size()};
  CHECK(refusal_in_memory(g, "obj") == "");
  CHECK(refusal_in_memory(g, "gltf").find("<memory>.gltf: cannot parse: glTF JSON: ") == 0);
  CHECK(refusal_in_memory(g, "GLTF").find("glTF JSON") != std::string::npos);
  // glTF 1.0 (dictionaries, its own rules) is assimp's: not checked.
  CHECK(refusal(with([](json& d) {
          d["asset"]["version"] = "1.0";
          d["accessors"][0]["count"] = 100000;
        })) == "");
}

TEST_CASE("gltf_check: bufferViews and accessors inside their bytes, to the byte") {
  check_cases({
      {"a view that ends at its buffer's end", [](json& d) { d["bufferViews"][2]["byteLength"] = 8; }, nullptr},
      {"one byte past it", [](json& d) { d["bufferViews"][2]["byteLength"] = 9; }, "glTF bufferViews[2]: bytes 72 to 81 are past buffer 0's 80"},
      {"an offset past the buffer", [](json& d) { d["bufferViews"][1]["byteOffset"] = 2147483648u; }, "bytes 2147483648 to 2147483684"},
      {"offset + length wrapping 64 bits", [](json& d) { d["bufferViews"][1]["byteOffset"] = 18446744073709551600ull; }, "past buffer 0's 80"},
      {"a missing buffer", [](json& d) { d["bufferViews"][1]["buffer"] = 1; }, "buffer 1 does not exist (1 buffers)"},
      {"a view without byteLength", [](json& d) { d["bufferViews"][0].erase("byteLength"); }, "bufferViews[0]: has no byteLength"},
      {"an accessor that ends at its view's end, offset 4", [](json& d) {
         d["bufferViews"][0]["byteLength"] = 40;
         d["accessors"][0]["byteOffset"] = 4;
       }, nullptr},
      {"offset 5: one byte past", [](json& d) {
         d["bufferViews"][0]["byteLength"] = 40;
         d["accessors"][0]["byteOffset"] = 5;
       }, "glTF accessors[0]: bytes 5 to 41 are past its bufferView's 40"},
      {"offset 4 into the 36-byte view (assimp read the next view's bytes)", [](json& d) { d["accessors"][0]["byteOffset"] = 4; }, "bytes 4 to 40"},
      {"count one past", [](json& d) { d["accessors"][2]["count"] = 4; }, "accessors[2]: bytes 0 to 8 are past its bufferView's 6"},
      {"count 2^31 of vec3", [](json& d) { d["accessors"][0]["count"] = 2147483648u; }, "bytes 0 to 25769803776"},
      {"count x stride wrapping 64 bits", [](json& d) {
         d["bufferViews"][0]["byteStride"] = 16;
         d["accessors"][0]["count"] = 1152921504606846977ull;  // 2^60 + 1: (count - 1) * 16 = 2^64
       }, "past its bufferView's 36"},
      {"stride 16, count 3: 44 bytes fit in 44", [](json& d) {
         d["bufferViews"][0]["byteLength"] = 44;
         d["bufferViews"][0]["byteStride"] = 16;
       }, nullptr},
      {"and not in 43", [](json& d) {
         d["bufferViews"][0]["byteLength"] = 43;
         d["bufferViews"][0]["byteStride"] = 16;
       }, "bytes 0 to 44 are past its bufferView's 43"},
      {"stride equal to the element", [](json& d) { d["bufferViews"][0]["byteStride"] = 12; }, nullptr},
      {"stride shorter than the element", [](json& d) { d["bufferViews"][0]["byteStride"] = 8; }, "byteStride 8 is shorter than its 12-byte element"},
      {"stride not a multiple of 4", [](json& d) { d["bufferViews"][0]["byteStride"] = 14; }, "byteStride 14 is not a multiple of 4 from 4 to 252"},
      {"stride 256", [](json& d) { d["bufferViews"][0]["byteStride"] = 256; }, "byteStride 256"},
      {"stride 252", [](json& d) {
         d["bufferViews"][0]["byteLength"] = 36;
         d["bufferViews"][0]["byteStride"] = 252;
         d["accessors"][0]["count"] = 1;
       }, nullptr},
      {"an accessor without a view is zeros", [](json& d) { d["accessors"][1].erase("bufferView"); }, nullptr},
      {"a missing view", [](json& d) { d["accessors"][1]["bufferView"] = 3; }, "accessors[1]: bufferView 3 does not exist (3 views)"},
      {"an unknown component type", [](json& d) { d["accessors"][2]["componentType"] = 1234; }, "componentType 1234 is not a glTF component type"},
      {"an unknown type", [](json& d) { d["accessors"][2]["type"] = "VEC5"; }, "type 'VEC5' is not a glTF accessor type"},
      {"no type", [](json& d) { d["accessors"][2].erase("type"); }, "accessors[2]: has no type"},
      {"float indices: 12 bytes in a 6-byte view", [](json& d) { d["accessors"][2]["componentType"] = 5126; }, "bytes 0 to 12"},
      {"count 0", [](json& d) { d["accessors"][0]["count"] = 0; }, "accessors[0]: count is 0"},
      {"count 3.0: assimp reads a float as absent", [](json& d) { d["accessors"][0]["count"] = 3.0; }, "count is not a non-negative integer (a JSON number with"},
      {"byteOffset 0.0 of an accessor", [](json& d) { d["accessors"][0]["byteOffset"] = 0.0; }, "accessors[0]: byteOffset is not a non-negative integer"},
      {"byteOffset 36.0 of a view", [](json& d) { d["bufferViews"][1]["byteOffset"] = 36.0; }, "bufferViews[1]: byteOffset is not"},
      {"count 2.5", [](json& d) { d["accessors"][0]["count"] = 2.5; }, "count is not a non-negative integer"},
      {"count -1", [](json& d) { d["accessors"][0]["count"] = -1; }, "count is not a non-negative integer"},
      {"count \"3\"", [](json& d) { d["accessors"][0]["count"] = "3"; }, "count is not a non-negative integer"},
      {"accessors not an array", [](json& d) { d["accessors"] = json::object(); }, "glTF accessors: is not an array"},
      {"NORMAL a VEC2", [](json& d) { d["accessors"][1]["type"] = "VEC2"; }, "glTF meshes[0].primitives[0]: NORMAL is a VEC2 accessor, not a VEC3"},
      {"POSITION a VEC4", [](json& d) { d["accessors"][0]["type"] = "VEC4"; d["bufferViews"][0]["byteLength"] = 48; d["bufferViews"][1]["byteOffset"] = 48; d["bufferViews"][1]["byteLength"] = 24; d["accessors"][1]["count"] = 2; }, "POSITION is a VEC4 accessor"},
      {"NORMAL an accessor that does not exist", [](json& d) { d["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 3; }, "NORMAL accessor 3 does not exist (3 accessors)"},
      {"indices a VEC3", [](json& d) { d["accessors"][2]["type"] = "VEC3"; d["accessors"][2]["count"] = 1; }, "indices are not a SCALAR of unsigned bytes, shorts or ints"},
      {"indices of signed shorts", [](json& d) { d["accessors"][2]["componentType"] = 5122; }, "indices are not a SCALAR"},
      {"indices of unsigned bytes", [](json& d) { d["accessors"][2]["componentType"] = 5121; }, nullptr},
      {"POSITION given as a float", [](json& d) { d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 0.0; }, "POSITION is not a non-negative integer"},
      {"an accessor not an object", [](json& d) { d["accessors"][1] = 7; }, "accessors[1]: is not an object"},
  });
}

TEST_CASE("gltf_check: matrices' columns are 4-byte aligned; sparse accessors") {
  // One extra accessor on a view of its own at the buffer's start.
  const auto matrix = [](const char* type, int component, int bytes) {
    return [=](json& d) {
      d["bufferViews"].push_back({{"buffer", 0}, {"byteLength", bytes}});
      d["accessors"].push_back({{"bufferView", 3}, {"componentType", component}, {"count", 1}, {"type", type}});
    };
  };
  check_cases({
      {"MAT3 of bytes: 12 bytes (not 9)", matrix("MAT3", 5121, 12), nullptr},
      {"MAT3 of bytes in 11", matrix("MAT3", 5121, 11), "accessors[3]: bytes 0 to 12 are past its bufferView's 11"},
      {"MAT2 of shorts: 8 bytes", matrix("MAT2", 5123, 8), nullptr},
      {"MAT2 of shorts in 7", matrix("MAT2", 5123, 7), "bytes 0 to 8"},
      {"MAT3 of shorts: 24 bytes (not 18)", matrix("MAT3", 5122, 24), nullptr},
      {"MAT3 of shorts in 23", matrix("MAT3", 5122, 23), "bytes 0 to 24"},
      {"MAT4 of floats: 64 bytes", matrix("MAT4", 5126, 64), nullptr},
      {"MAT4 of floats in 63", matrix("MAT4", 5126, 63), "bytes 0 to 64"},
      {"VEC3 of bytes: 3, unpadded", matrix("VEC3", 5120, 3), nullptr},
      {"VEC3 of bytes in 2", matrix("VEC3", 5120, 2), "bytes 0 to 3"},
  });
  // Sparse: one index (16-bit, view 2) and one vec3 value (view 1, from byte 24).
  const auto sparse = [](int count, int value_offset, int index_type = 5123) {
    return [=](json& d) {
      d["accessors"][0]["sparse"] = {{"count", count},
                                     {"indices", {{"bufferView", 2}, {"componentType", index_type}}},
                                     {"values", {{"bufferView", 1}, {"byteOffset", value_offset}}}};
    };
  };
  check_cases({
      {"a sparse accessor whose value ends at its view's end", sparse(1, 24), nullptr},
      {"one byte past", sparse(1, 25), "accessors[0].sparse.values: bytes 25 to 37 are past its bufferView's 36"},
      {"three values in 36 bytes, three indices in 6", sparse(3, 0), nullptr},
      {"four: more than the accessor's count", sparse(4, 0), "accessors[0].sparse: count 4 is not from 1 to the accessor's 3"},
      {"count 0", sparse(0, 0), "sparse: count 0"},
      {"32-bit indices: 12 bytes in 6", sparse(3, 0, 5125), "sparse.indices: bytes 0 to 12 are past its bufferView's 6"},
      {"float indices", sparse(1, 0, 5126), "sparse.indices: componentType 5126 is not an unsigned byte, short or int"},
      {"no values", [sparse](json& d) {
         sparse(1, 0)(d);
         d["accessors"][0]["sparse"].erase("values");
       }, "accessors[0].sparse.values: is missing"},
  });
}

TEST_CASE("gltf_check: a buffer's uri: data:, or a regular file inside the glTF's folder") {
  const auto uri = [](const char* u, int length = 80) {
    return [=](json& d) {
      d["buffers"][0]["uri"] = u;
      d["buffers"][0]["byteLength"] = length;
    };
  };
  const std::string data = std::string("data:application/octet-stream;base64,") + glint::test::kOneTriangleBase64;
  check_cases({
      {"a file beside it", uri("tri.bin"), nullptr},
      {"a file in a subfolder", uri("sub/tri.bin"), nullptr},
      {"a percent-encoded name", uri("my%20tri.bin"), nullptr},
      {"a FIFO under the name as written", uri("tri%2ebin"), "uri 'tri%2ebin', as written, names something that is not a regular file"},
      {"a file as long as byteLength", uri("tri.bin", 80), nullptr},
      {"one byte short", uri("tri.bin", 81), "uri 'tri.bin' is 80 bytes, less than its byteLength 81"},
      {"a missing file", uri("nowhere.bin"), "glTF buffers[0]: uri 'nowhere.bin': no such file"},
      {"a folder", uri("sub"), "uri 'sub' is not a regular file"},
      {"a FIFO (it blocked the importer until its time limit)", uri("fifo.bin"), "uri 'fifo.bin' is not a regular file"},
      {"an absolute path", uri("/etc/passwd"), "uri '/etc/passwd' is an absolute path"},
      {"/dev/zero", uri("/dev/zero"), "is an absolute path"},
      {"a backslash root", uri("\\etc\\passwd"), "is an absolute path"},
      {"'..' up and out", uri("../../../../etc/hostname"), "leaves the glTF's folder (a '..' segment)"},
      {"'..' in the middle", uri("sub/../tri.bin"), "a '..' segment"},
      {"'..' with backslashes", uri("sub\\..\\..\\x.bin"), "a '..' segment"},
      {"'..' percent-encoded", uri("%2e%2e/tri.bin"), "a '..' segment"},
      {"a name that only starts with dots", uri("..tri.bin"), "no such file"},
      {"file://", uri("file:///etc/passwd"), "has a scheme"},
      {"http://", uri("http://example.com/tri.bin"), "has a scheme"},
      {"a drive letter", uri("C:\\tri.bin"), "has a scheme"},
      {"a bad escape", uri("tri%zz.bin"), "is not a valid URI reference"},
      {"an escaped NUL", uri("tri.bin%00.txt"), "is not a valid URI reference"},
      {"a control byte is shown escaped", uri("nowhere\n.bin"), "uri 'nowhere\\x0a.bin': no such file"},
      {"an empty uri", uri(""), "buffers[0]: uri is empty"},
      {"a uri that is not a string", [](json& d) { d["buffers"][0]["uri"] = 5; }, "buffers[0]: uri is not a string"},
      {"no byteLength", [](json& d) { d["buffers"][0].erase("byteLength"); }, "buffers[0]: has no byteLength"},
      {"no uri outside a GLB", [](json& d) { d["buffers"][0].erase("uri"); }, "has no uri (and is not a GLB's BIN chunk)"},
      {"data: of 80 bytes for 80", uri(data.c_str(), 80), nullptr},
      {"data: of 80 bytes for 81", uri(data.c_str(), 81), "its data: uri holds 80 bytes, less than its byteLength 81"},
      {"DATA: in capitals", uri(("DATA:" + data.substr(5)).c_str(), 81), "holds 80 bytes"},
  });
  // In memory there is no folder: only data: uris.
  const std::string external = with(uri("tri.bin")).dump();
  CHECK(refusal_in_memory({reinterpret_cast<const std::uint8_t*>(external.data()), external.size()}, "gltf")
            .find("<memory>.gltf: cannot parse: glTF buffers[0]: uri 'tri.bin' names a file, and a glTF read from memory has no folder") == 0);
}

TEST_CASE("gltf_check: a GLB's header and chunk lengths against the file") {
  const auto good = glb_of(one_triangle_gltf());
  CHECK(refusal_of_glb(good) == "");
  const std::size_t json_length = good[12] | good[13] << 8 | good[14] << 16 | std::size_t(good[15]) << 24;
  const std::size_t bin_header = 20 + json_length;
  {
    auto b = good;
    set_u32(b, 8, std::uint32_t(good.size() + 1));
    CHECK(refusal_of_glb(b).find("the GLB header says " + std::to_string(good.size() + 1) + " bytes; the file has " +
                                 std::to_string(good.size())) != std::string::npos);
    set_u32(b, 8, 19);
    CHECK(refusal_of_glb(b).find("the GLB header says 19 bytes") != std::string::npos);
  }
  {
    auto b = good;
    set_u32(b, 12, 0xfffffff0u);  // took assimp 51 s to refuse
    CHECK(refusal_of_glb(b).find("the GLB's JSON chunk of 4294967280 bytes is past the file's") != std::string::npos);
    set_u32(b, 12, std::uint32_t(good.size() - 19));
    CHECK(refusal_of_glb(b).find("JSON chunk of") != std::string::npos);
  }
  {
    auto b = good;
    set_u32(b, bin_header, 81);
    CHECK(refusal_of_glb(b).find("the GLB's BIN chunk of 81 bytes is past the file's " + std::to_string(good.size())) !=
          std::string::npos);
  }
  {
    auto b = good;
    set_u32(b, 16, 0x12345678);
    CHECK(refusal_of_glb(b).find("the GLB's first chunk is not JSON") != std::string::npos);
  }
  CHECK(refusal_of_glb(std::vector<std::uint8_t>(good.begin(), good.begin() + 19)).find("a GLB of 19 bytes") !=
        std::string::npos);
  // A BIN chunk shorter than buffer 0's byteLength; and exactly as long.
  CHECK(refusal_of_glb(glb_of(one_triangle_gltf(), 76)).find("byteLength 80 is past the GLB's BIN chunk of 76 bytes") !=
        std::string::npos);
  CHECK(refusal_of_glb(glb_of(with([](json& d) { d["buffers"][0]["byteLength"] = 76; }), 76)).find(
            "bufferViews[2]: bytes 72 to 78 are past buffer 0's 76") != std::string::npos);
  // A GLB's own views are checked like a .gltf's.
  CHECK(refusal_of_glb(glb_of(with([](json& d) { d["accessors"][0]["byteOffset"] = 4; }))).find("bytes 4 to 40") !=
        std::string::npos);
  {
    auto b = good;
    set_u32(b, 4, 1);  // glTF 1.0's binary form: assimp's alone
    CHECK(refusal_of_glb(b) == "");
  }
}

TEST_CASE("gltf_check: load_mesh runs it (in the importer's child) before assimp") {
  std::ofstream(folder() / "ok.gltf") << one_triangle_gltf().dump();
  CHECK(glint::tools::load_mesh((folder() / "ok.gltf").string()).mesh.indices.size() == 3);
  std::ofstream(folder() / "abs.gltf") << with([](json& d) { d["buffers"][0]["uri"] = "/etc/passwd"; }).dump();
  try {
    static_cast<void>(glint::tools::load_mesh((folder() / "abs.gltf").string()));
    FAIL("an absolute uri was read");
  } catch (const glint::tools::MeshError& e) {
    CHECK(std::string(e.what()).find("uri '/etc/passwd' is an absolute path") != std::string::npos);
  }
  const auto glb = glb_of(with([](json& d) { d["accessors"][0]["byteOffset"] = 4; }));
  try {
    static_cast<void>(glint::tools::load_mesh_from_memory(glb, "glb"));
    FAIL("an accessor past its view was read");
  } catch (const glint::tools::MeshError& e) {
    CHECK(std::string(e.what()).find("<memory>.glb: cannot parse: glTF accessors[0]: bytes 4 to 40") == 0);
  }
  CHECK(glint::tools::load_mesh_from_memory(glb_of(one_triangle_gltf()), "glb").mesh.indices.size() == 3);
}

TEST_CASE("gltf_check: a key twice in one object is refused (this reader keeps the last, assimp's the first)") {
  const std::string base = one_triangle_gltf().dump();
  REQUIRE(base.back() == '}');
  const auto text_refusal = [](const std::string& text) {
    std::ofstream(folder() / "dup.gltf") << text;
    return refusal_of_file(folder() / "dup.gltf");
  };
  CHECK(text_refusal(base) == "");  // the same keys in different objects are fine
  // A glTF 2.0 asset for assimp, glTF 1.0 (unchecked) for the last one seen.
  const std::string second_asset = base.substr(0, base.size() - 1) + R"(,"asset":{"version":"1.0"}})";
  CHECK(text_refusal(second_asset).find("glTF JSON has the key 'asset' twice in one object") != std::string::npos);
  // Inside a buffer: a path out of the folder first, a harmless uri last.
  std::string uri_twice = base;
  const std::size_t at = uri_twice.find(R"("uri":)");
  REQUIRE(at != std::string::npos);
  uri_twice.insert(at, R"("uri":"../../etc/passwd",)");
  CHECK(text_refusal(uri_twice).find("the key 'uri' twice") != std::string::npos);
  // Deep in the tree, and a key whose name needs escaping when shown.
  std::string nested = base;
  const std::size_t type_at = nested.find(R"("type":"VEC3")");
  REQUIRE(type_at != std::string::npos);
  nested.insert(type_at, R"("x\n":1,"x\n":2,)");
  CHECK(text_refusal(nested).find("the key 'x\\x0a' twice") != std::string::npos);
}
