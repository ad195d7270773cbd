#include "archimedes/kernels/ray_sweep.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace archimedes::kernels {

namespace {

bool InWindow(const SweepRequest::Window& w, const Vec3& p) {
  const double u = p.dot(w.u), v = p.dot(w.v);
  return u >= w.u0 && u <= w.u1 && v >= w.v0 && v <= w.v1;
}

// Casts rays from inset samples of `surface` along `direction` against `obstacle`.
bool AnySampleHits(const TriangleScene& surface, const TriangleScene& obstacle,
                   const Vec3& direction, const SweepRequest& request) {
  const auto vertices = surface.vertices();
  for (const Triangle& t : surface.triangles()) {
    Vec3 a = vertices[t[0]], b = vertices[t[1]], c = vertices[t[2]];
    const Vec3 cross = (b - a).cross(c - a);
    const double doubled_area = cross.norm();
    if (!(doubled_area > 0)) continue;
    const Vec3 inward = -cross / doubled_area;
    if (request.window) {
      // Skip triangles whose projection misses the window entirely.
      const auto& w = *request.window;
      const double us[3] = {a.dot(w.u), b.dot(w.u), c.dot(w.u)};
      const double vs[3] = {a.dot(w.v), b.dot(w.v), c.dot(w.v)};
      if (*std::max_element(us, us + 3) < w.u0 || *std::min_element(us, us + 3) > w.u1 ||
          *std::max_element(vs, vs + 3) < w.v0 || *std::min_element(vs, vs + 3) > w.v1) {
        continue;
      }
    }
    // Shrink the triangle about its incentre so samples keep `inset` from its edges too (the
    // inward offset alone leaves points next to the silhouette of faces seen head-on).
    const double la = (b - c).norm(), lb = (c - a).norm(), lc = (a - b).norm();
    const double perimeter = la + lb + lc;
    const Vec3 incentre = (la * a + lb * b + lc * c) / perimeter;
    const double inradius = doubled_area / perimeter;
    const double keep = inradius > request.inset ? 1.0 - request.inset / inradius : 0.0;
    a = incentre + keep * (a - incentre);
    b = incentre + keep * (b - incentre);
    c = incentre + keep * (c - incentre);
    const double longest = std::max({la, lb, lc}) * keep;
    const int n = keep > 0 ? std::clamp(static_cast<int>(std::ceil(longest / request.spacing)), 1,
                                        request.max_subdivisions)
                           : 0;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n - i; ++j) {
        const double s = n > 0 ? static_cast<double>(i) / n : 0.0;
        const double r = n > 0 ? static_cast<double>(j) / n : 0.0;
        const Vec3 p = a + s * (b - a) + r * (c - a) + request.inset * inward;
        if (request.window && !InWindow(*request.window, p)) continue;
        // Where the part is thinner than the inset, the offset point would lie outside it.
        // (A ray from the surface point inward meets the part's surface again within the inset.)
        if (request.inset > 0 && surface.FirstHit(p - request.inset * inward, inward,
                                                  0.01 * request.inset, request.inset).hit) {
          continue;
        }
        if (obstacle.FirstHit(p, direction).hit) return true;
      }
    }
  }
  return false;
}

}  // namespace

bool SweepBlocked(const TriangleScene& a, const TriangleScene& b, const SweepRequest& request) {
  return AnySampleHits(a, b, request.direction, request) ||
         AnySampleHits(b, a, -request.direction, request);
}

bool RayBlocked(const TriangleScene& scene, const Vec3& point, const Vec3& direction,
                double length) {
  return scene.FirstHit(point, direction, 0.0, length).hit;
}

}  // namespace archimedes::kernels
