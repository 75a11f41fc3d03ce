// The files of tests/data/margins/: one per check, one case per line, every
// float as a C99 hex literal (exact), with the closeness it had when the
// search wrote it (for the reader; the test recomputes it).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "margin_search.hpp"

namespace glint::test::margins::corpus {

// `only`: the file was written by a run of this check alone (each check's
// search is seeded by the seed and the check, so alone or not it is the same).
inline std::string header(Check check, int starts, int steps, unsigned long long seed, bool only = false) {
  std::ostringstream s;
  s << "# glint worst cases for the check `" << name(check) << "` (tests/support/margin_checks.hpp).\n"
    << "# Regenerate: build/tests/glint_margin_search --write tests/data/margins --starts " << starts
    << " --steps " << steps << " --seed " << seed;
  if (only) s << " --only " << name(check);
  s << "\n"
    << "# closeness  a.x a.y a.z  b.x b.y b.z  c.x c.y c.z  h.x h.y h.z  shininess cutoff\n";
  return s.str();
}

inline std::string line(const Found& f) {
  Case k = f.input;
  std::string s;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", f.closeness);
  s += buf;
  for (int i = 0; i < 14; ++i) {
    std::snprintf(buf, sizeof buf, " %a", double(*search::field(k, i)));
    s += buf;
  }
  return s + "\n";
}

// The cases of one file (an empty list if it cannot be read).
inline std::vector<Found> read(const std::string& path) {
  std::vector<Found> cases;
  std::ifstream in(path);
  std::string text;
  while (std::getline(in, text)) {
    if (text.empty() || text[0] == '#') continue;
    std::istringstream fields(text);
    std::string word;
    Found f{};
    fields >> word;
    f.closeness = std::strtod(word.c_str(), nullptr);
    int n = 0;
    for (; n < 14 && fields >> word; ++n) *search::field(f.input, n) = std::strtof(word.c_str(), nullptr);
    if (n == 14) cases.push_back(f);
  }
  return cases;
}

}  // namespace glint::test::margins::corpus
