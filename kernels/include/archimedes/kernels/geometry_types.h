// The few value types kernels and the model share: points, triangles, boxes.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <span>

namespace archimedes {

using Vec3 = Eigen::Vector3d;
using Triangle = std::array<std::uint32_t, 3>;

// Axis-aligned box; default-constructed empty.
struct Bounds {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());

  static Bounds Of(std::span<const Vec3> points);
  bool empty() const { return (min.array() > max.array()).any(); }
  // Inline, with Overlaps and Contains: per-triangle and per-sample loops call them.
  void Extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void Extend(const Bounds& other);
  Vec3 size() const { return empty() ? Vec3::Zero() : Vec3(max - min); }
  double diagonal() const { return size().norm(); }
  Bounds Inflated(double margin) const {
    if (empty()) return *this;
    Bounds b = *this;
    b.min.array() -= margin;
    b.max.array() += margin;
    return b;
  }
  // Intersection; empty() when they do not overlap.
  Bounds Intersection(const Bounds& other) const {
    Bounds b;
    b.min = min.cwiseMax(other.min);
    b.max = max.cwiseMin(other.max);
    return b;
  }
  bool Overlaps(const Bounds& other, double margin = 0.0) const {
    return !Inflated(margin).Intersection(other).empty();
  }
  bool Contains(const Vec3& p, double margin = 0.0) const {
    return (p.array() >= min.array() - margin).all() && (p.array() <= max.array() + margin).all();
  }
};

// The axis with its largest component positive: a deterministic sign for an axis (a
// cylinder's, a fitted one) that has no preferred side.
Vec3 CanonicalAxis(const Vec3& axis);

// The exact surface a CAD face lies on (BRepAdaptor_Surface's analytic types), in the same
// frame and units as the mesh tessellating it.
struct AnalyticSurface {
  enum class Kind : unsigned char { kPlane, kCylinder, kCone, kSphere, kTorus, kOther };
  Kind kind = Kind::kOther;
  Vec3 origin = Vec3::Zero();  // plane: a point on it; cylinder, cone, torus: a point on the
                               // axis (cone: where its radius is `radius`); sphere: its centre
  Vec3 axis = Vec3::UnitZ();   // plane: its normal; cylinder, cone, torus: the axis (unit)
  double radius = 0.0;         // cylinder, sphere; cone: at origin; torus: major
  double minor_radius = 0.0;   // torus
  double half_angle = 0.0;     // cone, radians (the radius grows along +axis)

  // The unit normal at the surface point nearest p, pointing away from the axis (cylinder,
  // cone, torus: from the axis or the tube's centre circle; sphere: from its centre; plane:
  // along `axis`); zero where it is undefined (p on the axis or the centre).
  Vec3 NormalAt(const Vec3& p) const;
  // Signed distance from p to the surface, along that normal (kOther: 0).
  double DistanceTo(const Vec3& p) const;

  // Moved by a rigid transform scaled by `scale` (the mesh's Transform and a unit change).
  AnalyticSurface Transformed(const Eigen::Matrix3d& rotation, const Vec3& translation,
                              double scale = 1.0) const;
};

}  // namespace archimedes
