// Area samples of a triangle for surface integrals (contact areas, interference areas).
//
// The triangle is cut by a grid on its two edges at the vertex opposite its longest edge, each
// edge into pieces at most `spacing` long (and at most `max_subdivisions` of them); each sample is a cell's centroid, clipped to the
// triangle, weighted by the clipped cell's area. Every cell is at most `spacing` along either
// edge, as a uniform subdivision by the longest edge gives, but a sliver (a tessellated
// cylinder's facet, much longer than wide) is cut along its length only: its sample count grows
// with its area, not with the square of its length. The weights sum to the triangle's area.
#pragma once

#include <algorithm>
#include <cmath>

#include "archimedes/kernels/geometry_types.h"
#include "archimedes/kernels/polygon.h"

namespace archimedes::kernels {

// Calls visit(point, area) for each sample, in a fixed order (deterministic).
template <typename Visit>
void ForEachAreaSample(const Vec3& a, const Vec3& b, const Vec3& c, double spacing,
                       int max_subdivisions, Visit&& visit) {
  const Vec3* corner[3] = {&a, &b, &c};
  int apex = 0;  // opposite the longest edge
  double longest = -1;
  for (int k = 0; k < 3; ++k) {
    const double length = (*corner[(k + 1) % 3] - *corner[(k + 2) % 3]).norm();
    if (length > longest) {
      longest = length;
      apex = k;
    }
  }
  const Vec3& origin = *corner[apex];
  const Vec3 e1 = *corner[(apex + 1) % 3] - origin, e2 = *corner[(apex + 2) % 3] - origin;
  const double area = 0.5 * e1.cross(e2).norm();
  const auto pieces = [&](const Vec3& e) {
    return std::clamp(static_cast<int>(std::ceil(e.norm() / spacing)), 1, max_subdivisions);
  };
  const int n1 = pieces(e1), n2 = pieces(e2);
  // Cells in the parameter square (x along e1, y along e2) where x + y <= 1 is the triangle,
  // of area 1/2: a cell's share of the triangle is twice its parameter area.
  for (int i = 0; i < n1; ++i) {
    const double x0 = static_cast<double>(i) / n1, x1 = static_cast<double>(i + 1) / n1;
    for (int j = 0; j < n2; ++j) {
      const double y0 = static_cast<double>(j) / n2, y1 = static_cast<double>(j + 1) / n2;
      if (x0 + y0 >= 1) break;
      double cx, cy, cell_area;
      if (x1 + y1 <= 1) {
        cx = 0.5 * (x0 + x1);
        cy = 0.5 * (y0 + y1);
        cell_area = (x1 - x0) * (y1 - y0);
      } else {
        SmallPolygon cell;  // the rectangle cut by x + y <= 1, counter-clockwise
        cell.vertex[0] = {x0, y0};
        cell.vertex[1] = {x1, y0};
        cell.vertex[2] = {x1, y1};
        cell.vertex[3] = {x0, y1};
        cell.size = 4;
        ClipPolygon(cell, {1, -1, -1});
        cell_area = PolygonArea(cell);
        if (!(cell_area > 0)) continue;
        const Eigen::Vector2d centroid = PolygonCentroid(cell);
        cx = centroid.x();
        cy = centroid.y();
      }
      visit(Vec3(origin + cx * e1 + cy * e2), 2 * area * cell_area);
    }
  }
}

}  // namespace archimedes::kernels
