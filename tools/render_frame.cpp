#include "render_frame.hpp"

#include <chrono>
#include <stdexcept>
#include <utility>

namespace glint::tools {
namespace {

MeshDistance cluster_distance(const Mesh& mesh, const glint::Mesh& classifier) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> groups;
  for (const auto& c : classifier.clusters()) groups.emplace_back(c.first, c.count);
  return MeshDistance(mesh, classifier.cluster_order(), groups);
}

glint::Mesh build_timed(const Mesh& mesh, double& seconds) {
  const auto start = std::chrono::steady_clock::now();
  glint::Mesh m = glint::Mesh::build(mesh.positions, mesh.normals, mesh.indices);
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return m;
}

}  // namespace

RenderFrame::RenderFrame(const Mesh& mesh, const Lighting& lighting, const Camera& camera, int width, int height)
    : mesh_(mesh),
      lighting_(lighting),
      camera_(camera),
      width_(width),
      height_(height),
      classifier_(build_timed(mesh, mesh_build_seconds_)),
      distance_(cluster_distance(mesh, classifier_)),
      rays_(mesh),
      shader_(mesh, lighting, camera.eye),
      masks_(classifier_.size()) {
  if (lighting.lights.empty()) throw std::invalid_argument("no lights");
  for (const PointLight& l : lighting.lights) lights_.push_back(glint::Light::point(l.position));
}

void RenderFrame::visibility() { rays_.trace(camera_, width_, height_, vb_); }

void RenderFrame::classification() {
  // Cutoffs from where the lights and the eye are (docs/render.md §3), then
  // every light's bit of every triangle.
  cutoffs_ = choose_cutoffs(lighting_, distance_, camera_.eye);
  spots_.clear();
  always_ = 0;
  for (std::size_t j = 0; j < cutoffs_.size(); ++j) {
    spots_.push_back(cutoffs_[j].spot);
    always_ |= std::uint64_t(cutoffs_[j].always_evaluated) << j;
  }
  classifier_.specular_masks(lights_, eye(), spots_, masks_, glint::Threads::all);
}

void RenderFrame::reference_shading(Image& out, std::uint8_t* evaluated) const {
  shader_.shade(vb_, nullptr, 0, out, evaluated);
}

void RenderFrame::glint_shading(Image& out, std::uint8_t* evaluated) const {
  shader_.shade(vb_, masks_.data(), always_, out, evaluated);
}

}  // namespace glint::tools
