// Running a command line as a user would, for the tests of the glint tool
// and its figures: exit code, stdout and stderr, and a per-process scratch
// folder for files. Test support only.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace glint::test {

struct Run {
  int code;
  std::string out, err;
};

// A folder of this process's own under the system temp folder; `prefix`
// names the test binary.
inline std::filesystem::path make_scratch(const std::string& prefix) {
  std::filesystem::path d = std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs `command` through the shell, capturing its output in `scratch`.
inline Run run_command(const std::filesystem::path& scratch, const std::string& command) {
  const std::filesystem::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const int status = std::system((command + " >" + out.string() + " 2>" + err.string()).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

}  // namespace glint::test
