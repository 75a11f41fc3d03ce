// The tool's subcommands (tools/main.cpp parses, these run).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "printable.hpp"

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
  int truth_samples = 0;        // > 0: also tally against the exact oracle (tools/truth.hpp)
  std::uint64_t truth_seed = 1;
};
struct PlaceArgs {
  CommonArgs common;
  double shininess = 0;
  bool shininess_given = false;  // --shininess overrides every material's; else each material its own
  double cutoff = 1.0 / 255.0;
};
struct FigureArgs {
  std::string kind, out;
  std::string normals, h;          // "ax,ay,az:bx,by,bz:cx,cy,cz" and "X,Y,Z": replace the built-in example
  std::vector<std::string> meshes;  // accuracy: the meshes to measure
  int samples = 20;                 // accuracy: h per triangle
  std::uint64_t seed = 1;           // accuracy and the miss search
  std::string data;                 // accuracy: also write the bars' numbers as JSON here
};
struct RenderArgs {
  std::string mesh, out_dir, size, light, eye;
  // Whole numbers as typed, checked by run_render; not given: the default.
  struct Count {
    std::string text;
    bool given = false;
  };
  Count lights, threads, frames;
  double shininess = 128;
  bool shininess_given = false;  // --shininess overrides every material's; else each material its own
  bool json = false;
};

int run_detect(const DetectArgs&);
int run_place(const PlaceArgs&);
int run_render(const RenderArgs&);
int run_figure(const FigureArgs&);
int run_info(const std::string& mesh);  // mesh: empty, or a file whose scene to print

// "X,Y,Z": three finite numbers; `what` names the option in errors.
glm::vec3 parse_vector(const std::string& text, const char* what);

}  // namespace glint::tools
