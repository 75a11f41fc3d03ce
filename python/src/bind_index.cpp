// Bindings of glint/index.hpp: NormalIndex.
#include <cstdint>
#include <vector>

#include "arguments.hpp"
#include "arrays.hpp"
#include "bindings.hpp"

namespace glint::python {

namespace {

NormalIndex build_index(py::handle method, py::handle normals, py::handle resolution) {
  constexpr const char* who = "glint.NormalIndex.build";
  const Method m = method_arg(method, who);
  const Normals tris = normals_arg(normals, who);
  const IndexOptions options{uint32_arg(resolution, who, "resolution")};
  py::gil_scoped_release nogil;
  return NormalIndex::build(m, tris.view, options);
}

py::array query(const NormalIndex& index, py::handle h) {
  const glm::vec3 v = vec3_arg(h, "glint.NormalIndex.query", "h");
  std::vector<std::uint32_t> hits;
  {
    py::gil_scoped_release nogil;
    index.query(v, hits);
  }
  return uint32_array(std::move(hits));
}

py::array query_spot(const NormalIndex& index, py::handle h, double shininess, double cutoff) {
  const glm::vec3 v = vec3_arg(h, "glint.NormalIndex.query_spot", "h");
  const Spot spot{float_arg(shininess), float_arg(cutoff)};
  std::vector<std::uint32_t> lit;
  {
    py::gil_scoped_release nogil;
    index.query_spot(v, spot, lit);
  }
  return uint32_array(std::move(lit));
}

}  // namespace

void bind_index(py::module_& m) {
  py::class_<NormalIndex>(m, "NormalIndex", R"(An index over normal space for a static mesh (index.hpp: NormalIndex).

NormalIndex.build(method, normals) files every triangle under the cells of a
cube map that its accepting region may touch; a query then costs time in
proportion to its answer, and answers exactly like the scans:
  index.query(h)                 == numpy.flatnonzero(glint.detect(method, normals, h))
  index.query_spot(h, n, cutoff) == numpy.flatnonzero(glint.place(normals, h, n, cutoff) != 0)
on every ISA. It holds its own copy of the normals. Safe to query from many
threads at once.)")
      .def(py::init<>(), "An empty index: every query returns no triangles.")
      .def_static("build", &build_index, py::arg("method"), py::arg("normals"), py::arg("resolution") = 0,
                  R"(build(method, normals, resolution=0) -> glint.NormalIndex

method: Method.safe or Method.exact (any other raises ValueError). normals as
for glint.detect(). resolution: cells per cube-face side, 1 to 4096, or 0 to
choose from the triangles. Raises ValueError, TypeError; OverflowError for
more than 2^32 - 1 triangles.)")
      .def("query", &query, py::arg("h"),
           "query(h) -> uint32 array: the ascending i with glint.detect(self.method, normals, h)[i]; h of shape (3,). "
           "A hostile h (zero, non-finite) rules nothing out: every index.")
      .def("query_spot", &query_spot, py::arg("h"), py::arg("shininess"), py::arg("cutoff") = default_cutoff,
           "query_spot(h, shininess, cutoff=1/255) -> uint32 array: the ascending i with glint.place(normals, h, "
           "shininess, cutoff)[i] != Placement.outside. ValueError for an invalid spot.")
      .def("__len__", &NormalIndex::size)
      .def_property_readonly("method", [](const NormalIndex& i) { return method_object(i.method()); })
      .def_property_readonly("memory_bytes", &NormalIndex::memory_bytes,
                             "All bytes the index holds (cell copies, indices, offsets, overflow).")
      .def_property_readonly("resolution", &NormalIndex::resolution, "Cells per cube-face side (0 when empty).")
      .def_property_readonly("filed_entries", &NormalIndex::filed_entries,
                             "Sum over cells of their triangle counts.")
      .def_property_readonly("overflow_count", &NormalIndex::overflow_count, "Triangles every query scans.")
      .def_property_readonly("largest_cell", &NormalIndex::largest_cell, "Most triangles in one cell.")
      .def("__repr__", [](const NormalIndex& i) {
        return "<glint.NormalIndex " + std::string(to_string(i.method())) + ", " + std::to_string(i.size()) +
               " triangles, resolution " + std::to_string(i.resolution()) + ">";
      });
}

}  // namespace glint::python
