// glint_margin_search: regenerates the worst-case corpus tests/data/margins/
// (one file per check of tests/support/margin_checks.hpp) by the search of
// tests/support/margin_search.hpp, and prints the worst closeness per check.
//
//   build/tests/glint_margin_search [--write DIR] [--starts N] [--steps N] [--keep N] [--seed S] [--only CHECK]
//
// Defaults (the committed corpus): 400 starts of 4000 ulp steps per check,
// the 6 worst kept, seed 20. Without --write it only prints.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "support/margin_corpus.hpp"
#include "support/margin_search.hpp"

using namespace glint::test::margins;

int main(int argc, char** argv) {
  std::string dir, only;
  int starts = 400, steps = 4000, keep = 6;
  unsigned long long seed = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--write") dir = value();
    else if (arg == "--starts") starts = std::atoi(value());
    else if (arg == "--steps") steps = std::atoi(value());
    else if (arg == "--keep") keep = std::atoi(value());
    else if (arg == "--seed") seed = std::strtoull(value(), nullptr, 10);
    else if (arg == "--only") only = value();
    else {
      std::fprintf(stderr, "usage: %s [--write DIR] [--starts N] [--steps N] [--keep N] [--seed S] [--only CHECK]\n",
                   argv[0]);
      return 2;
    }
  }
  for (Check check : all_checks) {
    if (!only.empty() && only != name(check)) continue;
    const auto found = search::run(check, seed, starts, steps);
    std::printf("%-19s %6zu climbs, worst closeness %.4f", std::string(name(check)).c_str(), found.size(),
                found.empty() ? 0.0 : found.front().closeness);
    if (found.size() > 1) std::printf(", median %.4f", found[found.size() / 2].closeness);
    std::printf("\n");
    if (dir.empty()) continue;
    std::ofstream out(dir + "/" + std::string(name(check)) + ".txt");
    out << corpus::header(check, starts, steps, seed, !only.empty());
    for (int i = 0; i < keep && i < int(found.size()); ++i) out << corpus::line(found[std::size_t(i)]);
    if (!out) {
      std::fprintf(stderr, "cannot write %s/%s.txt\n", dir.c_str(), std::string(name(check)).c_str());
      return 1;
    }
  }
  return 0;
}
