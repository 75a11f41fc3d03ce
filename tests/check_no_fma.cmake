# Fails when the given library or object contains a fused multiply-add
# instruction. Every kernel and the scalar reference must round a*b+c as a
# product and a sum (-ffp-contract=off, GLINT_NUMERIC_FLAGS in
# cmake/GlintKernels.cmake), or the ISAs stop matching the reference bit for
# bit. GCC contracts by default wherever the target has FMA: everywhere on
# AArch64 (the neon object alone had 85 fmla without the flag), and in x86's
# avx512 object (-mavx512f implies FMA).
# Usage: cmake -DOBJDUMP=objdump -DFILE=libglint.a -P check_no_fma.cmake
cmake_minimum_required(VERSION 3.25)
execute_process(COMMAND ${OBJDUMP} -d --no-show-raw-insn ${FILE} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${OBJDUMP} failed on ${FILE}")
endif()
# x86: vfmadd132ps, vfnmsub231ss, vfmaddsub...; AArch64: fmadd, fnmsub (scalar), fmla, fmls (vector).
string(REGEX MATCHALL "\t(v?fn?m(add|sub)[a-z0-9]*|fml[as][a-z0-9]*)[ \t]" hits "${out}")
list(LENGTH hits count)
if(count GREATER 0)
  list(REMOVE_DUPLICATES hits)
  string(REGEX REPLACE "[ \t]" "" hits "${hits}")
  # The count on a line of its own: FATAL_ERROR text is re-wrapped by CMake,
  # and no_fma.selftest matches this line.
  message(STATUS "found: ${count} fused multiply-add instructions (${hits})")
  message(FATAL_ERROR "${FILE}: fused multiply-add instructions: was it built without -ffp-contract=off?")
endif()
string(LENGTH "${out}" size)
message(STATUS "${FILE}: no fused multiply-add in ${size} bytes of disassembly")
