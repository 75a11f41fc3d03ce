// An OBJ file's material libraries, checked before assimp opens them
// (docs/import.md §4, "OBJ material libraries").
//
// assimp 5.2 opens every `mtllib` an OBJ names, relative to the OBJ's
// folder: a FIFO there blocked the importer until its time limit (120 s by
// default), and a device or a folder is no material library either.
// check_obj_file refuses such a name; a library that does not exist is
// assimp's to warn about (it imports the mesh with default materials).
#pragma once

#include <filesystem>

namespace glint::tools {

// `path`: the file itself, when its extension is .obj; any other returns at
// once. (A mesh read from memory opens no library.)
void check_obj_file(const std::filesystem::path& path);

}  // namespace glint::tools
