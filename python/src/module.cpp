// The Python module `glint`: numpy arrays in, the C++ library's kernels,
// numpy arrays out. docs/python.md is its manual.
#include <string>

#include "arguments.hpp"
#include "arrays.hpp"
#include "bindings.hpp"

PYBIND11_MODULE(glint, m) {
  namespace py = pybind11;
  m.doc() = R"(glint: can the specular highlight fall on each triangle? SIMD batch kernels on numpy arrays.

The C++ library's API (include/glint/glint.hpp, index.hpp, mesh.hpp) with the same
concepts and contract:
  detect(method, normals, h)      -> bool per triangle (may hold the highlight centre)
  place(normals, h, shininess)    -> uint8 Placement code per triangle
  prepare(method, normals)        -> Prepared, with .detect(h)
  NormalIndex.build(method, normals) with .query(h), .query_spot(h, shininess)
  Mesh.build(positions, normals, indices) with .place(light, eye, shininess),
      .specular_masks(lights, eye, shininess), .cluster_masks(...); Light, Eye
  halfway, halfway_at_centroids, triangle_normals, spot_radius
  active_isa, supported_isas, force_isa, reset_isa; Method, Placement, Isa, Threads (IntEnum)

normals: shape (n, 3, 3) (triangle, corner, xyz) or a tuple of three (n, 3)
corner arrays; h: (3,) for all triangles or (n, 3), one per triangle. Read in
place (no copy) when float32, native byte order, aligned and with unit stride
along the triangle axis, i.e. glint's SoA layout: numpy.asfortranarray(x,
dtype=numpy.float32), glint.triangle_normals() and halfway_at_centroids()
give it. Other float32 strides (the C-ordered array) are read in batches
through a small buffer by detect() and place(), other real dtypes converted
(copied); anything else raises TypeError or ValueError. The GIL is released while the kernels run;
an input array must not be written by another thread during a call that
reads it.)";
  m.attr("__version__") = std::string(glint::version());
  glint::python::import_numpy();
  glint::python::register_exceptions();
  glint::python::add_enums(m);
  glint::python::bind_glint(m);
  glint::python::bind_index(m);
  glint::python::bind_mesh(m);
}
