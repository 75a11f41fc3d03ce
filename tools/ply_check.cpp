#include "ply_check.hpp"

#include <algorithm>
#include <cctype>
#include <optional>
#include <string>
#include <vector>

#include "mapped_file.hpp"
#include "mesh_io.hpp"
#include "printable.hpp"

namespace glint::tools {
namespace {

using u128 = unsigned __int128;  // byte ends: a hostile count times a row overflows 64 bits

// What the header says. A property is a scalar of `value_bytes`, or a list:
// a count of `count_bytes` (an integer type) and that many values.
struct Property {
  bool list = false;
  unsigned count_bytes = 0, value_bytes = 0;
  bool count_signed = false;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

enum class Format { ascii, little_endian, big_endian };

struct Header {
  Format format = Format::ascii;
  std::vector<Element> elements;
  std::size_t body = 0;  // the first byte after the end_header line
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  for (std::size_t at = 0; at < line.size();) {
    while (at < line.size() && is_space(line[at])) ++at;
    const std::size_t from = at;
    while (at < line.size() && !is_space(line[at])) ++at;
    if (at > from) out.push_back(line.substr(from, at - from));
  }
  return out;
}

// Bytes of a PLY scalar type (0: unknown), and whether it is a signed integer.
unsigned type_bytes(std::string_view t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}
bool is_integer_type(std::string_view t) { return type_bytes(t) && t != "float" && t != "float32" && t != "double" && t != "float64"; }
bool is_signed_type(std::string_view t) { return t == "char" || t == "int8" || t == "short" || t == "int16" || t == "int" || t == "int32"; }

// The file starts with assimp's PLY magic: "ply" in any case (it reads
// only those three letters, so "PLY" skipped every check here).
bool ply_magic(std::string_view text) {
  if (text.size() < 3) return false;
  for (int i = 0; i < 3; ++i)
    if (std::tolower(static_cast<unsigned char>(text[std::size_t(i)])) != "ply"[i]) return false;
  return true;
}

// The line starting at `at`, and where the next one starts: a line ends at
// LF, CR LF or a lone CR (assimp ends lines at either byte; a file of
// CR-only line ends imports). nullopt at the end of the text.
std::optional<std::string_view> next_line(std::string_view text, std::size_t& at) {
  if (at >= text.size()) return std::nullopt;
  const std::size_t end = std::min(text.find_first_of("\r\n", at), text.size());
  const std::string_view line = text.substr(at, end - at);
  at = end + (end < text.size() && text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n' ? 2 : 1);
  return line;
}

std::optional<std::uint64_t> unsigned_number(std::string_view w) {
  if (w.empty() || w.size() > 19) return std::nullopt;
  std::uint64_t v = 0;
  for (const char c : w) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + std::uint64_t(c - '0');
  }
  return v;
}

[[noreturn]] void refuse(const std::string& what, const std::string& problem) {
  throw MeshError(what + ": cannot parse: PLY " + problem);
}

// The header, or a refusal: a header line this check does not understand is
// refused, not left to assimp, which reads more than the check does (a
// property line with a word more, a list counted by a float) and then
// builds faces the file does not hold from a body the check never walked.
Header parse_header(std::string_view text, const std::string& what) {
  Header h;
  bool format_seen = false;
  std::size_t at = 0, number = 0;
  while (const auto next = next_line(text, at)) {
    if (at > text.size()) break;  // (the last line had no line end: no end_header line either)
    const std::string_view line = *next;
    ++number;
    const auto w = words(line);
    const auto unknown = [&](const std::string& why) {
      refuse(what, "header line " + std::to_string(number) + " '" + printable(std::string(line.substr(0, 80))) +
                       "': " + why);
    };
    if (number == 1) {
      if (w.size() != 1 || !ply_magic(w[0]) || w[0].size() != 3) unknown("the first line is not 'ply'");
      continue;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      if (w.size() != 1) unknown("words after end_header");
      if (!format_seen) unknown("no format line before it");
      h.body = at;
      return h;
    }
    if (w[0] == "format") {
      if (w.size() != 3) unknown("not 'format TYPE VERSION'");
      if (w[1] == "ascii") h.format = Format::ascii;
      else if (w[1] == "binary_little_endian") h.format = Format::little_endian;
      else if (w[1] == "binary_big_endian") h.format = Format::big_endian;
      else unknown("an unknown format");
      format_seen = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) unknown("not 'element NAME COUNT'");
      const auto count = unsigned_number(w[2]);
      if (!count) unknown("the count is not a number");
      // assimp 5.2 reads a triangle strip as one triangle, wound backwards.
      if (w[1] == "tristrips") unknown("triangle strips (glint imports faces only)");
      h.elements.push_back({std::string(w[1]), *count, {}});
    } else if (w[0] == "property") {
      if (h.elements.empty()) unknown("a property before any element");
      Property p;
      if (w.size() >= 2 && w[1] == "list") {
        if (w.size() != 5) unknown("not 'property list COUNT_TYPE VALUE_TYPE NAME'");
        if (!is_integer_type(w[2])) unknown("a list counted by a type that is not an integer");
        if (!type_bytes(w[3])) unknown("an unknown value type");
        p = {true, type_bytes(w[2]), type_bytes(w[3]), is_signed_type(w[2])};
      } else {
        if (w.size() != 3) unknown("not 'property TYPE NAME'");
        if (!type_bytes(w[1])) unknown("an unknown type");
        p.value_bytes = type_bytes(w[1]);
      }
      h.elements.back().properties.push_back(p);
    }
    // Any other line is skipped, as assimp skips it (Wuson.ply's header has
    // a comment without the keyword): it declares nothing either reads.
  }
  refuse(what, "header without an end_header line");
}

std::string where(const Element& e, std::uint64_t i) {
  return printable(e.name) + " " + std::to_string(i) + " of " + std::to_string(e.count);
}

// assimp 5.2 aborts (a failed assertion in its triangulation) on a face of
// no vertices.
void empty_face(const Element& e, std::uint64_t i, const std::string& what) {
  if (e.name == "face") refuse(what, where(e, i) + " has no vertices");
}

void walk_binary(const Header& h, std::span<const std::uint8_t> bytes, const std::string& what) {
  const std::size_t n = bytes.size();
  u128 at = h.body;
  const auto read_count = [&](const Property& p, std::size_t from) -> std::int64_t {
    std::uint64_t v = 0;
    for (unsigned b = 0; b < p.count_bytes; ++b) {
      const unsigned shift = h.format == Format::little_endian ? 8 * b : 8 * (p.count_bytes - 1 - b);
      v |= std::uint64_t(bytes[from + b]) << shift;
    }
    if (p.count_signed && (v >> (8 * p.count_bytes - 1)) & 1) return -1;
    return std::int64_t(v);
  };
  for (const Element& e : h.elements) {
    bool has_list = false;
    u128 row = 0;
    for (const Property& p : e.properties) has_list |= p.list, row += p.value_bytes;
    if (!has_list) {  // fixed rows: no walk
      if (at + row * e.count > n)
        refuse(what, "body ends inside " + where(e, (n - std::uint64_t(at)) / std::uint64_t(row ? row : 1)) +
                         " (the header's counts need more bytes than the file has)");
      at += row * e.count;
      continue;
    }
    for (std::uint64_t i = 0; i < e.count; ++i)
      for (const Property& p : e.properties) {
        if (!p.list) {
          at += p.value_bytes;
        } else {
          if (at + p.count_bytes > n) refuse(what, "body ends inside " + where(e, i));
          const std::int64_t count = read_count(p, std::size_t(at));
          if (count < 0) refuse(what, where(e, i) + " has a negative list count");
          if (count == 0) empty_face(e, i, what);
          at += p.count_bytes + u128(std::uint64_t(count)) * p.value_bytes;
        }
        if (at > n) refuse(what, "body ends inside " + where(e, i) + " (a list count or the header's counts are too large)");
      }
  }
  for (std::size_t k = std::size_t(at); k < n; ++k)
    if (bytes[k] != 0 && !is_space(char(bytes[k])))
      refuse(what, "body goes on for " + std::to_string(n - std::size_t(at)) +
                       " bytes after its last element (a list count or the header's counts are too small)");
}

// ASCII: one element a line, as assimp 5.2 reads it:
// it takes each element from the next line, fills the values the line lacks
// with zeros and ignores the ones past what its properties need. Walking by
// words instead let an element span lines, which assimp read as zeros (a
// face `3` with its indices on the next line became (0, 0, 0)). So a line
// must hold exactly its element's values.
void walk_ascii(const Header& h, std::span<const std::uint8_t> bytes, const std::string& what) {
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  std::size_t at = h.body;
  std::vector<std::string_view> w;
  // Element i of e's line, as its words; false at the end of the text. A
  // blank line (or one of spaces) inside the body is refused: assimp skips
  // one empty line after a line and reads the next, and lines of spaces, as
  // elements of zeros (two empty lines in a row aborted its triangulation).
  // So is a form feed, vertical tab or NUL byte, where readers split lines
  // differently (assimp ends a line at a form feed or NUL).
  constexpr std::string_view kOddBytes("\f\v\0", 3);
  const auto element_line = [&](const Element& e, std::uint64_t i) {
    const auto line = next_line(text, at);
    if (!line) return false;
    if (line->find_first_of(kOddBytes) != std::string_view::npos)
      refuse(what, where(e, i) + "'s line holds a form feed, vertical tab or NUL byte (readers split its lines differently)");
    w = words(*line);
    if (w.empty()) refuse(what, "a blank line where " + where(e, i) + " should be (assimp reads some blank lines as elements of zeros)");
    return true;
  };
  for (const Element& e : h.elements) {
    if (e.properties.empty()) continue;  // (nothing to read, however many)
    for (std::uint64_t i = 0; i < e.count; ++i) {
      if (!element_line(e, i)) refuse(what, "body ends inside " + where(e, i) + " (a list count or the header's counts are too large)");
      const auto short_line = [&]() {
        refuse(what, where(e, i) + " has " + std::to_string(w.size()) +
                         " values on its line, fewer than its properties need (one element a line, as assimp reads it)");
      };
      std::size_t k = 0;  // the line's next word
      for (const Property& p : e.properties) {
        if (k >= w.size()) short_line();
        if (!p.list) {
          ++k;
          continue;
        }
        const auto count = unsigned_number(w[k]);
        if (!count) refuse(what, where(e, i) + "'s list count '" + printable(std::string(w[k].substr(0, 32))) + "' is not a count");
        if (*count == 0) empty_face(e, i, what);
        if (*count > w.size() - k - 1) short_line();
        k += 1 + std::size_t(*count);
      }
      if (k != w.size())
        refuse(what, where(e, i) + " has " + std::to_string(w.size()) + " values on its line, more than the " +
                         std::to_string(k) + " its properties take (one element a line, as assimp reads it)");
    }
  }
  // After the last element, blank lines only.
  while (const auto line = next_line(text, at))
    if (!words(*line).empty())
      refuse(what, "body goes on after its last element (a list count or the header's counts are too small)");
}

}  // namespace

void check_ply_header(std::string_view head, const std::string& what) {
  if (!ply_magic(head)) return;
  constexpr std::string_view word = "end_header";
  for (std::size_t at = head.find(word); at != std::string_view::npos; at = head.find(word, at + 1)) {
    const std::string_view rest = head.substr(at + word.size());
    const bool line_start = at > 0 && (head[at - 1] == '\n' || head[at - 1] == '\r');
    const bool line_end = rest.empty() || rest[0] == '\n' || rest.substr(0, 2) == "\r\n";
    if (line_start && line_end) return;
  }
  throw MeshError(what + ": cannot parse: PLY header without an end_header line in its first " +
                  std::to_string(head.size()) + " bytes");
}

void check_ply_body(std::span<const std::uint8_t> bytes, const std::string& what) {
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (!ply_magic(text)) return;
  const Header header = parse_header(text, what);
  if (header.format == Format::ascii)
    walk_ascii(header, bytes, what);
  else
    walk_binary(header, bytes, what);
}

void check_ply_file(const std::filesystem::path& path) {
  const MappedFile file(path);
  check_ply_body(file.bytes(), path.string());  // (returns at once unless it starts with "ply")
}

}  // namespace glint::tools
