// Display copies of part meshes for the report's viewer only: parts equal up to a translation
// share one shape (a product repeats its bolts, nuts and pins), and vertex clustering on a grid
// keeps the triangles within a budget.
#pragma once

#include <cstdint>
#include <vector>

#include "archimedes/model/mesh.h"

namespace archimedes::reports {

struct DisplayMesh {
  std::vector<float> positions;       // x y z per vertex
  std::vector<std::uint32_t> indices;  // three per triangle
};

// Positions relative to `origin` (in double before they are rounded to float).
DisplayMesh ToDisplayMesh(const TriangleMesh& mesh, const Vec3& origin);

// Clusters vertices on a grid of `cells` cells along the mesh's longest side, merging each
// cell's vertices into their mean and dropping triangles that collapse.
DisplayMesh Simplified(const TriangleMesh& mesh, int cells, const Vec3& origin);

// The meshes as shapes and instances: mesh i is shapes[shape_of[i]] moved by offset_of[i]
// (a shape's positions are relative to the lowest corner of its first mesh's bounds).
struct DisplayShapes {
  std::vector<DisplayMesh> shapes;
  std::vector<int> shape_of;
  std::vector<Vec3> offset_of;
  std::size_t shown_triangles = 0;  // over all instances
  bool simplified = false;          // the meshes exceeded the budget
};

// Meshes are one shape when they have the same triangles and their vertices, relative to their
// bounds' lowest corner, agree to about 2^-20 of the bounds' longest side (far below what a
// viewer shows). When the instances' triangles exceed `budget`, each shape is simplified to a share
// of it in proportion to its triangles, so what is drawn stays within the budget.
DisplayShapes InstancedDisplayMeshes(const std::vector<const TriangleMesh*>& meshes,
                                     std::size_t budget);

}  // namespace archimedes::reports
