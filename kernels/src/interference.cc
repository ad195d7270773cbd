#include "archimedes/kernels/interference.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace archimedes::kernels {

namespace {

// Samples `surface` where it lies within `box` and records those deep inside `solid`; returns
// how many lie outside it by more than twice the tolerance (flush faces of a part inside
// another, tessellated apart, stray by about the tolerance).
std::size_t SampleInto(const TriangleScene& surface, const TriangleScene& solid, const Bounds& box,
                       double spacing, const InterferenceRequest& request,
                       InterferenceResult& out) {
  std::size_t outside = 0;
  const auto vertices = surface.vertices();
  for (const Triangle& t : surface.triangles()) {
    const Vec3 &a = vertices[t[0]], &b = vertices[t[1]], &c = vertices[t[2]];
    Bounds tb;
    tb.Extend(a);
    tb.Extend(b);
    tb.Extend(c);
    if (!tb.Overlaps(box)) continue;
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::clamp(static_cast<int>(std::ceil(longest / spacing)), 1,
                             request.max_subdivisions);
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const int count = (n + 1) * (n + 2) / 2;
    const double area_per_sample = area / count;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n - i; ++j) {
        // Pull samples slightly into the triangle so edges shared by two triangles are not
        // counted twice and points never sit exactly on the other part's edges.
        const double u = (i + 1.0 / 3.0) / (n + 1.0), v = (j + 1.0 / 3.0) / (n + 1.0);
        const Vec3 p = a + u * (b - a) + v * (c - a);
        if (!box.Contains(p)) continue;
        ++out.samples;
        const ClosestPoint nearest = solid.Closest(p);
        if (!nearest.found || nearest.distance <= request.tolerance) continue;
        if (!solid.Contains(p)) {
          outside += nearest.distance > 2 * request.tolerance;
          continue;
        }
        ++out.samples_inside;
        out.area_inside += area_per_sample;
        if (nearest.distance > out.max_depth) {
          out.max_depth = nearest.distance;
          out.deepest_point = p;
        }
      }
    }
  }
  return outside;
}

}  // namespace

InterferenceResult MeasureInterference(const TriangleScene& a, const TriangleScene& b,
                                       const InterferenceRequest& request) {
  InterferenceResult out;
  const Bounds bounds_a = Bounds::Of(a.vertices()), bounds_b = Bounds::Of(b.vertices());
  const Bounds box = bounds_a.Intersection(bounds_b).Inflated(request.tolerance);
  if (box.empty()) return out;
  const double spacing =
      std::max(box.diagonal() / std::max(1, request.samples_per_box_edge), 1e-12);
  const std::size_t a_outside = SampleInto(a, b, box, spacing, request, out);
  const std::size_t a_inside = out.samples_inside;
  const std::size_t b_outside = SampleInto(b, a, box, spacing, request, out);
  const std::size_t b_inside = out.samples_inside - a_inside;
  out.interferes = out.samples_inside > 0;
  // Only a part whose whole surface lay in the sampled box can be wholly inside.
  const auto within = [&](const Bounds& inner, const Bounds& outer) {
    const Bounds reach = outer.Inflated(request.tolerance);
    return reach.Contains(inner.min) && reach.Contains(inner.max);
  };
  out.a_inside_b = a_inside > 0 && a_outside == 0 && within(bounds_a, bounds_b);
  out.b_inside_a = b_inside > 0 && b_outside == 0 && within(bounds_b, bounds_a);
  return out;
}

}  // namespace archimedes::kernels
