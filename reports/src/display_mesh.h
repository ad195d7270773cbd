// Display copies of part meshes: vertex clustering on a grid, for the report's viewer only.
#pragma once

#include <cstdint>
#include <vector>

#include "archimedes/model/mesh.h"

namespace archimedes::reports {

struct DisplayMesh {
  std::vector<float> positions;       // x y z per vertex
  std::vector<std::uint32_t> indices;  // three per triangle
};

DisplayMesh ToDisplayMesh(const TriangleMesh& mesh);

// Clusters vertices on a grid of `cells` cells along the mesh's longest side, merging each
// cell's vertices into their mean and dropping triangles that collapse.
DisplayMesh Simplified(const TriangleMesh& mesh, int cells);

// Simplified copies whose triangles total at most `budget` (when the meshes exceed it), with
// each part keeping a share proportional to its size.
std::vector<DisplayMesh> DisplayMeshes(const std::vector<const TriangleMesh*>& meshes,
                                       std::size_t budget, bool& simplified);

}  // namespace archimedes::reports
