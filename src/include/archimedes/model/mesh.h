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
  // From a B-rep: the exact surfaces of its faces, and per triangle the index of its face's
  // surface (-1 for none). Empty for a mesh read from a mesh file.
  std::vector<AnalyticSurface> surfaces;
  std::vector<std::int32_t> triangle_surface;

  bool empty() const { return triangles.empty(); }
  // Appends other's triangles (its vertices are copied; indices shifted).
  void Append(const TriangleMesh& other);
  // Applies a 4x4 rigid transform to every vertex (and surface).
  void Transform(const Eigen::Matrix4d& transform);
  // Scales every length by `factor` (a unit change).
  void Scale(double factor);
  // Keeps the triangles flagged (with their surfaces), in order.
  void KeepTriangles(const std::vector<bool>& keep);
  Bounds bounds() const { return Bounds::Of(vertices); }
  // A copy with every vertex scaled per axis (analytic surfaces are dropped: they would not
  // stay analytic).
  TriangleMesh Scaled(const Vec3& factors) const;
};

// Meshes that are one shape up to a translation (a product repeats its bolts, nuts and pins):
// the same triangles, and vertices relative to the bounds' lowest corner equal on a grid whose
// step is a power of two between 2^-(grid_bits+1) and 2^-grid_bits of the bounds' longest side
// (a power of two, so that a scaled copy does not land on the same grid values).
struct TranslatedShapes {
  std::vector<int> shape_of;    // per mesh: its shape, numbered in the order of their first mesh
  std::vector<int> first_of;    // per shape: its first mesh
  std::vector<Vec3> offset_of;  // per mesh: its bounds' lowest corner (zero for an empty mesh)
};
TranslatedShapes FindTranslatedShapes(std::span<const TriangleMesh* const> meshes, int grid_bits);

}  // namespace archimedes
