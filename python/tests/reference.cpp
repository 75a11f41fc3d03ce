// glint_py_reference: the C++ API's answers on inputs the Python tests write,
// so that tests/test_agreement.py can compare the module with C++ byte for
// byte. It uses only the public C++ API, with triangles built one by one
// (TriangleNormals::push_back), none of the binding's conversion code.
//
//   glint_py_reference --isas        the supported ISAs, one name per line
//   glint_py_reference --version     glint::version()
//   glint_py_reference ISA DIR       force ISA, read DIR's inputs, write DIR/ISA/
//
// Inputs (raw native-endian arrays; the optional ones may be absent):
//   normals.f32       n x 3 x 3 (triangle, corner, xyz)
//   h_uniform.f32     k x 3      uniform h, one call each
//   h_varying.f32     n x 3      per-triangle h (optional)
//   spots.f32         s x 2      (shininess, cutoff), valid or not
//   resolutions.u32   r          NormalIndex resolutions (0: automatic)
//   positions.f32, vertex_normals.f32 (v x 3), indices.u32 (3t), light_eye.f32 (6)   (optional)
//   halfway.f32       p x 6      (to_light, to_eye) pairs (optional)
// Outputs, one file per call (NAME below), or NAME.error holding the C++
// exception's type and message when the call throws:
//   detect.M.uJ.u8  detect.M.v.u8  prepared.M.uJ.u8  prepared.M.v.u8  prepared.M.txt
//   place.uJ.sS.u8  place.v.sS.u8  spot_radius.sS.f64
//   index.M.rR.txt  index.M.rR.qJ.u32  index.M.rR.sS.qJ.u32
//   halfway_at_centroids.f32 (t x 3)  triangle_normals.f32 (t x 3 x 3)  halfway.f32 (p x 3)
// and glint::Mesh's, from the mesh_* inputs: reference_mesh.cpp.
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "glint/glint.hpp"
#include "reference.hpp"

namespace fs = std::filesystem;
using glint::py_reference::read;
using glint::py_reference::record;
using glint::py_reference::vec3s;
using glint::py_reference::write;

namespace {

std::string u(std::size_t j) { return "u" + std::to_string(j); }
std::string s(std::size_t j) { return "s" + std::to_string(j); }

void run(const fs::path& dir, const fs::path& out) {
  const std::vector<float> normals = read<float>(dir / "normals.f32");
  glint::TriangleNormals tris;
  for (std::size_t t = 0; t < normals.size() / 9; ++t) {
    const float* f = &normals[9 * t];
    tris.push_back({f[0], f[1], f[2]}, {f[3], f[4], f[5]}, {f[6], f[7], f[8]});
  }
  const std::size_t n = tris.size();
  const std::vector<glm::vec3> hs = vec3s(read<float>(dir / "h_uniform.f32"));
  const std::vector<float> hv = read<float>(dir / "h_varying.f32");
  std::vector<float> hx(n), hy(n), hz(n);
  for (std::size_t i = 0; i < n && hv.size() == 3 * n; ++i) hx[i] = hv[3 * i], hy[i] = hv[3 * i + 1], hz[i] = hv[3 * i + 2];
  const glint::VectorsView h_view{hx.data(), hy.data(), hz.data(), n};
  const std::vector<float> spot_pairs = read<float>(dir / "spots.f32");
  std::vector<glint::Spot> spots;
  for (std::size_t i = 0; i + 1 < spot_pairs.size(); i += 2) spots.push_back({spot_pairs[i], spot_pairs[i + 1]});

  std::vector<std::uint8_t> bytes(n);
  std::vector<glint::Placement> codes(n);
  const auto placement_bytes = [&] {
    std::vector<std::uint8_t> b(n);
    for (std::size_t i = 0; i < n; ++i) b[i] = std::uint8_t(codes[i]);
    return b;
  };
  for (glint::Method m : glint::all_methods) {
    const std::string name(glint::to_string(m));
    for (std::size_t j = 0; j < hs.size(); ++j) {
      glint::detect(m, tris.view(), hs[j], bytes);
      write(out / ("detect." + name + "." + u(j) + ".u8"), bytes);
    }
    if (hv.size() == 3 * n) {
      glint::detect(m, tris.view(), h_view, bytes);
      write(out / ("detect." + name + ".v.u8"), bytes);
    }
    const glint::Prepared p = glint::prepare(m, tris.view());
    for (std::size_t j = 0; j < hs.size(); ++j) {
      glint::detect(p, hs[j], bytes);
      write(out / ("prepared." + name + "." + u(j) + ".u8"), bytes);
    }
    if (hv.size() == 3 * n) {
      glint::detect(p, h_view, bytes);
      write(out / ("prepared." + name + ".v.u8"), bytes);
    }
    std::ofstream(out / ("prepared." + name + ".txt")) << p.size() << ' ' << p.bytes_per_triangle() << ' '
                                                       << p.memory_bytes() << ' ' << p.cone_side_count() << ' '
                                                       << p.exact_side_count();
  }
  for (std::size_t k = 0; k < spots.size(); ++k) {
    record(out / ("spot_radius." + s(k) + ".f64"),
           [&] { write(out / ("spot_radius." + s(k) + ".f64"), std::vector<double>{glint::spot_radius(spots[k])}); });
    for (std::size_t j = 0; j < hs.size(); ++j) {
      const fs::path name = out / ("place." + u(j) + "." + s(k) + ".u8");
      record(name, [&] {
        glint::place(tris.view(), hs[j], spots[k], codes);
        write(name, placement_bytes());
      });
    }
    if (hv.size() == 3 * n) {
      const fs::path name = out / ("place.v." + s(k) + ".u8");
      record(name, [&] {
        glint::place(tris.view(), h_view, spots[k], codes);
        write(name, placement_bytes());
      });
    }
  }
  for (glint::Method m : glint::all_methods)
    for (std::uint32_t r : read<std::uint32_t>(dir / "resolutions.u32")) {
      const std::string base = "index." + std::string(glint::to_string(m)) + ".r" + std::to_string(r);
      record(out / (base + ".txt"), [&] {
        const glint::NormalIndex index = glint::NormalIndex::build(m, tris.view(), {r});
        std::ofstream(out / (base + ".txt")) << index.size() << ' ' << index.memory_bytes() << ' '
                                             << index.resolution() << ' ' << index.filed_entries() << ' '
                                             << index.overflow_count() << ' ' << index.largest_cell();
        std::vector<std::uint32_t> ids;
        for (std::size_t j = 0; j < hs.size(); ++j) {
          index.query(hs[j], ids);
          write(out / (base + ".q" + std::to_string(j) + ".u32"), ids);
          for (std::size_t k = 0; k < spots.size(); ++k) {
            const fs::path name = out / (base + "." + s(k) + ".q" + std::to_string(j) + ".u32");
            record(name, [&] {
              index.query_spot(hs[j], spots[k], ids);
              write(name, ids);
            });
          }
        }
      });
    }

  const std::vector<glm::vec3> positions = vec3s(read<float>(dir / "positions.f32"));
  const std::vector<glm::vec3> vertex_normals = vec3s(read<float>(dir / "vertex_normals.f32"));
  const std::vector<std::uint32_t> indices = read<std::uint32_t>(dir / "indices.u32");
  const std::vector<float> light_eye = read<float>(dir / "light_eye.f32");
  if (light_eye.size() == 6) {
    record(out / "halfway_at_centroids.f32", [&] {
      const std::size_t t = indices.size() / 3;
      std::vector<float> x(t), y(t), z(t), xyz;
      glint::halfway_at_centroids(positions, indices, {light_eye[0], light_eye[1], light_eye[2]},
                                  {light_eye[3], light_eye[4], light_eye[5]}, x.data(), y.data(), z.data());
      for (std::size_t i = 0; i < t; ++i) xyz.insert(xyz.end(), {x[i], y[i], z[i]});
      write(out / "halfway_at_centroids.f32", xyz);
    });
    record(out / "triangle_normals.f32", [&] {
      const glint::TriangleNormals g = glint::TriangleNormals::gather(vertex_normals, indices);
      const glint::TriangleNormalsView v = g.view();
      std::vector<float> aos;
      for (std::size_t i = 0; i < v.count; ++i)
        aos.insert(aos.end(), {v.ax[i], v.ay[i], v.az[i], v.bx[i], v.by[i], v.bz[i], v.cx[i], v.cy[i], v.cz[i]});
      write(out / "triangle_normals.f32", aos);
    });
  }
  const std::vector<float> pairs = read<float>(dir / "halfway.f32");
  std::vector<float> halfways;
  for (std::size_t i = 0; i + 5 < pairs.size(); i += 6) {
    const glm::vec3 h = glint::halfway({pairs[i], pairs[i + 1], pairs[i + 2]}, {pairs[i + 3], pairs[i + 4], pairs[i + 5]});
    halfways.insert(halfways.end(), {h.x, h.y, h.z});
  }
  if (!pairs.empty()) write(out / "halfway.f32", halfways);
  glint::py_reference::run_mesh(dir, out);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string first = argc > 1 ? argv[1] : "";
    if (argc == 2 && first == "--isas") {
      for (glint::Isa isa : glint::supported_isas()) std::cout << glint::to_string(isa) << '\n';
      return 0;
    }
    if (argc == 2 && first == "--version") {
      std::cout << glint::version() << '\n';
      return 0;
    }
    if (argc != 3) {
      std::cerr << "usage: glint_py_reference --isas | --version | ISA DIR\n";
      return 2;
    }
    const std::optional<glint::Isa> isa = glint::parse_isa(first);
    if (!isa) throw std::invalid_argument("unknown ISA " + first);
    glint::force_isa(*isa);
    const fs::path dir = argv[2], out = dir / first;
    fs::create_directories(out);
    run(dir, out);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "glint_py_reference: " << e.what() << '\n';
    return 1;
  }
}
