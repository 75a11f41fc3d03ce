// numpy arrays in and out of glint's views (arrays.hpp): the layout rules.
#include "arrays.hpp"

#include <bit>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <glm/vec3.hpp>

#include "arguments.hpp"

namespace glint::python {

namespace {

// The packed case (a C-ordered (n, 3, 3) or (n, 3) array): components
// adjacent, one step of exactly their size; a constant inner loop the
// compiler unrolls.
template <int Components>
void gather_packed(const char* base, std::size_t first, std::size_t count, float* rows, std::size_t row_stride) {
  const float* src = reinterpret_cast<const float*>(base) + first * Components;
  for (std::size_t t = 0; t < count; ++t, src += Components)
    for (int j = 0; j < Components; ++j) rows[j * row_stride + t] = src[j];
}

}  // namespace

void Strided::gather(std::size_t first, std::size_t count, float* rows, std::size_t row_stride) const noexcept {
  bool packed = true;
  for (int j = 0; j < components; ++j)
    packed = packed && base[j] == base[0] + j * std::ptrdiff_t(sizeof(float)) &&
             step[j] == components * std::ptrdiff_t(sizeof(float));
  if (packed && components == 9) return gather_packed<9>(base[0], first, count, rows, row_stride);
  if (packed && components == 3) return gather_packed<3>(base[0], first, count, rows, row_stride);
  for (std::size_t t = 0; t < count; ++t)
    for (int j = 0; j < components; ++j)
      std::memcpy(rows + j * row_stride + t, base[j] + std::ptrdiff_t(first + t) * step[j], sizeof(float));
}

namespace {

static_assert(sizeof(glm::vec3) == 3 * sizeof(float) && alignof(glm::vec3) == alignof(float),
              "points are handed to the C++ API as a contiguous glm::vec3 array");

// Set at import (import_numpy), kept for the life of the process (no
// destructor that could run after the interpreter has finalized). Not a
// function-local static: its first use could import numpy, which may release
// the GIL inside the static's guarded initialization, and a second thread
// waiting on the guard with the GIL would then deadlock the first.
py::module_* numpy_module = nullptr;

py::module_ numpy() { return *numpy_module; }

std::string text(py::handle obj) { return py::str(obj).cast<std::string>(); }
std::string shape_of(const py::array& a) { return text(a.attr("shape")); }
std::string type_name(py::handle obj) { return text(py::type::handle_of(obj).attr("__name__")); }

// The argument as an ndarray of real numbers (integer or floating kinds; not
// bool, complex, object, string, datetime or structured). Sequences are
// converted by numpy.asarray, so their errors (ragged lists, ...) are numpy's.
py::array real_array(py::handle obj, const std::string& what) {
  if (obj.is_none()) throw py::type_error(what + " is None, not an array");
  py::array a = py::isinstance<py::array>(obj) ? py::reinterpret_borrow<py::array>(obj)
                                               : py::array(numpy().attr("asarray")(obj));
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(what + " must hold real numbers (float32 is read in place, other integer and float dtypes "
                                "are converted), not dtype " +
                         text(a.dtype()) + " (from a " + type_name(obj) + ")");
  return a;
}

bool native_order(const py::dtype& d) {
  const char order = d.byteorder();
  return order == '=' || order == '|' || order == (std::endian::native == std::endian::little ? '<' : '>');
}

// float32 in native byte order with every element 4-byte aligned: the bytes
// are floats the kernels can read as they are.
bool float32_readable(const py::array& a) {
  const py::dtype d = a.dtype();
  if (d.kind() != 'f' || d.itemsize() != 4 || !native_order(d)) return false;
  if (reinterpret_cast<std::uintptr_t>(a.data()) % alignof(float) != 0) return false;
  for (py::ssize_t axis = 0; axis < a.ndim(); ++axis)
    if (a.strides(axis) % py::ssize_t(sizeof(float)) != 0) return false;
  return true;
}

// ... and the first axis (triangles) has unit stride, so each component is
// one run of floats: a pointer per component is a view of it.
bool soa_readable(const py::array& a) {
  return float32_readable(a) && (a.shape(0) <= 1 || a.strides(0) == py::ssize_t(sizeof(float)));
}

const float* at(const py::array& a, py::ssize_t byte_offset) {
  return reinterpret_cast<const float*>(static_cast<const char*>(a.data()) + byte_offset);
}

py::array empty_float32(py::tuple shape) { return numpy().attr("empty")(shape, "float32"); }

// `a` as the dtype, aligned and (when `c_order`) C-contiguous: `a` itself when
// it already is, else a copy. (numpy.ascontiguousarray returns an unaligned
// array as it is.)
py::array require(const py::array& a, const char* dtype, bool c_order) {
  return numpy().attr("require")(a, dtype, c_order ? "CA" : "A");
}

// The strided reading of readable float32 (n, 3) or (n, 3, 3) arrays: one
// (n, 3, 3) array, or three (n, 3) corners; components in C order of the
// trailing axes (a.x, a.y, ..., c.z).
Strided strided_of(const py::array* arrays, int count) {
  Strided s;
  for (int i = 0; i < count; ++i) {
    const py::array& a = arrays[i];
    const char* base = static_cast<const char*>(a.data());
    const int corners = a.ndim() == 3 ? 3 : 1;
    for (int c = 0; c < corners; ++c)
      for (int k = 0; k < 3; ++k) {
        s.base[s.components] = base + (a.ndim() == 3 ? c * a.strides(1) : 0) + k * a.strides(a.ndim() - 1);
        s.step[s.components++] = a.strides(0);
      }
  }
  return s;
}

// `arrays` (one (n, 3, 3) or (n, 3), or three (n, 3) corners) copied whole
// into `rows`, a C-ordered float32 array of their 9 or 3 components x n:
// readable float32 (any strides) here, in one pass with the GIL released;
// anything else by numpy, which converts the dtype.
void copy_rows(const py::array* arrays, int count, const py::array& rows) {
  const py::ssize_t n = arrays[0].shape(0);
  bool readable = true;
  for (int i = 0; i < count; ++i) readable = readable && float32_readable(arrays[i]);
  if (readable) {
    const Strided s = strided_of(arrays, count);
    float* dst = static_cast<float*>(const_cast<void*>(rows.data()));
    py::gil_scoped_release nogil;
    s.gather(0, std::size_t(n), dst, std::size_t(n));
    return;
  }
  // Real dtypes only reach here (real_array), so "unsafe" casting is the
  // rounding of float64 (or int) to the nearest float32, as astype() does.
  for (int i = 0; i < count; ++i) {
    const py::array& a = arrays[i];
    numpy().attr("copyto")(count == 1 ? py::object(rows) : py::object(rows[py::int_(i)]),
                           a.ndim() == 3 ? a.attr("transpose")(1, 2, 0) : a.attr("T"), py::arg("casting") = "unsafe");
  }
}

// The normals' view over 9 rows of n floats.
TriangleNormalsView rows_view(const float* rows, std::size_t n) {
  const float* p[9];
  for (int i = 0; i < 9; ++i) p[i] = rows + i * n;
  return {p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], n};
}

// Normals from one (n, 3, 3) array or three (n, 3) corners, by the rules of
// arrays.hpp.
Normals normals_of(const py::array* arrays, int count, Use use) {
  const py::ssize_t n = arrays[0].shape(0);
  bool in_place = true, readable = true;
  for (int i = 0; i < count; ++i) {
    in_place = in_place && soa_readable(arrays[i]);
    readable = readable && float32_readable(arrays[i]);
  }
  Normals out;
  out.keep_alive = count == 1 ? py::object(arrays[0]) : py::object(py::make_tuple(arrays[0], arrays[1], arrays[2]));
  if (in_place) {
    // Unit stride along the triangles: each component's pointer is the view.
    const Strided s = strided_of(arrays, count);
    const float* p[9];
    for (int i = 0; i < 9; ++i) p[i] = reinterpret_cast<const float*>(s.base[i]);
    out.view = {p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], std::size_t(n)};
  } else if (readable && use == Use::batches) {
    out.strided = strided_of(arrays, count);
    out.view.count = std::size_t(n);
  } else {
    const py::array soa = empty_float32(py::make_tuple(3, 3, n));
    copy_rows(arrays, count, soa);
    out.view = rows_view(static_cast<const float*>(soa.data()), std::size_t(n));
    out.keep_alive = soa;
  }
  return out;
}

void check_corner_shape(const py::array& a, const std::string& what) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(what + " must have shape (n, 3) (triangle, xyz), not " + shape_of(a));
}

Normals corners_arg(const py::tuple& corners, const char* who, Use use) {
  const std::string what = std::string(who) + ": normals";
  if (corners.size() != 3)
    throw py::value_error(what + " as a tuple must be the three corners (a, b, c), not " +
                          std::to_string(corners.size()) + " items");
  py::array a[3];
  for (int c = 0; c < 3; ++c) {
    const std::string name = what + " corner " + "abc"[c];
    a[c] = real_array(corners[c], name);
    check_corner_shape(a[c], name);
  }
  const py::ssize_t n = a[0].shape(0);
  if (a[1].shape(0) != n || a[2].shape(0) != n)
    throw py::value_error(what + ": the corner arrays have " + std::to_string(n) + ", " +
                          std::to_string(a[1].shape(0)) + " and " + std::to_string(a[2].shape(0)) +
                          " rows; they must be equal");
  return normals_of(a, 3, use);
}

}  // namespace

void import_numpy() { numpy_module = new py::module_(py::module_::import("numpy")); }

Normals normals_arg(py::handle obj, const char* who, Use use) {
  if (py::isinstance<py::tuple>(obj)) return corners_arg(py::reinterpret_borrow<py::tuple>(obj), who, use);
  const std::string what = std::string(who) + ": normals";
  // A list of three 2-D arrays is either three corner arrays or, when n is 3,
  // three triangles: numpy would read it as the latter. Refused rather than
  // guessed.
  if (py::isinstance<py::list>(obj)) {
    const py::list list = py::reinterpret_borrow<py::list>(obj);
    bool arrays = list.size() == 3;
    for (py::handle item : list)
      arrays = arrays && py::isinstance<py::array>(item) && py::reinterpret_borrow<py::array>(item).ndim() == 2;
    if (arrays)
      throw py::value_error(what + ": a list of three 2-D arrays is ambiguous; pass three corner arrays as a tuple "
                                   "(a, b, c), or one array of shape (n, 3, 3)");
  }
  const py::array a = real_array(obj, what);
  if (a.ndim() != 3 || a.shape(1) != 3 || a.shape(2) != 3)
    throw py::value_error(what + " must have shape (n, 3, 3) (triangle, corner, xyz), not " + shape_of(a));
  return normals_of(&a, 1, use);
}

Halfway h_arg(py::handle obj, const char* who, Use use) {
  const std::string what = std::string(who) + ": h";
  const py::array a = real_array(obj, what);
  Halfway out;
  if (a.ndim() == 1 && a.shape(0) == 3) {
    out.h = vec3_arg(a, who, "h");
    return out;
  }
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(what + " must be one direction, shape (3,), or one per triangle, shape (n, 3); not " +
                          shape_of(a));
  out.uniform = false;
  const py::ssize_t n = a.shape(0);
  out.keep_alive = a;
  if (soa_readable(a)) {
    out.per_triangle = {at(a, 0), at(a, a.strides(1)), at(a, 2 * a.strides(1)), std::size_t(n)};
  } else if (float32_readable(a) && use == Use::batches) {
    out.strided = strided_of(&a, 1);
    out.per_triangle.count = std::size_t(n);
  } else {
    const py::array soa = empty_float32(py::make_tuple(3, n));
    copy_rows(&a, 1, soa);
    const float* x = static_cast<const float*>(soa.data());
    out.per_triangle = {x, x + n, x + 2 * n, std::size_t(n)};
    out.keep_alive = soa;
  }
  return out;
}

glm::vec3 vec3_arg(py::handle obj, const char* who, const char* name) {
  const std::string what = std::string(who) + ": " + name;
  const py::array a = real_array(obj, what);
  if (a.ndim() != 1 || a.shape(0) != 3) throw py::value_error(what + " must have shape (3,), not " + shape_of(a));
  const py::array f = float32_readable(a) ? a : require(a, "float32", false);
  return {*at(f, 0), *at(f, f.strides(0)), *at(f, 2 * f.strides(0))};
}

Points points_arg(py::handle obj, const char* who, const char* name) {
  const std::string what = std::string(who) + ": " + name;
  py::array a = real_array(obj, what);
  if (a.ndim() != 2 || a.shape(1) != 3) throw py::value_error(what + " must have shape (v, 3), not " + shape_of(a));
  const py::ssize_t v = a.shape(0);
  const bool packed = float32_readable(a) && a.strides(1) == py::ssize_t(sizeof(float)) &&
                      (v <= 1 || a.strides(0) == py::ssize_t(sizeof(glm::vec3)));
  if (!packed) a = require(a, "float32", true);
  return {{reinterpret_cast<const glm::vec3*>(a.data()), std::size_t(v)}, a};
}

Vec3Rows vec3_rows_arg(py::handle obj, const char* who, const char* name) {
  const py::array a = real_array(obj, std::string(who) + ": " + name);
  if (a.ndim() == 1) return {{vec3_arg(a, who, name)}, true};
  const Points p = points_arg(a, who, name);
  return {{p.points.begin(), p.points.end()}, false};
}

FloatRows float_rows_arg(py::handle obj, const char* who, const char* name, std::initializer_list<py::ssize_t> columns) {
  const std::string what = std::string(who) + ": " + name;
  // An empty list or tuple: no rows (numpy would make it shape (0,)).
  if ((py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) && py::len(obj) == 0)
    return {{}, *columns.begin()};
  py::array a = real_array(obj, what);
  std::string shapes;
  bool fits = false;
  for (py::ssize_t c : columns) {
    shapes += (shapes.empty() ? "(k, " : " or (k, ") + std::to_string(c) + ")";
    fits = fits || (a.ndim() == 2 && a.shape(1) == c);
  }
  if (!fits) throw py::value_error(what + " must have shape " + shapes + ", not " + shape_of(a));
  a = require(a, "float32", true);
  const float* f = static_cast<const float*>(a.data());
  return {{f, f + a.size()}, a.shape(1)};
}

Floats floats_arg(py::handle obj, const char* who, const char* name) {
  const std::string what = std::string(who) + ": " + name;
  // A Python int past 64 bits is a number as for glint.place, not numpy's
  // object array (a TypeError for shininess=2**64).
  if (PyLong_CheckExact(obj.ptr())) {
    const double d = PyLong_AsDouble(obj.ptr());  // (OverflowError past a double's range)
    if (d == -1.0 && PyErr_Occurred()) throw py::error_already_set();
    return {{float_arg(d)}, true};
  }
  const py::array a = real_array(obj, what);
  if (a.ndim() > 1) throw py::value_error(what + " must be a number or a 1-D array, not shape " + shape_of(a));
  // float64 holds every value of the real dtypes real_array() admits but
  // (u)int64's above 2^53, which it rounds as any conversion to float must.
  const py::array d = require(a, "float64", true);
  const double* v = static_cast<const double*>(d.data());
  Floats out{{}, a.ndim() == 0};
  for (py::ssize_t i = 0; i < d.size(); ++i) out.values.push_back(float_arg(v[i]));
  return out;
}

Indices indices_arg(py::handle obj, const char* who) {
  const std::string what = std::string(who) + ": indices";
  if (obj.is_none()) throw py::type_error(what + " is None, not an array");
  // numpy.asarray: an ndarray subclass as its base class, so that a masked
  // array's min and max below see every value the copy takes (theirs skip
  // masked entries: a masked 2^32 + 1 wrapped onto vertex 1).
  py::array a = numpy().attr("asarray")(obj);
  const py::dtype d = a.dtype();
  // (An empty list becomes a float64 array: nothing to misread.)
  if (d.kind() != 'i' && d.kind() != 'u' && !(a.size() == 0 && d.kind() == 'f'))
    throw py::type_error(what + " must be integers, not dtype " + text(d) + " (from a " +
                         type_name(obj) + ")");
  if (a.ndim() == 2 ? a.shape(1) != 3 : a.ndim() != 1)
    throw py::value_error(what + " must have shape (t, 3) or (3t,), not " + shape_of(a));
  if (a.size() > 0) {
    // Vertex numbers are 0 .. 2^32 - 2; read as uint32, a negative or wider
    // value would wrap onto a valid one.
    const auto index_at = [&](const char* arg) {
      const py::ssize_t flat = py::int_(a.attr(arg)());
      return std::pair{text(a.attr("ravel")()[py::int_(flat)]), flat};
    };
    if (d.kind() == 'i' && py::int_(a.attr("min")()).cast<long long>() < 0) {
      const auto [value, position] = index_at("argmin");
      throw py::index_error(what + ": index " + value + " at position " + std::to_string(position) + " is negative");
    }
    if (d.itemsize() > 4 && py::int_(a.attr("max")()) > py::int_(std::numeric_limits<std::uint32_t>::max())) {
      const auto [value, position] = index_at("argmax");
      throw py::index_error(what + ": index " + value + " at position " + std::to_string(position) +
                            " does not fit in 32 bits");
    }
  }
  // Always a copy of glint's own, made with the GIL held: the C++ code
  // checks every index and then reads them again, so an index another
  // thread writes during the call (the GIL released) read in place passed
  // the check and then read out of bounds (a review's race crashed
  // triangle_normals, halfway_at_centroids and Mesh.build). 4 bytes an
  // index; positions and normals are still read in place (a racing write
  // there changes answers, never an access: docs/python.md §5).
  a = numpy().attr("array")(a, py::arg("dtype") = "uint32", py::arg("order") = "C", py::arg("copy") = true);
  return {{static_cast<const std::uint32_t*>(a.data()), std::size_t(a.size())}, a};
}

py::array bool_array(std::size_t n) { return py::array(py::dtype("bool"), {py::ssize_t(n)}, {}); }
py::array uint8_array(std::size_t n) { return py::array(py::dtype("uint8"), {py::ssize_t(n)}, {}); }
py::array uint64_array(std::size_t n) { return py::array(py::dtype("uint64"), {py::ssize_t(n)}, {}); }

py::array read_only_view(const py::dtype& dtype, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
                         const void* data, py::handle owner) {
  py::ssize_t size = 1;
  for (py::ssize_t extent : shape) size *= extent;
  // Nothing to view (an empty mesh's spans may have no storage): an empty
  // array of its own.
  py::array a = size == 0 ? py::array(dtype, shape, strides) : py::array(dtype, shape, strides, data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

Vectors vectors_array(std::size_t n) {
  const py::array rows = empty_float32(py::make_tuple(3, n));
  float* x = static_cast<float*>(const_cast<void*>(rows.data()));
  return {py::array(rows.attr("T")), x, x + n, x + 2 * n};
}

py::array uint32_array(std::vector<std::uint32_t>&& values) {
  auto owned = std::make_unique<std::vector<std::uint32_t>>(std::move(values));
  const py::ssize_t n = py::ssize_t(owned->size());
  const std::uint32_t* data = owned->data();
  py::capsule base(owned.get(), [](void* p) { delete static_cast<std::vector<std::uint32_t>*>(p); });
  owned.release();
  return py::array(py::dtype("uint32"), {n}, {py::ssize_t(sizeof(std::uint32_t))}, data, base);
}

py::array normals_array(TriangleNormals&& tris) {
  auto owned = std::make_unique<TriangleNormals>(std::move(tris));
  const TriangleNormalsView v = owned->view();
  const py::ssize_t n = py::ssize_t(v.count);
  if (n == 0) return empty_float32(py::make_tuple(0, 3, 3));
  // TriangleNormals keeps its nine component arrays at one spacing (its
  // capacity): one strided array covers them.
  const float* lanes[9] = {v.ax, v.ay, v.az, v.bx, v.by, v.bz, v.cx, v.cy, v.cz};
  const std::ptrdiff_t spacing = v.ay - v.ax;
  for (int i = 0; i < 9; ++i)
    if (lanes[i] != v.ax + i * spacing)
      throw std::logic_error("glint.triangle_normals: TriangleNormals' component arrays are not evenly spaced");
  const py::ssize_t s = py::ssize_t(spacing) * py::ssize_t(sizeof(float));
  py::capsule base(owned.get(), [](void* p) { delete static_cast<TriangleNormals*>(p); });
  owned.release();
  return py::array(py::dtype("float32"), {n, py::ssize_t(3), py::ssize_t(3)},
                   {py::ssize_t(sizeof(float)), 3 * s, s}, v.ax, base);
}

}  // namespace glint::python
