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
        // The rectangle cut by x + y <= 1: a polygon of at most five corners.
        double px[5], py[5];
        int count = 0;
        const double rx[4] = {x0, x1, x1, x0}, ry[4] = {y0, y0, y1, y1};
        for (int k = 0; k < 4; ++k) {
          const double fp = 1 - rx[k] - ry[k], fq = 1 - rx[(k + 1) % 4] - ry[(k + 1) % 4];
          if (fp >= 0) {
            px[count] = rx[k];
            py[count++] = ry[k];
          }
          if ((fp >= 0) != (fq >= 0)) {
            const double t = fp / (fp - fq);
            px[count] = rx[k] + t * (rx[(k + 1) % 4] - rx[k]);
            py[count++] = ry[k] + t * (ry[(k + 1) % 4] - ry[k]);
          }
        }
        double twice = 0, sx = 0, sy = 0;
        for (int k = 0; k < count; ++k) {
          const int l = (k + 1) % count;
          const double cross = px[k] * py[l] - px[l] * py[k];
          twice += cross;
          sx += (px[k] + px[l]) * cross;
          sy += (py[k] + py[l]) * cross;
        }
        if (!(twice > 0)) continue;
        cell_area = 0.5 * twice;
        cx = sx / (3 * twice);
        cy = sy / (3 * twice);
      }
      visit(Vec3(origin + cx * e1 + cy * e2), 2 * area * cell_area);
    }
  }
}

}  // namespace archimedes::kernels
