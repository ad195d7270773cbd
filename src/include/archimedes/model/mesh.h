// Triangle meshes and axis-aligned bounds: the geometry every later stage works on.
#pragma once

#include <limits>
#include <span>
#include <vector>

#include "archimedes/kernels/geometry_types.h"

namespace archimedes {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;

  bool empty() const { return triangles.empty(); }
  // Appends other's triangles (its vertices are copied; indices shifted).
  void Append(const TriangleMesh& other);
  // Applies a 4x4 rigid or affine transform to every vertex.
  void Transform(const Eigen::Matrix4d& transform);
  Bounds bounds() const { return Bounds::Of(vertices); }
  // A copy with every vertex scaled per axis.
  TriangleMesh Scaled(const Vec3& factors) const;
};

}  // namespace archimedes
