#include "archimedes/kernels/geometry_types.h"

#include <cmath>

namespace archimedes {

Vec3 CanonicalAxis(const Vec3& axis) {
  int k = 0;
  axis.cwiseAbs().maxCoeff(&k);
  return axis[k] < 0 ? Vec3(-axis) : axis;
}

Bounds Bounds::Of(std::span<const Vec3> points) {
  Bounds b;
  for (const Vec3& p : points) b.Extend(p);
  return b;
}

void Bounds::Extend(const Bounds& other) {
  if (other.empty()) return;
  min = min.cwiseMin(other.min);
  max = max.cwiseMax(other.max);
}

namespace {

// p's offset from the axis line through `origin`, and its height along it.
Vec3 Radial(const AnalyticSurface& s, const Vec3& p, double& height) {
  const Vec3 offset = p - s.origin;
  height = offset.dot(s.axis);
  return offset - height * s.axis;
}

Vec3 UnitOrZero(const Vec3& v) { return v.norm() > 0 ? Vec3(v.normalized()) : Vec3::Zero(); }

}  // namespace

Vec3 AnalyticSurface::NormalAt(const Vec3& p) const {
  double height = 0;
  switch (kind) {
    case Kind::kPlane: return axis;
    case Kind::kCylinder: return UnitOrZero(Radial(*this, p, height));
    case Kind::kCone: {
      const Vec3 radial = UnitOrZero(Radial(*this, p, height));
      if (radial.isZero()) return radial;
      // The radius grows along +axis, so the outward normal leans back against it.
      return std::cos(half_angle) * radial - std::sin(half_angle) * axis;
    }
    case Kind::kSphere: return UnitOrZero(p - origin);
    case Kind::kTorus: {
      const Vec3 radial = UnitOrZero(Radial(*this, p, height));
      return UnitOrZero(p - (origin + radius * radial));
    }
    case Kind::kOther: break;
  }
  return Vec3::Zero();
}

double AnalyticSurface::DistanceTo(const Vec3& p) const {
  double height = 0;
  switch (kind) {
    case Kind::kPlane: return (p - origin).dot(axis);
    case Kind::kCylinder: return Radial(*this, p, height).norm() - radius;
    case Kind::kCone: {
      const double r = Radial(*this, p, height).norm();
      return (r - (radius + height * std::tan(half_angle))) * std::cos(half_angle);
    }
    case Kind::kSphere: return (p - origin).norm() - radius;
    case Kind::kTorus: {
      const Vec3 radial = UnitOrZero(Radial(*this, p, height));
      return (p - (origin + radius * radial)).norm() - minor_radius;
    }
    case Kind::kOther: break;
  }
  return 0.0;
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
