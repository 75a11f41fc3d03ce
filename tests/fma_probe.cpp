// Built with contraction on and FMA available (tests/CMakeLists.txt): the
// object that tests/check_no_fma.cmake must reject, so that no_fma.selftest
// shows the check can fail.
float glint_fma_probe(float a, float b, float c) { return a * b + c; }
