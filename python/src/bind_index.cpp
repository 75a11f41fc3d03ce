// Bindings of glint/index.hpp: NormalIndex.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "arguments.hpp"
#include "arrays.hpp"
#include "bindings.hpp"

namespace glint::python {

namespace {

constexpr std::pair<const char*, IndexPlan> kPlans[] = {{"automatic", IndexPlan::automatic},
                                                         {"cells", IndexPlan::cells},
                                                         {"culled_scan", IndexPlan::culled_scan},
                                                         {"plain_scan", IndexPlan::plain_scan}};

IndexPlan plan_arg(py::handle obj, const char* who) {
  if (!py::isinstance<py::str>(obj))
    throw py::type_error(std::string(who) + ": plan must be a str, not a " + std::string(py::str(obj.get_type().attr("__name__"))));
  const std::string name = obj.cast<std::string>();
  for (const auto& [text, plan] : kPlans)
    if (name == text) return plan;
  throw py::value_error(std::string(who) + ": plan '" + name +
                        "' is not one of 'automatic', 'cells', 'culled_scan', 'plain_scan'");
}

NormalIndex build_index(py::handle method, py::handle normals, py::handle resolution, py::handle plan,
                        py::handle threads) {
  constexpr const char* who = "glint.NormalIndex.build";
  const Method m = method_arg(method, who);
  const Normals tris = normals_arg(normals, who);
  const IndexOptions options{uint32_arg(resolution, who, "resolution"), plan_arg(plan, who), threads_arg(threads, who)};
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
  py::class_<NormalIndex> index(m, "NormalIndex", R"(An index over normal space for a static mesh (index.hpp: NormalIndex).

NormalIndex.build(method, normals) files every triangle by a cap proven to
hold its accepting region: in the cells of a multi-level cube map, or, where
cells cannot pay off (noisy scans, CAD parts, small meshes) or are slower
(smooth meshes of 20K-250K triangles), in blocks of up to 64 triangles with
similar caps that a query skips when their cap misses h (the
culled scan), or not at all (the plain scan); `strategy` and `scan_blocks`
say which. Every query answers exactly like the scans:
  index.query(h)                 == numpy.flatnonzero(glint.detect(method, normals, h))
  index.query_spot(h, n, cutoff) == numpy.flatnonzero(glint.place(normals, h, n, cutoff) != 0)
on every ISA. It holds its own copy of the normals (each distinct one once). Safe to query from many
threads at once.)");
  construct_on_new(index, "NormalIndex.build(method, normals)");
  index.def(py::init<>(), "An empty index: every query returns no triangles.")
      .def_static("build", &build_index, py::arg("method"), py::arg("normals"), py::arg("resolution") = 0,
                  py::arg("plan") = "automatic", py::kw_only(), py::arg("threads") = threads_object(Threads::calling),
                  R"(build(method, normals, resolution=0, plan="automatic", *, threads=Threads.calling) -> glint.NormalIndex

method: Method.safe or Method.exact (any other raises ValueError). normals as
for glint.detect(). resolution: cells per cube-face side, 1 to 4096, or 0 to
choose from the triangles. plan: "automatic" (index.hpp's rule), "cells",
"culled_scan" or "plain_scan" (with a nonzero resolution only "automatic" or
"cells"). threads (keyword only): Threads.calling or Threads.all (the filing,
the records, the shared corners and the culled scan's sort on oneTBB's
workers too); the index is the same either way. Raises ValueError,
TypeError; OverflowError for more than 2^32 - 1 triangles.)")
      .def("query", &query, py::arg("h"),
           "query(h) -> uint32 array: the ascending i with glint.detect(self.method, normals, h)[i]; h of shape (3,). "
           "A hostile h (zero, non-finite) rules nothing out: every index.")
      .def("query_spot", &query_spot, py::arg("h"), py::arg("shininess"), py::arg("cutoff") = default_cutoff,
           "query_spot(h, shininess, cutoff=1/255) -> uint32 array: the ascending i with glint.place(normals, h, "
           "shininess, cutoff)[i] != Placement.outside. ValueError for an invalid spot.")
      .def("__len__", &NormalIndex::size)
      .def_property_readonly("method", [](const NormalIndex& i) { return method_object(i.method()); })
      .def_property_readonly("memory_bytes", &NormalIndex::memory_bytes,
                             "All bytes the index holds (records, each distinct corner normal once, offsets, "
                             "overflow; for the scans the prepared data, the scan order and the corners).")
      .def_property_readonly("strategy",
                             [](const NormalIndex& i) { return i.strategy() == IndexStrategy::cells ? "cells" : "scan"; },
                             "\"cells\" or \"scan\" (the culled or the plain scan; \"scan\" when empty).")
      .def_property_readonly("scan_blocks", &NormalIndex::scan_blocks,
                             "Blocks the culled scan may skip (0: cells, or the plain scan).")
      .def_property_readonly("levels", &NormalIndex::levels, "Levels of cells (0 for the scans).")
      .def_property_readonly("resolution", &NormalIndex::resolution,
                             "Cells per cube-face side of the finest level (0 when empty or for the scans).")
      .def_property_readonly("filed_entries", &NormalIndex::filed_entries,
                             "Sum over cells of their triangle counts.")
      .def_property_readonly("overflow_count", &NormalIndex::overflow_count,
                             "Triangles every query scans or returns whatever h (the overflow list; the culled scan's "
                             "tail and its always-hit triangles; all).")
      .def_property_readonly("largest_cell", &NormalIndex::largest_cell, "Most triangles in one cell.")
      .def("__repr__", [](const NormalIndex& i) {
        return "<glint.NormalIndex " + std::string(to_string(i.method())) + ", " + std::to_string(i.size()) +
               " triangles, " +
               (i.strategy() == IndexStrategy::cells ? "resolution " + std::to_string(i.resolution())
                : i.scan_blocks()                     ? "culled scan, " + std::to_string(i.scan_blocks()) + " blocks"
                                                      : std::string("plain scan")) +
               ">";
      });
}

}  // namespace glint::python
