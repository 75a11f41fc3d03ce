// Replays fuzz inputs without libFuzzer (the fuzz sources compiled with
// -DGLINT_FUZZ_REPLAY, which renames their entry points).
//
//   glint_fuzz_replay [--open] TARGET PATH...
//
// TARGET is `kernels`, or `mesh` or `checks` (when built with mesh import,
// GLINT_FUZZ_REPLAY_MESH). Each PATH is a file or a directory whose
// files (not recursively; README* and hidden files skipped) are taken in name
// order.
//
// Default mode: every input whose name does not start with "open-" runs
// through the entry point, in this process. A finding aborts inside the entry
// point, naming the problem (this program prints the file first); an input
// that runs longer than GLINT_FUZZ_REPLAY_TIMEOUT seconds (default 60, 0: no
// limit) is a hang: exit 3. Exit 0 when every input ran, 1 on a usage error
// or a missing path, 2 when no input was found at all.
//
// --open: only the "open-*" inputs (known, not yet fixed findings, see
// tests/fuzz/README.md), each in a child process. Exit 0 while every one
// still fails (crash, abort, hang: 5 s by default); exit 1 naming those that now pass, so
// that the fix is noticed and the file renamed (without "open-") into a
// regression test that guards it.
#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#if __has_include(<unistd.h>) && __has_include(<sys/wait.h>)
#include <sys/wait.h>
#include <unistd.h>
#define GLINT_REPLAY_POSIX 1
#endif

extern "C" int glint_fuzz_kernels_one_input(const std::uint8_t* data, std::size_t size);
#ifdef GLINT_FUZZ_REPLAY_MESH
extern "C" int glint_fuzz_mesh_one_input(const std::uint8_t* data, std::size_t size);
extern "C" int glint_fuzz_checks_one_input(const std::uint8_t* data, std::size_t size);
#endif

namespace fs = std::filesystem;

namespace {

using Entry = int (*)(const std::uint8_t*, std::size_t);

#ifdef GLINT_REPLAY_POSIX
void on_alarm(int) {
  static const char msg[] = "glint_fuzz_replay: FAILED: the input above timed out (a hang)\n";
  (void)!write(2, msg, sizeof msg - 1);
  _exit(3);
}
#endif

// The per-input limit: GLINT_FUZZ_REPLAY_TIMEOUT, else 60 s (5 s for the
// known-open inputs, which are tiny: a hang among them costs the whole limit).
unsigned timeout_seconds(bool open_mode) {
  const char* v = std::getenv("GLINT_FUZZ_REPLAY_TIMEOUT");
  return v && *v ? unsigned(std::strtoul(v, nullptr, 10)) : open_mode ? 5u : 60u;
}

bool is_open(const fs::path& p) { return p.filename().string().rfind("open-", 0) == 0; }

bool read_file(const fs::path& f, std::vector<std::uint8_t>& bytes) {
  std::ifstream in(f, std::ios::binary);
  if (!in) return false;
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

// Runs one input with the time limit; returns only if it passed.
void run_here(Entry entry, const std::vector<std::uint8_t>& bytes, unsigned limit) {
#ifdef GLINT_REPLAY_POSIX
  alarm(limit);
#else
  (void)limit;
#endif
  entry(bytes.data(), bytes.size());
#ifdef GLINT_REPLAY_POSIX
  alarm(0);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  int arg = 1;
  const bool open_mode = argc > 1 && std::strcmp(argv[1], "--open") == 0;
  if (open_mode) ++arg;
  if (argc - arg < 2) {
    std::fprintf(stderr, "usage: %s [--open] kernels|mesh|checks PATH...\n", argv[0]);
    return 1;
  }
  const std::string target = argv[arg++];
  Entry entry = nullptr;
  if (target == "kernels") entry = glint_fuzz_kernels_one_input;
#ifdef GLINT_FUZZ_REPLAY_MESH
  else if (target == "mesh") entry = glint_fuzz_mesh_one_input;
  else if (target == "checks") entry = glint_fuzz_checks_one_input;
#endif
  else {
    std::fprintf(stderr, "glint_fuzz_replay: unknown target '%s' (kernels, mesh, checks)\n", target.c_str());
    return 1;
  }

  std::vector<fs::path> files;
  for (; arg < argc; ++arg) {
    const fs::path p = argv[arg];
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> here;
      for (const auto& e : fs::directory_iterator(p)) {
        const std::string name = e.path().filename().string();
        if (!e.is_regular_file() || name.empty() || name[0] == '.' || name.rfind("README", 0) == 0) continue;
        here.push_back(e.path());
      }
      std::sort(here.begin(), here.end());
      files.insert(files.end(), here.begin(), here.end());
    } else if (fs::is_regular_file(p, ec)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "glint_fuzz_replay: no such file or directory: %s\n", p.c_str());
      return 1;
    }
  }
  const unsigned limit = timeout_seconds(open_mode);
#ifdef GLINT_REPLAY_POSIX
  std::signal(SIGALRM, on_alarm);
#endif

  if (!open_mode) {
    std::size_t ran = 0, skipped = 0;
    for (const auto& f : files) {
      if (is_open(f)) {
        std::fprintf(stderr, "%s: %s: skipped (open issue: see the --open test)\n", target.c_str(), f.c_str());
        ++skipped;
        continue;
      }
      std::vector<std::uint8_t> bytes;
      if (!read_file(f, bytes)) {
        std::fprintf(stderr, "glint_fuzz_replay: cannot read %s\n", f.c_str());
        return 1;
      }
      std::fprintf(stderr, "%s: %s (%zu bytes)\n", target.c_str(), f.c_str(), bytes.size());
      std::fflush(stderr);
      run_here(entry, bytes, limit);
      ++ran;
    }
    if (ran == 0) {
      std::fprintf(stderr, "glint_fuzz_replay: no inputs found\n");
      return 2;
    }
    std::printf("glint_fuzz_replay %s: %zu inputs, no finding (%zu open issues skipped)\n", target.c_str(), ran,
                skipped);
    return 0;
  }

#ifdef GLINT_REPLAY_POSIX
  std::vector<std::string> fixed;
  std::size_t open = 0;
  for (const auto& f : files) {
    if (!is_open(f)) continue;
    ++open;
    std::vector<std::uint8_t> bytes;
    if (!read_file(f, bytes)) {
      std::fprintf(stderr, "glint_fuzz_replay: cannot read %s\n", f.c_str());
      return 1;
    }
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t pid = fork();
    if (pid < 0) {
      std::perror("glint_fuzz_replay: fork");
      return 1;
    }
    if (pid == 0) {
      // The child's own report (sanitizer, abort message) would be noise
      // here: the issue is known. Keep it unless GLINT_FUZZ_REPLAY_VERBOSE.
      if (!std::getenv("GLINT_FUZZ_REPLAY_VERBOSE")) {
        if (std::FILE* null = std::freopen("/dev/null", "w", stderr)) (void)null;
      }
      run_here(entry, bytes, limit);
      _exit(0);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      std::printf("%s: %s: now PASSES: rename it without \"open-\" so that it guards the fix\n", target.c_str(),
                  f.c_str());
      fixed.push_back(f.string());
    } else if (WIFSIGNALED(status)) {
      std::printf("%s: %s: still open (signal %d: %s)\n", target.c_str(), f.c_str(), WTERMSIG(status),
                  strsignal(WTERMSIG(status)));
    } else {
      std::printf("%s: %s: still open (exit %d%s)\n", target.c_str(), f.c_str(), WEXITSTATUS(status),
                  WEXITSTATUS(status) == 3 ? ": a hang" : "");
    }
  }
  std::printf("glint_fuzz_replay --open %s: %zu open issues, %zu now fixed\n", target.c_str(), open, fixed.size());
  return fixed.empty() ? 0 : 1;
#else
  std::printf("glint_fuzz_replay --open: needs fork(); not supported on this platform\n");
  return 0;
#endif
}
