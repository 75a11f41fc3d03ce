// Enum and integer arguments, exception mapping (arguments.hpp).
#include "arguments.hpp"

#include <cmath>
#include <limits>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace glint::python {

namespace {

// The IntEnum classes, kept for the life of the process (no destructor that
// could run after the interpreter has finalized).
py::object* method_class = nullptr;
py::object* isa_class = nullptr;
py::object* threads_class = nullptr;
py::object* numpy_bool = nullptr;  // numpy.bool_
py::object* enum_base = nullptr;   // enum.Enum

std::string text(py::handle obj) { return py::str(obj).cast<std::string>(); }
std::string type_name(py::handle obj) { return text(py::type::handle_of(obj).attr("__name__")); }

// glint::Threads has no to_string()/parse in the C++ API: its enumerators'
// names, here and nowhere else.
std::string_view threads_name(Threads t) { return t == Threads::calling ? "calling" : "all"; }
std::optional<Threads> parse_threads(std::string_view name) {
  if (name == "calling") return Threads::calling;
  if (name == "all") return Threads::all;
  return std::nullopt;
}

template <class E>
py::object make_enum(py::module_& m, const char* name, std::size_t count, const char* doc,
                     std::string_view (*name_of)(E)) {
  py::list members;
  for (std::size_t i = 0; i < count; ++i) members.append(py::make_tuple(std::string(name_of(static_cast<E>(i))), i));
  py::object cls = py::module_::import("enum").attr("IntEnum")(name, members, py::arg("module") = m.attr("__name__"));
  cls.attr("__doc__") = doc;
  m.attr(name) = cls;
  return cls;
}

std::string names_of(const py::object& cls) {
  std::string names;
  for (py::handle member : cls) names += (names.empty() ? "" : ", ") + member.attr("name").cast<std::string>();
  return names;
}

bool is_bool(py::handle obj) { return PyBool_Check(obj.ptr()) || py::isinstance(obj, *numpy_bool); }

template <class E>
E enum_arg(py::handle obj, const char* who, const char* what, const py::object& cls,
           std::optional<E> (*parse)(std::string_view)) {
  const std::string arg = std::string(who) + ": " + what;
  const std::string type = cls.attr("__name__").cast<std::string>();
  if (py::isinstance<py::str>(obj)) {
    const std::string name = obj.cast<std::string>();
    if (const std::optional<E> e = parse(name)) return *e;
    throw py::value_error(arg + " '" + name + "' is not one of " + names_of(cls));
  }
  // A member of another enum (an Isa where a Method is wanted) is refused,
  // not taken for its value.
  const bool foreign_enum = py::isinstance(obj, *enum_base) && !py::isinstance(obj, cls);
  if (!is_bool(obj) && !foreign_enum && PyIndex_Check(obj.ptr())) {
    const py::int_ value = py::reinterpret_steal<py::int_>(PyNumber_Index(obj.ptr()));
    if (!value) throw py::error_already_set();
    const py::ssize_t count = py::len(cls);
    if (value >= py::int_(0) && value < py::int_(count)) return static_cast<E>(value.cast<int>());
    throw py::value_error(arg + " " + text(value) + " is not a glint." + type + " value (0 to " +
                          std::to_string(count - 1) + ")");
  }
  throw py::type_error(arg + " must be a glint." + type + ", its name or its value, not a " +
                       type_name(obj));
}

}  // namespace

void add_enums(py::module_& m) {
  numpy_bool = new py::object(py::module_::import("numpy").attr("bool_"));
  enum_base = new py::object(py::module_::import("enum").attr("Enum"));
  method_class = new py::object(make_enum<Method>(m, "Method", std::size(all_methods),
                                                  "glint's detection methods (glint.hpp: enum class Method).",
                                                  to_string));
  make_enum<Placement>(m, "Placement", std::size_t(Placement::covering) + 1,
                       "Where the light spot sits on a triangle: the codes glint.place() and Mesh.place() return "
                       "(glint.hpp: enum class Placement).",
                       to_string);
  isa_class = new py::object(make_enum<Isa>(m, "Isa", std::size_t(Isa::neon) + 1,
                                            "Instruction sets (glint.hpp: enum class Isa); supported_isas() lists "
                                            "those of this build and CPU.",
                                            to_string));
  threads_class = new py::object(make_enum<Threads>(m, "Threads", std::size_t(Threads::all) + 1,
                                                    "Who runs a Mesh query (mesh.hpp: enum class Threads): the calling "
                                                    "thread only, or it and oneTBB's worker threads.",
                                                    threads_name));
}

py::object method_object(Method m) { return (*method_class)(static_cast<int>(m)); }
py::object isa_object(Isa isa) { return (*isa_class)(static_cast<int>(isa)); }
py::object threads_object(Threads t) { return (*threads_class)(static_cast<int>(t)); }

Method method_arg(py::handle obj, const char* who) {
  return enum_arg<Method>(obj, who, "method", *method_class, parse_method);
}
Isa isa_arg(py::handle obj, const char* who) { return enum_arg<Isa>(obj, who, "isa", *isa_class, parse_isa); }
Threads threads_arg(py::handle obj, const char* who) {
  return enum_arg<Threads>(obj, who, "threads", *threads_class, parse_threads);
}

float float_arg(double d) {
  constexpr double largest = std::numeric_limits<float>::max();
  if (!(std::fabs(d) > largest)) return static_cast<float>(d);  // in range, or NaN
  // Above the largest float: it, up to half its ulp (2^103) short of the
  // next power of two; the tie and beyond round to infinity.
  const double magnitude = std::fabs(d) < largest + 0x1p103 ? largest : std::numeric_limits<double>::infinity();
  return static_cast<float>(std::copysign(magnitude, d));
}

std::uint32_t uint32_arg(py::handle obj, const char* who, const char* name) {
  const std::string arg = std::string(who) + ": " + name;
  if (is_bool(obj) || !PyIndex_Check(obj.ptr()))
    throw py::type_error(arg + " must be an integer, not a " +
                         type_name(obj));
  const py::int_ value = py::reinterpret_steal<py::int_>(PyNumber_Index(obj.ptr()));
  if (!value) throw py::error_already_set();
  if (value < py::int_(0)) throw py::value_error(arg + " " + text(value) + " is negative");
  if (value > py::int_(std::numeric_limits<std::uint32_t>::max()))
    throw py::value_error(arg + " " + text(value) + " does not fit in 32 bits");
  return value.cast<std::uint32_t>();
}

void register_exceptions() {
  // Tried before pybind11's own translator; exceptions not caught here
  // (pybind11's, std::runtime_error, ...) fall through to it.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::out_of_range& e) {
      PyErr_SetString(PyExc_IndexError, e.what());
    } catch (const std::length_error& e) {
      PyErr_SetString(PyExc_OverflowError, e.what());
    } catch (const std::bad_alloc&) {
      PyErr_SetString(PyExc_MemoryError, "glint: out of memory");
    }
  });
}

}  // namespace glint::python
