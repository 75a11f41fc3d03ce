// The binding functions, one per public C++ header, called at import by
// module.cpp. A new header's bindings go in a new bind_<header>.cpp declared
// here.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

namespace glint::python {

void bind_glint(pybind11::module_& m);  // glint/glint.hpp
void bind_index(pybind11::module_& m);  // glint/index.hpp
void bind_mesh(pybind11::module_& m);   // glint/mesh.hpp

// Every instance of `cls` itself is born constructed: `__new__` returns an
// empty T, and pybind11 ignores the `__init__` that follows on an instance
// already set up (py::init<>() would make the same empty T). Without it,
// `Cls.__new__(Cls)` gave an object whose C++ value pybind11 2.10 had
// allocated but never constructed: `len()` on it read garbage (UBSan) or
// crashed. Arguments are refused here, as the `__init__` they would reach
// refused them (`factory` names what makes a full object). A Python
// subclass is allocated by pybind11 as before: its `__init__` must run the
// base's (pybind11 checks that it does). For the default-constructible
// classes (Prepared, NormalIndex, Mesh); their factories make instances
// without `__new__`.
template <class T>
void construct_on_new(pybind11::class_<T>& cls, const char* factory) {
  namespace py = pybind11;
  const std::string name = py::str(cls.attr("__name__"));
  cls.def_static(
      "__new__",
      [name, factory](const py::handle& type, const py::args& args, const py::kwargs& kwargs) -> py::object {
        if (!type.is(py::type::of<T>())) {
          auto* base = reinterpret_cast<PyTypeObject*>(py::detail::get_internals().instance_base);
          PyObject* made = base->tp_new(reinterpret_cast<PyTypeObject*>(type.ptr()), args.ptr(), kwargs.ptr());
          if (!made) throw py::error_already_set();
          return py::reinterpret_steal<py::object>(made);
        }
        if (!args.empty() || !kwargs.empty())
          throw py::type_error("glint." + name + "() takes no arguments (" + factory + " makes one from data)");
        return py::cast(T{});
      },
      "An empty object (what the class's factories and __init__ start from).");
}

}  // namespace glint::python
