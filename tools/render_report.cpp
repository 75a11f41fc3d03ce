#include "render_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "glint/glint.hpp"

namespace glint::tools {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// The stages of one frame (or of the medians), in milliseconds. Medians are
// taken per quantity over frames 1.. (the steady state), so a frame total's
// median is the median of the frames' totals, not the sum of the medians.
nlohmann::json stages_ms(const std::vector<StageTimes>& frames, std::size_t from) {
  const auto pick = [&](auto f) {
    std::vector<double> v;
    for (std::size_t k = from; k < frames.size(); ++k) v.push_back(f(frames[k]) * 1e3);
    return median(v);
  };
  return {{"visibility", pick([](const StageTimes& s) { return s.visibility; })},
          {"classification", pick([](const StageTimes& s) { return s.classification; })},
          {"reference_shading", pick([](const StageTimes& s) { return s.reference_shading; })},
          {"glint_shading", pick([](const StageTimes& s) { return s.glint_shading; })},
          {"no_specular_shading", pick([](const StageTimes& s) { return s.no_specular_shading; })},
          {"classification_and_glint_shading", pick([](const StageTimes& s) { return s.classification + s.glint_shading; })},
          {"reference_frame", pick([](const StageTimes& s) { return s.reference_frame(); })},
          {"glint_frame", pick([](const StageTimes& s) { return s.glint_frame(); })},
          {"no_specular_frame", pick([](const StageTimes& s) { return s.visibility + s.no_specular_shading; })}};
}

nlohmann::json vec(const glm::vec3& v) { return {v.x, v.y, v.z}; }

}  // namespace

nlohmann::json report_json(const RenderSummary& s) {
  nlohmann::json lights = nlohmann::json::array();
  double bound = 0;
  for (std::size_t j = 0; j < s.cutoffs.size(); ++j) {
    const PointLight& l = s.lighting.lights[j];
    const LightCutoff& c = s.cutoffs[j];
    bound += c.share;
    lights.push_back({{"position", vec(l.position)},
                      {"colour", vec(l.colour)},
                      {"intensity", l.intensity},
                      {"nearest_distance", c.nearest_distance},
                      {"weight", c.weight},
                      {"share", c.share},
                      {"rounding_turn_radians", c.rounding_turn},
                      {"cutoff", c.always_evaluated ? 0.0 : double(c.spot.cutoff)},
                      {"spot_radius_degrees", c.always_evaluated ? 90.0 : spot_radius(c.spot) * 180.0 / M_PI},
                      {"always_evaluated", c.always_evaluated}});
  }
  const nlohmann::json median_ms = stages_ms(s.frames, s.frames.size() > 1 ? 1 : 0);
  const auto ratio = [&](const char* a, const char* b) { return median_ms[a].get<double>() / median_ms[b].get<double>(); };
  nlohmann::json per_frame;
  for (const char* k : {"visibility", "classification", "reference_shading", "glint_shading", "no_specular_shading"})
    per_frame[k] = nlohmann::json::array();
  for (const StageTimes& f : s.frames) {
    per_frame["visibility"].push_back(f.visibility * 1e3);
    per_frame["classification"].push_back(f.classification * 1e3);
    per_frame["reference_shading"].push_back(f.reference_shading * 1e3);
    per_frame["glint_shading"].push_back(f.glint_shading * 1e3);
    per_frame["no_specular_shading"].push_back(f.no_specular_shading * 1e3);
  }
  nlohmann::json classes;
  for (int k = 0; k < 5; ++k) classes[std::string(to_string(Placement(k)))] = s.classes[std::size_t(k)];
  const double ref = double(s.reference_evaluations), gl = double(s.glint_evaluations);
  return {{"mesh", s.mesh},
          {"triangles", s.triangles},
          {"clusters", s.clusters},
          {"size", {s.width, s.height}},
          {"isa", std::string(to_string(active_isa()))},
          {"threads", s.threads},
          {"embree_packet_width", s.packet_width},
          {"shininess", s.lighting.material.shininess},
          {"falloff_distance", s.lighting.falloff},
          {"light_count", s.lighting.lights.size()},
          {"lights", lights},
          {"error_bound",
           {{"skipped_budget_per_channel", kSkippedBudget},
            {"sum_of_light_shares", bound},
            {"max_pixel_difference", s.max_pixel_difference},
            {"holds", s.max_pixel_difference <= 1}}},
          {"frames", s.frames.size()},
          {"setup_ms",
           {{"locality_order", s.locality_order_seconds * 1e3},
            {"mesh_build", s.mesh_build_seconds * 1e3},
            {"ray_scene_build", s.ray_scene_build_seconds * 1e3}}},
          {"first_frame_ms", stages_ms({s.frames.begin(), s.frames.begin() + std::min<std::ptrdiff_t>(1, std::ssize(s.frames))}, 0)},
          {"median_ms", median_ms},
          {"frames_ms", per_frame},
          {"speedup",
           {{"shading", ratio("reference_shading", "glint_shading")},
            {"classification_and_shading", ratio("reference_shading", "classification_and_glint_shading")},
            {"frame", ratio("reference_frame", "glint_frame")},
            // What skipping every specular term for free would give: the limits.
            {"shading_limit", ratio("reference_shading", "no_specular_shading")},
            {"frame_limit", ratio("reference_frame", "no_specular_frame")}}},
          {"covered_pixels", s.covered_pixels},
          {"specular_evaluations",
           {{"reference", s.reference_evaluations},
            {"glint", s.glint_evaluations},
            {"skipped_share", ref > 0 ? 1.0 - gl / ref : 0.0},
            {"reference_per_covered_pixel", s.covered_pixels ? ref / double(s.covered_pixels) : 0.0},
            {"glint_per_covered_pixel", s.covered_pixels ? gl / double(s.covered_pixels) : 0.0}}},
          {"triangle_light_bits_skipped_share", s.skipped_bits_share},
          {"classes_of_light_1", classes},
          {"max_pixel_difference", s.max_pixel_difference}};
}

void print_report(const RenderSummary& s, const nlohmann::json& j, const std::string& out_dir) {
  std::printf("glint render: %s, %zu triangles, %dx%d, %zu light%s, shininess %g, %d thread%s, ISA %s, Embree packets of %d\n",
              s.mesh.c_str(), s.triangles, s.width, s.height, s.lighting.lights.size(),
              s.lighting.lights.size() == 1 ? "" : "s", double(s.lighting.material.shininess), s.threads,
              s.threads == 1 ? "" : "s", std::string(to_string(active_isa())).c_str(), s.packet_width);
  if (!s.scene.empty()) std::printf("  scene: %s\n", s.scene.c_str());
  double lo = INFINITY, hi = 0, rlo = INFINITY, rhi = 0;
  int always = 0;
  for (const auto& l : j["lights"]) {
    if (l["always_evaluated"].get<bool>()) {
      ++always;
      continue;
    }
    lo = std::min(lo, l["cutoff"].get<double>()), hi = std::max(hi, l["cutoff"].get<double>());
    rlo = std::min(rlo, l["spot_radius_degrees"].get<double>()), rhi = std::max(rhi, l["spot_radius_degrees"].get<double>());
  }
  if (always < int(s.cutoffs.size()))
    std::printf("  cutoffs %.3g to %.3g (spot radii %.1f to %.1f deg), skipped terms <= %.2f/255 per channel in sum%s\n", lo, hi,
                rlo, rhi, j["error_bound"]["sum_of_light_shares"].get<double>() * 255.0,
                always ? " (some lights always evaluated: touching the mesh)" : "");
  const auto& m = j["median_ms"];
  const auto& f = j["first_frame_ms"];
  char label[64];
  std::snprintf(label, sizeof label, "ms, median of %zu frames (first apart)", s.frames.size() > 1 ? s.frames.size() - 1 : 1);
  std::printf("  %-38s  visibility  classification   shading     frame\n", label);
  std::printf("    %-36s %11.2f %15s %9.2f %9.2f\n", "reference", m["visibility"].get<double>(), "-",
              m["reference_shading"].get<double>(), m["reference_frame"].get<double>());
  std::printf("    %-36s %11.2f %15.2f %9.2f %9.2f\n", "glint", m["visibility"].get<double>(),
              m["classification"].get<double>(), m["glint_shading"].get<double>(), m["glint_frame"].get<double>());
  std::printf("    first frame: reference %.2f, glint %.2f (classification %.2f)\n", f["reference_frame"].get<double>(),
              f["glint_frame"].get<double>(), f["classification"].get<double>());
  const auto& x = j["speedup"];
  std::printf("  speed-up: shading %.2fx, classification + shading %.2fx, whole frame %.2fx\n", x["shading"].get<double>(),
              x["classification_and_shading"].get<double>(), x["frame"].get<double>());
  std::printf("  limits (no specular term at all, %.2f ms of shading): shading %.2fx, whole frame %.2fx\n",
              m["no_specular_shading"].get<double>(), x["shading_limit"].get<double>(), x["frame_limit"].get<double>());
  const auto& e = j["specular_evaluations"];
  std::printf("  specular terms skipped: %.2f%% of (pixel, light) pairs (per covered pixel: glint %.2f, reference %.2f)\n",
              100.0 * e["skipped_share"].get<double>(), e["glint_per_covered_pixel"].get<double>(),
              e["reference_per_covered_pixel"].get<double>());
  std::printf("  set-up (once per mesh): locality order %.1f ms, glint::Mesh %.1f ms, Embree scene %.1f ms\n",
              s.locality_order_seconds * 1e3, s.mesh_build_seconds * 1e3, s.ray_scene_build_seconds * 1e3);
  std::printf("  largest pixel difference %d/255\n", s.max_pixel_difference);
  std::printf("  wrote reference.png, glint.png, classes.png, lights.png and render.json in %s\n", out_dir.c_str());
}

}  // namespace glint::tools
