// Which path runs: the automatic choice (GLINT_ISA, else the best supported),
// made once and thread-safely, and the run-time override of force_isa().
#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>

#include "dispatch/kernels.hpp"

namespace glint::dispatch {
namespace {

struct Automatic {
  const Kernels* kernels = nullptr;  // null: GLINT_ISA was bad, `error` says why
  std::string error;
};

// The ISAs whose kernels this build compiled: an ISA outside it is refused
// as absent from the build, not as missing from the CPU.
constexpr bool in_build(Isa isa) {
  switch (isa) {
    case Isa::scalar: return true;
    case Isa::sse4_1:
    case Isa::avx2:
    case Isa::avx512:
#if defined(__x86_64__)
      return true;
#else
      return false;
#endif
    case Isa::neon:
#if defined(__aarch64__)
      return true;
#else
      return false;
#endif
  }
  return false;
}

#if defined(__x86_64__)
constexpr const char* kBuild = "this x86-64 build";
#else
constexpr const char* kBuild = "this AArch64 build";
#endif

// Why `isa` (a valid name) cannot be used here.
std::string unavailable(Isa isa) {
  return in_build(isa) ? " is not supported by this CPU" : std::string(" is not part of ") + kBuild;
}

const std::vector<Isa>& supported() {
  static const std::vector<Isa> isas = isas_supported_by(read_cpu_features());
  return isas;
}

std::string valid_choices() {
  std::string s;
  for (Isa isa : supported()) s += (s.empty() ? "" : ", ") + std::string(to_string(isa));
  return s;
}

const Automatic& automatic() {
  static const Automatic choice = [] {
    Automatic a;
    const char* env = std::getenv("GLINT_ISA");
    if (!env || !*env) {
      a.kernels = &kernels_for(supported().front());
      return a;
    }
    const auto isa = parse_isa(env);
    if (!isa || std::find(supported().begin(), supported().end(), *isa) == supported().end()) {
      a.error = "GLINT_ISA=" + std::string(env) + (isa ? unavailable(*isa) : " is not an ISA") +
                "; valid choices here: " + valid_choices();
      return a;
    }
    a.kernels = &kernels_for(*isa);
    return a;
  }();
  return choice;
}

std::atomic<const Kernels*> forced{nullptr};

}  // namespace

const Kernels& kernels_for(Isa isa) {
  switch (isa) {
#if defined(__x86_64__)
    case Isa::sse4_1: return sse4_1_kernels();
    case Isa::avx2: return avx2_kernels();
    case Isa::avx512: return avx512_kernels();
    case Isa::neon: break;  // not in this build: never in supported()
#else
    case Isa::neon: return neon_kernels();
    case Isa::sse4_1:
    case Isa::avx2:
    case Isa::avx512: break;  // not in this build: never in supported()
#endif
    case Isa::scalar: break;
  }
  return scalar_kernels();
}

const Kernels& active_kernels() {
  if (const Kernels* k = forced.load(std::memory_order_acquire)) return *k;
  const Automatic& a = automatic();
  if (!a.kernels) throw std::runtime_error("glint: " + a.error);
  return *a.kernels;
}

}  // namespace glint::dispatch

namespace glint {

Isa active_isa() { return dispatch::active_kernels().isa; }

std::vector<Isa> supported_isas() { return dispatch::supported(); }

void force_isa(Isa isa) {
  const auto& s = dispatch::supported();
  if (std::find(s.begin(), s.end(), isa) == s.end())
    throw std::invalid_argument("glint::force_isa: " + std::string(to_string(isa)) +
                                dispatch::unavailable(isa) + "; valid choices here: " +
                                dispatch::valid_choices());
  dispatch::forced.store(&dispatch::kernels_for(isa), std::memory_order_release);
}

void reset_isa() { dispatch::forced.store(nullptr, std::memory_order_release); }

}  // namespace glint
