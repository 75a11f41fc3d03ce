// glint render: the whole frame of a many-light renderer, with and without
// glint (docs/render.md): Embree visibility, glint::Mesh classification,
// per-pixel Blinn-Phong over N lights, each stage timed over several frames.
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <unistd.h>

#include <array>
#include <bit>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "commands.hpp"
#include "glint/glint.hpp"
#include "import_report.hpp"
#include "mesh_io.hpp"
#include "render_frame.hpp"
#include "render_images.hpp"
#include "render_report.hpp"
#include "scene_defaults.hpp"

namespace glint::tools {
namespace {

void parse_size(const std::string& text, int& w, int& h) {
  // Digits, 'x' or 'X', digits, nothing else; each side parsed as a long
  // long and range-checked (sscanf's %d is undefined past int's range, and
  // glibc wrapped 4294967297 to 1).
  const std::size_t cut = text.find_first_of("xX");
  const auto side = [&](const std::string& part, long long& value) {
    if (part.empty() || part.size() > 18 || part.find_first_not_of("0123456789") != std::string::npos) return false;
    value = std::stoll(part);
    return true;
  };
  long long a = 0, b = 0;
  if (cut == std::string::npos || !side(text.substr(0, cut), a) || !side(text.substr(cut + 1), b))
    throw UsageError("--size: malformed size '" + text + "' (want WxH)");
  if (a < 1 || b < 1 || a > 16384 || b > 16384)
    throw UsageError("--size: " + text + " is out of range (1 to 16384 per side)");
  w = int(a), h = int(b);
}

// A whole number in [lo, hi]; not given: `fallback`.
int parse_count(const RenderArgs::Count& arg, const char* what, int lo, int hi, int fallback) {
  if (!arg.given) return fallback;
  const std::string& text = arg.text;
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used);
  } catch (const std::out_of_range&) {
    throw UsageError(std::string(what) + ": " + text + " is out of range (" + std::to_string(lo) + " to " +
                     std::to_string(hi) + ")");
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || std::isspace(static_cast<unsigned char>(text[0])))
    throw UsageError(std::string(what) + ": '" + text + "' is not a whole number");
  if (v < lo || v > hi)
    throw UsageError(std::string(what) + ": " + text + " is out of range (" + std::to_string(lo) + " to " +
                     std::to_string(hi) + ")");
  return int(v);
}

// Step names on stderr while a terminal is watching.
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
  // Every argument is checked before anything is loaded or written.
  int width = 0, height = 0;
  parse_size(args.size, width, height);
  if (!std::isfinite(args.shininess) || !(args.shininess > 0)) throw UsageError("--shininess must be finite and > 0");
  if (!std::isfinite(float(args.shininess)) || !(float(args.shininess) > 0))
    throw UsageError("--shininess " + std::to_string(args.shininess) + " is out of a float's range");
  const std::optional<glm::vec3> eye_arg =
      args.eye.empty() ? std::nullopt : std::optional(parse_vector(args.eye, "--eye"));
  // Embree 3 takes a ray as valid only with its origin inside +-1.844e18
  // (its FLT_LARGE), and Debian's build asserts on an invalid one: the eye,
  // and so the scene it frames, must stay within that (with room to spare).
  constexpr float kEmbreeRange = 1e18f;
  const auto beyond_embree = [&](const glm::vec3& p) {
    return !(std::fabs(p.x) <= kEmbreeRange && std::fabs(p.y) <= kEmbreeRange && std::fabs(p.z) <= kEmbreeRange);
  };
  if (eye_arg && beyond_embree(*eye_arg)) throw UsageError("--eye: a coordinate is beyond +-1e18 (the ray tracer's range)");
  const std::optional<glm::vec3> light_arg =
      args.light.empty() ? std::nullopt : std::optional(parse_vector(args.light, "--light"));
  const int light_count = parse_count(args.lights, "--lights", 1, int(max_lights), light_arg ? 1 : 8);
  if (light_arg && light_count != 1) throw UsageError("--light places one light: give --lights 1 or no --lights");
  const int threads = parse_count(args.threads, "--threads", 1, 1024, int(tbb::info::default_concurrency()));
  const int frame_count = parse_count(args.frames, "--frames", 2, 1000, 9);

  Progress progress;
  progress.step("loading the mesh");
  const LoadedMesh loaded = args.mesh.empty() ? single_mesh(default_scene(), "default scene") : load_for_tool(args.mesh);
  const Mesh& mesh = loaded.mesh;
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const auto& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  if (!mesh.positions.empty() && (beyond_embree(lo) || beyond_embree(hi)))
    throw UsageError("the mesh has a coordinate beyond +-1e18 (the ray tracer's range, with its camera): scale it down");
  const glm::vec3 centre = (lo + hi) * 0.5f;
  // In double: a 1e-30 mesh's squared lengths underflow in float, and it
  // was then reported as having no extent at all.
  double extent = 0.0;
  for (const auto& p : mesh.positions) extent = std::max(extent, glm::length(glm::dvec3(p) - glm::dvec3(centre)));
  if (!std::isfinite(extent) || !(extent > 0.0)) throw UsageError("the mesh has no extent (all vertices equal or not finite)");
  // The ray tracer intersects in float: the bunny renders the same image at
  // radii from 1e-10 down to 7e-16, loses pixels at 7e-18 (its products of
  // coordinates reach float's subnormals) and is blank at 7e-20.
  if (extent < 1e-15) {
    char shown[32];
    std::snprintf(shown, sizeof shown, "%.3g", extent);
    throw UsageError(std::string("the mesh's radius is ") + shown +
                     ", below 1e-15 (the ray tracer's float precision): scale it up");
  }
  const float radius = float(extent);
  // The default eye: along the tool's view direction, as near as keeps the
  // mesh's box in 90% of the frame.
  const Camera camera = eye_arg ? Camera{*eye_arg, centre} : framing_camera(lo, hi, centre, default_view_direction(), width, height);
  if (glm::length(camera.eye - centre) <= 1e-6f * radius) throw UsageError("--eye is at the mesh's centre");
  if (beyond_embree(camera.eye))
    throw UsageError("the camera that frames this mesh is beyond +-1e18 (the ray tracer's range): give --eye or scale the mesh");
  Lighting lighting = light_arg ? single_light(*light_arg, centre, radius) : default_lighting(light_count, centre, radius);
  lighting.material.shininess = float(args.shininess);
  // --shininess given: one exponent for everything; otherwise each
  // material's (docs/materials.md §4), for its triangles' shading and spots.
  const ShininessChoice choice{args.shininess_given ? std::optional(args.shininess) : std::nullopt};
  std::vector<float> exponent(loaded.triangle_material.size());
  for (std::size_t t = 0; t < exponent.size(); ++t)
    exponent[t] = float(choice.of(loaded.materials[loaded.triangle_material[t]]));

  std::error_code ec;
  std::filesystem::create_directories(args.out_dir, ec);
  if (ec) throw UsageError(args.out_dir + ": cannot create folder: " + ec.message());

  // oneTBB runs visibility, classification and both shading passes alike.
  const tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, std::size_t(threads));

  RenderSummary summary;
  summary.mesh = args.mesh.empty() ? "(embedded default scene)" : args.mesh;
  summary.scene = scene_summary(loaded);
  summary.width = width, summary.height = height, summary.threads = threads;
  progress.step("building glint::Mesh and the Embree scene");
  // Sorted by exponent, then along the curve: one glint::Mesh per exponent.
  LocalityOrder ordered;
  const double order_seconds = timed([&] { ordered = locality_order(mesh, exponent); });
  std::vector<float> ordered_exponent(exponent.size());
  std::vector<std::uint32_t> material_of(exponent.size());  // per rendered triangle
  for (std::size_t t = 0; t < exponent.size(); ++t) {
    ordered_exponent[t] = exponent[ordered.source_triangle[t]];
    material_of[t] = loaded.triangle_material[ordered.source_triangle[t]];
  }
  RenderFrame frame(std::move(ordered.mesh), lighting, camera, width, height, std::move(ordered_exponent));
  summary.locality_order_seconds = order_seconds;
  summary.triangles = frame.mesh().indices.size() / 3;
  summary.clusters = frame.cluster_count();
  summary.mesh_build_seconds = frame.mesh_build_seconds();
  summary.ray_scene_build_seconds = frame.ray_scene().build_seconds();
  summary.packet_width = frame.ray_scene().packet_width();

  // The frames: the same view each time, every buffer reused as a renderer's
  // would be.
  Image reference, culled, floor;
  for (int f = 0; f < frame_count; ++f) {
    progress.step(("frame " + std::to_string(f + 1) + " of " + std::to_string(frame_count)).c_str());
    StageTimes t;
    t.visibility = timed([&] { frame.visibility(); });
    t.classification = timed([&] { frame.classification(); });
    // The shading passes take turns at going first.
    const std::function<void()> passes[3] = {
        [&] { t.reference_shading = timed([&] { frame.reference_shading(reference); }); },
        [&] { t.glint_shading = timed([&] { frame.glint_shading(culled); }); },
        [&] { t.no_specular_shading = timed([&] { frame.no_specular_shading(floor); }); }};
    for (int k = 0; k < 3; ++k) passes[(f + k) % 3]();
    summary.frames.push_back(t);
  }

  // Untimed: what each pass evaluated, the difference, light 1's classes.
  progress.step("counting and drawing");
  const VisibilityBuffer& vb = frame.visibility_buffer();
  const std::size_t pixels = vb.triangle.size();
  std::vector<std::uint8_t> evaluated_reference(pixels), evaluated_glint(pixels);
  Image scratch;
  frame.reference_shading(scratch, evaluated_reference.data());
  frame.glint_shading(scratch, evaluated_glint.data());
  const std::size_t group_count = frame.groups().size();
  summary.groups.resize(group_count);
  std::vector<std::array<std::uint64_t, 2>> material_evaluations(loaded.materials.size());  // reference, glint
  for (std::size_t i = 0; i < pixels; ++i) {
    if (vb.triangle[i] == kNoTriangle) continue;
    ++summary.covered_pixels;
    summary.reference_evaluations += evaluated_reference[i];
    summary.glint_evaluations += evaluated_glint[i];
    GroupSummary& g = summary.groups[frame.group_of(vb.triangle[i])];
    g.reference_evaluations += evaluated_reference[i], g.glint_evaluations += evaluated_glint[i];
    auto& e = material_evaluations[material_of[vb.triangle[i]]];
    e[0] += evaluated_reference[i], e[1] += evaluated_glint[i];
  }
  std::uint64_t bits = 0;
  for (std::uint64_t m : frame.masks()) bits += std::uint64_t(std::popcount(m));
  summary.skipped_bits_share = 1.0 - double(bits) / (double(frame.masks().size()) * double(lighting.lights.size()));
  summary.max_pixel_difference = max_channel_difference(reference, culled);
  summary.budgets = frame.budgets();
  // Light 1's classes, each group's triangles with that group's spot.
  std::vector<Placement> classes(summary.triangles);
  for (std::size_t k = 0; k < group_count; ++k) {
    const ShininessGroup& g = frame.groups()[k];
    GroupSummary& out = summary.groups[k];
    out.shininess = g.shininess, out.triangles = g.count, out.clusters = g.classifier.cluster_count();
    out.cutoffs = g.cutoffs, out.mesh_build_seconds = g.build_seconds;
    for (const Material& m : loaded.materials)
      if (float(choice.of(m)) == g.shininess) out.materials.push_back(m.name);
    g.classifier.place(frame.lights()[0], frame.eye(), g.cutoffs[0].spot,
                       std::span(classes).subspan(g.first, g.count), glint::Threads::all);
  }
  for (Placement c : classes) ++summary.classes[std::size_t(c)];
  summary.lighting = lighting;

  progress.step("writing");
  const std::filesystem::path dir(args.out_dir);
  write_png((dir / "reference.png").string(), reference);
  write_png((dir / "glint.png").string(), culled);
  char caption[96];
  if (group_count == 1)
    std::snprintf(caption, sizeof caption, "light 1 of %zu, cutoff %.2g", lighting.lights.size(),
                  double(frame.groups()[0].cutoffs[0].spot.cutoff));
  else
    std::snprintf(caption, sizeof caption, "light 1 of %zu, %zu exponents", lighting.lights.size(), group_count);
  write_png((dir / "classes.png").string(),
            classes_image(vb, frame.mesh(), lighting.lights[0].position, reinterpret_cast<const std::uint8_t*>(classes.data()), caption));
  const double covered = double(std::max<std::size_t>(summary.covered_pixels, 1));
  write_png((dir / "lights.png").string(),
            lights_image(vb, evaluated_glint.data(), int(lighting.lights.size()), double(summary.glint_evaluations) / covered,
                         double(summary.reference_evaluations) / covered));
  nlohmann::json j = report_json(summary);
  add_scene_json(j, loaded, choice);
  // Per material: its group's spot per light and the share of its (pixel,
  // light) specular terms glint skipped.
  for (std::size_t m = 0; m < loaded.materials.size(); ++m) {
    nlohmann::json& e = j["materials"][m];
    for (std::size_t k = 0; k < group_count; ++k)
      if (summary.groups[k].shininess == float(choice.of(loaded.materials[m]))) {
        e["shininess_group"] = k;
        e["spot_radius_degrees"] = j["shininess_groups"][k]["spot_radius_degrees"];
      }
    const auto& [ref, gl] = material_evaluations[m];
    e["specular_evaluations"] = {
        {"reference", ref}, {"glint", gl}, {"skipped_share", ref ? 1.0 - double(gl) / double(ref) : 0.0}};
  }
  std::ofstream((dir / "render.json").string()) << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  progress.step("");
  if (args.json)
    std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  else
    print_report(summary, j, args.out_dir);
  if (summary.max_pixel_difference > 1) {
    std::fprintf(stderr, "glint: pixel difference %d exceeds the 1/255 bound: a bug\n", summary.max_pixel_difference);
    return 1;
  }
  return 0;
}

}  // namespace glint::tools
