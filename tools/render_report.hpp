// What `glint render` measured, as render.json and as the lines on stdout:
// per-stage times of every frame, their medians (the first frame apart), the
// speed-ups, the work glint saved and the error bound (docs/render.md §5).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lighting.hpp"

namespace glint::tools {

// Seconds per stage of one frame.
struct StageTimes {
  double visibility = 0, classification = 0, reference_shading = 0, glint_shading = 0;
  double no_specular_shading = 0;  // not a stage: the limit of what skipping specular terms can save
  double reference_frame() const { return visibility + reference_shading; }
  double glint_frame() const { return visibility + classification + glint_shading; }
};

// The triangles of one Blinn-Phong exponent (RenderFrame's ShininessGroup).
struct GroupSummary {
  float shininess = 0;
  std::size_t triangles = 0, clusters = 0;
  std::vector<LightCutoff> cutoffs;  // per light
  std::vector<std::string> materials;  // the names of the materials with this exponent
  std::uint64_t reference_evaluations = 0, glint_evaluations = 0;  // on its pixels
  double mesh_build_seconds = 0;
};

struct RenderSummary {
  std::string mesh;  // the path, or the embedded scene's name
  std::string scene;  // scene_summary: meshes, instances, materials
  std::size_t triangles = 0, clusters = 0;
  int width = 0, height = 0, threads = 0, packet_width = 0;
  Lighting lighting;
  std::vector<LightBudget> budgets;   // per light
  std::vector<GroupSummary> groups;   // per exponent; the lights' cutoffs in each
  double locality_order_seconds = 0, mesh_build_seconds = 0, ray_scene_build_seconds = 0;
  std::vector<StageTimes> frames;  // frames[0] is the first frame
  std::uint64_t reference_evaluations = 0, glint_evaluations = 0;  // (pixel, light) specular terms
  std::size_t covered_pixels = 0;
  double skipped_bits_share = 0;  // (triangle, light) bits glint left at 0
  std::array<std::size_t, 5> classes{};  // light 1's triangles per glint::Placement
  int max_pixel_difference = 0;
};

nlohmann::json report_json(const RenderSummary&);
// The human-readable lines of `report` (report_json's object), for stdout.
void print_report(const RenderSummary&, const nlohmann::json& report, const std::string& out_dir);

}  // namespace glint::tools
