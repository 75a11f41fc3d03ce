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

double share_skipped(std::uint64_t reference, std::uint64_t glint) {
  return reference > 0 ? 1.0 - double(glint) / double(reference) : 0.0;
}

double degrees(const LightCutoff& c) { return c.always_evaluated ? 90.0 : spot_radius(c.spot) * 180.0 / M_PI; }

}  // namespace

nlohmann::json report_json(const RenderSummary& s) {
  // The lights' cutoffs and spots depend on the exponent: the lights list
  // gives the first group's, `shininess_groups` every group's (docs/render.md §5).
  nlohmann::json lights = nlohmann::json::array();
  double bound = 0;
  for (std::size_t j = 0; j < s.budgets.size(); ++j) {
    const PointLight& l = s.lighting.lights[j];
    const LightBudget& b = s.budgets[j];
    const LightCutoff& c = s.groups.at(0).cutoffs.at(j);
    bound += b.share;
    lights.push_back({{"position", vec(l.position)},
                      {"colour", vec(l.colour)},
                      {"intensity", l.intensity},
                      {"nearest_distance", b.nearest_distance},
                      {"weight", b.weight},
                      {"share", b.share},
                      {"rounding_turn_radians", b.rounding_turn},
                      {"cutoff", c.always_evaluated ? 0.0 : double(c.spot.cutoff)},
                      {"spot_radius_degrees", degrees(c)},
                      {"always_evaluated", c.always_evaluated}});
  }
  nlohmann::json groups = nlohmann::json::array();
  for (const GroupSummary& g : s.groups) {
    nlohmann::json cutoffs = nlohmann::json::array(), radii = nlohmann::json::array(), always = nlohmann::json::array();
    for (const LightCutoff& c : g.cutoffs) {
      cutoffs.push_back(c.always_evaluated ? 0.0 : double(c.spot.cutoff));
      radii.push_back(degrees(c));
      always.push_back(c.always_evaluated);
    }
    groups.push_back({{"shininess", g.shininess},
                      {"triangles", g.triangles},
                      {"clusters", g.clusters},
                      {"materials", g.materials},
                      {"cutoffs", cutoffs},
                      {"spot_radius_degrees", radii},
                      {"always_evaluated", always},
                      {"mesh_build_ms", g.mesh_build_seconds * 1e3},
                      {"specular_evaluations",
                       {{"reference", g.reference_evaluations},
                        {"glint", g.glint_evaluations},
                        {"skipped_share", share_skipped(g.reference_evaluations, g.glint_evaluations)}}}});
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
          {"shininess", s.groups.size() == 1 ? nlohmann::json(s.groups[0].shininess) : nlohmann::json("per material")},
          {"shininess_groups", groups},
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
            {"skipped_share", share_skipped(s.reference_evaluations, s.glint_evaluations)},
            {"reference_per_covered_pixel", s.covered_pixels ? ref / double(s.covered_pixels) : 0.0},
            {"glint_per_covered_pixel", s.covered_pixels ? gl / double(s.covered_pixels) : 0.0}}},
          {"triangle_light_bits_skipped_share", s.skipped_bits_share},
          {"classes_of_light_1", classes},
          {"max_pixel_difference", s.max_pixel_difference}};
}

void print_report(const RenderSummary& s, const nlohmann::json& j, const std::string& out_dir) {
  char shininess[48];
  if (s.groups.size() == 1)
    std::snprintf(shininess, sizeof shininess, "shininess %g", double(s.groups[0].shininess));
  else
    std::snprintf(shininess, sizeof shininess, "%zu exponents", s.groups.size());
  std::printf("glint render: %s, %zu triangles, %dx%d, %zu light%s, %s, %d thread%s, ISA %s, Embree packets of %d\n",
              s.mesh.c_str(), s.triangles, s.width, s.height, s.lighting.lights.size(),
              s.lighting.lights.size() == 1 ? "" : "s", shininess, s.threads, s.threads == 1 ? "" : "s",
              std::string(to_string(active_isa())).c_str(), s.packet_width);
  if (!s.scene.empty()) std::printf("  scene: %s\n", s.scene.c_str());
  // One line per exponent: its cutoffs and spot radii over the lights.
  for (const auto& g : j["shininess_groups"]) {
    double lo = INFINITY, hi = 0, rlo = INFINITY, rhi = 0;
    std::size_t always = 0, n = g["cutoffs"].size();
    for (std::size_t k = 0; k < n; ++k) {
      if (g["always_evaluated"][k].get<bool>()) {
        ++always;
        continue;
      }
      lo = std::min(lo, g["cutoffs"][k].get<double>()), hi = std::max(hi, g["cutoffs"][k].get<double>());
      const double r = g["spot_radius_degrees"][k].get<double>();
      rlo = std::min(rlo, r), rhi = std::max(rhi, r);
    }
    std::string who;
    if (s.groups.size() > 1) {
      char line[128];
      std::snprintf(line, sizeof line, "shininess %g (%zu material%s, %zu triangles, %.1f%% skipped): ",
                    g["shininess"].get<double>(), g["materials"].size(), g["materials"].size() == 1 ? "" : "s",
                    g["triangles"].get<std::size_t>(), 100 * g["specular_evaluations"]["skipped_share"].get<double>());
      who = line;
    }
    if (always < n)
      std::printf("  %scutoffs %.3g to %.3g (spot radii %.1f to %.1f deg)%s\n", who.c_str(), lo, hi, rlo, rhi,
                  always ? " (some lights always evaluated: touching the mesh)" : "");
    else
      std::printf("  %severy light always evaluated (touching the mesh)\n", who.c_str());
  }
  std::printf("  skipped terms <= %.2f/255 per channel in sum\n", j["error_bound"]["sum_of_light_shares"].get<double>() * 255.0);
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
