#include "gltf_check.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <optional>
#include <string_view>
#include <unordered_set>
#include <vector>

#include <nlohmann/json.hpp>

#include "mapped_file.hpp"
#include "mesh_io.hpp"
#include "printable.hpp"

namespace glint::tools {
namespace {

using json = nlohmann::json;
using u128 = unsigned __int128;  // byte ends: count × stride overflows 64 bits on hostile counts

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;

std::uint32_t read_u32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string show(u128 v) {
  if (v == 0) return "0";
  std::string s;
  for (; v; v /= 10) s.insert(s.begin(), char('0' + int(v % 10)));
  return s;
}

// What the check knows besides the JSON: the file's name for messages, the
// folder relative uris resolve in (none in memory), a GLB's BIN chunk.
struct Source {
  std::string what;
  std::optional<std::filesystem::path> folder;
  std::optional<std::uint64_t> glb_bin_length;
};

[[noreturn]] void refuse(const Source& s, const std::string& object, const std::string& problem) {
  throw MeshError(s.what + ": cannot parse: glTF " + object + ": " + problem);
}

std::string name_of(const char* array, std::size_t i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

// A count, offset or index: a non-negative JSON integer; absent gives
// nullopt. Not a float, even an integral one: assimp (RapidJSON's IsUint)
// takes 12.0 or 1.2e1 for an absent field, so a byteOffset of 12.0 was
// checked as 12 and read from 0.
std::optional<std::uint64_t> integer(const Source& s, const json& object, const char* key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) return std::nullopt;
  if (it->is_number_unsigned()) return it->get<std::uint64_t>();
  if (it->is_number_integer() && it->get<std::int64_t>() >= 0) return std::uint64_t(it->get<std::int64_t>());
  refuse(s, where, std::string(key) + " is not a non-negative integer" +
                       (it->is_number_float() ? " (a JSON number with a fraction or an exponent)" : ""));
}

std::uint64_t required(const Source& s, const json& object, const char* key, const std::string& where) {
  const auto v = integer(s, object, key, where);
  if (!v) refuse(s, where, std::string("has no ") + key);
  return *v;
}

const json& array_of(const Source& s, const json& root, const char* key) {
  static const json empty = json::array();
  const auto it = root.find(key);
  if (it == root.end()) return empty;
  if (!it->is_array()) refuse(s, key, "is not an array");
  for (std::size_t i = 0; i < it->size(); ++i)
    if (!(*it)[i].is_object()) refuse(s, name_of(key, i), "is not an object");
  return *it;
}

// A uri's %XX escapes decoded (glTF uris are URI references).
std::optional<std::string> percent_decoded(std::string_view uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] != '%') {
      out += uri[i];
      continue;
    }
    if (i + 2 >= uri.size() || !std::isxdigit(static_cast<unsigned char>(uri[i + 1])) ||
        !std::isxdigit(static_cast<unsigned char>(uri[i + 2])))
      return std::nullopt;
    out += char(std::stoi(std::string(uri.substr(i + 1, 2)), nullptr, 16));
    i += 2;
  }
  return out;
}

// The byte length a base64 data: uri decodes to (nullopt when it is not
// base64: plain data: payloads are left to assimp).
std::optional<std::uint64_t> data_uri_length(std::string_view uri) {
  const std::size_t comma = uri.find(',');
  if (comma == std::string_view::npos) return std::nullopt;
  if (lower(std::string(uri.substr(0, comma))).ends_with(";base64") == false) return std::nullopt;
  std::string_view payload = uri.substr(comma + 1);
  while (!payload.empty() && payload.back() == '=') payload.remove_suffix(1);
  return std::uint64_t(payload.size()) * 3 / 4;
}

// docs/import.md §4: a buffer's bytes come from the GLB's BIN chunk, a
// data: uri, or a regular file inside the glTF's folder.
std::uint64_t check_buffer(const Source& s, const json& buffer, std::size_t index) {
  const std::string where = name_of("buffers", index);
  const std::uint64_t length = required(s, buffer, "byteLength", where);
  const auto uri_it = buffer.find("uri");
  if (uri_it == buffer.end()) {
    if (index != 0 || !s.glb_bin_length) refuse(s, where, "has no uri (and is not a GLB's BIN chunk)");
    if (length > *s.glb_bin_length)
      refuse(s, where, "byteLength " + std::to_string(length) + " is past the GLB's BIN chunk of " +
                           std::to_string(*s.glb_bin_length) + " bytes");
    return length;
  }
  if (!uri_it->is_string()) refuse(s, where, "uri is not a string");
  const std::string& uri = uri_it->get_ref<const std::string&>();
  if (lower(uri.substr(0, 5)) == "data:") {
    if (const auto decoded = data_uri_length(uri); decoded && *decoded < length)
      refuse(s, where, "its data: uri holds " + std::to_string(*decoded) + " bytes, less than its byteLength " +
                           std::to_string(length));
    return length;
  }
  const std::string shown = "uri '" + printable(uri) + "'";
  const auto path = percent_decoded(uri);
  if (!path || path->find('\0') != std::string::npos) refuse(s, where, shown + " is not a valid URI reference");
  const std::size_t colon = path->find(':'), slash = path->find_first_of("/\\");
  if (colon != std::string::npos && (slash == std::string::npos || colon < slash))
    refuse(s, where, shown + " has a scheme (glint reads only data: uris and files in the glTF's folder)");
  if (path->empty()) refuse(s, where, "uri is empty");
  if (path->front() == '/' || path->front() == '\\')
    refuse(s, where, shown + " is an absolute path (a glTF's files must lie in its folder)");
  for (std::size_t at = 0; at <= path->size();) {
    const std::size_t end = std::min(path->find_first_of("/\\", at), path->size());
    if (path->substr(at, end - at) == "..") refuse(s, where, shown + " leaves the glTF's folder (a '..' segment)");
    at = end + 1;
  }
  if (!s.folder) refuse(s, where, shown + " names a file, and a glTF read from memory has no folder");
  const std::filesystem::path file = *s.folder / *path;
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status)) refuse(s, where, shown + ": no such file");
  if (!std::filesystem::is_regular_file(status)) refuse(s, where, shown + " is not a regular file");
  const std::uint64_t size = std::filesystem::file_size(file, ec);
  if (ec || size < length)
    refuse(s, where, shown + " is " + std::to_string(size) + " bytes, less than its byteLength " + std::to_string(length));
  // assimp 5.2 opens the uri as written, without decoding it: that name,
  // when it is another file, must be a regular file too (a FIFO there
  // blocked the importer until its time limit).
  if (*path != uri) {
    const auto literal = std::filesystem::status(*s.folder / uri, ec);
    if (!ec && std::filesystem::exists(literal) && !std::filesystem::is_regular_file(literal))
      refuse(s, where, shown + ", as written, names something that is not a regular file");
  }
  return length;
}

struct View {
  std::uint64_t length = 0;
  std::optional<std::uint64_t> stride;
};

View check_view(const Source& s, const json& view, std::size_t index, const std::vector<std::uint64_t>& buffers) {
  const std::string where = name_of("bufferViews", index);
  const std::uint64_t buffer = required(s, view, "buffer", where);
  if (buffer >= buffers.size())
    refuse(s, where, "buffer " + std::to_string(buffer) + " does not exist (" + std::to_string(buffers.size()) + " buffers)");
  const std::uint64_t offset = integer(s, view, "byteOffset", where).value_or(0);
  View v;
  v.length = required(s, view, "byteLength", where);
  if (u128(offset) + v.length > buffers[buffer])
    refuse(s, where, "bytes " + std::to_string(offset) + " to " + show(u128(offset) + v.length) + " are past buffer " +
                         std::to_string(buffer) + "'s " + std::to_string(buffers[buffer]));
  v.stride = integer(s, view, "byteStride", where);
  if (v.stride && (*v.stride < 4 || *v.stride > 252 || *v.stride % 4 != 0))
    refuse(s, where, "byteStride " + std::to_string(*v.stride) + " is not a multiple of 4 from 4 to 252");
  return v;
}

// Bytes of one component type, 0 for an unknown one.
unsigned component_bytes(std::uint64_t type) {
  switch (type) {
    case 5120: case 5121: return 1;  // (un)signed byte
    case 5122: case 5123: return 2;  // (un)signed short
    case 5125: case 5126: return 4;  // unsigned int, float
    default: return 0;
  }
}

// An index component type: unsigned byte, short or int (sparse indices and
// a primitive's indices).
bool index_component(std::uint64_t type) { return type == 5121 || type == 5123 || type == 5125; }

const View& view_at(const Source& s, const json& object, const std::string& where, const std::vector<View>& views) {
  const std::uint64_t view = required(s, object, "bufferView", where);
  if (view >= views.size())
    refuse(s, where, "bufferView " + std::to_string(view) + " does not exist (" + std::to_string(views.size()) + " views)");
  return views[view];
}

void check_range(const Source& s, const std::string& where, u128 end, const View& view, std::uint64_t offset) {
  if (end > view.length)
    refuse(s, where, "bytes " + std::to_string(offset) + " to " + show(end) + " are past its bufferView's " +
                         std::to_string(view.length));
}

void check_accessor(const Source& s, const json& accessor, std::size_t index, const std::vector<View>& views) {
  const std::string where = name_of("accessors", index);
  const std::uint64_t component_type = required(s, accessor, "componentType", where);
  const unsigned size = component_bytes(component_type);
  if (!size) refuse(s, where, "componentType " + std::to_string(component_type) + " is not a glTF component type");
  const auto type_it = accessor.find("type");
  if (type_it == accessor.end() || !type_it->is_string()) refuse(s, where, "has no type");
  static constexpr std::array<std::pair<std::string_view, unsigned>, 7> kTypes{
      {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT2", 2}, {"MAT3", 3}, {"MAT4", 4}}};
  const std::string& type = type_it->get_ref<const std::string&>();
  const auto found = std::find_if(kTypes.begin(), kTypes.end(), [&](const auto& t) { return t.first == type; });
  if (found == kTypes.end()) refuse(s, where, "type '" + printable(type) + "' is not a glTF accessor type");
  // A matrix's columns start on 4-byte boundaries (the glTF 2.0 spec,
  // "Data Alignment"): a MAT3 of bytes is 12 bytes, not 9.
  const unsigned n = found->second;
  const std::uint64_t element =
      type.starts_with("MAT") ? std::uint64_t(n) * ((n * size + 3) / 4 * 4) : std::uint64_t(n) * size;
  const std::uint64_t count = required(s, accessor, "count", where);
  if (count == 0) refuse(s, where, "count is 0");
  if (accessor.contains("bufferView")) {
    const View& view = view_at(s, accessor, where, views);
    const std::uint64_t offset = integer(s, accessor, "byteOffset", where).value_or(0);
    const std::uint64_t stride = view.stride.value_or(element);
    if (stride < element)
      refuse(s, where, "its bufferView's byteStride " + std::to_string(stride) + " is shorter than its " +
                           std::to_string(element) + "-byte element");
    check_range(s, where, u128(offset) + u128(stride) * (count - 1) + element, view, offset);
  }
  const auto sparse_it = accessor.find("sparse");
  if (sparse_it == accessor.end()) return;
  const std::string sparse = where + ".sparse";
  if (!sparse_it->is_object()) refuse(s, sparse, "is not an object");
  const std::uint64_t changed = required(s, *sparse_it, "count", sparse);
  if (changed == 0 || changed > count)
    refuse(s, sparse, "count " + std::to_string(changed) + " is not from 1 to the accessor's " + std::to_string(count));
  for (const char* part : {"indices", "values"}) {
    const std::string at = sparse + "." + part;
    const auto it = sparse_it->find(part);
    if (it == sparse_it->end() || !it->is_object()) refuse(s, at, "is missing");
    std::uint64_t bytes = element;
    if (std::string_view(part) == "indices") {
      const std::uint64_t index_type = required(s, *it, "componentType", at);
      if (!index_component(index_type))
        refuse(s, at, "componentType " + std::to_string(index_type) + " is not an unsigned byte, short or int");
      bytes = component_bytes(index_type);
    }
    const View& view = view_at(s, *it, at, views);
    const std::uint64_t offset = integer(s, *it, "byteOffset", at).value_or(0);
    check_range(s, at, u128(offset) + u128(bytes) * changed, view, offset);
  }
}

// The accessors a primitive reads as positions, normals and indices have
// the types the glTF 2.0 specification gives them: POSITION and NORMAL a
// VEC3, indices a SCALAR of unsigned integers. assimp takes a VEC2 for
// positions or normals as it comes (normals in the face's plane, positions
// from the wrong bytes).
void check_primitives(const Source& s, const json& mesh, std::size_t index, const json& accessors) {
  const auto primitives = mesh.find("primitives");
  if (primitives == mesh.end() || !primitives->is_array()) return;  // (assimp's to judge)
  for (std::size_t p = 0; p < primitives->size(); ++p) {
    const json& primitive = (*primitives)[p];
    if (!primitive.is_object()) continue;
    const std::string where = name_of("meshes", index) + ".primitives[" + std::to_string(p) + "]";
    const auto accessor_of = [&](const json& object, const char* key, const std::string& role) -> const json* {
      const auto a = integer(s, object, key, where);
      if (!a) return nullptr;
      if (*a >= accessors.size())
        refuse(s, where, role + " accessor " + std::to_string(*a) + " does not exist (" +
                             std::to_string(accessors.size()) + " accessors)");
      return &accessors[*a];
    };
    const auto type_of = [](const json& accessor) {
      const auto t = accessor.find("type");  // (check_accessor has seen that it is a string)
      return t != accessor.end() && t->is_string() ? t->get<std::string>() : std::string();
    };
    if (const auto attributes = primitive.find("attributes"); attributes != primitive.end() && attributes->is_object())
      for (const char* role : {"POSITION", "NORMAL"})
        if (const json* a = accessor_of(*attributes, role, role); a && type_of(*a) != "VEC3")
          refuse(s, where, std::string(role) + " is a " + printable(type_of(*a)) + " accessor, not a VEC3");
    if (const json* a = accessor_of(primitive, "indices", "indices")) {
      const auto component = integer(s, *a, "componentType", where);
      if (type_of(*a) != "SCALAR" || !component || !index_component(*component))
        refuse(s, where, "indices are not a SCALAR of unsigned bytes, shorts or ints");
    }
  }
}

void check_document(const Source& s, std::string_view text) {
  json root;
  // A key twice in one object: this JSON reader keeps the last, assimp's
  // (RapidJSON) the first, so the check would judge another document than
  // the one imported (a second "asset" or "uri" hid a path out of the
  // folder from it). Refused, with the key.
  std::vector<std::unordered_set<std::string>> keys;  // per open object (a list was quadratic: 200K keys, 21 s)
  std::string duplicate;
  const json::parser_callback_t note_keys = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) {
      keys.emplace_back();
    } else if (event == json::parse_event_t::object_end) {
      if (!keys.empty()) keys.pop_back();
    } else if (event == json::parse_event_t::key && !keys.empty() && parsed.is_string()) {
      const std::string& key = parsed.get_ref<const std::string&>();
      if (!keys.back().insert(key).second && duplicate.empty()) duplicate = key;
    }
    return true;
  };
  try {
    root = json::parse(text.begin(), text.end(), note_keys);
  } catch (const json::exception& e) {
    std::string message = e.what();
    if (const std::size_t at = message.find("] "); at != std::string::npos) message.erase(0, at + 2);
    throw MeshError(s.what + ": cannot parse: glTF JSON: " + printable(message));
  }
  if (!duplicate.empty())
    throw MeshError(s.what + ": cannot parse: glTF JSON has the key '" + printable(duplicate) +
                    "' twice in one object (readers disagree on which one counts)");
  if (!root.is_object()) throw MeshError(s.what + ": cannot parse: glTF JSON is not an object");
  // glTF 1.0 (dictionaries, not arrays) is assimp's alone.
  const auto asset = root.find("asset");
  if (asset == root.end() || !asset->is_object() || !asset->contains("version") || !(*asset)["version"].is_string() ||
      !(*asset)["version"].get_ref<const std::string&>().starts_with("2"))
    return;
  std::vector<std::uint64_t> buffers;
  const json& buffer_list = array_of(s, root, "buffers");
  for (std::size_t i = 0; i < buffer_list.size(); ++i) buffers.push_back(check_buffer(s, buffer_list[i], i));
  std::vector<View> views;
  const json& view_list = array_of(s, root, "bufferViews");
  for (std::size_t i = 0; i < view_list.size(); ++i) views.push_back(check_view(s, view_list[i], i, buffers));
  const json& accessors = array_of(s, root, "accessors");
  for (std::size_t i = 0; i < accessors.size(); ++i) check_accessor(s, accessors[i], i, views);
  const json& meshes = array_of(s, root, "meshes");
  for (std::size_t i = 0; i < meshes.size(); ++i) check_primitives(s, meshes[i], i, accessors);
}

// A GLB: a 12-byte header, then a JSON chunk and an optional BIN chunk,
// each an 8-byte header and its bytes. Only the headers and the JSON are
// read: a file's BIN chunk stays unread in its mapping.
void check_glb(Source s, std::span<const std::uint8_t> file) {
  const std::uint64_t size = file.size();
  if (size < 20) throw MeshError(s.what + ": cannot parse: a GLB of " + std::to_string(size) + " bytes (its headers are 20)");
  const std::uint8_t* const head = file.data();
  if (read_u32(&head[4]) != 2) return;  // glTF 1.0's binary form is assimp's alone
  const std::uint64_t stated = read_u32(&head[8]);
  if (stated < 20 || stated > size)
    throw MeshError(s.what + ": cannot parse: the GLB header says " + std::to_string(stated) + " bytes; the file has " +
                    std::to_string(size));
  const std::uint64_t json_length = read_u32(&head[12]);
  if (read_u32(&head[16]) != kChunkJson) throw MeshError(s.what + ": cannot parse: the GLB's first chunk is not JSON");
  if (json_length > stated - 20)
    throw MeshError(s.what + ": cannot parse: the GLB's JSON chunk of " + std::to_string(json_length) +
                    " bytes is past the file's " + std::to_string(stated));
  const std::uint64_t bin_at = 20 + json_length;
  if (bin_at + 8 <= stated) {
    const std::uint8_t* const bin = file.data() + bin_at;
    if (read_u32(&bin[4]) == kChunkBin) {
      const std::uint64_t bin_length = read_u32(&bin[0]);
      if (bin_length > stated - bin_at - 8)
        throw MeshError(s.what + ": cannot parse: the GLB's BIN chunk of " + std::to_string(bin_length) +
                        " bytes is past the file's " + std::to_string(stated));
      s.glb_bin_length = bin_length;
    }
  }
  check_document(s, std::string_view(reinterpret_cast<const char*>(file.data() + 20), json_length));
}

// Whether assimp may take the bytes for a glTF's JSON, whatever the file's
// name: its glTF readers go by content (a JSON object naming "asset"), so
// the check must too (a glTF named .json imported /etc/passwd past it).
// Every JSON object is checked: one without a glTF 2.0 asset passes as
// before (check_document).
bool json_object(std::span<const std::uint8_t> bytes) {
  std::size_t at = bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF ? 3 : 0;  // a BOM
  while (at < bytes.size() && (bytes[at] == ' ' || bytes[at] == '\t' || bytes[at] == '\r' || bytes[at] == '\n')) ++at;
  return at < bytes.size() && bytes[at] == '{';
}

// A glTF (a JSON object, whatever the extension) or a GLB (by its magic,
// whatever the extension).
void check_gltf_bytes(const Source& s, std::span<const std::uint8_t> bytes, std::string_view extension) {
  const bool glb = bytes.size() >= 4 && read_u32(bytes.data()) == kGlbMagic;
  if (glb) return check_glb(s, bytes);
  if (lower(std::string(extension)) == "gltf" || json_object(bytes))
    check_document(s, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace

void check_gltf_file(const std::filesystem::path& path) {
  const MappedFile file(path);  // empty when it cannot be read: load_mesh reports that
  std::string extension = path.extension().string();
  if (!extension.empty()) extension.erase(0, 1);
  check_gltf_bytes(Source{path.string(), path.parent_path(), std::nullopt}, file.bytes(), extension);
}

void check_gltf_memory(std::span<const std::uint8_t> bytes, const std::string& extension, const std::string& what) {
  check_gltf_bytes(Source{what, std::nullopt, std::nullopt}, bytes, extension);
}

}  // namespace glint::tools
