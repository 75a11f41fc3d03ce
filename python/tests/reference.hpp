// glint_py_reference's file helpers (reference.cpp, reference_mesh.cpp): raw
// native-endian arrays in and out, and C++ exceptions recorded as NAME.error
// (type, newline, message) for test_agreement.py to compare.
#pragma once

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace glint::py_reference {

namespace fs = std::filesystem;

// An absent file reads as empty: the inputs it would hold are optional.
template <class T>
std::vector<T> read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() % sizeof(T)) throw std::runtime_error(path.string() + ": size is not a multiple of the element");
  std::vector<T> v(bytes.size() / sizeof(T));
  if (!v.empty()) std::memcpy(v.data(), bytes.data(), bytes.size());
  return v;
}

template <class T>
void write(const fs::path& path, const std::vector<T>& v) {
  std::ofstream out(path, std::ios::binary);
  if (!v.empty()) out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

// Runs `call`, which writes NAME's file; a C++ exception becomes NAME.error.
inline void record(const fs::path& name, const std::function<void()>& call) {
  const auto fail = [&](const char* type, const char* what) {
    std::ofstream(name.string() + ".error") << type << '\n' << what;
  };
  try {
    call();
  } catch (const std::invalid_argument& e) {
    fail("invalid_argument", e.what());
  } catch (const std::out_of_range& e) {
    fail("out_of_range", e.what());
  } catch (const std::length_error& e) {
    fail("length_error", e.what());
  }
}

inline std::vector<glm::vec3> vec3s(const std::vector<float>& f) {
  std::vector<glm::vec3> v(f.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {f[3 * i], f[3 * i + 1], f[3 * i + 2]};
  return v;
}

// Everything glint::Mesh is asked about DIR's mesh_* inputs (reference_mesh.cpp).
void run_mesh(const fs::path& dir, const fs::path& out);

}  // namespace glint::py_reference
