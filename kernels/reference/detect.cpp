// detect_one(): the decision ladder shared by all methods (docs/method.md §5.1):
// hostile input -> 1; a degenerate spherical triangle -> the cone rule; then
// the method itself.
#include "reference.hpp"

namespace glint::reference {
namespace {

bool projected_test(const Projection& p, const BoundingLines& lines,
                    const vec3& h) {
  return same_hemisphere(p, h) && inside_lines(lines, project(h, p.axis));
}

bool decide(Method method, const SphericalTriangle& t, const vec3& h) {
  if (method == Method::cone || t.degenerate) return cone_accepts(t, h);
  switch (method) {
    case Method::paper_xoy: {
      const Projection p = xoy_projection(t);
      return projected_test(p, paper_lines(t, p), h);
    }
    case Method::paper: {
      const Projection p = dominant_projection(t);
      return projected_test(p, paper_lines(t, p), h);
    }
    case Method::safe: {
      const Projection p = dominant_projection(t);
      if (!safe_decidable(t, p)) return exact_accepts(t, h);
      return projected_test(p, safe_lines(t, p), h);
    }
    case Method::exact: return exact_accepts(t, h);
    case Method::cone: break;
  }
  return true;
}

}  // namespace

std::uint8_t detect_one(Method method, const vec3& na, const vec3& nb, const vec3& nc,
                        const Unit& h) {
  const SphericalTriangle t = analyse(na, nb, nc);
  if (!t.valid || !h.ok) return 1;
  return decide(method, t, h.n) ? 1 : 0;
}

std::uint8_t detect_one(Method method, const vec3& na, const vec3& nb, const vec3& nc,
                        const vec3& h) {
  return detect_one(method, na, nb, nc, normalize(h));
}

void detect(Method method, const TriangleNormalsView& v, const Unit& h, std::uint8_t* out) {
  for (std::size_t i = 0; i < v.count; ++i)
    out[i] = detect_one(method, {v.ax[i], v.ay[i], v.az[i]}, {v.bx[i], v.by[i], v.bz[i]},
                        {v.cx[i], v.cy[i], v.cz[i]}, h);
}

void detect(Method method, const TriangleNormalsView& v, const VectorsView& h, std::uint8_t* out) {
  for (std::size_t i = 0; i < v.count; ++i)
    out[i] = detect_one(method, {v.ax[i], v.ay[i], v.az[i]}, {v.bx[i], v.by[i], v.bz[i]},
                        {v.cx[i], v.cy[i], v.cz[i]}, {h.x[i], h.y[i], h.z[i]});
}

}  // namespace glint::reference
