# Cross-compiling glint for AArch64 Linux with Debian's g++-aarch64-linux-gnu,
# tests run under Debian's qemu-user. scripts/cross-test uses it:
#   cmake -S . -B build-aarch64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-aarch64.cmake ...
#
# The cross toolchain's sysroot, /usr/aarch64-linux-gnu, has the AArch64 C and
# C++ runtime only. Header-only dependencies (xsimd, GLM, doctest) come from the
# host's Debian packages, staged without the rest of /usr/include (which holds
# the host's C library headers): pass their config directories as xsimd_DIR,
# glm_DIR and doctest_DIR (scripts/cross-test stages them). Nothing else is
# searched on the host.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(GLINT_AARCH64_SYSROOT /usr/aarch64-linux-gnu)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

set(CMAKE_FIND_ROOT_PATH ${GLINT_AARCH64_SYSROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)  # tools (nm, ar) and programs run on the host
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# add_test() commands that name a target run through the emulator, so plain
# ctest runs the suite emulated; -L: the dynamic loader and libraries from the
# cross toolchain's sysroot (no binfmt registration needed). LD_LIBRARY_PATH
# keeps the C library the sysroot's too: Debian's arm64 multiarch packages
# (meshoptimizer, oneTBB) bring libc6:arm64 into /usr/lib/aarch64-linux-gnu,
# whose libc.so.6 the sysroot's loader would otherwise load through the
# host's ld.so.cache; a loader and a libc from different glibc builds hang
# in pthread_create (any test that starts a thread never returned).
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64;-L;${GLINT_AARCH64_SYSROOT};-E;LD_LIBRARY_PATH=${GLINT_AARCH64_SYSROOT}/lib)
