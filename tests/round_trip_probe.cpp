// Does this build keep a double -> float -> double round trip? GCC 12.2's
// SLP vectorizer (Debian's 12.2.0-14, x86-64 at -O2 and above) folds the
// pair away when two such conversions sit side by side, so a bound computed
// in double "from the stored float" is computed from the unrounded double
// instead (docs/xsimd.md §5, "No folded round trips"). Built twice by
// tests/CMakeLists.txt: with GLINT_NUMERIC_FLAGS (round_trip, must pass) and
// without (round_trip.selftest, where this compiler is known to fold it).
// Exit status 0 when every coordinate was rounded to float.
#include <cstdio>

namespace {

struct Double2 {
  double x, y;
};
struct Float2 {
  float x, y;
};

// Opaque to the optimizer, so the values are not constants.
[[gnu::noinline]] Double2 values(int scale) { return {0.1 * scale, 0.2 * scale}; }
[[gnu::noinline]] bool is_float(double v) { return v == static_cast<double>(static_cast<float>(v)); }
[[gnu::noinline]] bool both_float(const Double2* p) { return is_float(p->x) && is_float(p->y); }

}  // namespace

int main(int argc, char**) {
  const Double2 d = values(argc);
  const Float2 f{static_cast<float>(d.x), static_cast<float>(d.y)};
  const Double2 back{f.x, f.y};
  // Through memory, as a bound's inputs are: the pair is stored as a vector.
  const bool ok = both_float(&back);
  std::printf("double -> float -> double: %s (%a, %a)\n", ok ? "rounded" : "FOLDED, not rounded", back.x, back.y);
  return ok ? 0 : 1;
}
