// Text from a file (a node's name, a uri) made safe for one line of a
// terminal: shared by the subcommands' messages and the importers' checks.
#pragma once

#include <string>

namespace glint::tools {

// `text` for one line of a terminal: control bytes (a file's node name may
// hold a newline or an escape sequence) as \xNN, everything else as is.
inline std::string printable(const std::string& text) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto b = static_cast<unsigned char>(c);
    if (b < 0x20 || b == 0x7f)
      out += {'\\', 'x', hex[b >> 4], hex[b & 15]};
    else
      out += c;
  }
  return out;
}

}  // namespace glint::tools
