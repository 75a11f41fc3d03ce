// numpy arrays in and out of glint's views: which layouts are read in place,
// which are copied, which are refused (docs/python.md §3).
//
// Every function here runs with the GIL held and checks everything about an
// argument that the C++ contract does not (Python types, dtypes, shapes,
// strides, index signs); what the C++ contract checks itself (counts that
// must agree, index ranges, Spot values) is left to it, so that its message
// reaches Python unchanged. `who` names the Python function in messages.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "glint/glint.hpp"

namespace glint::python {

namespace py = pybind11;

// Imports numpy for the functions below; called once, at import.
void import_numpy();

// Float rows read through strides: component j of triangle t is the float
// at base[j] + t * step[j] (bytes). How an aligned float32 array that is not
// in glint's layout (the C-ordered (n, 3, 3) array above all) is read.
struct Strided {
  const char* base[9] = {};
  std::ptrdiff_t step[9] = {};
  int components = 0;  // 9 (normals), 3 (h); 0: not strided
  // Triangles [first, first + count) into `components` rows of `count`
  // floats, row j at rows + j * row_stride. Needs no GIL.
  void gather(std::size_t first, std::size_t count, float* rows, std::size_t row_stride) const noexcept;
};

// What an argument is needed for: `whole`, one view of every triangle (what
// prepare() and NormalIndex::build() keep); `batches`, read batch by batch by
// run_batched() (batches.hpp), so that a strided source is transposed a few
// thousand triangles at a time instead of copied whole.
enum class Use { whole, batches };

// Triangle normals from a Python argument: an array of shape (n, 3, 3)
// (triangle, corner, xyz) or a tuple (a, b, c) of three (n, 3) corner arrays
// (docs/python.md §3). Read in place when float32, native byte order, 4-byte
// aligned and with unit stride along the triangle axis (strides[0] == 4: an
// SoA buffer seen through a transpose, as np.asfortranarray(normals) or
// glint.triangle_normals() give). Otherwise: for Use::batches, an aligned
// float32 array is read through `strided`; anything else (and, for
// Use::whole, everything else) is copied once into glint's own SoA buffer,
// other real dtypes converted to float32.
struct Normals {
  TriangleNormalsView view{};  // glint's layout (in place or copied); when strided, only view.count
  Strided strided;
  py::object keep_alive;  // the caller's array(s) or the copy: what `view` or `strided` points into
};
Normals normals_arg(py::handle obj, const char* who, Use use = Use::whole);

// h: one direction (shape (3,)) or one per triangle (shape (n, 3); read as
// the normals are, strides[0] == 4 in place).
struct Halfway {
  bool uniform = true;
  glm::vec3 h{0.0f};  // when uniform
  VectorsView per_triangle{};  // when strided, only per_triangle.count
  Strided strided;
  py::object keep_alive;
};
Halfway h_arg(py::handle obj, const char* who, Use use = Use::whole);

// One 3-vector (any real sequence or array of shape (3,)), rounded to float32.
glm::vec3 vec3_arg(py::handle obj, const char* who, const char* name);

// One 3-vector, shape (3,) (`single`), or rows of them, shape (m, 3); copied.
struct Vec3Rows {
  std::vector<glm::vec3> rows;
  bool single;
};
Vec3Rows vec3_rows_arg(py::handle obj, const char* who, const char* name);

// Points of shape (v, 3), as the contiguous glm::vec3 array the C++ API takes
// (read in place when C-contiguous float32, else copied).
struct Points {
  std::span<const glm::vec3> points;
  py::object keep_alive;
};
Points points_arg(py::handle obj, const char* who, const char* name);

// Rows of floats, shape (k, c) with c one of `columns` (an empty list or
// tuple: k = 0, c = columns[0]), copied to float32 in C order: row i is
// values[i * c .. i * c + c).
struct FloatRows {
  std::vector<float> values;
  py::ssize_t columns;
};
FloatRows float_rows_arg(py::handle obj, const char* who, const char* name, std::initializer_list<py::ssize_t> columns);

// One real number (a Python or numpy scalar, a 0-d array: `single`) or a 1-D
// array of them, each rounded to float32 as float_arg() rounds a double.
struct Floats {
  std::vector<float> values;
  bool single;
};
Floats floats_arg(py::handle obj, const char* who, const char* name);

// Triangle vertex indices, shape (t, 3) or flat (3t,), any integer dtype:
// negative values and values above 2^32 - 1 raise IndexError (they cannot be
// vertex numbers; read as uint32 they would wrap onto valid ones). Always
// copied to uint32 while the GIL is held (a racing write to indices read in
// place passed the C++ code's check and was then read out of bounds).
struct Indices {
  std::span<const std::uint32_t> indices;
  py::object keep_alive;
};
Indices indices_arg(py::handle obj, const char* who);

// Outputs, allocated with the GIL held and filled after it is released.
py::array bool_array(std::size_t n);
py::array uint8_array(std::size_t n);
py::array uint64_array(std::size_t n);
// An (n, 3) float32 array laid out as three rows of n (strides (4, 4n)): what
// detect() reads in place as per-triangle h. Fill through the row pointers.
struct Vectors {
  py::array array;
  float *x, *y, *z;
};
Vectors vectors_array(std::size_t n);
// Takes the vector's storage: no copy.
py::array uint32_array(std::vector<std::uint32_t>&& values);

// A read-only array over memory that `owner` keeps alive (no copy).
py::array read_only_view(const py::dtype& dtype, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
                         const void* data, py::handle owner);

// Triangle normals owned by a C++ TriangleNormals, handed to numpy as an
// (n, 3, 3) array over its nine component arrays (no copy).
py::array normals_array(TriangleNormals&& tris);

}  // namespace glint::python
