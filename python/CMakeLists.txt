# The Python module `glint` (pybind11, numpy), its pytest suite and its install
# rule. Python binding layer only: every computation is the C++ library's.
#
# The interpreter: Debian's /usr/bin/python3 by default, because that is the
# one python3-numpy, python3-pytest, python3-meshio and python3-matplotlib are
# installed for (a `python3` earlier on PATH, e.g. pyenv's, may be another
# build without them, and its headers are not Debian's). Another one:
# -DPython_EXECUTABLE=/path/to/python3 (it needs numpy).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the glint module is built for")
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
# pybind11 builds for the Python found above (FindPython), not one of its own.
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 REQUIRED CONFIG)

# The modules this interpreter needs: numpy for the module itself; with the
# tests, pytest, meshio and matplotlib (the example). A missing one is a
# configure error naming its Debian package, not a test skipped in silence.
set(glint_python_needs numpy:python3-numpy)
if(GLINT_BUILD_TESTS)
  list(APPEND glint_python_needs pytest:python3-pytest meshio:python3-meshio matplotlib:python3-matplotlib)
endif()
foreach(need IN LISTS glint_python_needs)
  string(REPLACE ":" ";" need "${need}")
  list(GET need 0 module)
  list(GET need 1 package)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import ${module}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "glint: ${Python_EXECUTABLE} cannot import ${module} (Debian: ${package}; or configure with "
                        "-DPython_EXECUTABLE=<a python3 that has it>, or -DGLINT_BUILD_PYTHON=OFF)")
  endif()
endforeach()

# The extension module: one binding source per public header (docs/python.md §8).
# NO_EXTRAS: no link-time optimization (the kernels are in libglint.a, built
# without it; LTO here would only slow the link of the glue) and no strip.
pybind11_add_module(glint_python MODULE NO_EXTRAS
  src/module.cpp
  src/arrays.cpp
  src/arguments.cpp
  src/bind_glint.cpp
  src/bind_index.cpp
  src/bind_mesh.cpp
)
target_link_libraries(glint_python PRIVATE glint::glint)
target_compile_options(glint_python PRIVATE ${GLINT_NUMERIC_FLAGS} -Wall -Wextra)
# build/python/glint.cpython-*.so: PYTHONPATH=build/python is enough.
set_target_properties(glint_python PROPERTIES OUTPUT_NAME glint LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)

# Installed next to the C++ package, in the directory Debian's python3 reads
# for /usr (lib/python3/dist-packages; for another prefix, put it on
# PYTHONPATH). `cmake --install build --component python` installs it alone.
if(GLINT_INSTALL)
  set(GLINT_INSTALL_PYTHONDIR "lib/python3/dist-packages"
      CACHE STRING "Where the glint Python module is installed (relative to the prefix)")
  mark_as_advanced(GLINT_INSTALL_PYTHONDIR)
  install(TARGETS glint_python LIBRARY DESTINATION ${GLINT_INSTALL_PYTHONDIR} COMPONENT python)
endif()

if(GLINT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(GLINT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
