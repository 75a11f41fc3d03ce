# Install rules: the static library, the public headers (with the generated
# glint/version.hpp), a CMake package (find_package(glint), target glint::glint)
# and a pkg-config file (glint.pc).
#
#   cmake --install <build> [--prefix <prefix>]
#
# installs
#   <libdir>/libglint.a
#   <includedir>/glint/*.hpp                  (glint.hpp, version.hpp)
#   <libdir>/cmake/glint/glintConfig.cmake, glintConfigVersion.cmake,
#                        glintTargets.cmake, glintTargets-<config>.cmake
#   <libdir>/pkgconfig/glint.pc
# with <libdir>, <includedir> from GNUInstallDirs. Every installed file refers
# to the others by relative paths, so the tree can be moved (--prefix at
# install time works; so does DESTDIR).

# On when glint is the top-level project; off under add_subdirectory(), so a
# parent project's `cmake --install` does not also install glint (set it ON
# there if the parent's own installed package needs glint's).
option(GLINT_INSTALL "Generate glint's install rules" ${GLINT_TOP_LEVEL})
if(NOT GLINT_INSTALL)
  return()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GLINT_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/glint"
    CACHE STRING "Where glint's CMake package is installed (relative to the prefix)")
mark_as_advanced(GLINT_INSTALL_CMAKEDIR)

# --- Library and headers ----------------------------------------------------

# The exported include directory is <prefix>/include, from glint's
# $<INSTALL_INTERFACE:include> (GlintKernels.cmake); a different
# CMAKE_INSTALL_INCLUDEDIR is added here.
if(CMAKE_INSTALL_INCLUDEDIR STREQUAL "include")
  set(GLINT_INSTALL_INCLUDES "")
else()
  set(GLINT_INSTALL_INCLUDES INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
install(TARGETS glint
  EXPORT glintTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ${GLINT_INSTALL_INCLUDES})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/glint
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/include/glint/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/glint)

# --- CMake package ------------------------------------------------------------

# glintTargets.cmake: the imported target glint::glint. Its link interface is
# glm::glm only: xsimd is linked as $<BUILD_INTERFACE:xsimd> (GlintKernels.cmake),
# so neither xsimd nor xtl is needed to use the installed package.
install(EXPORT glintTargets
  NAMESPACE glint::
  DESTINATION ${GLINT_INSTALL_CMAKEDIR})

# The config template lives here rather than in a separate .in file.
file(WRITE ${PROJECT_BINARY_DIR}/glintConfig.cmake.in [=[
# glint's CMake package: find_package(glint) gives the target glint::glint.
@PACKAGE_INIT@

include(CMakeFindDependencyMacro)
# GLM is part of glint's public API (glm::vec3 in glint.hpp). xsimd is not
# needed: it is used only inside libglint.a.
find_dependency(glm CONFIG)
# libglint.a's own dependencies (glint::Mesh), which its consumers link:
# meshoptimizer (clustering) and oneTBB (Threads::all).
find_dependency(meshoptimizer CONFIG)
find_dependency(TBB CONFIG)

include("${CMAKE_CURRENT_LIST_DIR}/glintTargets.cmake")
check_required_components(glint)
]=])
configure_package_config_file(
  ${PROJECT_BINARY_DIR}/glintConfig.cmake.in
  ${PROJECT_BINARY_DIR}/glintConfig.cmake
  INSTALL_DESTINATION ${GLINT_INSTALL_CMAKEDIR}
  NO_SET_AND_CHECK_MACRO)

# Compatibility: SameMinorVersion, i.e. find_package(glint 0.1) accepts 0.1.x
# (x >= the requested patch) and nothing else. Neither of the usual choices
# fits a 0.x version:
# - AnyNewerVersion would let a request for 0.1 accept 0.2, 1.0, 2.0, ...
# - SameMajorVersion would let a request for 0.1 accept 0.2, 0.3, ...
# while under semantic versioning every 0.MINOR release may break the API
# (the API is not stable before 1.0). SameMinorVersion is the semantic-
# versioning rule for 0.x. Once glint reaches 1.0, switch to SameMajorVersion.
# Any of them rejects find_package(glint 1.0) for 0.1.0.
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/glintConfigVersion.cmake
  VERSION ${glint_VERSION}
  COMPATIBILITY SameMinorVersion)
# No ARCH_INDEPENDENT: the package holds a compiled x86-64 library, and the
# version file's pointer-size check (CMAKE_SIZEOF_VOID_P) then rejects a
# 32-bit consumer.

install(FILES
  ${PROJECT_BINARY_DIR}/glintConfig.cmake
  ${PROJECT_BINARY_DIR}/glintConfigVersion.cmake
  DESTINATION ${GLINT_INSTALL_CMAKEDIR})

# --- pkg-config ---------------------------------------------------------------

# Relocatable: the prefix is found from the .pc file's own location
# (${pcfiledir}, understood by pkg-config and pkgconf), so it stays right with
# `cmake --install --prefix` and DESTDIR. Absolute GNUInstallDirs paths are
# used as they are.
set(GLINT_PC_DIR "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
if(IS_ABSOLUTE "${GLINT_PC_DIR}")
  set(GLINT_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  # From <prefix>/<libdir>/pkgconfig back to <prefix>: one ".." per component.
  file(RELATIVE_PATH GLINT_PC_UP "/glint-prefix/${GLINT_PC_DIR}" "/glint-prefix")
  string(REGEX REPLACE "/$" "" GLINT_PC_UP "${GLINT_PC_UP}")
  set(GLINT_PC_PREFIX "\${pcfiledir}/${GLINT_PC_UP}")
endif()
foreach(dir LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${dir}}")
    set(GLINT_PC_${dir} "${CMAKE_INSTALL_${dir}}")
  else()
    set(GLINT_PC_${dir} "\${prefix}/${CMAKE_INSTALL_${dir}}")
  endif()
endforeach()

# GLM is a public dependency, and Debian's libglm-dev ships glm.pc
# (/usr/share/pkgconfig/glm.pc), so glint.pc requires it. Where glm.pc is
# missing (some other distributions' GLM packages, or GLM found through its
# CMake package only), pkg-config would reject glint.pc as a whole:
# configure with -DGLINT_PKGCONFIG_REQUIRES= and put GLM's include directory
# on the compiler's path yourself.
set(GLINT_PKGCONFIG_REQUIRES "glm"
    CACHE STRING "The Requires: line of glint.pc (pkg-config modules glint's headers need)")
mark_as_advanced(GLINT_PKGCONFIG_REQUIRES)

# glint.hpp needs C++20; pkg-config has no portable way to say so (no -std in
# Cflags: it would override the consumer's choice). Compile with -std=c++20 or
# later. libglint.a is static, so its own dependencies (meshoptimizer and
# oneTBB, for glint::Mesh) go in Libs, not Libs.private: a plain
# `pkg-config --libs glint` must link.
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/glint.pc @ONLY CONTENT [=[
prefix=@GLINT_PC_PREFIX@
libdir=@GLINT_PC_LIBDIR@
includedir=@GLINT_PC_INCLUDEDIR@

Name: glint
Description: SIMD batch kernels: can the specular highlight centre fall on each triangle (C++20)
Version: @glint_VERSION@
Requires: @GLINT_PKGCONFIG_REQUIRES@
Cflags: -I${includedir}
Libs: -L${libdir} -lglint -lmeshoptimizer -ltbb
]=])
install(FILES ${PROJECT_BINARY_DIR}/glint.pc DESTINATION ${GLINT_PC_DIR})
