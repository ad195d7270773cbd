// Convex polygons in the plane: the hull of a point set, and how far a point lies outside it.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace archimedes::kernels {

// Andrew's monotone chain: counter-clockwise, no collinear points; fewer than three distinct
// points come back as they are (sorted).
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points);

// The distance from `point` to the convex polygon `hull` (counter-clockwise, as ConvexHull
// gives it; one or two points are a point or a segment): 0 inside or on it.
double DistanceOutside(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& point);

}  // namespace archimedes::kernels
