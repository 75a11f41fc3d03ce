// The smallest useful glTF 2.0 document: one triangle, (0,0,0) (1,0,0)
// (0,1,0) with normals +z, in one 80-byte buffer (positions at 0, normals
// at 36, three 16-bit indices at 72 and 2 bytes of padding), drawn by the
// nodes the test gives. Tests mutate its numbers to make hostile files
// (tests/test_gltf_check.cpp, tests/test_tool.cpp). Test support only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace glint::test {

// The buffer's 80 bytes as base64, and as they are.
inline constexpr const char* kOneTriangleBase64 =
    "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/AAABAAIAAAA=";

inline std::vector<std::uint8_t> one_triangle_bytes() {
  std::vector<std::uint8_t> out;
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::uint32_t bits = 0;
  int held = 0;
  for (const char* c = kOneTriangleBase64; *c && *c != '='; ++c) {
    bits = bits << 6 | std::uint32_t(alphabet.find(*c));
    if ((held += 6) >= 8) out.push_back(std::uint8_t(bits >> (held -= 8)));
  }
  return out;
}

// `nodes` is the document's node list; the scene draws node 0.
inline nlohmann::json one_triangle_gltf(nlohmann::json nodes = nlohmann::json::array({{{"mesh", 0}}})) {
  using nlohmann::json;
  return json{
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", {0}}}})},
      {"nodes", std::move(nodes)},
      {"meshes", json::array({{{"name", "m0"},
                               {"primitives", json::array({{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}},
                                                             {"indices", 2}}})}}})},
      {"buffers", json::array({{{"byteLength", 80},
                                {"uri", std::string("data:application/octet-stream;base64,") + kOneTriangleBase64}}})},
      {"bufferViews", json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
                                   {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 36}},
                                   {{"buffer", 0}, {"byteOffset", 72}, {"byteLength", 6}}})},
      {"accessors", json::array({{{"bufferView", 0},
                                  {"componentType", 5126},
                                  {"count", 3},
                                  {"type", "VEC3"},
                                  {"min", {0, 0, 0}},
                                  {"max", {1, 1, 0}}},
                                 {{"bufferView", 1}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
                                 {{"bufferView", 2}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}})}};
}

}  // namespace glint::test
