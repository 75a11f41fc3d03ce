// Bindings of glint/mesh.hpp: Light, Eye, Threads (arguments.cpp), Mesh,
// max_lights.
//
// As in bind_glint.cpp: arguments checked and converted with the GIL held,
// the output allocated, then the C++ call with the GIL released. What the C++
// contract checks itself (how many lights, spots per light, a light's w, the
// Spot values, index ranges, counts that must agree) is left to it, so its
// message reaches Python unchanged (docs/python.md §4).
#include <cstdint>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "arrays.hpp"
#include "bindings.hpp"

namespace glint::python {

namespace {

std::string type_name(py::handle obj) { return py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>(); }

std::string float_text(float f) { return py::repr(py::float_(f)).cast<std::string>(); }

// Light and Eye are both (xyz, w): w = 1 a position, w = 0 a direction.
template <class Source>
std::string source_repr(const Source& s, const char* cls, const char* at_name, const char* towards_name) {
  const std::string xyz = "(" + float_text(s.xyz.x) + ", " + float_text(s.xyz.y) + ", " + float_text(s.xyz.z) + ")";
  if (s.w == 1.0f) return std::string("glint.") + cls + "." + at_name + "(" + xyz + ")";
  if (s.w == 0.0f) return std::string("glint.") + cls + "." + towards_name + "(" + xyz + ")";
  return std::string("glint.") + cls + "(" + xyz + ", w=" + float_text(s.w) + ")";
}

template <class Source>
void bind_source(py::module_& m, const char* cls, const char* doc, const char* at_name, const char* at_arg,
                 const char* at_doc, const char* towards_name, const char* towards_arg, const char* towards_doc) {
  const std::string who = std::string("glint.") + cls;
  py::class_<Source>(m, cls, doc)
      .def(py::init([who](py::handle xyz, double w) {
             return Source{vec3_arg(xyz, who.c_str(), "xyz"), float_arg(w)};
           }),
           py::arg("xyz") = py::make_tuple(0.0, 0.0, 0.0), py::arg("w") = 1.0,
           "As the C++ aggregate: xyz (3 numbers) and w (1 a position, 0 a direction; any other w is refused by the "
           "queries, with the C++ ValueError).")
      .def_static(
          at_name, [who](py::handle xyz) { return Source{vec3_arg(xyz, who.c_str(), "xyz"), 1.0f}; }, py::arg(at_arg),
          at_doc)
      .def_static(
          towards_name, [who](py::handle xyz) { return Source{vec3_arg(xyz, who.c_str(), "xyz"), 0.0f}; },
          py::arg(towards_arg), towards_doc)
      .def_property_readonly(
          "xyz", [](const Source& s) { return py::make_tuple(s.xyz.x, s.xyz.y, s.xyz.z); },
          "(x, y, z) as the float32 values the C++ side holds.")
      .def_property_readonly("w", [](const Source& s) { return s.w; }, "1.0 for a position, 0.0 for a direction.")
      .def("__repr__", [cls, at_name, towards_name](const Source& s) {
        return source_repr(s, cls, at_name, towards_name);
      });
}

Light light_arg(py::handle obj, const char* who, const std::string& name) {
  if (!py::isinstance<Light>(obj))
    throw py::type_error(std::string(who) + ": " + name + " must be a glint.Light (Light.point(position) or "
                         "Light.directional(towards_light)), not a " + type_name(obj));
  return obj.cast<Light>();
}

Eye eye_arg(py::handle obj, const char* who) {
  if (!py::isinstance<Eye>(obj))
    throw py::type_error(std::string(who) + ": eye must be a glint.Eye (Eye.at(position) or "
                         "Eye.distant(towards_eye)), not a " + type_name(obj));
  return obj.cast<Eye>();
}

// Lights: a list or tuple of glint.Light, or rows: (k, 3) point-light
// positions, (k, 4) (x, y, z, w) as the C++ Light holds them. Their number
// and w are the C++ call's to check.
std::vector<Light> lights_arg(py::handle obj, const char* who) {
  if (py::isinstance<Light>(obj))
    throw py::type_error(std::string(who) + ": lights must be a sequence of glint.Light (one light: [light]) or an "
                                            "array of rows (k, 3) of point-light positions or (k, 4) of (x, y, z, w)");
  const bool sequence = py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj);
  if (sequence && py::len(obj) > 0 && py::isinstance<Light>(py::reinterpret_borrow<py::sequence>(obj)[0])) {
    std::vector<Light> lights;
    for (py::handle item : obj) lights.push_back(light_arg(item, who, "lights[" + std::to_string(lights.size()) + "]"));
    return lights;
  }
  const FloatRows rows = float_rows_arg(obj, who, "lights", {3, 4});
  std::vector<Light> lights;
  for (std::size_t i = 0; i < rows.values.size(); i += std::size_t(rows.columns)) {
    const float* r = &rows.values[i];
    lights.push_back({{r[0], r[1], r[2]}, rows.columns == 4 ? r[3] : 1.0f});
  }
  return lights;
}

// shininess and cutoff, each a number or a 1-D array: one Spot for all
// lights when both are numbers, else one per entry (a number repeated).
std::vector<Spot> spots_arg(py::handle shininess, py::handle cutoff, const char* who) {
  const Floats n = floats_arg(shininess, who, "shininess"), c = floats_arg(cutoff, who, "cutoff");
  if (!n.single && !c.single && n.values.size() != c.values.size())
    throw py::value_error(std::string(who) + ": " + std::to_string(n.values.size()) + " shininess values but " +
                          std::to_string(c.values.size()) + " cutoffs");
  const std::size_t count = n.single ? c.values.size() : n.values.size();
  std::vector<Spot> spots;
  for (std::size_t j = 0; j < count; ++j)
    spots.push_back({n.values[n.single ? 0 : j], c.values[c.single ? 0 : j]});
  return spots;
}

Mesh build_mesh(py::handle positions, py::handle normals, py::handle indices, py::handle threads) {
  constexpr const char* who = "glint.Mesh.build";
  const Points p = points_arg(positions, who, "positions");
  const Points n = points_arg(normals, who, "normals");
  const Indices i = indices_arg(indices, who);
  const Threads t = threads_arg(threads, who);
  py::gil_scoped_release nogil;
  return Mesh::build(p.points, n.points, i.indices, t);
}

py::array mesh_place(const Mesh& mesh, py::handle light, py::handle eye, double shininess, double cutoff,
                     py::handle threads) {
  constexpr const char* who = "glint.Mesh.place";
  const Light l = light_arg(light, who, "light");
  const Eye e = eye_arg(eye, who);
  const Spot spot{float_arg(shininess), float_arg(cutoff)};
  const Threads t = threads_arg(threads, who);
  py::array out = uint8_array(mesh.size());
  const std::span<Placement> codes(static_cast<Placement*>(out.mutable_data()), mesh.size());
  {
    py::gil_scoped_release nogil;
    mesh.place(l, e, spot, codes, t);
  }
  return out;
}

// specular_masks (one entry per triangle) and cluster_masks (per cluster):
// one body, with what differs in a descriptor.
using MasksQuery = void (Mesh::*)(std::span<const Light>, const Eye&, std::span<const Spot>, std::span<std::uint64_t>,
                                  Threads) const;
struct SpecularMasks {
  static constexpr const char* who = "glint.Mesh.specular_masks";
  static constexpr MasksQuery query = &Mesh::specular_masks;
  static std::size_t entries(const Mesh& mesh) { return mesh.size(); }
};
struct ClusterMasks {
  static constexpr const char* who = "glint.Mesh.cluster_masks";
  static constexpr MasksQuery query = &Mesh::cluster_masks;
  static std::size_t entries(const Mesh& mesh) { return mesh.cluster_count(); }
};

template <class Q>
py::array mesh_masks(const Mesh& mesh, py::handle lights, py::handle eye, py::handle shininess, py::handle cutoff,
                     py::handle threads) {
  const std::vector<Light> ls = lights_arg(lights, Q::who);
  const Eye e = eye_arg(eye, Q::who);
  const std::vector<Spot> spots = spots_arg(shininess, cutoff, Q::who);
  const Threads t = threads_arg(threads, Q::who);
  const std::size_t count = Q::entries(mesh);
  py::array out = uint64_array(count);
  const std::span<std::uint64_t> bits(static_cast<std::uint64_t*>(out.mutable_data()), count);
  {
    py::gil_scoped_release nogil;
    (mesh.*Q::query)(ls, e, std::span<const Spot>(spots), bits, t);
  }
  return out;
}

const char* const masks_args_doc = R"(
lights    -- a list of glint.Light, or rows: (k, 3) point-light positions,
             (k, 4) (x, y, z, w) with w 1 (a point) or 0 (a direction);
             at most glint.max_lights (64): more raise the C++ ValueError.
eye       -- a glint.Eye.
shininess, cutoff -- numbers (one spot for every light) or 1-D arrays (one
             spot per light; a number beside an array is repeated). A count
             that is neither 1 nor k, or an invalid spot, raises the C++
             ValueError.
threads   -- Threads.calling (default) or Threads.all (oneTBB's workers too);
             the bits do not depend on it.
Bits at and above k are 0. The GIL is released while the query runs.)";

template <class Q>
void def_masks(py::class_<Mesh>& mesh, const char* name, const char* doc) {
  mesh.def(name, &mesh_masks<Q>, py::arg("lights"), py::arg("eye"), py::arg("shininess"),
           py::arg("cutoff") = default_cutoff, py::kw_only(), py::arg("threads") = threads_object(Threads::calling),
           (std::string(doc) + masks_args_doc).c_str());
}

}  // namespace

void bind_mesh(py::module_& m) {
  m.attr("max_lights") = max_lights;

  bind_source<Light>(m, "Light",
                     "A light (mesh.hpp: Light): a point light at a position (w = 1) or a directional light (w = 0, "
                     "xyz the direction from the scene towards it, any length).",
                     "point", "position", "Light.point(position) -> a point light at `position` (3 numbers).",
                     "directional", "towards_light",
                     "Light.directional(towards_light) -> a directional light; the direction from the scene towards "
                     "it (any length).");
  bind_source<Eye>(m, "Eye",
                   "The eye (mesh.hpp: Eye): at a position (w = 1, a perspective view) or distant (w = 0, xyz the "
                   "direction from the scene towards it: an orthographic view).",
                   "at", "position", "Eye.at(position) -> the eye at `position` (3 numbers).", "distant",
                   "towards_eye", "Eye.distant(towards_eye) -> a distant eye in that direction (any length).");

  py::class_<Mesh> mesh(m, "Mesh", R"(A static mesh clustered for many local lights (mesh.hpp: Mesh).

Mesh.build(positions, normals, indices) copies what it needs (the arrays may
change or go away afterwards). For each light and triangle a query says
whether the light's Blinn-Phong spot can reach any point p of the triangle,
with h(p) = normalize(normalize(light - p) + normalize(eye - p)) turning
across it: a 0 bit (or Placement.outside) only when no point and no blend of
its vertex normals is lit, exactly, for the float32 inputs (docs/mesh.md §1).
Hostile input (non-finite or zero normals, non-finite positions, a light or
eye inside a triangle's ball, a light opposite the eye) keeps the bit 1 /
gives Placement.outside_crossing. Every ISA and both Threads give the same
bytes. Safe to query from many threads at once.)");
  construct_on_new(mesh, "Mesh.build(positions, normals, indices)");
  mesh.def(py::init<>(), "An empty mesh (len 0): every query returns an empty array.")
      .def_static("build", &build_mesh, py::arg("positions"), py::arg("normals"), py::arg("indices"), py::kw_only(),
                  py::arg("threads") = threads_object(Threads::calling),
                  R"(build(positions, normals, indices, *, threads=Threads.calling) -> glint.Mesh

positions, normals -- (v, 3) real arrays, one vertex normal per position (any
                      length); read in place when C-ordered float32, else
                      converted.
indices            -- (t, 3) or (3t,) of any integer dtype: triangle t has
                      corners positions[indices[t]].
threads            -- Threads.calling (default) or Threads.all (oneTBB's
                      workers too); the mesh is the same either way.
Raises ValueError (normals and positions differ in count, 3t not a multiple
of 3, bad shapes), IndexError (an index negative or >= v), OverflowError
(2^32 - 1 or more vertices or triangles), TypeError (not real numbers).)")
      .def("__len__", &Mesh::size, "Triangles.")
      .def_property_readonly("memory_bytes", &Mesh::memory_bytes,
                             "All bytes the mesh holds (per-triangle and per-cluster data, order).")
      .def_property_readonly("cluster_count", &Mesh::cluster_count)
      .def_property_readonly(
          "clusters",
          [](py::object self) {
            static_assert(sizeof(Mesh::Cluster) == 2 * sizeof(std::uint32_t));
            const std::span<const Mesh::Cluster> c = self.cast<const Mesh&>().clusters();
            return read_only_view(py::dtype("uint32"), {py::ssize_t(c.size()), 2},
                                  {py::ssize_t(sizeof(Mesh::Cluster)), py::ssize_t(sizeof(std::uint32_t))}, c.data(),
                                  self);
          },
          "uint32 (cluster_count, 2), read-only, over the mesh's own storage: row k is (first, count): cluster k "
          "holds the triangles cluster_order[first:first + count].")
      .def_property_readonly(
          "cluster_order",
          [](py::object self) {
            const std::span<const std::uint32_t> order = self.cast<const Mesh&>().cluster_order();
            return read_only_view(py::dtype("uint32"), {py::ssize_t(order.size())},
                                  {py::ssize_t(sizeof(std::uint32_t))}, order.data(), self);
          },
          "uint32 (len(self),), read-only, over the mesh's own storage: every caller triangle index once, cluster "
          "by cluster.")
      .def("place", &mesh_place, py::arg("light"), py::arg("eye"), py::arg("shininess"),
           py::arg("cutoff") = default_cutoff, py::kw_only(), py::arg("threads") = threads_object(Threads::calling),
           R"(place(light, eye, shininess, cutoff=1/255, *, threads=Threads.calling) -> uint8 array (len(self),)

Where the spot of `light` (a glint.Light) sits on each triangle, in the
caller's triangle order, as glint.Placement codes (mesh.hpp: Mesh::place):
outside only with the guarantee above; covering when the whole triangle is
lit for every h(p); inside/inside_crossing when h at the centroid is in the
spherical triangle. eye: a glint.Eye. Raises ValueError for an invalid spot
or a w other than 0 or 1 (the C++ message), TypeError for a light or eye that
is not a glint.Light / glint.Eye.)")
      .def("__repr__", [](const Mesh& mesh) {
        return "<glint.Mesh " + std::to_string(mesh.size()) + " triangles, " + std::to_string(mesh.cluster_count()) +
               " clusters>";
      });
  def_masks<SpecularMasks>(mesh, "specular_masks", R"(specular_masks(lights, eye, shininess, cutoff=1/255, *, threads=Threads.calling) -> uint64 array (len(self),)

Bit j of entry t is 0 only when light j's spot reaches no point of triangle t
(mesh.hpp: Mesh::specular_masks), in the caller's triangle order.
)");
  def_masks<ClusterMasks>(mesh, "cluster_masks", R"(cluster_masks(lights, eye, shininess, cutoff=1/255, *, threads=Threads.calling) -> uint64 array (cluster_count,)

The cluster level alone (mesh.hpp: Mesh::cluster_masks): bit j of entry k is
0 only when light j's spot reaches no triangle of cluster k (self.clusters[k]),
decided from the cluster's cone and ball; a superset of the OR of its
triangles' specular_masks bits.
)");
}

}  // namespace glint::python
