// Bindings of glint/glint.hpp: detect, place, prepare/Prepared, halfway
// vectors, triangle normals from an indexed mesh, instruction sets.
//
// Each function converts and checks its arguments with the GIL held
// (arrays.hpp, arguments.hpp), allocates its output, then releases the GIL
// for the C++ call. The docstrings are the Python side of the contract in
// glint.hpp; docs/python.md §3 has the layout rules in full.
#include <cstdint>
#include <vector>

#include "arguments.hpp"
#include "arrays.hpp"
#include "batches.hpp"
#include "bindings.hpp"

namespace glint::python {

namespace {

py::array detect_fused(py::handle method, py::handle normals, py::handle h) {
  constexpr const char* who = "glint.detect";
  const Method m = method_arg(method, who);
  const Normals tris = normals_arg(normals, who, Use::batches);
  const Halfway hv = h_arg(h, who, Use::batches);
  py::array out = bool_array(tris.view.count);
  const std::span<std::uint8_t> bytes(static_cast<std::uint8_t*>(out.mutable_data()), tris.view.count);
  {
    py::gil_scoped_release nogil;
    run_batched(tris, hv, "glint::detect", [&](const TriangleNormalsView& v, const VectorsView* per_triangle, std::size_t first) {
      const std::span<std::uint8_t> part = bytes.subspan(first, v.count);
      if (per_triangle)
        detect(m, v, *per_triangle, part);
      else
        detect(m, v, hv.h, part);
    });
  }
  return out;
}

py::array detect_prepared(const Prepared& p, py::handle h) {
  constexpr const char* who = "glint.Prepared.detect";
  const Halfway hv = h_arg(h, who);
  py::array out = bool_array(p.size());
  const std::span<std::uint8_t> bytes(static_cast<std::uint8_t*>(out.mutable_data()), p.size());
  {
    py::gil_scoped_release nogil;
    if (hv.uniform)
      detect(p, hv.h, bytes);
    else
      detect(p, hv.per_triangle, bytes);
  }
  return out;
}

py::array place_spot(py::handle normals, py::handle h, double shininess, double cutoff) {
  constexpr const char* who = "glint.place";
  const Normals tris = normals_arg(normals, who, Use::batches);
  const Halfway hv = h_arg(h, who, Use::batches);
  const Spot spot{float_arg(shininess), float_arg(cutoff)};
  py::array out = uint8_array(tris.view.count);
  const std::span<Placement> codes(static_cast<Placement*>(out.mutable_data()), tris.view.count);
  {
    py::gil_scoped_release nogil;
    run_batched(tris, hv, "glint::place", [&](const TriangleNormalsView& v, const VectorsView* per_triangle, std::size_t first) {
      const std::span<Placement> part = codes.subspan(first, v.count);
      if (per_triangle)
        place(v, *per_triangle, spot, part);
      else
        place(v, hv.h, spot, part);
    });
  }
  return out;
}

Prepared prepare_normals(py::handle method, py::handle normals) {
  constexpr const char* who = "glint.prepare";
  const Method m = method_arg(method, who);
  const Normals tris = normals_arg(normals, who);
  py::gil_scoped_release nogil;
  return prepare(m, tris.view);
}

// One pair, shape (3,) each, gives shape (3,); rows of pairs, (m, 3) with
// (m, 3) or (3,), give (m, 3) (in the layout detect() reads in place).
py::array halfway_vectors(py::handle to_light, py::handle to_eye) {
  constexpr const char* who = "glint.halfway";
  const auto [light, light_one] = vec3_rows_arg(to_light, who, "to_light");
  const auto [eye, eye_one] = vec3_rows_arg(to_eye, who, "to_eye");
  if (light_one && eye_one) {
    const glm::vec3 h = halfway(light[0], eye[0]);
    py::array one(py::dtype("float32"), {py::ssize_t(3)}, {});
    float* xyz = static_cast<float*>(one.mutable_data());
    xyz[0] = h.x, xyz[1] = h.y, xyz[2] = h.z;
    return one;
  }
  if (!light_one && !eye_one && light.size() != eye.size())
    throw py::value_error(std::string(who) + ": " + std::to_string(light.size()) + " to_light rows but " +
                          std::to_string(eye.size()) + " to_eye rows");
  const std::size_t n = light_one ? eye.size() : light.size();
  Vectors out = vectors_array(n);
  {
    py::gil_scoped_release nogil;
    for (std::size_t i = 0; i < n; ++i) {
      const glm::vec3 h = halfway(light[light_one ? 0 : i], eye[eye_one ? 0 : i]);
      out.x[i] = h.x, out.y[i] = h.y, out.z[i] = h.z;
    }
  }
  return out.array;
}

py::array halfway_centroids(py::handle positions, py::handle indices, py::handle light, py::handle eye) {
  constexpr const char* who = "glint.halfway_at_centroids";
  const Points p = points_arg(positions, who, "positions");
  const Indices i = indices_arg(indices, who);
  const glm::vec3 l = vec3_arg(light, who, "light_position"), e = vec3_arg(eye, who, "eye_position");
  Vectors out = vectors_array(i.indices.size() / 3);
  {
    py::gil_scoped_release nogil;
    halfway_at_centroids(p.points, i.indices, l, e, out.x, out.y, out.z);
  }
  return out.array;
}

py::array triangle_normals(py::handle vertex_normals, py::handle indices) {
  constexpr const char* who = "glint.triangle_normals";
  const Points v = points_arg(vertex_normals, who, "vertex_normals");
  const Indices i = indices_arg(indices, who);
  TriangleNormals tris;
  {
    py::gil_scoped_release nogil;
    tris = TriangleNormals::gather(v.points, i.indices);
  }
  return normals_array(std::move(tris));
}

py::list supported() {
  py::list isas;
  for (Isa isa : supported_isas()) isas.append(isa_object(isa));
  return isas;
}

}  // namespace

void bind_glint(py::module_& m) {
  m.def("detect", &detect_fused, py::arg("method"), py::arg("normals"), py::arg("h"),
        R"(detect(method, normals, h) -> numpy.ndarray of bool, shape (n,)

True where the highlight centre (direction h) may lie on triangle i, False
where it cannot (glint.hpp: detect). Boundaries are inclusive; a triangle or h
with NaN, +-Inf or a zero vector gives True (cannot be ruled out).

method  -- a glint.Method, its name ("safe") or its value.
normals -- the triangles' vertex normals: shape (n, 3, 3) (triangle, corner,
           xyz), or a tuple (a, b, c) of three (n, 3) corner arrays. Read in
           place when float32 with unit stride along the triangle axis (e.g.
           numpy.asfortranarray(normals, dtype=numpy.float32), or what
           glint.triangle_normals() returns); other float32 strides (the
           C-ordered array) 4096 triangles at a time through a small buffer;
           other real dtypes converted, copied once per call
           (docs/python.md §3).
h       -- one direction, shape (3,), or one per triangle, shape (n, 3)
           (read by the same rules).

Raises ValueError (bad shape, unknown method, h rows != n), TypeError (not
real numbers). The GIL is released while the kernel runs.)");

  py::class_<Prepared> prepared(m, "Prepared", R"(A method's per-triangle data for a static mesh (glint.hpp: Prepared).

Made by glint.prepare(method, normals); holds its own copy of what it needs
(the normals may change or go away afterwards). p.detect(h) gives exactly the
bytes glint.detect(p.method, normals, h) gives, on every ISA. Safe to use
from many threads at once.)");
  construct_on_new(prepared, "glint.prepare(method, normals)");
  prepared.def(py::init<>(), "An empty Prepared (len 0).")
      .def("detect", &detect_prepared, py::arg("h"),
           "detect(h) -> bool array of len(self): as glint.detect(self.method, normals, h) for the normals it was "
           "prepared from; h of shape (3,) or (len(self), 3).")
      .def("clone", &Prepared::clone, "An independent copy.")
      .def("__len__", &Prepared::size)
      .def_property_readonly("method", [](const Prepared& p) { return method_object(p.method()); })
      .def_property_readonly("bytes_per_triangle", &Prepared::bytes_per_triangle,
                             "All bytes held for the triangles / len(self), rounded up; 0 when empty.")
      .def_property_readonly("memory_bytes", &Prepared::memory_bytes)
      .def_property_readonly("cone_side_count", &Prepared::cone_side_count,
                             "Triangles decided by the cone side table.")
      .def_property_readonly("exact_side_count", &Prepared::exact_side_count,
                             "Triangles decided by the exact side table.")
      .def("__repr__", [](const Prepared& p) {
        return "<glint.Prepared " + std::string(to_string(p.method())) + ", " + std::to_string(p.size()) +
               " triangles, " + std::to_string(p.bytes_per_triangle()) + " bytes per triangle>";
      });

  m.def("prepare", &prepare_normals, py::arg("method"), py::arg("normals"),
        R"(prepare(method, normals) -> glint.Prepared

Everything `method` computes before it looks at h, for a static mesh
(glint.hpp: prepare). normals as for glint.detect(). Raises ValueError,
TypeError as detect() does; OverflowError for more than 2^32 - 1 triangles.)");

  m.def("place", &place_spot, py::arg("normals"), py::arg("h"), py::arg("shininess"),
        py::arg("cutoff") = default_cutoff,
        R"(place(normals, h, shininess, cutoff=1/255) -> numpy.ndarray of uint8, shape (n,)

The placement of the light spot around h on each triangle, as glint.Placement
codes (glint.hpp: place): outside (0) only when no point of the spot
{N : (N.h)^shininess >= cutoff} lies on the triangle. Hostile normals or h give
outside_crossing. normals and h as for glint.detect(). Raises ValueError for
an invalid spot (shininess finite and > 0, cutoff in (0, 1)).)");

  m.def("spot_radius",
        [](double shininess, double cutoff) { return spot_radius(Spot{float_arg(shininess), float_arg(cutoff)}); },
        py::arg("shininess"), py::arg("cutoff") = default_cutoff,
        "spot_radius(shininess, cutoff=1/255) -> float: the spot's angular radius acos(cutoff^(1/shininess)) in "
        "radians. ValueError for an invalid spot.");

  m.def("halfway", &halfway_vectors, py::arg("to_light"), py::arg("to_eye"),
        R"(halfway(to_light, to_eye) -> float32 array

normalize(normalize(to_light) + normalize(to_eye)) (glint.hpp: halfway);
(0, 0, 0) where it is undefined (a zero or non-finite input, the light
exactly opposite the eye), which detect() treats as "cannot rule out".
Shapes (3,) and (3,) give (3,); (m, 3) with (m, 3) or (3,) give (m, 3), in the
layout detect() reads in place as per-triangle h.)");

  m.def("halfway_at_centroids", &halfway_centroids, py::arg("positions"), py::arg("indices"),
        py::arg("light_position"), py::arg("eye_position"),
        R"(halfway_at_centroids(positions, indices, light_position, eye_position) -> float32 array (t, 3)

One h per triangle at its centroid, for a point light and a local eye
(glint.hpp: halfway_at_centroids). positions: (v, 3); indices: (t, 3) or (3t,)
of any integer dtype. The result is laid out for detect() to read in place.
Raises ValueError (3t not a multiple of 3, bad shapes), IndexError (an index
negative or >= v).)");

  m.def("triangle_normals", &triangle_normals, py::arg("vertex_normals"), py::arg("indices"),
        R"(triangle_normals(vertex_normals, indices) -> float32 array (t, 3, 3)

The triangles' vertex normals from an indexed mesh: [t, corner] =
vertex_normals[indices[t, corner]] (glint.hpp: TriangleNormals::gather), in
glint's SoA layout, which every entry point reads in place. vertex_normals:
(v, 3); indices: (t, 3) or (3t,). Raises ValueError, IndexError as
halfway_at_centroids() does.)");

  m.def("active_isa", [] { return isa_object(active_isa()); },
        "The instruction set the kernels use now (a glint.Isa). RuntimeError if GLINT_ISA names an unknown or "
        "unsupported one.");
  m.def("supported_isas", &supported,
        "The glint.Isa members this build, CPU and OS support, best first; always ends with Isa.scalar.");
  m.def("force_isa", [](py::handle isa) { force_isa(isa_arg(isa, "glint.force_isa")); }, py::arg("isa"),
        "Force a path (a glint.Isa, its name or its value) for every later call in the process. ValueError if this "
        "build or CPU lacks it.");
  m.def("reset_isa", &reset_isa, "Back to the automatic choice (GLINT_ISA is not re-read).");
}

}  // namespace glint::python
