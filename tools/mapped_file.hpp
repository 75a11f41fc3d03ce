// A file's bytes, mapped read-only for the checks that read a file before
// assimp does (tools/gltf_check.hpp, tools/ply_check.hpp,
// tools/obj_check.hpp): a walk touches each byte once, pages it never reads
// (a GLB's BIN chunk) are never read, and assimp then reads the same pages
// from the cache, where a copy would double the importer's memory.
#pragma once

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <span>

namespace glint::tools {

class MappedFile {
 public:
  // Empty when the file cannot be opened or mapped, or is empty: the
  // checks then leave the file to load_mesh's own errors.
  explicit MappedFile(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    struct stat st{};
    if (::fstat(fd, &st) == 0 && st.st_size > 0) {
      void* const map = ::mmap(nullptr, std::size_t(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
      if (map != MAP_FAILED) data_ = static_cast<const std::uint8_t*>(map), size_ = std::size_t(st.st_size);
    }
    ::close(fd);
  }
  ~MappedFile() {
    if (data_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::span<const std::uint8_t> bytes() const { return {data_, size_}; }

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace glint::tools
