#include "archimedes/kernels/surface_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace archimedes::kernels {
namespace {

using Kind = AnalyticSurface::Kind;

struct Samples {
  std::span<const Vec3> points, normals;
  std::span<const double> weights;
  double total = 0.0;
};

bool AllWithinAngle(const Samples& s, const Vec3& mean, double angle) {
  const double cos_angle = std::cos(angle);
  return std::all_of(s.normals.begin(), s.normals.end(), [&](const Vec3& n) { return n.dot(mean) >= cos_angle; });
}

// The weighted point nearest every line p + t m (m: the normals with their component along
// `axis` removed), in the plane through the origin across `axis`: a point on the axis line of
// a surface of revolution. Empty when the lines are (nearly) parallel.
std::optional<Vec3> NearestToNormalLines(const Samples& s, const Vec3& axis) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Vec3 rhs = Vec3::Zero();
  const Eigen::Matrix3d along = axis * axis.transpose();
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    Vec3 m = s.normals[i] - s.normals[i].dot(axis) * axis;
    if (m.norm() < 1e-12) continue;
    m.normalize();
    const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - m * m.transpose() - along;
    a += s.weights[i] * across;
    rhs += s.weights[i] * across * s.points[i];
  }
  a /= s.total;
  rhs /= s.total;
  // The lines must cross at an angle: the normal matrix has no second null direction.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a + along);
  if (!(eig.eigenvalues()(0) > 1e-6)) return std::nullopt;
  return Vec3((a + along).ldlt().solve(rhs));
}

std::optional<AnalyticSurface> FitPlane(const Samples& s, double angle) {
  Vec3 mean = Vec3::Zero(), centroid = Vec3::Zero();
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    mean += s.weights[i] * s.normals[i];
    centroid += s.weights[i] * s.points[i];
  }
  if (mean.norm() < 1e-12) return std::nullopt;
  mean.normalize();
  if (!AllWithinAngle(s, mean, angle)) return std::nullopt;
  AnalyticSurface plane;
  plane.kind = Kind::kPlane;
  plane.axis = mean;
  plane.origin = centroid / s.total;
  return plane;
}

// The weighted least-squares slope of the points' distance from an axis line against their
// height along it.
double RadiusSlope(const Samples& s, const Vec3& origin, const Vec3& axis) {
  double sh = 0, sr = 0, shh = 0, shr = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Vec3 offset = s.points[i] - origin;
    const double h = offset.dot(axis), r = (offset - h * axis).norm(), w = s.weights[i];
    sh += w * h;
    sr += w * r;
    shh += w * h * h;
    shr += w * h * r;
  }
  const double mean_height = sh / s.total;
  const double var = shh / s.total - mean_height * mean_height;
  return var > 1e-300 ? (shr / s.total - mean_height * sr / s.total) / var : 0.0;
}

// The axis line (direction `axis`, through the returned point) and the radius at that point
// of the surface of revolution r = r0 + slope * h through the points, for a known slope:
// |q - c|^2 = (r0 + slope h)^2 over the points' offsets q across the axis is linear in
// (c, 2 slope r0, r0^2 - |c|^2) (Kasa's circle fit, generalised to a cone).
std::optional<std::pair<Vec3, double>> FitAxisLine(const Samples& s, const Vec3& axis, double slope) {
  const Vec3 u = axis.unitOrthogonal(), v = axis.cross(u);
  const bool cone = slope != 0.0;
  const int unknowns = cone ? 4 : 3;
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  const Vec3 reference = s.points[0];  // offsets from a sample keep the system well scaled
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Vec3 p = s.points[i] - reference;
    const double x = p.dot(u), y = p.dot(v), h = p.dot(axis);
    Eigen::Vector4d row(2 * x, 2 * y, 1.0, cone ? 2 * h : 0.0);
    const double target = x * x + y * y - slope * slope * h * h;
    normal += s.weights[i] * row * row.transpose();
    rhs += s.weights[i] * target * row;
  }
  const Eigen::MatrixXd a = normal.topLeftCorner(unknowns, unknowns);
  const Eigen::VectorXd solution = a.ldlt().solve(rhs.head(unknowns));
  if (!solution.allFinite()) return std::nullopt;
  const double cx = solution[0], cy = solution[1];
  // slope * r0 (cone) and r0^2 - |c|^2, at the reference's height.
  const double r0 = cone ? solution[3] / slope : std::sqrt(std::max(0.0, solution[2] + cx * cx + cy * cy));
  if (!(r0 > 0) || !std::isfinite(r0)) return std::nullopt;
  return std::pair{Vec3(reference + cx * u + cy * v), r0};
}

std::optional<AnalyticSurface> FitCylinder(const Samples& s, double angle) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < s.normals.size(); ++i) {
    scatter += s.weights[i] * s.normals[i] * s.normals[i].transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter / s.total);
  const Vec3 axis = CanonicalAxis(eig.eigenvectors().col(0).normalized());
  for (const Vec3& n : s.normals) {
    if (std::abs(n.dot(axis)) > std::sin(angle)) return std::nullopt;
  }
  const auto line = FitAxisLine(s, axis, 0.0);
  if (!line) return std::nullopt;
  AnalyticSurface cylinder;
  cylinder.kind = Kind::kCylinder;
  cylinder.axis = axis;
  cylinder.origin = line->first;
  cylinder.radius = line->second;
  return cylinder;
}

// A cone's normals all make one angle with its axis: the axis is the direction along which
// they vary least.
std::optional<AnalyticSurface> FitCone(const Samples& s, double angle) {
  Vec3 mean = Vec3::Zero();
  for (std::size_t i = 0; i < s.normals.size(); ++i) mean += s.weights[i] * s.normals[i];
  mean /= s.total;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < s.normals.size(); ++i) {
    const Vec3 d = s.normals[i] - mean;
    covariance += s.weights[i] * d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance / s.total);
  Vec3 axis = eig.eigenvectors().col(0).normalized();
  const double along = mean.dot(axis);
  for (const Vec3& n : s.normals) {
    if (std::abs(n.dot(axis) - along) > std::sin(angle)) return std::nullopt;
  }
  const double half_angle = std::asin(std::min(1.0, std::abs(along)));
  if (half_angle < angle || half_angle > std::numbers::pi / 2 - angle) return std::nullopt;
  const std::optional<Vec3> centre = NearestToNormalLines(s, axis);
  if (!centre) return std::nullopt;
  // The opening side from the points (a first axis line through the normals), then the line
  // and radius fitted to the points.
  if (RadiusSlope(s, *centre, axis) < 0) axis = -axis;
  const auto line = FitAxisLine(s, axis, std::tan(half_angle));
  if (!line) return std::nullopt;
  AnalyticSurface cone;
  cone.kind = Kind::kCone;
  cone.axis = axis;
  cone.half_angle = half_angle;
  cone.origin = line->first;
  cone.radius = line->second;
  return cone;
}

// Kasa's fit: |p - c|^2 = r^2 is linear in (c, r^2 - |c|^2).
std::optional<AnalyticSurface> FitSphere(const Samples& s) {
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  const Vec3 reference = s.points[0];
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Vec3 p = s.points[i] - reference;
    const Eigen::Vector4d row(2 * p.x(), 2 * p.y(), 2 * p.z(), 1.0);
    normal += s.weights[i] * row * row.transpose();
    rhs += s.weights[i] * p.squaredNorm() * row;
  }
  const Eigen::Vector4d solution = normal.ldlt().solve(rhs);
  const Vec3 c = solution.head<3>();
  const double r2 = solution[3] + c.squaredNorm();
  if (!solution.allFinite() || !(r2 > 0)) return std::nullopt;
  AnalyticSurface sphere;
  sphere.kind = Kind::kSphere;
  sphere.origin = reference + c;
  sphere.radius = std::sqrt(r2);
  return sphere;
}

}  // namespace

SurfaceFit FitSurface(std::span<const Vec3> points, std::span<const Vec3> normals,
                      std::span<const double> weights, const SurfaceFitRequest& request) {
  SurfaceFit out;
  Samples s{points, normals, weights};
  for (const double w : weights) s.total += w;
  if (points.size() < 3 || !(s.total > 0)) return out;
  const auto accept = [&](const std::optional<AnalyticSurface>& candidate) {
    if (!candidate) return false;
    double worst = 0;
    for (const Vec3& p : points) worst = std::max(worst, std::abs(candidate->DistanceTo(p)));
    if (!(worst <= request.max_distance)) return false;
    out = {true, *candidate, worst};
    return true;
  };
  if (accept(FitPlane(s, request.normal_angle))) return out;
  if (accept(FitCylinder(s, request.normal_angle))) return out;
  if (accept(FitCone(s, request.normal_angle))) return out;
  accept(FitSphere(s));
  return out;
}

}  // namespace archimedes::kernels
