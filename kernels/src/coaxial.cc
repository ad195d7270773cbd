#include "archimedes/kernels/coaxial.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace archimedes::kernels {
namespace {

struct SidePlane {
  Vec3 normal;            // unit, square to the axis
  double area = 0.0;
  double distance = 0.0;  // area-weighted, from the axis
};

// Where the line origin + t axis crosses the triangle, if it does (Moller-Trumbore on a line).
bool LineCrossing(const Vec3& origin, const Vec3& axis, const Vec3& p0, const Vec3& p1,
                  const Vec3& p2, double& t) {
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const Vec3 p = axis.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-14 * e1.squaredNorm() * e2.norm()) return false;
  const Vec3 s = origin - p0;
  const double u = s.dot(p) / det;
  if (u < 0 || u > 1) return false;
  const Vec3 q = s.cross(e1);
  const double v = axis.dot(q) / det;
  if (v < 0 || u + v > 1) return false;
  t = e2.dot(q) / det;
  return true;
}

}  // namespace

CoaxialProfile ProfileAboutAxis(std::span<const Vec3> vertices, std::span<const Triangle> triangles,
                                const CoaxialRequest& request) {
  CoaxialProfile out;
  const Vec3& o = request.origin;
  const Vec3& u = request.axis;
  const double r = request.radius, tol = request.tolerance;
  std::vector<double> axial(vertices.size()), radial(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Vec3 offset = vertices[i] - o;
    axial[i] = offset.dot(u);
    radial[i] = (offset - axial[i] * u).norm();
    out.axial_min = std::min(out.axial_min, axial[i]);
    out.axial_max = std::max(out.axial_max, axial[i]);
    out.radial_max = std::max(out.radial_max, radial[i]);
    if (radial[i] > r + tol) {
      out.wide_min = std::min(out.wide_min, axial[i]);
      out.wide_max = std::max(out.wide_max, axial[i]);
    }
  }
  const double sin_lateral = std::sin(request.lateral_angle);
  const double cos_plane = std::cos(request.plane_angle);
  constexpr std::size_t kMaxPlanes = 64;  // more: not a prism, stop telling planes apart
  std::vector<SidePlane> planes;
  for (const Triangle& tri : triangles) {
    const Vec3 &p0 = vertices[tri[0]], &p1 = vertices[tri[1]], &p2 = vertices[tri[2]];
    const Vec3 cross = (p1 - p0).cross(p2 - p0);
    const double area = 0.5 * cross.norm();
    if (!(area > 0)) continue;
    const Vec3 normal = cross.normalized();
    const Vec3 centroid = (p0 + p1 + p2) / 3.0;
    const Vec3 offset = centroid - o;
    const Vec3 outward = offset - offset.dot(u) * u;
    double t = 0;
    if (LineCrossing(o, u, p0, p1, p2, t)) out.axis_crossings.push_back(t);
    const bool on_cylinder = std::all_of(tri.begin(), tri.end(), [&](std::uint32_t v) {
      return std::abs(radial[v] - r) <= tol;
    });
    if (on_cylinder) {
      (normal.dot(outward) >= 0 ? out.outward_area : out.inward_area) += area;
      for (std::uint32_t v : tri) {
        out.cylinder_min = std::min(out.cylinder_min, axial[v]);
        out.cylinder_max = std::max(out.cylinder_max, axial[v]);
      }
      continue;
    }
    const bool beyond = std::all_of(tri.begin(), tri.end(), [&](std::uint32_t v) {
      return radial[v] > r + tol;
    });
    if (!beyond || std::abs(normal.dot(u)) > sin_lateral) continue;
    const Vec3 across = (normal - normal.dot(u) * u).normalized();
    if (across.dot(outward) <= 0) continue;  // facing the axis: inside, not an outside flat
    out.side_area += area;
    auto plane = std::find_if(planes.begin(), planes.end(), [&](const SidePlane& p) {
      return p.normal.dot(across) >= cos_plane;
    });
    if (plane == planes.end()) {
      if (planes.size() >= kMaxPlanes) continue;
      planes.push_back(SidePlane{across, 0.0, 0.0});
      plane = planes.end() - 1;
    }
    plane->area += area;
    plane->distance += area * across.dot(offset);
  }
  std::sort(out.axis_crossings.begin(), out.axis_crossings.end());
  // A line through a shared edge or vertex crosses each facet there: one crossing.
  const double merge = 1e-9 * std::max(1.0, out.axial_max - out.axial_min);
  out.axis_crossings.erase(std::unique(out.axis_crossings.begin(), out.axis_crossings.end(),
                                       [&](double a, double b) { return b - a <= merge; }),
                           out.axis_crossings.end());
  if (planes.size() < kMaxPlanes) {
    double held = 0.0;
    for (const SidePlane& p : planes) {
      if (p.area < request.plane_share * out.side_area) continue;
      ++out.side_planes;
      held += p.area;
      out.side_plane_distance = std::min(out.side_plane_distance, p.distance / p.area);
    }
    if (out.side_area > 0) out.side_plane_share = held / out.side_area;
  }
  return out;
}

}  // namespace archimedes::kernels
