#include "mesh_io.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <new>
#include <string_view>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "gltf_check.hpp"
#include "import_files.hpp"
#include "obj_check.hpp"
#include "ply_check.hpp"
#include "scene_import.hpp"

namespace glint::tools {
namespace {

// Validate (out-of-range face indices become an error, not a crash in a
// later step), triangulate, split by primitive type; no normal generation (we do our own, area-weighted, and
// must know whether the file had normals), no vertex joining, no reordering.
constexpr unsigned kFlags = aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_SortByPType;

LoadedMesh finish(Imported in) {
  LoadedMesh out;
  out.mesh.positions = std::move(in.positions);
  out.mesh.normals = std::move(in.normals);
  out.mesh.indices = std::move(in.indices);
  out.triangle_material = std::move(in.triangle_material);
  out.materials = std::move(in.materials);
  out.instances = std::move(in.instances);
  out.dropped = std::move(in.dropped);
  out.meshes = in.meshes;
  out.unreferenced_meshes = in.unreferenced_meshes;
  for (auto h : in.has_normal) out.generated_normals += !h;
  if (out.generated_normals) {
    const auto smooth = smooth_normals(out.mesh.positions, out.mesh.indices);
    for (std::size_t v = 0; v < in.has_normal.size(); ++v)
      if (!in.has_normal[v]) out.mesh.normals[v] = smooth[v];
    out.normals_generated = true;
  }
  return out;
}

// ---- the importer runs in a child process ---------------------------------
//
// assimp parses hostile bytes with C++ code that can abort (a failed
// assertion in its triangulation on a truncated binary PLY, found by
// tests/fuzz) or crash. A renderer's asset pipeline must survive that: the
// child imports and sends the triangles back through a pipe; if it dies, the
// file is reported as unparsable. Normal generation and everything after run
// here, in the parent.

bool write_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w, n -= std::size_t(w);
  }
  return true;
}

template <class T>
bool send(int fd, const std::vector<T>& v) {
  const std::uint64_t n = v.size();
  return write_all(fd, &n, sizeof n) && write_all(fd, v.data(), n * sizeof(T));
}

// The small records (materials, instances, dropped instances, counts) as one
// byte string: fixed-size fields and length-prefixed strings.
struct Packer {
  std::vector<char> bytes;
  template <class T>
  void put(const T& v) {
    const char* p = reinterpret_cast<const char*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof v);
  }
  void put(const std::string& s) {
    put(std::uint64_t(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
};

std::vector<char> pack_records(const Imported& in) {
  Packer p;
  p.put(in.meshes), p.put(in.unreferenced_meshes);
  p.put(std::uint64_t(in.materials.size()));
  for (const Material& m : in.materials)
    p.put(m.name), p.put(m.file_index), p.put(m.source), p.put(m.parameter), p.put(m.shininess);
  p.put(std::uint64_t(in.instances.size()));
  for (const Instance& i : in.instances)
    p.put(i.node), p.put(i.mesh), p.put(i.mesh_index), p.put(i.material), p.put(i.first_triangle),
        p.put(i.triangles), p.put(std::uint8_t(i.mirrored));
  p.put(std::uint64_t(in.dropped.size()));
  for (const DroppedInstance& d : in.dropped) p.put(d.node), p.put(d.mesh), p.put(d.triangles), p.put(d.reason);
  return p.bytes;
}

struct Reader {
  std::string_view bytes;
  std::size_t at = 0;
  template <class T>
  bool get(T& v) {
    if (bytes.size() - at < sizeof v) return false;
    std::memcpy(&v, bytes.data() + at, sizeof v);
    at += sizeof v;
    return true;
  }
  bool get(std::string& s) {
    std::uint64_t n;
    if (!get(n) || n > bytes.size() - at) return false;
    s.assign(bytes.data() + at, n);
    at += n;
    return true;
  }
  template <class T, class F>
  bool records(std::vector<T>& v, F&& one) {
    std::uint64_t n;
    if (!get(n) || n > bytes.size() - at) return false;  // every record takes at least a byte
    v.resize(n);
    for (T& r : v)
      if (!one(r)) return false;
    return true;
  }
};

// The parent's end of the pipe: exact reads, and length-prefixed arrays no
// larger than `limit` bytes (too_large says one was).
struct PipeReader {
  int fd;
  std::uint64_t limit;
  bool too_large = false;
  bool exact(void* data, std::size_t n) {
    char* p = static_cast<char*>(data);
    while (n > 0) {
      const ssize_t r = ::read(fd, p, n);
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) return false;
      p += r, n -= std::size_t(r);
    }
    return true;
  }
  template <class T>
  bool take(std::vector<T>& v) {
    std::uint64_t n;
    if (!exact(&n, sizeof n)) return false;
    if (n > limit / sizeof(T)) return !(too_large = true);
    v.resize(std::size_t(n));
    return exact(v.data(), std::size_t(n) * sizeof(T));
  }
  bool at_end() {
    char c;
    for (;;) {
      const ssize_t r = ::read(fd, &c, 1);
      if (r < 0 && errno == EINTR) continue;
      return r == 0;
    }
  }
};

bool unpack_records(std::string_view bytes, Imported& out) {
  Reader in{bytes};
  const bool ok =
      in.get(out.meshes) && in.get(out.unreferenced_meshes) &&
      in.records(out.materials, [&](Material& m) {
        return in.get(m.name) && in.get(m.file_index) && in.get(m.source) && in.get(m.parameter) &&
               in.get(m.shininess) && std::uint8_t(m.source) <= std::uint8_t(ShininessSource::glossiness);
      }) &&
      in.records(out.instances, [&](Instance& i) {
        std::uint8_t mirrored = 0;
        const bool got = in.get(i.node) && in.get(i.mesh) && in.get(i.mesh_index) && in.get(i.material) &&
                         in.get(i.first_triangle) && in.get(i.triangles) && in.get(mirrored) && mirrored <= 1;
        i.mirrored = mirrored == 1;
        return got;
      }) &&
      in.records(out.dropped, [&](DroppedInstance& d) {
        return in.get(d.node) && in.get(d.mesh) && in.get(d.triangles) && in.get(d.reason);
      });
  return ok && in.at == bytes.size();
}

// The parent's check of what the child sent: sizes agree, every index in range.
bool consistent(const Imported& r) {
  const std::size_t triangles = r.indices.size() / 3;
  if (r.normals.size() != r.positions.size() || r.has_normal.size() != r.positions.size() ||
      r.indices.size() % 3 != 0 || r.triangle_material.size() != triangles)
    return false;
  for (std::uint32_t i : r.indices)
    if (i >= r.positions.size()) return false;
  for (std::uint32_t m : r.triangle_material)
    if (m >= r.materials.size()) return false;
  std::size_t next = 0;
  for (const Instance& i : r.instances) {
    if (i.first_triangle != next || i.triangles > triangles - next || i.material >= r.materials.size()) return false;
    next += i.triangles;
  }
  return next == triangles;
}

unsigned import_timeout_seconds() {
  const char* v = std::getenv("GLINT_IMPORT_TIMEOUT");
  const unsigned long s = v && *v ? std::strtoul(v, nullptr, 10) : 0;
  return s > 0 && s < 100000 ? unsigned(s) : 120u;
}

// The importer's address space, in bytes (0: no limit). assimp expands a
// glTF's shared nodes into a tree before glint can count the instances'
// triangles, so a 2 KB file whose every node draws the next one twice asks
// for gigabytes (2^24 instances: 5.9 GB and climbing when a hostile-file
// probe stopped it); with a limit that is a bad_alloc in the child, reported
// as a failure, not the machine's memory. GLINT_IMPORT_MAX_MEMORY_MB, by
// default half the physical memory (at least 2 GiB). None under
// AddressSanitizer or ThreadSanitizer, which reserve terabytes of address
// space up front.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define GLINT_SANITIZED_ADDRESS_SPACE 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define GLINT_SANITIZED_ADDRESS_SPACE 1
#endif
#endif
std::uint64_t import_memory_limit() {
#ifdef GLINT_SANITIZED_ADDRESS_SPACE
  return 0;
#else
  const char* v = std::getenv("GLINT_IMPORT_MAX_MEMORY_MB");
  const unsigned long long mb = v && *v ? std::strtoull(v, nullptr, 10) : 0;
  if (mb > 0 && mb < (1ull << 40)) return mb << 20;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  const std::uint64_t half = pages > 0 && page > 0 ? std::uint64_t(pages) * std::uint64_t(page) / 2 : 0;
  return std::max<std::uint64_t>(half, 2ull << 30);
#endif
}

LoadedMesh import_isolated(const std::string& what, const std::function<Imported()>& import) {
  int fds[2];
  if (::pipe(fds) != 0) throw MeshError(what + ": cannot create a pipe: " + std::strerror(errno));
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]), ::close(fds[1]);
    throw MeshError(what + ": cannot fork the importer: " + std::strerror(errno));
  }
  if (child == 0) {
    ::close(fds[0]);
    // Die by the signal itself: a crash handler inherited from the parent
    // (a sanitizer's, a fuzzer's, a crash reporter's) must not treat the
    // importer's crash as the parent's.
    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGALRM, SIGTRAP}) ::signal(sig, SIG_DFL);
    // assimp prints its failed assertions before it aborts: that is not one
    // line naming the problem (the parent's "the importer crashed" is). Kept
    // under the sanitizers, whose reports from the child are the point.
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
    if (const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC); null >= 0) ::dup2(null, 2), ::close(null);
#endif
    // A parser that loops forever (assimp's PLY header reader without an
    // end_header line does) is stopped by SIGALRM and reported as a failure.
    ::alarm(import_timeout_seconds());
    if (const std::uint64_t limit = import_memory_limit()) {
      const struct rlimit address_space{rlim_t(limit), rlim_t(limit)};
      ::setrlimit(RLIMIT_AS, &address_space);  // (a failure leaves the import unlimited, as before)
    }
    char status = 'E';
    std::string message;
    Imported result;
    try {
      result = import();
      status = 'M';
    } catch (const std::bad_alloc&) {
      message = what + ": cannot import: the importer ran out of memory (its limit: " +
                std::to_string(import_memory_limit() >> 20) + " MiB, GLINT_IMPORT_MAX_MEMORY_MB)";
    } catch (const std::exception& e) {
      message = e.what();
      // assimp catches its own bad_alloc and reports it as its error text.
      if (message.ends_with("std::bad_alloc") && import_memory_limit())
        message += " (the importer's memory limit: " + std::to_string(import_memory_limit() >> 20) +
                   " MiB, GLINT_IMPORT_MAX_MEMORY_MB)";
    }
    bool ok = write_all(fds[1], &status, 1);
    if (status == 'M')
      ok = ok && send(fds[1], result.positions) && send(fds[1], result.normals) && send(fds[1], result.has_normal) &&
           send(fds[1], result.indices) && send(fds[1], result.triangle_material) &&
           send(fds[1], pack_records(result));
    else
      ok = ok && send(fds[1], std::vector<char>(message.begin(), message.end()));
    ::_exit(ok ? 0 : 1);  // no destructors, no atexit handlers of the parent's state
  }
  ::close(fds[1]);
  // Read straight into the arrays (no copy of the whole transfer: the
  // parent held three, 3.4x the child's memory, on a hostile-file probe),
  // each no larger than the child's own limit. On a short or refused read
  // the pipe is closed before the wait, so a child still writing ends.
  PipeReader in{fds[0], import_memory_limit() ? import_memory_limit() : std::numeric_limits<std::uint64_t>::max()};
  char kind = 0;
  Imported result;
  std::vector<char> message, records;
  bool received = false;
  try {
    received = in.exact(&kind, 1);
    if (received && kind == 'E')
      received = in.take(message);
    else if (received && kind == 'M')
      received = in.take(result.positions) && in.take(result.normals) && in.take(result.has_normal) &&
                 in.take(result.indices) && in.take(result.triangle_material) && in.take(records);
    received = received && in.at_end();
  } catch (...) {  // (bad_alloc: the parent's memory, not the child's limit) no open pipe, no zombie
    ::close(fds[0]);
    ::kill(child, SIGKILL);
    while (::waitpid(child, nullptr, 0) < 0 && errno == EINTR) {
    }
    throw MeshError(what + ": cannot import: out of memory while reading the importer's output");
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (in.too_large)
    throw MeshError(what + ": cannot parse: the importer's output is larger than its memory limit (" +
                    std::to_string(import_memory_limit() >> 20) + " MiB, GLINT_IMPORT_MAX_MEMORY_MB)");
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM)
    throw MeshError(what + ": cannot parse: the importer did not finish in " +
                    std::to_string(import_timeout_seconds()) + " s (GLINT_IMPORT_TIMEOUT)");
  if (WIFSIGNALED(status))
    throw MeshError(what + ": cannot parse: the importer crashed on this file (signal " +
                    std::to_string(WTERMSIG(status)) + ")");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !received)
    throw MeshError(what + ": cannot parse: the importer failed");
  if (kind == 'E') throw MeshError(std::string(message.begin(), message.end()));
  if (kind != 'M' || !unpack_records(std::string_view(records.data(), records.size()), result) || !consistent(result))
    throw MeshError(what + ": cannot parse: garbled importer output");
  records = std::vector<char>();
  return finish(std::move(result));
}

}  // namespace

LoadedMesh load_mesh(const std::string& path) {
  // A regular file only: opening a FIFO blocks (before the import's time
  // limit applies), and a directory or a device is no mesh.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw MeshError(path + ": cannot open file");
  if (std::filesystem::is_directory(status)) throw MeshError(path + ": is a directory, not a mesh file");
  if (!std::filesystem::is_regular_file(status)) throw MeshError(path + ": not a regular file");
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw MeshError(path + ": cannot open file");
  std::string head(1 << 16, '\0');
  probe.read(head.data(), std::streamsize(head.size()));
  head.resize(std::size_t(probe.gcount()));
  check_ply_header(head, path);
  return import_isolated(path, [&] {
    check_gltf_file(path);  // (in the child: its time and memory limits hold)
    check_ply_file(path);
    check_obj_file(path);
    Assimp::Importer importer;
    ImportFiles* const files = new ImportFiles(std::filesystem::path(path));
    importer.SetIOHandler(files);  // (the importer owns it)
    const aiScene* scene = importer.ReadFile(path, kFlags);  // before GetErrorString (argument order is unspecified)
    if (!files->refusal().empty()) throw MeshError(path + ": cannot parse: " + files->refusal());
    return flatten_scene(scene, path, importer.GetErrorString());
  });
}

LoadedMesh load_mesh_from_memory(std::span<const std::uint8_t> bytes, const std::string& extension) {
  const std::string what = "<memory>." + extension;
  if (bytes.empty()) throw MeshError(what + ": empty");
  check_ply_header(std::string_view(reinterpret_cast<const char*>(bytes.data()), std::min<std::size_t>(bytes.size(), 1 << 16)),
                   what);
  return import_isolated(what, [&] {
    check_gltf_memory(bytes, extension, what);
    check_ply_body(bytes, what);
    Assimp::Importer importer;
    ImportFiles* const files = new ImportFiles(std::nullopt);  // bytes alone: no file may be opened
    importer.SetIOHandler(files);
    const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), kFlags, extension.c_str());
    if (!files->refusal().empty()) throw MeshError(what + ": cannot parse: " + files->refusal());
    return flatten_scene(scene, what, importer.GetErrorString());
  });
}

LoadedMesh single_mesh(Mesh mesh, const std::string& name) {
  LoadedMesh out;
  const std::uint32_t triangles = std::uint32_t(mesh.indices.size() / 3);
  out.mesh = std::move(mesh);
  out.triangle_material.assign(triangles, 0);
  out.materials.push_back({name, 0, ShininessSource::none, 0.0f, 0.0f});
  out.instances.push_back({name, name, 0, 0, 0, triangles, false});
  out.meshes = 1;
  return out;
}

}  // namespace glint::tools
