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
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "archimedes/kernels/geometry_types.h"
#include "archimedes/kernels/polygon.h"

namespace archimedes::kernels {

// The samples of a grid of n1 x n2 cells in a triangle's parameter square (x along its first
// edge, y along its second, x + y <= 1 the triangle), which depend on nothing else: kept once
// computed, so a run over many triangles clips each pattern's cells once. Not thread-safe;
// one per caller.
class AreaSamplePatterns {
 public:
  struct Cell {
    double x, y;   // the cell's centroid, in parameters
    double share;  // its parameter area (twice it is its share of the triangle's area)
  };
  explicit AreaSamplePatterns(int max_subdivisions) : most_(std::max(1, max_subdivisions)) {}

  int max_subdivisions() const { return most_; }

  const std::vector<Cell>& Of(int n1, int n2) {
    const std::uint64_t key =
        (static_cast<std::uint64_t>(n1) << 32) | static_cast<std::uint32_t>(n2);
    if (last_ == nullptr || key != last_key_) {
      auto [it, added] = patterns_.try_emplace(key);
      if (added) it->second = Compute(n1, n2);
      last_key_ = key;
      last_ = &it->second;
    }
    return *last_;
  }

 private:
  // The triangle is x + y <= 1, of parameter area 1/2: a cell's share of it is twice its
  // parameter area.
  static std::vector<Cell> Compute(int n1, int n2) {
    std::vector<Cell> cells;
    for (int i = 0; i < n1; ++i) {
      const double x0 = static_cast<double>(i) / n1, x1 = static_cast<double>(i + 1) / n1;
      for (int j = 0; j < n2; ++j) {
        const double y0 = static_cast<double>(j) / n2, y1 = static_cast<double>(j + 1) / n2;
        if (x0 + y0 >= 1) break;
        if (x1 + y1 <= 1) {
          cells.push_back({0.5 * (x0 + x1), 0.5 * (y0 + y1), (x1 - x0) * (y1 - y0)});  // whole
          continue;
        }
        SmallPolygon cell;  // the rectangle cut by x + y <= 1, counter-clockwise
        cell.vertex[0] = {x0, y0};
        cell.vertex[1] = {x1, y0};
        cell.vertex[2] = {x1, y1};
        cell.vertex[3] = {x0, y1};
        cell.size = 4;
        ClipPolygon(cell, {1, -1, -1});
        const double cell_area = PolygonArea(cell);
        if (!(cell_area > 0)) continue;
        const Eigen::Vector2d centroid = PolygonCentroid(cell);
        cells.push_back({centroid.x(), centroid.y(), cell_area});
      }
    }
    return cells;
  }

  int most_;
  std::unordered_map<std::uint64_t, std::vector<Cell>> patterns_;  // by (n1, n2)
  std::uint64_t last_key_ = 0;
  const std::vector<Cell>* last_ = nullptr;  // the pattern asked for last (triangles run alike)
};

// Calls visit(point, area) for each sample, in a fixed order (deterministic), with the cell
// patterns from `patterns` (its max_subdivisions is the most pieces an edge is cut into).
template <typename Visit>
void ForEachAreaSample(const Vec3& a, const Vec3& b, const Vec3& c, double spacing,
                       AreaSamplePatterns& patterns, Visit&& visit) {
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
    return std::clamp(static_cast<int>(std::ceil(e.norm() / spacing)), 1,
                      patterns.max_subdivisions());
  };
  for (const AreaSamplePatterns::Cell& cell : patterns.Of(pieces(e1), pieces(e2))) {
    visit(Vec3(origin + cell.x * e1 + cell.y * e2), 2 * area * cell.share);
  }
}

// The same, for one triangle.
template <typename Visit>
void ForEachAreaSample(const Vec3& a, const Vec3& b, const Vec3& c, double spacing,
                       int max_subdivisions, Visit&& visit) {
  AreaSamplePatterns patterns(max_subdivisions);
  ForEachAreaSample(a, b, c, spacing, patterns, std::forward<Visit>(visit));
}

}  // namespace archimedes::kernels
