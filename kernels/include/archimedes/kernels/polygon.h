// Convex polygons in the plane: the hull of a point set, how far a point lies outside it, and
// small polygons clipped by half-planes (a triangle by a triangle and a plane).
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

namespace archimedes::kernels {

// Andrew's monotone chain: counter-clockwise, no collinear points; fewer than three distinct
// points come back as they are (sorted).
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points);

// The distance from `point` to the convex polygon `hull` (counter-clockwise, as ConvexHull
// gives it; one or two points are a point or a segment, collinear ones their segments): 0
// inside or on it.
double DistanceOutside(std::span<const Eigen::Vector2d> hull, const Eigen::Vector2d& point);

// An affine function of the plane: c + gx x + gy y.
struct Affine2 {
  double c = 0, gx = 0, gy = 0;
  double operator()(const Eigen::Vector2d& q) const { return c + gx * q.x() + gy * q.y(); }
};

// A convex polygon of at most a few vertices.
struct SmallPolygon {
  static constexpr int kMost = 12;
  Eigen::Vector2d vertex[kMost];
  int size = 0;
};

// Twice the signed area of the triangle corner[0..2] (positive counter-clockwise).
double Turn(const Eigen::Vector2d* corner);

// Keeps the part of `polygon` where f >= 0.
void ClipPolygon(SmallPolygon& polygon, const Affine2& f);

// Its area (either orientation), and its centroid (counter-clockwise, of positive area).
double PolygonArea(const SmallPolygon& polygon);
Eigen::Vector2d PolygonCentroid(const SmallPolygon& polygon);

// The inner sides of a triangle (either orientation): affine functions, all >= 0 inside it.
std::array<Affine2, 3> InnerSides(const Eigen::Vector2d* corner);

}  // namespace archimedes::kernels
