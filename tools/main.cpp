// glint: the command-line tool. Classifies real meshes with glint's kernels
// and renders and times a many-light frame with and without glint (render).
//
//   glint detect MESH [--method safe] [--index] [--h X,Y,Z | --light X,Y,Z --view X,Y,Z] [--isa ISA] [--out FILE] [--json]
//                [--truth-samples N [--seed S]]
//   glint place  MESH [--shininess N] [--cutoff C] [--h ... | --light ... --view ...] [--isa ISA] [--out FILE] [--json]
//   glint render [MESH] [--out DIR] [--size WxH] [--lights N | --light X,Y,Z] [--shininess N] [--eye X,Y,Z]
//                [--threads N] [--frames N] [--json]
//   glint figure projection|miss|placements|accuracy --out FILE.svg|png [options]
//   glint info [MESH]
//
// Bad input of any kind: one line on stderr, exit code 2, nothing written.
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace glint::tools;
  CLI::App app{"glint: where can the specular highlight fall? Classify meshes, render the picture."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all");

  DetectArgs detect;
  auto* d = app.add_subcommand("detect", "flag the triangles that may hold the highlight centre");
  d->add_option("mesh", detect.common.mesh, "mesh file (OBJ, PLY, OFF, STL, glTF, ... anything assimp reads)")->required();
  d->add_option("--method", detect.method, "paper_xoy, paper, safe, exact or cone")->default_val("safe");
  d->add_flag("--index", detect.index,
              "also build a NormalIndex (safe or exact) and time its query against the fused and prepared scans");
  d->add_option("--truth-samples", detect.truth_samples, "also count truly-inside h and misses with the exact oracle, N h per triangle");
  d->add_option("--seed", detect.truth_seed, "seed of the --truth-samples h")->default_val(1);
  add_common_options(*d, detect.common);

  PlaceArgs place;
  auto* p = app.add_subcommand("place", "class each triangle by the light spot's placement");
  p->add_option("mesh", place.common.mesh, "mesh file")->required();
  auto* place_shininess = p->add_option(
      "--shininess", place.shininess,
      "Blinn-Phong exponent n (> 0) for every material; default: each material's own (docs/materials.md), else 128");
  p->add_option("--cutoff", place.cutoff, "visibility cutoff in (0, 1)")->default_val(1.0 / 255.0);
  add_common_options(*p, place.common);

  RenderArgs render;
  auto* r = app.add_subcommand("render", "render and time a frame with and without glint: reference.png, glint.png, "
                                          "classes.png, lights.png, render.json");
  r->add_option("mesh", render.mesh, "mesh file (default: the embedded scene)");
  r->add_option("--out", render.out_dir, "output folder")->default_val("out");
  r->add_option("--size", render.size, "image size WxH")->default_val("1280x720");
  auto* lights = r->add_option("--lights", render.lights.text, "number of coloured point lights, 1 to 64 (default 8)");
  r->add_option("--light", render.light, "one white point light at X,Y,Z (instead of --lights)");
  auto* render_shininess = r->add_option(
      "--shininess", render.shininess,
      "Blinn-Phong exponent n (> 0) for every material; default: each material's own (docs/materials.md), else 128");
  r->add_option("--eye", render.eye, "eye position X,Y,Z (default: in front of the mesh)");
  auto* threads = r->add_option("--threads", render.threads.text, "oneTBB threads for every stage (default: all cores)");
  auto* frames = r->add_option("--frames", render.frames.text,
                               "frames rendered and timed, 2 to 1000; the first is reported apart (default 9)");
  r->add_flag("--json", render.json, "print the numbers as one JSON object");

  FigureArgs figure;
  auto* f = app.add_subcommand("figure", "draw a figure of docs/method.md from glint's own computations");
  f->add_option("kind", figure.kind, "projection, miss, placements or accuracy")->required();
  f->add_option("--out", figure.out, "output file, .svg or .png")->required();
  f->add_option("--normals", figure.normals, "projection, miss: the triangle's normals ax,ay,az:bx,by,bz:cx,cy,cz");
  f->add_option("--h", figure.h, "projection, miss: the halfway vector X,Y,Z");
  f->add_option("--mesh", figure.meshes, "accuracy: a mesh to measure (repeatable)");
  f->add_option("--samples", figure.samples, "accuracy: h per triangle")->default_val(20);
  f->add_option("--seed", figure.seed, "accuracy: seed of the h; miss: seed of the search")->default_val(1);
  f->add_option("--data", figure.data, "accuracy: also write the bars' numbers as JSON");

  std::string info_mesh;
  auto* info = app.add_subcommand("info", "version, ISAs of this CPU, the active one, build flags; a mesh's scene");
  info->add_option("mesh", info_mesh, "also print this mesh file's meshes, instances and materials");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "glint: %s\n", printable(e.what()).c_str());
    return 2;
  }
  render.lights.given = lights->count() > 0;
  render.threads.given = threads->count() > 0;
  render.frames.given = frames->count() > 0;
  render.shininess_given = render_shininess->count() > 0;
  try {
    if (*d) return run_detect(detect);
    if (*p) {
      place.shininess_given = place_shininess->count() > 0;
      return run_place(place);
    }
    if (*r) return run_render(render);
    if (*f) return run_figure(figure);
    if (*info) return run_info(info_mesh);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "glint: %s\n", printable(e.what()).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glint: %s\n", printable(e.what()).c_str());
    return 2;
  }
  return 2;
}
