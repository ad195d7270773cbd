// How far one closed surface can translate along a direction before it meets another, from
// their triangles projected on the plane normal to the direction (multi-move disassembly,
// DESIGN.md section 11). Where a triangle of the mover and one of the other overlap in
// projection, their depth difference is affine on the overlap (a convex polygon), so its least
// value there, at a vertex, is the distance at which they meet: exact for polyhedra, vertex to
// face and edge to edge alike.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "archimedes/kernels/geometry_types.h"

namespace archimedes::kernels {

struct ProjectedTriangle {
  Eigen::Vector2d corner[3];
  double depth0 = 0, depth_x = 0, depth_y = 0;  // depth = depth0 + depth_x x + depth_y y
  Eigen::Vector2d lo, hi;
  bool facing_d = false;  // its outward normal points along d
  double Depth(const Eigen::Vector2d& p) const {
    return depth0 + depth_x * p.x() + depth_y * p.y();
  }
};

// A mesh's triangles projected along a direction (edge-on ones dropped: they cover no area),
// binned on a uniform grid, with the depths of its faces normal to the direction.
struct ProjectedSurface {
  std::vector<ProjectedTriangle> triangles;
  Eigen::Vector2d lo{0, 0}, hi{0, 0};
  double depth_lo = 0, depth_hi = 0;
  int cells = 1;
  Eigen::Vector2d cell{1, 1};
  std::vector<std::uint32_t> start, members;  // per grid cell, the triangles meeting it
  std::vector<double> face_depths;            // distinct depths of faces normal to d
  bool empty() const { return triangles.empty(); }
};

// `u`, `v` complete `d` (unit) to an orthonormal frame; `scale` is the model's size (triangles
// of less than 1e-12 scale^2 projected area are edge-on).
ProjectedSurface ProjectSurface(std::span<const Vec3> vertices, std::span<const Triangle> triangles,
                                const Vec3& d, const Vec3& u, const Vec3& v, double scale);

// Where `a`, displaced by `shift` in the plane and `lift` along d, and `b` overlap in projection
// over a region wider than `tol` (narrower: two tessellations of one flush surface): the least
// and the greatest depth of b over a there.
bool OverlapGaps(const ProjectedTriangle& a, const Eigen::Vector2d& shift, double lift,
                 const ProjectedTriangle& b, double tol, double& least, double& most);

// Calls fn(i) once for each triangle i of `s` binned in the grid cells that the box [lo, hi]
// meets; `seen` (sized to s's triangles, zeros at first) and `stamp` carry over between calls.
template <typename Fn>
void ForEachTriangleNear(const ProjectedSurface& s, const Eigen::Vector2d& lo,
                         const Eigen::Vector2d& hi, std::vector<std::uint32_t>& seen,
                         std::uint32_t& stamp, Fn&& fn) {
  ++stamp;
  const auto cell = [&](double x, double origin, double size) {
    const double c = (x - origin) / size;
    return c <= 0 ? 0 : c >= s.cells - 1 ? s.cells - 1 : static_cast<int>(c);
  };
  const int x0 = cell(lo.x(), s.lo.x(), s.cell.x()), x1 = cell(hi.x(), s.lo.x(), s.cell.x());
  const int y0 = cell(lo.y(), s.lo.y(), s.cell.y()), y1 = cell(hi.y(), s.lo.y(), s.cell.y());
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const std::size_t c = static_cast<std::size_t>(y) * s.cells + x;
      for (std::uint32_t m = s.start[c]; m < s.start[c + 1]; ++m) {
        const std::uint32_t i = s.members[m];
        if (seen[i] == stamp) continue;
        seen[i] = stamp;
        fn(i);
      }
    }
  }
}

// Whether two boxes of the plane are apart by more than -margin (touching within `margin`
// counts as apart).
inline bool BoxesApart(const Eigen::Vector2d& lo_a, const Eigen::Vector2d& hi_a,
                       const Eigen::Vector2d& lo_b, const Eigen::Vector2d& hi_b, double margin) {
  return hi_a.x() <= lo_b.x() + margin || hi_b.x() <= lo_a.x() + margin ||
         hi_a.y() <= lo_b.y() + margin || hi_b.y() <= lo_a.y() + margin;
}

// How far `moving`, displaced by `offset` (in the frame: u, v, d), can go along d before it
// meets `still`: 0 when they touch ahead of it (or overlap) over a region wider than `tol`,
// infinity when nothing of `still` lies ahead. Gaps within `tol` count as touching; overlaps
// narrower than `tol` are two tessellations of one flush surface and are passed over.
double ContactDistance(const ProjectedSurface& moving, const Eigen::Vector3d& offset,
                       const ProjectedSurface& still, double tol);

}  // namespace archimedes::kernels
