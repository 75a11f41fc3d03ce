// glint render: the scene with and without glint's culling, side by side.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "culling.hpp"
#include "glint/glint.hpp"
#include "import_report.hpp"
#include "mesh_io.hpp"
#include "render.hpp"
#include "scene_defaults.hpp"

namespace glint::tools {
namespace {

void parse_size(const std::string& text, int& w, int& h) {
  int a = 0, b = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || (x != 'x' && x != 'X'))
    throw UsageError("--size: malformed size '" + text + "' (want WxH)");
  if (a < 1 || b < 1 || a > 16384 || b > 16384)
    throw UsageError("--size: " + text + " is out of range (1 to 16384 per side)");
  w = a, h = b;
}

// Step names on stderr while a terminal is watching (the whole render of a
// large mesh takes seconds).
struct Progress {
  bool on = isatty(2);
  void step(const char* what) const {
    if (on) std::fprintf(stderr, "\rglint render: %-40s", what), std::fflush(stderr);
  }
  ~Progress() {
    if (on) std::fprintf(stderr, "\r%60s\r", "");
  }
};

template <class F>
double timed(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int run_render(const RenderArgs& args) {
  int width = 0, height = 0;
  parse_size(args.size, width, height);
  if (!std::isfinite(args.shininess) || !(args.shininess > 0)) throw UsageError("--shininess must be finite and > 0");
  const Spot spot{float(args.shininess)};
  spot_radius(spot);
  const std::optional<glm::vec3> eye_arg =
      args.eye.empty() ? std::nullopt : std::optional(parse_vector(args.eye, "--eye"));
  const std::optional<glm::vec3> light_arg =
      args.light.empty() ? std::nullopt : std::optional(parse_vector(args.light, "--light"));

  Progress progress;
  progress.step("loading the mesh");
  const LoadedMesh loaded = args.mesh.empty() ? single_mesh(default_scene(), "default scene") : load_for_tool(args.mesh);
  const Mesh& mesh = loaded.mesh;
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const auto& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const glm::vec3 centre = (lo + hi) * 0.5f;
  float radius = 0.0f;
  for (const auto& p : mesh.positions) radius = std::max(radius, glm::length(p - centre));
  if (!std::isfinite(radius) || !(radius > 0.0f)) throw UsageError("the mesh has no extent (all vertices equal or not finite)");
  const Camera camera{eye_arg.value_or(centre + default_view_offset() * radius), centre};
  if (glm::length(camera.eye - centre) <= 1e-6f * radius) throw UsageError("--eye is at the mesh's centre");
  Lighting lighting;
  lighting.light_position = light_arg.value_or(centre + default_light_offset() * radius);
  lighting.eye = camera.eye;
  lighting.shininess = float(args.shininess);

  std::error_code ec;
  std::filesystem::create_directories(args.out_dir, ec);
  if (ec) throw UsageError(args.out_dir + ": cannot create folder: " + ec.message());

  const TriangleNormals tris = TriangleNormals::gather(mesh.normals, mesh.indices);
  progress.step("rasterizing");
  VisibilityBuffer vb;
  const double raster_s = timed([&] { vb = rasterize(mesh, camera, width, height); });
  progress.step("classifying (glint::place)");
  // Twice: the second, timed run has its buffers, as a renderer's every frame would.
  Culling culling;
  classify(mesh, tris, lighting.light_position, camera.eye, spot, culling);
  classify(mesh, tris, lighting.light_position, camera.eye, spot, culling);
  std::vector<std::uint8_t> skip(tris.size());
  std::size_t skipped = 0;
  for (std::size_t t = 0; t < tris.size(); ++t) skipped += skip[t] = culling.classes[t] == Placement::outside;
  progress.step("shading the reference");
  // Each shading pass twice, the second timed (same reason).
  Image reference = shade(vb, mesh, lighting, nullptr), culled = shade(vb, mesh, lighting, skip.data());
  const double reference_s = timed([&] { reference = shade(vb, mesh, lighting, nullptr); });
  progress.step("shading with glint's culling");
  const double glint_s = timed([&] { culled = shade(vb, mesh, lighting, skip.data()); });
  const Image classes = classes_image(vb, mesh, lighting, reinterpret_cast<const std::uint8_t*>(culling.classes.data()));
  std::size_t covered = 0, skipped_pixels = 0;
  for (std::uint32_t t : vb.triangle)
    if (t != kNoTriangle) ++covered, skipped_pixels += skip[t];
  const int difference = max_channel_difference(reference, culled);

  progress.step("writing");
  const std::filesystem::path dir(args.out_dir);
  write_png((dir / "reference.png").string(), reference);
  write_png((dir / "glint.png").string(), culled);
  write_png((dir / "classes.png").string(), classes);
  nlohmann::json j = {{"mesh", args.mesh.empty() ? "(embedded default scene)" : args.mesh},
                      {"triangles", tris.size()},
                      {"size", {width, height}},
                      {"shininess", args.shininess},
                      {"spot_radius_degrees", spot_radius(spot) * 180.0 / M_PI},
                      {"isa", std::string(to_string(active_isa()))},
                      {"skipped_triangle_share", double(skipped) / double(tris.size())},
                      {"skipped_pixel_share", covered ? double(skipped_pixels) / double(covered) : 0.0},
                      {"classification_ms", culling.seconds * 1e3},
                      {"raster_ms", raster_s * 1e3},
                      {"shading_reference_ms", reference_s * 1e3},
                      {"shading_glint_ms", glint_s * 1e3},
                      {"shading_speedup", reference_s / glint_s},
                      {"speedup_including_classification", reference_s / (glint_s + culling.seconds)},
                      {"max_pixel_difference", difference}};
  // One spot for the whole mesh: every material is shaded with --shininess.
  add_scene_json(j, loaded, ShininessChoice{args.shininess});
  for (int k = 0; k < 5; ++k) {
    std::size_t n = 0;
    for (Placement c : culling.classes) n += c == Placement(k);
    j["classes"][std::string(to_string(Placement(k)))] = n;
  }
  std::ofstream((dir / "render.json").string()) << j.dump(2) << "\n";
  progress.step("");
  if (args.json) {
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("glint render: %s, %zu triangles, %dx%d, shininess %g (spot radius %.2f°), ISA %s\n",
                args.mesh.empty() ? "embedded default scene" : args.mesh.c_str(), tris.size(), width, height,
                args.shininess, spot_radius(spot) * 180.0 / M_PI, std::string(to_string(active_isa())).c_str());
    std::printf("  scene: %s\n", scene_summary(loaded).c_str());
    std::printf("  specular skipped on %.2f%% of triangles, %.2f%% of covered pixels\n",
                100.0 * double(skipped) / double(tris.size()), covered ? 100.0 * double(skipped_pixels) / double(covered) : 0.0);
    std::printf("  classification %.2f ms; shading: reference %.2f ms, glint %.2f ms: %.2fx (%.2fx with classification)\n",
                culling.seconds * 1e3, reference_s * 1e3, glint_s * 1e3, reference_s / glint_s,
                reference_s / (glint_s + culling.seconds));
    std::printf("  rasterization (shared) %.2f ms; largest pixel difference %d/255\n", raster_s * 1e3, difference);
    std::printf("  wrote %s/{reference,glint,classes}.png and render.json\n", args.out_dir.c_str());
  }
  if (difference > 1) {
    std::fprintf(stderr, "glint: pixel difference %d exceeds the 1/255 bound: a bug\n", difference);
    return 1;
  }
  return 0;
}

}  // namespace glint::tools
