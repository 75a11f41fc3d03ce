// glint figure: the figures of docs/method.md, as SVG or PNG.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "figures/figures.hpp"
#include "mesh_io.hpp"
#include "raster.hpp"
#include "svg.hpp"
#include "truth.hpp"

namespace glint::tools {
namespace {

// "ax,ay,az:bx,by,bz:cx,cy,cz"
void parse_normals(const std::string& text, figures::Configuration& c) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ':')) parts.push_back(part);
  if (parts.size() != 3 || text.back() == ':')
    throw UsageError("--normals: malformed '" + text + "' (want ax,ay,az:bx,by,bz:cx,cy,cz)");
  c.a = parse_vector(parts[0], "--normals");
  c.b = parse_vector(parts[1], "--normals");
  c.c = parse_vector(parts[2], "--normals");
}

figures::Configuration configuration(const FigureArgs& args, figures::Configuration builtin) {
  if (!args.normals.empty()) parse_normals(args.normals, builtin);
  if (!args.h.empty()) builtin.h = parse_vector(args.h, "--h");
  return builtin;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f || !f.write(text.data(), std::streamsize(text.size()))) throw UsageError(path + ": cannot write");
}

// Whether `path` can be created or replaced, without touching it: an
// output that cannot be written is an error before any output is.
void check_writable(const std::string& path, const char* what) {
  const std::filesystem::path p(path);
  const std::filesystem::path dir = p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
  std::error_code ec;
  if (std::filesystem::is_directory(p, ec)) throw UsageError(std::string(what) + ": " + path + " is a directory");
  if (!std::filesystem::is_directory(dir, ec) || ::access(dir.c_str(), W_OK) != 0)
    throw UsageError(std::string(what) + ": " + path + ": cannot write (no writable folder " + dir.string() + ")");
}

std::string mesh_name(const std::string& path) { return std::filesystem::path(path).stem().string(); }

}  // namespace

int run_figure(const FigureArgs& args) {
  const std::string extension = std::filesystem::path(args.out).extension().string();
  if (extension != ".svg" && extension != ".png") throw UsageError("--out: " + args.out + " must end in .svg or .png");
  const bool takes_triangle = args.kind == "projection" || args.kind == "miss";
  if (!takes_triangle && (!args.normals.empty() || !args.h.empty()))
    throw UsageError("--normals and --h apply to the projection and miss figures only");
  if (args.kind != "accuracy" && (!args.meshes.empty() || !args.data.empty()))
    throw UsageError("--mesh and --data apply to the accuracy figure only");
  check_writable(args.out, "--out");
  if (!args.data.empty()) check_writable(args.data, "--data");

  draw::Drawing drawing;
  nlohmann::json data;
  try {
    if (args.kind == "projection") {
      drawing = figures::projection_figure(configuration(args, figures::projection_example()));
    } else if (args.kind == "miss") {
      const bool given = !args.normals.empty();
      if (given != !args.h.empty()) throw UsageError("miss: give both --normals and --h, or neither (seeded search)");
      drawing = figures::miss_figure(given ? configuration(args, {}) : figures::find_miss(args.seed));
    } else if (args.kind == "placements") {
      drawing = figures::placements_figure();
    } else if (args.kind == "accuracy") {
      if (args.meshes.empty()) throw UsageError("accuracy: give at least one --mesh");
      if (args.samples < 1 || args.samples > 1000000)
        throw UsageError("--samples: " + std::to_string(args.samples) + " is out of range (1 to 1000000)");
      const TruthSampling sampling{args.samples, args.seed};
      std::vector<figures::MeshAccuracy> meshes;
      data = {{"samples", args.samples}, {"seed", args.seed}, {"meshes", nlohmann::json::array()}};
      for (const std::string& path : args.meshes) {
        LoadedMesh loaded;
        try {
          loaded = load_mesh(path);
        } catch (const MeshError& e) {
          throw UsageError(e.what());
        }
        const TriangleNormals tris = TriangleNormals::gather(loaded.mesh.normals, loaded.mesh.indices);
        meshes.push_back({mesh_name(path), tris.size(), tally_against_truth(all_methods, tris, sampling)});
        nlohmann::json per_method;
        for (Method m : all_methods)
          per_method[std::string(to_string(m))] = truth_json(meshes.back().per_method[int(m)], args.samples, args.seed);
        data["meshes"].push_back({{"mesh", mesh_name(path)}, {"triangles", tris.size()}, {"methods", per_method}});
      }
      drawing = figures::accuracy_figure(meshes, sampling);
    } else {
      throw UsageError("figure: unknown kind '" + args.kind + "' (projection, miss, placements, accuracy)");
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError("figure " + args.kind + ": " + e.what());
  }

  if (extension == ".svg") {
    write_text(args.out, draw::to_svg(drawing));
  } else {
    try {
      write_png(args.out, draw::rasterize(drawing));
    } catch (const std::runtime_error& e) {
      throw UsageError(e.what());
    }
  }
  if (!args.data.empty()) write_text(args.data, data.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  return 0;
}

}  // namespace glint::tools
