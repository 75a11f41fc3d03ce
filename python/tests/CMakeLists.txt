# The pytest suite of the Python module: one CTest test per test file (so a
# failure names its file), all labelled `python` (ctest -L python).
#
# glint_py_reference answers the same inputs through the C++ API, for the
# byte-for-byte comparisons of test_agreement.py.
add_executable(glint_py_reference reference.cpp)
target_link_libraries(glint_py_reference PRIVATE glint::glint)

set(glint_pytest_files test_agreement test_layouts test_hostile test_threads test_api test_example test_install)
foreach(t IN LISTS glint_pytest_files)
  # -p no:cacheprovider and PYTHONDONTWRITEBYTECODE: nothing written into the
  # source tree.
  add_test(NAME python.${t}
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${t}.py)
  set_tests_properties(python.${t} PROPERTIES LABELS python ENVIRONMENT
    "PYTHONPATH=$<TARGET_FILE_DIR:glint_python>;PYTHONDONTWRITEBYTECODE=1;GLINT_PY_MODULE=$<TARGET_FILE:glint_python>;GLINT_PY_REFERENCE=$<TARGET_FILE:glint_py_reference>;GLINT_VERSION=${glint_VERSION};GLINT_SOURCE_DIR=${PROJECT_SOURCE_DIR};GLINT_BUILD_DIR=${PROJECT_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND}")
endforeach()
set_tests_properties(python.test_agreement PROPERTIES COST 60)
