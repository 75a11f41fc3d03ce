// The tool's subcommands (tools/main.cpp parses, these run).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include <glm/vec3.hpp>

namespace CLI {
class App;
}

namespace glint::tools {

// Bad input: the message goes to stderr as one line, the exit code is 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CommonArgs {
  std::string mesh;
  std::string h, light, view;  // "X,Y,Z"
  std::string isa;
  std::string out;
  bool json = false;
};
void add_common_options(CLI::App&, CommonArgs&);

struct DetectArgs {
  CommonArgs common;
  std::string method;
  bool index = false;  // also answer through a NormalIndex and time it against the scans
};
struct PlaceArgs {
  CommonArgs common;
  double shininess = 0;
  double cutoff = 1.0 / 255.0;
};
struct RenderArgs {
  std::string mesh, out_dir, size, light, eye;
  double shininess = 128;
  bool json = false;
};

int run_detect(const DetectArgs&);
int run_place(const PlaceArgs&);
int run_render(const RenderArgs&);
int run_info();

// "X,Y,Z": three finite numbers; `what` names the option in errors.
glm::vec3 parse_vector(const std::string& text, const char* what);

}  // namespace glint::tools
