#include "archimedes/model/mesh.h"

#include <Eigen/Geometry>

namespace archimedes {

void TriangleMesh::Append(const TriangleMesh& other) {
  const auto offset = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const Triangle& t : other.triangles) {
    triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
  // Surfaces survive only if both sides have them for every triangle.
  const bool both = !other.triangle_surface.empty() &&
                    triangle_surface.size() + other.triangle_surface.size() == triangles.size();
  if (!both) {
    surfaces.clear();
    triangle_surface.clear();
    return;
  }
  const auto base = static_cast<std::int32_t>(surfaces.size());
  surfaces.insert(surfaces.end(), other.surfaces.begin(), other.surfaces.end());
  for (std::int32_t s : other.triangle_surface) triangle_surface.push_back(s < 0 ? s : s + base);
}

void TriangleMesh::Transform(const Eigen::Matrix4d& transform) {
  const Eigen::Matrix3d linear = transform.topLeftCorner<3, 3>();
  const Vec3 translation = transform.topRightCorner<3, 1>();
  for (Vec3& v : vertices) v = linear * v + translation;
  for (AnalyticSurface& s : surfaces) s = s.Transformed(linear, translation);
}

void TriangleMesh::Scale(double factor) {
  for (Vec3& v : vertices) v *= factor;
  for (AnalyticSurface& s : surfaces) s = s.Transformed(Eigen::Matrix3d::Identity(), Vec3::Zero(), factor);
}

void TriangleMesh::KeepTriangles(const std::vector<bool>& keep) {
  std::vector<Triangle> kept;
  std::vector<std::int32_t> kept_surface;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    if (!keep[i]) continue;
    kept.push_back(triangles[i]);
    if (!triangle_surface.empty()) kept_surface.push_back(triangle_surface[i]);
  }
  triangles = std::move(kept);
  triangle_surface = std::move(kept_surface);
}

TriangleMesh TriangleMesh::Scaled(const Vec3& factors) const {
  TriangleMesh out = *this;
  out.surfaces.clear();
  out.triangle_surface.clear();
  for (Vec3& v : out.vertices) v = v.cwiseProduct(factors);
  return out;
}

}  // namespace archimedes
