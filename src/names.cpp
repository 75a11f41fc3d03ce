// Spellings of Method and Isa: the names the tool, GLINT_ISA and benchmark
// filters use.
#include "glint/glint.hpp"

namespace glint {
namespace {

constexpr std::string_view kMethodNames[] = {"paper_xoy", "paper", "safe", "exact", "cone"};
constexpr std::string_view kIsaNames[] = {"scalar", "sse4_1", "avx2", "avx512", "neon"};
constexpr std::string_view kPlacementNames[] = {"outside", "outside_crossing", "inside", "inside_crossing",
                                                "covering"};

}  // namespace

std::string_view to_string(Method m) {
  const auto i = static_cast<std::size_t>(m);
  return i < std::size(kMethodNames) ? kMethodNames[i] : std::string_view("unknown");
}

std::optional<Method> parse_method(std::string_view s) {
  for (std::size_t i = 0; i < std::size(kMethodNames); ++i)
    if (s == kMethodNames[i]) return static_cast<Method>(i);
  return std::nullopt;
}

std::string_view to_string(Placement p) {
  const auto i = static_cast<std::size_t>(p);
  return i < std::size(kPlacementNames) ? kPlacementNames[i] : std::string_view("unknown");
}

std::string_view to_string(Isa isa) {
  const auto i = static_cast<std::size_t>(isa);
  return i < std::size(kIsaNames) ? kIsaNames[i] : std::string_view("unknown");
}

std::optional<Isa> parse_isa(std::string_view s) {
  for (std::size_t i = 0; i < std::size(kIsaNames); ++i)
    if (s == kIsaNames[i]) return static_cast<Isa>(i);
  return std::nullopt;
}

}  // namespace glint
