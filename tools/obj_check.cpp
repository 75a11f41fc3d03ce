#include "obj_check.hpp"

#include <cctype>
#include <string>
#include <string_view>

#include "mapped_file.hpp"
#include "mesh_io.hpp"
#include "printable.hpp"

namespace glint::tools {
namespace {

bool blank(char c) { return c == ' ' || c == '\t'; }

// Each `mtllib NAME` line: NAME is the rest of the line, trimmed, as assimp
// reads it (spaces included).
template <class F>
void for_each_library(std::string_view text, F&& f) {
  for (std::size_t at = 0; at < text.size();) {
    std::size_t eol = text.find_first_of("\r\n", at);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view line = text.substr(at, eol - at);
    at = eol + 1;
    while (!line.empty() && blank(line.front())) line.remove_prefix(1);
    if (!line.starts_with("mtllib") || line.size() == 6 || !blank(line[6])) continue;
    line.remove_prefix(6);
    while (!line.empty() && blank(line.front())) line.remove_prefix(1);
    while (!line.empty() && blank(line.back())) line.remove_suffix(1);
    if (!line.empty()) f(line);
  }
}

}  // namespace

void check_obj_file(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (extension != ".obj") return;
  const MappedFile file(path);
  const auto bytes = file.bytes();
  // assimp joins the OBJ's folder and the name as strings.
  const std::string folder = path.parent_path().empty() ? std::string("./") : path.parent_path().string() + "/";
  for_each_library(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), [&](std::string_view name) {
    std::error_code ec;
    const auto status = std::filesystem::status(folder + std::string(name), ec);
    if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
      throw MeshError(path.string() + ": cannot parse: its material library 'mtllib " + printable(std::string(name)) +
                      "' is not a regular file");
  });
}

}  // namespace glint::tools
