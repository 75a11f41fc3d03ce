// A glTF 2.0 file's references, checked before assimp reads it
// (docs/import.md §4, "glTF references").
//
// assimp 5.2 reads what a glTF's numbers point at with few questions: a
// buffer's uri may name any file on the machine (an absolute path,
// "../../etc/passwd", a FIFO that blocks until the time limit, /dev/zero),
// an accessor may run past its bufferView into the next one, a stride may
// be shorter than its element, and a GLB's chunk lengths are trusted (a
// 4 GiB JSON chunk length took 51 s to refuse). Each of those is silent
// garbage or a long wait, not a clear error. check_gltf refuses them with
// a MeshError naming the object, in well under a millisecond for a normal
// file; whatever it does not check (the schema, the scene graph) stays
// assimp's.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace glint::tools {

// `path`: the file itself, when it is a glTF (a GLB's magic, or the
// extension .gltf); any other file returns at once. A buffer's relative uri
// resolves in the file's folder and must stay inside it (no absolute path,
// no scheme but data:, no ".." segment) and name a regular file at least
// the buffer's byteLength long.
void check_gltf_file(const std::filesystem::path& path);

// The same for a file in memory (`extension` as load_mesh_from_memory takes
// it): there is no folder, so every uri but data: is refused.
void check_gltf_memory(std::span<const std::uint8_t> bytes, const std::string& extension, const std::string& what);

}  // namespace glint::tools
