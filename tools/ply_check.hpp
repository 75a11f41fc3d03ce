// A PLY file's header and body, checked before assimp reads it
// (docs/import.md §4, "PLY bodies").
//
// assimp 5.2 trusts a PLY's counts: a face whose list claims 255 entries
// takes the numbers of the faces after it as its own (fabricated triangles,
// exit 0), and an element count larger than the body reads past it until
// memory or time runs out. check_ply_body walks the body against the header,
// element by element and list by list, and refuses a body that ends inside
// an element or goes on after the last one. A header it does not understand
// (an unknown property type, a missing format line) is left to assimp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace glint::tools {

// assimp 5.2's PLY reader loops forever on a header without its
// "end_header" line (found by tests/fuzz): such a file is refused up front,
// in the parent, from `head`, the file's first bytes. The line must be
// exactly end_header (a CR before its LF allowed): the word inside a comment
// or as "end_headerX" is no end, and assimp looped on those too.
void check_ply_header(std::string_view head, const std::string& what);

// The whole file (`bytes`), when it starts with "ply"; any other returns at
// once.
void check_ply_body(std::span<const std::uint8_t> bytes, const std::string& what);

// The same for a file on disk (mapped: tools/mapped_file.hpp; in the
// importer's child, whose time limit holds), only when it starts with "ply".
void check_ply_file(const std::filesystem::path& path);

}  // namespace glint::tools
