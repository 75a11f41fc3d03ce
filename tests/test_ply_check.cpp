// tools/ply_check.hpp: a PLY's body walked against its header before assimp
// reads it (docs/import.md §4). One triangle in ASCII and in both binary
// byte orders, each count one too large and one too small.
#include <doctest/doctest.h>

#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tools/mesh_io.hpp"
#include "tools/ply_check.hpp"

namespace {

namespace fs = std::filesystem;

std::string refusal(const std::string& bytes) {
  try {
    glint::tools::check_ply_body({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, "t.ply");
    return "";
  } catch (const glint::tools::MeshError& e) {
    return e.what();
  }
}

std::string ascii(const std::string& vertices, const std::string& faces, const std::string& body,
                  const std::string& extra_header = "") {
  return "ply\nformat ascii 1.0\ncomment one triangle\nelement vertex " + vertices +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + faces +
         "\nproperty list uchar int vertex_indices\n" + extra_header + "end_header\n" + body;
}

const std::string kTriangle = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

// The triangle in binary: 3 vertices of 3 floats, one face of a count
// (`count_type`, `count`) and `entries` int32 indices 0, 1, 2, ...
std::string binary(bool little, std::uint64_t vertices, const char* count_type, std::uint32_t count, unsigned entries,
                   const std::string& tail = "") {
  std::string s = std::string("ply\nformat ") + (little ? "binary_little_endian" : "binary_big_endian") +
                  " 1.0\nelement vertex " + std::to_string(vertices) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list " + count_type +
                  " int vertex_indices\nend_header\n";
  const auto put = [&](std::uint64_t v, unsigned bytes) {
    for (unsigned b = 0; b < bytes; ++b) s += char(v >> 8 * (little ? b : bytes - 1 - b));
  };
  const float corners[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (float f : corners) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    put(u, 4);
  }
  put(count, std::string(count_type) == "uchar" || std::string(count_type) == "char" ? 1
             : std::string(count_type) == "ushort" || std::string(count_type) == "short" ? 2
                                                                                          : 4);
  for (unsigned k = 0; k < entries; ++k) put(k % 3, 4);
  return s + tail;
}

}  // namespace

TEST_CASE("ply_check: ASCII, one element a line, every count one too large and one too small") {
  CHECK(refusal(ascii("3", "1", kTriangle)) == "");
  CHECK(refusal(ascii("3", "1", kTriangle + "\n\n  \r\n\f")) == "");               // trailing blank lines
  CHECK(refusal(ascii("3", "1", "0 0 0\n1 0 0\r\n 0\t1 0 \r3 0 1 2")) == "");  // LF, CR LF, a lone CR, no last line end
  std::string cr_only = ascii("3", "1", kTriangle);
  for (char& c : cr_only) c = c == '\n' ? '\r' : c;
  CHECK(refusal(cr_only) == "");  // CR-only line ends, header too (the body check; load_mesh's pre-check still wants LF after end_header)
  // "PLY" in any case is assimp's magic: checked as "ply" (it skipped every check).
  std::string upper = ascii("3", "1", "0 0 0\n1 0 0\n0 1 0\n3\n0 1 2\n");
  upper.replace(0, 3, "PLY");
  CHECK(refusal(upper).find("face 0 of 1 has 1 values on its line, fewer") != std::string::npos);
  upper.replace(0, 3, "pLy");
  CHECK(refusal(upper).find("face 0 of 1 has 1 values") != std::string::npos);
  // A blank line inside the body: assimp skips one empty line and reads
  // the next, and a line of spaces, as an element of zeros (two empty lines
  // aborted its triangulation).
  for (const char* blank : {"\n", "   \n", "\n\n", "\t\r\n"}) {
    CAPTURE(blank);
    CHECK(refusal(ascii("3", "1", std::string("0 0 0\n1 0 0\n") + blank + "0 1 0\n3 0 1 2\n")) ==
          "t.ply: cannot parse: PLY a blank line where vertex 2 of 3 should be (assimp reads some blank lines as elements of zeros)");
  }
  // Form feeds, vertical tabs and NUL bytes: assimp ends a line at a form
  // feed or NUL and does not take a vertical tab for a space.
  for (const std::string odd : {std::string("\f"), std::string("\v"), std::string(1, '\0')}) {
    CHECK(refusal(ascii("3", "1", "0 0 0\n1 0 0\n0 1 0\n3 0 1" + odd + "2\n")).find("face 0 of 1's line holds a form feed, vertical tab or NUL byte") !=
          std::string::npos);
  }
  CHECK(refusal(ascii("3", "1", kTriangle).insert(3, "\r")) == "");             // CR LF after "ply"
  // assimp reads one element a line, zeros for what the line lacks and
  // nothing of what it has past that: an element across lines was faces of
  // vertex 0 (0, 0, 0), one with a value more a shifted walk.
  CHECK(refusal(ascii("3", "1", "0 0\n0 1 0 0 0 1 0 3\n0\t1 2")) ==
        "t.ply: cannot parse: PLY vertex 0 of 3 has 2 values on its line, fewer than its properties need (one element a line, as assimp reads it)");
  CHECK(refusal(ascii("3", "1", "0 0 0\n1 0 0\n0 1 0\n3\n0 1 2\n")).find("face 0 of 1 has 1 values on its line, fewer") != std::string::npos);
  CHECK(refusal(ascii("3", "1", "0 0 0\n1 0 0 7\n0 1 0\n3 0 1 2\n")) ==
        "t.ply: cannot parse: PLY vertex 1 of 3 has 4 values on its line, more than the 3 its properties take (one element a line, as assimp reads it)");
  CHECK(refusal(ascii("3", "2", kTriangle)) ==
        "t.ply: cannot parse: PLY body ends inside face 1 of 2 (a list count or the header's counts are too large)");
  CHECK(refusal(ascii("3", "0", kTriangle)).find("body goes on after its last element") != std::string::npos);
  CHECK(refusal(ascii("4", "1", kTriangle)).find("vertex 3 of 4 has 4 values on its line, more than the 3") != std::string::npos);
  CHECK(refusal(ascii("2", "1", kTriangle)).find("face 0 of 1 has no vertices") != std::string::npos);  // its count falls on a 0
  CHECK(refusal(ascii("2", "1", "0 0 0\n1 0 0\n3 1 0 3 0 1 2\n")).find("face 0 of 1 has 7 values on its line, more than the 4") != std::string::npos);
  CHECK(refusal(ascii("3", "1", "0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n")).find("face 0 of 1 has 4 values on its line, fewer") != std::string::npos);
  CHECK(refusal(ascii("3", "1", "0 0 0\n1 0 0\n0 1 0\n2 0 1 2\n")).find("face 0 of 1 has 4 values on its line, more than the 3") != std::string::npos);
  // A face claiming 255 entries took the next faces' numbers as its own
  // (fabricated triangles, exit 0).
  CHECK(refusal(ascii("3", "3", "0 0 0\n1 0 0\n0 1 0\n255 0 1 2\n3 0 1 2\n3 2 1 0\n")).find("face 0 of 3 has 4 values on its line, fewer") !=
        std::string::npos);
  CHECK(refusal(ascii("3", "1", "0 0 0\n1 0 0\n0 1 0\nx 0 1 2\n")).find("face 0 of 1's list count 'x' is not a count") !=
        std::string::npos);
  CHECK(refusal(ascii("3", "1", "0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n")).find("list count '-3' is not a count") != std::string::npos);
  // A face of no vertices aborted assimp (its triangulation's assertion);
  // an empty list elsewhere is only a list.
  CHECK(refusal(ascii("3", "2", "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0\n")) == "t.ply: cannot parse: PLY face 1 of 2 has no vertices");
  CHECK(refusal(ascii("3", "1", kTriangle + "0\n", "element edge 1\nproperty list uchar int vertex_indices\n")) == "");
  // An element count no body can hold is refused when the lines run out,
  // at once; an element of no properties reads nothing, however many.
  CHECK(refusal(ascii("1152921504606846976", "1", kTriangle)).find("vertex 3 of 1152921504606846976 has 4 values") !=
        std::string::npos);
  CHECK(refusal(ascii("1152921504606846976", "0", "0 0 0\n")).find("ends inside vertex 1 of 1152921504606846976") !=
        std::string::npos);
  CHECK(refusal(ascii("3", "1", kTriangle, "element nothing 1152921504606846976\n")) == "");
  CHECK(refusal("not a ply at all") == "");
}

TEST_CASE("ply_check: a header line the check does not understand is refused, not left to assimp") {
  // assimp reads more headers than the check walks, and then builds faces
  // the file does not hold from a body nobody checked: a property line with
  // a word more gave a triangle of another face's corners; a list counted
  // by a float a degenerate one.
  const struct {
    std::string header_change;
    const char* refused;
  } cases[] = {
      {"property quaternion q\n", "header line 10 'property quaternion q': an unknown type"},
      {"property float w extra\n", "header line 10 'property float w extra': not 'property TYPE NAME'"},
      {"property list float uchar more\n", "a list counted by a type that is not an integer"},
      {"property list uchar quaternion more\n", "an unknown value type"},
      {"property list uchar int\n", "not 'property list COUNT_TYPE VALUE_TYPE NAME'"},
      {"element tristrips 1\nproperty list int int vertex_indices\n", "'element tristrips 1': triangle strips (glint imports faces only)"},
      {"element things x\n", "the count is not a number"},
      {"element things\n", "not 'element NAME COUNT'"},
      {"Created by a tool, no keyword\n", ""},  // skipped by both (Wuson.ply has one)
      {"format ascii 1.0\n", ""},  // a second format line: the last one counts, as before
  };
  for (const auto& c : cases) {
    CAPTURE(c.header_change);
    const std::string r = refusal(ascii("3", "1", kTriangle, c.header_change));
    if (!*c.refused) {
      CHECK(r == "");
    } else {
      CHECK(r.find("t.ply: cannot parse: PLY header line") == 0);
      CHECK(r.find(c.refused) != std::string::npos);
    }
  }
  CHECK(refusal(ascii("3", "7", kTriangle).replace(4, 16, "format ascii 2 x")).find("header line 2 'format ascii 2 x': not 'format TYPE VERSION'") != std::string::npos);
  CHECK(refusal(ascii("3", "7", kTriangle).replace(4, 16, "format binary_middle_endian 1.0")).find("an unknown format") != std::string::npos);
  CHECK(refusal("plywood\n" + kTriangle).find("header line 1 'plywood': the first line is not 'ply'") != std::string::npos);
  CHECK(refusal("ply\nelement vertex 0\nend_header\n").find("header line 3 'end_header': no format line before it") != std::string::npos);
  CHECK(refusal("ply\nformat ascii 1.0\nend_header now\n").find("words after end_header") != std::string::npos);
  CHECK(refusal("ply\nformat ascii 1.0\nproperty float x\nend_header\n").find("a property before any element") != std::string::npos);
  CHECK(refusal("ply\nformat ascii 1.0\nelement vertex 0").find("header without an end_header line") != std::string::npos);
  // A binary body behind a header with a word more: refused at the header.
  std::string extra = binary(true, 3, "uchar", 3, 3);
  extra.replace(extra.find("property float z"), 16, "property float z extra");
  CHECK(refusal(extra).find("'property float z extra': not 'property TYPE NAME'") != std::string::npos);
}

TEST_CASE("ply_check: binary, both byte orders, counts signed and unsigned, 128-bit ends") {
  for (const bool little : {true, false}) {
    CAPTURE(little);
    CHECK(refusal(binary(little, 3, "uchar", 3, 3)) == "");
    CHECK(refusal(binary(little, 3, "ushort", 3, 3)) == "");
    CHECK(refusal(binary(little, 3, "uint", 3, 3)) == "");
    CHECK(refusal(binary(little, 3, "uchar", 3, 3, "\n")) == "");  // a trailing newline
    CHECK(refusal(binary(little, 3, "uchar", 3, 3, std::string(3, '\0'))) == "");
    CHECK(refusal(binary(little, 3, "uchar", 4, 3)) ==
          "t.ply: cannot parse: PLY body ends inside face 0 of 1 (a list count or the header's counts are too large)");
    CHECK(refusal(binary(little, 3, "uchar", 2, 3)) ==
          "t.ply: cannot parse: PLY body goes on for 4 bytes after its last element (a list count or the header's counts are too small)");
    CHECK(refusal(binary(little, 3, "uchar", 3, 3, "x")).find("goes on for 1 bytes after its last element") != std::string::npos);
    CHECK(refusal(binary(little, 3, "uchar", 255, 3)).find("ends inside face 0 of 1") != std::string::npos);
    // A count as large as its type holds, and a big-endian count read the other way round would be small.
    CHECK(refusal(binary(little, 3, "ushort", 0x0300, 3)).find("ends inside face 0 of 1") != std::string::npos);
    CHECK(refusal(binary(little, 3, "uint", 0xffffffffu, 3)).find("ends inside face 0 of 1") != std::string::npos);
    // Signed counts: 0xff is -1 as a char and 255 as a uchar.
    CHECK(refusal(binary(little, 3, "char", 0xff, 3)).find("face 0 of 1 has a negative list count") != std::string::npos);
    CHECK(refusal(binary(little, 3, "short", 0xffff, 3)).find("has a negative list count") != std::string::npos);
    CHECK(refusal(binary(little, 3, "char", 3, 3)) == "");
    CHECK(refusal(binary(little, 3, "uchar", 0, 0)) == "t.ply: cannot parse: PLY face 0 of 1 has no vertices");
    // Vertex counts: two too many (one too many can line up: the face's
    // count then falls on a zero byte of an index), one too few, and 2^62
    // (12 x 2^62 wraps to 0 in 64 bits).
    CHECK(refusal(binary(little, 5, "uchar", 3, 3)).find("body ends inside vertex 4 of 5 (the header's counts need more") !=
          std::string::npos);
    CHECK(refusal(binary(little, 2, "uchar", 3, 3)).find("face 0 of 1 has no vertices") != std::string::npos);  // on a 0 byte
    CHECK(refusal(binary(little, 4611686018427387904ull, "uchar", 3, 3))
              .find("body ends inside vertex 4 of 4611686018427387904 (the header's counts need more bytes than the file has)") !=
          std::string::npos);
  }
  // The body starts after the end_header line's CR LF.
  std::string crlf = binary(true, 3, "uchar", 3, 3);
  crlf.insert(crlf.find("end_header\n") + 10, "\r");
  CHECK(refusal(crlf) == "");
}

TEST_CASE("ply_check: load_mesh and load_mesh_from_memory run it before assimp") {
  const fs::path dir = fs::temp_directory_path() / ("glint_ply_check_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string good = ascii("3", "1", kTriangle), fabricated = ascii("3", "3", "0 0 0\n1 0 0\n0 1 0\n255 0 1 2\n3 0 1 2\n3 2 1 0\n");
  std::ofstream(dir / "good.ply") << good;
  std::ofstream(dir / "fabricated.ply") << fabricated;
  CHECK(glint::tools::load_mesh((dir / "good.ply").string()).mesh.indices.size() == 3);
  try {
    static_cast<void>(glint::tools::load_mesh((dir / "fabricated.ply").string()));
    FAIL("the 255-entry face was read");
  } catch (const glint::tools::MeshError& e) {
    CHECK(std::string(e.what()) == (dir / "fabricated.ply").string() +
                                       ": cannot parse: PLY face 0 of 3 has 4 values on its line, fewer than its properties need (one element a line, as assimp reads it)");
  }
  const std::string bin = binary(true, 3, "uchar", 255, 3);
  try {
    static_cast<void>(glint::tools::load_mesh_from_memory({reinterpret_cast<const std::uint8_t*>(bin.data()), bin.size()}, "ply"));
    FAIL("the 255-entry face was read");
  } catch (const glint::tools::MeshError& e) {
    CHECK(std::string(e.what()).find("<memory>.ply: cannot parse: PLY body ends inside face 0 of 1") == 0);
  }
  const std::string ok = binary(false, 3, "uchar", 3, 3);
  CHECK(glint::tools::load_mesh_from_memory({reinterpret_cast<const std::uint8_t*>(ok.data()), ok.size()}, "ply").mesh.indices.size() == 3);
  fs::remove_all(dir);
}
