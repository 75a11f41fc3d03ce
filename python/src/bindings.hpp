// The binding functions, one per public C++ header, called at import by
// module.cpp. A new header's bindings go in a new bind_<header>.cpp declared
// here.
#pragma once

#include <pybind11/pybind11.h>

namespace glint::python {

void bind_glint(pybind11::module_& m);  // glint/glint.hpp
void bind_index(pybind11::module_& m);  // glint/index.hpp
void bind_mesh(pybind11::module_& m);   // glint/mesh.hpp

// Every instance of `cls` is born constructed: `__new__` returns an empty T,
// and pybind11 ignores the `__init__` that follows on an instance already
// set up (py::init<>() would make the same empty T). Without it,
// `Cls.__new__(Cls)` gave an object whose C++ value pybind11 2.10 had
// allocated but never constructed: `len()` on it read garbage (UBSan) or
// crashed. For the default-constructible classes (Prepared, NormalIndex,
// Mesh); their factories (prepare, build) make instances without `__new__`.
template <class T>
void construct_on_new(pybind11::class_<T>& cls) {
  cls.def_static(
      "__new__", [](const pybind11::object&, const pybind11::args&, const pybind11::kwargs&) { return T{}; },
      "An empty object (what the class's factories and __init__ start from).");
}

}  // namespace glint::python
