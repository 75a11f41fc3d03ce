// Figure `placements`: the five classes of glint::place, one panel each.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "construction.hpp"

namespace glint::tools::figures {
namespace {

struct Panel {
  Placement expected;
  glm::vec3 h;
  Spot spot;
};

double angle_between(const glm::dvec3& u, const glm::dvec3& v) {
  return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
}

// The point `angle` along the great circle from unit p through unit q.
glm::dvec3 towards(const glm::dvec3& p, const glm::dvec3& q, double angle) {
  const glm::dvec3 e = glm::normalize(q - glm::dot(p, q) * p);
  return std::cos(angle) * p + std::sin(angle) * e;
}

// The shininess whose spot has angular radius rho at the default cutoff:
// (cos rho)^n = cutoff. An input chosen for the picture; the drawn radius is
// what glint::spot_radius() then says.
float shininess_for(double rho) { return float(std::log(double(Spot{1.0f}.cutoff)) / std::log(std::cos(rho))); }

}  // namespace

draw::Drawing placements_figure() {
  // One 15-20 degree triangle; h walks from its centre out across edge bc.
  const glm::vec3 na = glm::normalize(glm::vec3(0.15f, 0.05f, 1.0f)), nb = glm::normalize(glm::vec3(0.55f, 0.10f, 0.85f)),
                  nc = glm::normalize(glm::vec3(0.25f, 0.50f, 0.85f));
  const glm::dvec3 a(na), b(nb), c(nc);
  const glm::dvec3 centre = glm::normalize(a + b + c);
  const glm::dvec3 edge_normal = glm::normalize(glm::cross(b, c));
  const glm::dvec3 foot = glm::normalize(centre - glm::dot(centre, edge_normal) * edge_normal);  // on bc's circle
  const double to_edge = angle_between(centre, foot);
  const double to_far_corner = std::max({angle_between(centre, a), angle_between(centre, b), angle_between(centre, c)});
  const Spot small{shininess_for(0.5 * to_edge)}, large{shininess_for(1.3 * to_far_corner)};
  const auto at = [&](double fraction_of_edge) { return glm::vec3(towards(centre, foot, fraction_of_edge * to_edge)); };
  const Panel panels[5] = {
      {Placement::outside, at(2.2), small},
      {Placement::outside_crossing, at(1.25), small},
      {Placement::inside, at(0.0), small},
      {Placement::inside_crossing, at(0.75), small},
      {Placement::covering, at(0.0), large},
  };

  const reference::SphericalTriangle t = reference::analyse(na, nb, nc);
  const int axis = reference::dominant_projection(t).axis;
  const std::vector<glm::dvec2> region = projected_region(t, axis);
  TriangleNormals tris;
  tris.push_back(na, nb, nc);

  draw::Drawing d;
  d.width = 800, d.height = 330;
  add_text(d, 20, 28, "Five placements of the light spot, as glint::place classes them", 16,
           draw::Anchor::start, true);
  add_text(d, 20, 50, "spot: (N.H)^n >= 1/255, a cap of radius acos((1/255)^(1/n))", 13);
  for (int i = 0; i < 5; ++i) {
    const Panel& p = panels[i];
    Placement got{};
    place(tris.view(), p.h, p.spot, std::span(&got, 1));
    if (got != p.expected)
      throw std::logic_error("placements figure: the " + std::string(to_string(p.expected)) +
                             " panel's configuration gives " + std::string(to_string(got)));
    const double rho = spot_radius(p.spot);
    const std::vector<glm::dvec2> cap = projected_cap(p.h, rho, axis);
    std::vector<glm::dvec2> all = region;
    all.insert(all.end(), cap.begin(), cap.end());
    const double left = 12 + i * 157.0;
    const Frame f = frame_around(all, 0.12, left, 64, 150, 170);
    add_panel_border(d, f);
    d.add(draw::Path{map_all(f, region), true, draw::filled_and_stroked(palette::light, 1.0, palette::ink, 1.8)});
    d.add(draw::Path{map_all(f, cap), true, draw::filled_and_stroked(palette::spot, 0.45, palette::spot_edge, 1.4)});
    const glm::vec2 hp = reference::project(reference::normalize(p.h).n, axis);
    d.add(draw::Circle{f.map({hp.x, hp.y}), 3.5, draw::filled(palette::h)});
    const std::string name(to_string(got));
    const auto split = name.find('_');
    add_text(d, left + 75, 258, name.substr(0, split), 13, draw::Anchor::middle, true);
    if (split != std::string::npos) add_text(d, left + 75, 276, name.substr(split + 1), 13, draw::Anchor::middle, true);
    add_text(d, left + 75, 298, "n = " + fixed(p.spot.shininess, 0), 12, draw::Anchor::middle);
    add_text(d, left + 75, 316, "rho " + fixed(rho * 180.0 / std::numbers::pi, 1) + " deg", 12,
             draw::Anchor::middle);
  }
  return d;
}

}  // namespace glint::tools::figures
