// Python arguments that are not arrays (the enums, integer options) and the
// mapping of C++ exceptions to Python ones.
#pragma once

#include <cstdint>

#include <pybind11/pybind11.h>

#include "glint/glint.hpp"

namespace glint::python {

namespace py = pybind11;

// glint.Method, glint.Placement, glint.Isa and glint.Threads: enum.IntEnum
// classes whose members are named by the C++ to_string() (for Threads, which
// has none, by its enumerators' names) and valued as the C++ enums, so the
// two never disagree. Added to `m` once, at import.
void add_enums(py::module_& m);
py::object method_object(Method);
py::object isa_object(Isa);
py::object threads_object(Threads);

// A Method, Isa or Threads argument: a member of the IntEnum, its name ("safe",
// "avx2") or its integer value. Unknown names and values raise ValueError,
// anything else (bool, float, None, ...) TypeError. `what` names it in
// messages ("glint.detect: method").
Method method_arg(py::handle obj, const char* who);
Isa isa_arg(py::handle obj, const char* who);
Threads threads_arg(py::handle obj, const char* who);

// The default visibility threshold of a Spot, as C++'s Spot{} has it.
inline const float default_cutoff = Spot{1.0f}.cutoff;

// A Python float (a double) rounded to float32 as IEEE 754 rounds: to
// nearest, and beyond the float range to +-inf (a plain cast would be
// undefined behaviour there). NaN stays NaN.
float float_arg(double d);

// A non-negative integer that must fit in 32 bits (not a bool): ValueError
// when negative or wider, TypeError when not an integer.
std::uint32_t uint32_arg(py::handle obj, const char* who, const char* name);

// std::invalid_argument -> ValueError, std::out_of_range -> IndexError,
// std::length_error -> OverflowError (a size beyond a C++ limit),
// std::bad_alloc -> MemoryError, each with the C++ message. Others keep
// pybind11's mapping (std::runtime_error -> RuntimeError, ...).
void register_exceptions();

}  // namespace glint::python
