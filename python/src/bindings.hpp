// The binding functions, one per public C++ header, called at import by
// module.cpp. A new header's bindings go in a new bind_<header>.cpp declared
// here.
#pragma once

#include <pybind11/pybind11.h>

namespace glint::python {

void bind_glint(pybind11::module_& m);  // glint/glint.hpp
void bind_index(pybind11::module_& m);  // glint/index.hpp
void bind_mesh(pybind11::module_& m);   // glint/mesh.hpp

}  // namespace glint::python
