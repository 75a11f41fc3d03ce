# Every reference in the sources and docs resolves inside the repository:
# `.md` paths, `§N` sections (a heading `## N. Title`) and Markdown links
# (tests/docs/check_refs.py says exactly what counts). It checks the source
# tree, not the build, so the cross build (which runs no host scripts) skips it.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter)
set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_refs.py)
add_test(NAME docs.refs COMMAND ${Python3_EXECUTABLE} ${check} ${PROJECT_SOURCE_DIR})
# ... and the checker can fail: every kind of dead reference in fixtures/broken
# is reported at its line and nothing in fixtures/good is ...
add_test(NAME docs.refs.selftest COMMAND ${Python3_EXECUTABLE} ${check} --self-test ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
# ... and a tree with a dead reference fails the check itself.
add_test(NAME docs.refs.dead_reference COMMAND ${Python3_EXECUTABLE} ${check} ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/broken)
set_tests_properties(docs.refs.dead_reference PROPERTIES WILL_FAIL TRUE)
set_tests_properties(docs.refs docs.refs.selftest docs.refs.dead_reference PROPERTIES LABELS docs)
