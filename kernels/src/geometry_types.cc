#include "archimedes/kernels/geometry_types.h"

namespace archimedes {

Bounds Bounds::Of(std::span<const Vec3> points) {
  Bounds b;
  for (const Vec3& p : points) b.Extend(p);
  return b;
}

void Bounds::Extend(const Vec3& p) {
  min = min.cwiseMin(p);
  max = max.cwiseMax(p);
}

void Bounds::Extend(const Bounds& other) {
  if (other.empty()) return;
  min = min.cwiseMin(other.min);
  max = max.cwiseMax(other.max);
}

Bounds Bounds::Inflated(double margin) const {
  if (empty()) return *this;
  Bounds b = *this;
  b.min.array() -= margin;
  b.max.array() += margin;
  return b;
}

Bounds Bounds::Intersection(const Bounds& other) const {
  Bounds b;
  b.min = min.cwiseMax(other.min);
  b.max = max.cwiseMin(other.max);
  return b;
}

bool Bounds::Overlaps(const Bounds& other, double margin) const {
  return !Inflated(margin).Intersection(other).empty();
}

bool Bounds::Contains(const Vec3& p, double margin) const {
  return (p.array() >= min.array() - margin).all() && (p.array() <= max.array() + margin).all();
}

AnalyticSurface AnalyticSurface::Transformed(const Eigen::Matrix3d& rotation,
                                             const Vec3& translation, double scale) const {
  AnalyticSurface out = *this;
  out.origin = scale * (rotation * origin + translation);
  out.axis = (rotation * axis).normalized();
  out.radius = scale * radius;
  out.minor_radius = scale * minor_radius;
  return out;
}

}  // namespace archimedes
