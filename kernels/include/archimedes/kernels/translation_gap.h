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

// How far `moving`, displaced by `offset` (in the frame: u, v, d), can go along d before it
// meets `still`: 0 when they touch ahead of it (or overlap) over a region wider than `tol`,
// infinity when nothing of `still` lies ahead. Gaps within `tol` count as touching; overlaps
// narrower than `tol` are two tessellations of one flush surface and are passed over.
double ContactDistance(const ProjectedSurface& moving, const Eigen::Vector3d& offset,
                       const ProjectedSurface& still, double tol);

}  // namespace archimedes::kernels
