// Pure mesh checks: welding, degenerate triangles, open and non-manifold edges.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "archimedes/kernels/geometry_types.h"

namespace archimedes::kernels {

struct WeldResult {
  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;
};

// Merges vertices whose coordinates are bitwise equal (lossless). Triangle order is kept.
WeldResult WeldExactVertices(std::span<const Vec3> vertices, std::span<const Triangle> triangles);

// Marks triangles that repeat a vertex index or whose area is at most `min_area`.
// Returns the number marked; is_degenerate gets one flag per triangle.
std::size_t FindDegenerateTriangles(std::span<const Vec3> vertices,
                                    std::span<const Triangle> triangles, double min_area,
                                    std::vector<bool>& is_degenerate);

struct EdgeTopology {
  std::size_t edges = 0;
  std::size_t boundary_edges = 0;      // used by one triangle: the mesh is open there
  std::size_t non_manifold_edges = 0;  // used by three or more triangles
  std::size_t inconsistent_edges = 0;  // two triangles traverse it in the same direction
  bool closed() const { return boundary_edges == 0 && non_manifold_edges == 0; }
};

// Counts edge uses after snapping vertices to a grid of cell `weld_tolerance`, so that faces
// tessellated separately (with their own copies of shared boundary vertices) still join.
EdgeTopology AnalyzeEdges(std::span<const Vec3> vertices, std::span<const Triangle> triangles,
                          double weld_tolerance);

// The chordal deflection a tessellated curved surface implies: across each edge where the
// facets bend by less than `smooth_angle` (tessellation, not a feature edge), a facet of
// width w bending by theta stands w theta / 8 off the circle through its edges (the sagitta);
// the largest over the mesh. 0 for a mesh of flat faces. Vertices are joined as AnalyzeEdges
// joins them.
double EstimateChordalDeflection(std::span<const Vec3> vertices, std::span<const Triangle> triangles,
                                 double weld_tolerance, double smooth_angle = 0.5236);

}  // namespace archimedes::kernels
