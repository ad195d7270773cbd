#include "archimedes/kernels/directions.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace archimedes::kernels {

std::vector<Vec3> AxisDirections() {
  return {Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitY(), Vec3::UnitZ(),
          -Vec3::UnitZ()};
}

std::vector<Vec3> NeighbourhoodDirections() {
  std::vector<Vec3> set = AxisDirections();
  std::vector<Vec3> rest;
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y) {
      for (int z = -1; z <= 1; ++z) {
        const int nonzero = (x != 0) + (y != 0) + (z != 0);
        if (nonzero >= 2) rest.push_back(Vec3(x, y, z).normalized());
      }
    }
  }
  AppendDistinct(set, rest, 1e-6);
  return set;
}

std::vector<Vec3> FibonacciDirections(int n) {
  std::vector<Vec3> out;
  if (n <= 0) return out;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    out.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return out;
}

void AppendDistinct(std::vector<Vec3>& set, std::span<const Vec3> candidates, double angle) {
  for (const Vec3& c : candidates) {
    const double length = c.norm();
    if (!(length > 0) || !std::isfinite(length)) continue;
    const Vec3 d = c / length;
    if (FindDirection(set, d, angle) < 0) set.push_back(d);
  }
}

int FindDirection(std::span<const Vec3> set, const Vec3& d, double angle) {
  const double cos_limit = std::cos(angle);
  for (std::size_t i = 0; i < set.size(); ++i) {
    if (set[i].dot(d) >= cos_limit) return static_cast<int>(i);
  }
  return -1;
}

void OrthonormalFrame(const Vec3& d, Vec3& u, Vec3& v) {
  // Cross with the axis least aligned with d.
  const Vec3 a = d.cwiseAbs();
  const Vec3 helper = (a.x() <= a.y() && a.x() <= a.z()) ? Vec3::UnitX()
                      : (a.y() <= a.z())                 ? Vec3::UnitY()
                                                         : Vec3::UnitZ();
  u = helper.cross(d).normalized();
  v = d.cross(u);
}

}  // namespace archimedes::kernels
