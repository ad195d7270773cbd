// What a part looks like about the axis of a cylinder it shares with another part: a shank or
// a bore, a head or a flange beyond it, a nut's prism around it, a blind hole's bottom across
// it. The evidence from which fits and threads are inferred (a designer's declarations).
#pragma once

#include <limits>
#include <span>
#include <vector>

#include "archimedes/kernels/geometry_types.h"

namespace archimedes::kernels {

struct CoaxialRequest {
  Vec3 origin = Vec3::Zero();  // a point on the axis
  Vec3 axis = Vec3::UnitZ();   // unit
  double radius = 0.0;         // of the shared cylinder
  double tolerance = 0.0;      // a vertex this near the radius is on the cylinder
  double lateral_angle = 0.0873;  // 5 degrees: a side facet's normal is this near square to the axis
  double plane_angle = 0.0349;    // 2 degrees: side facets of one plane
  double plane_share = 0.02;      // a side plane holds at least this share of the side area
};

struct CoaxialProfile {
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  // Facets on the cylinder (every vertex within the tolerance of it), by whether their normals
  // point away from the axis (a shank: material inside) or toward it (a bore).
  double outward_area = 0.0, inward_area = 0.0;
  double cylinder_min = kNone, cylinder_max = -kNone;  // their axial extent
  double axial_min = kNone, axial_max = -kNone;        // the part's
  double radial_max = 0.0;                             // its farthest vertex from the axis
  // Axial extent of the vertices beyond the cylinder (a head, a flange, a nut's corners).
  double wide_min = kNone, wide_max = -kNone;
  // Side facets beyond the cylinder facing away from the axis (normals square to it, the
  // outside of a prism or a cylinder about it): the area, the planes that
  // hold at least `plane_share` of it, their share together, and the least distance of those
  // planes from the axis (a hex nut's across-flats half width).
  double side_area = 0.0;
  int side_planes = 0;
  double side_plane_share = 0.0;
  double side_plane_distance = kNone;
  // Where the axis line crosses the part's facets, as axial coordinates, ascending.
  std::vector<double> axis_crossings;

  bool Shank() const { return outward_area > 2 * inward_area && outward_area > 0; }
  bool Bore() const { return inward_area > 2 * outward_area && inward_area > 0; }
  bool HasWide() const { return wide_min <= wide_max; }
};

// The profile of a closed, outward-oriented triangle mesh about the request's axis.
CoaxialProfile ProfileAboutAxis(std::span<const Vec3> vertices, std::span<const Triangle> triangles,
                                const CoaxialRequest& request);

}  // namespace archimedes::kernels
