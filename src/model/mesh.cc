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
}

void TriangleMesh::Transform(const Eigen::Matrix4d& transform) {
  const Eigen::Matrix3d linear = transform.topLeftCorner<3, 3>();
  const Vec3 translation = transform.topRightCorner<3, 1>();
  for (Vec3& v : vertices) v = linear * v + translation;
}

TriangleMesh TriangleMesh::Scaled(const Vec3& factors) const {
  TriangleMesh out = *this;
  for (Vec3& v : out.vertices) v = v.cwiseProduct(factors);
  return out;
}

}  // namespace archimedes
