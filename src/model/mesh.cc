#include "archimedes/model/mesh.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <unordered_map>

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

namespace {

// A mesh's vertices relative to its bounds' lowest corner, on the grid FindTranslatedShapes
// describes: equal for copies of one shape moved anywhere.
std::vector<std::int64_t> RelativeGrid(const TriangleMesh& mesh, const Bounds& bounds,
                                       int grid_bits) {
  const double side = bounds.size().maxCoeff();
  const double step = side > 0 ? std::ldexp(1.0, std::ilogb(side) - grid_bits) : 1.0;
  std::vector<std::int64_t> grid;
  grid.reserve(mesh.vertices.size() * 3);
  for (const Vec3& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k) grid.push_back(std::llround((v[k] - bounds.min[k]) / step));
  }
  return grid;
}

std::uint64_t Mix(std::uint64_t hash, std::uint64_t value) {
  return (hash ^ value) * 0x100000001b3ull + (hash >> 29);
}

std::uint64_t ShapeHash(const std::vector<std::int64_t>& grid, const TriangleMesh& mesh) {
  std::uint64_t hash = Mix(0xcbf29ce484222325ull, mesh.triangles.size());
  for (const std::int64_t g : grid) hash = Mix(hash, static_cast<std::uint64_t>(g));
  for (const Triangle& t : mesh.triangles) {
    hash = Mix(hash, t[0] | static_cast<std::uint64_t>(t[1]) << 21 |
                         static_cast<std::uint64_t>(t[2]) << 42);
  }
  return hash;
}

}  // namespace

TranslatedShapes FindTranslatedShapes(std::span<const TriangleMesh* const> meshes, int grid_bits) {
  TranslatedShapes out;
  out.shape_of.resize(meshes.size());
  out.offset_of.assign(meshes.size(), Vec3::Zero());
  std::vector<std::vector<std::int64_t>> first_grid;
  std::unordered_multimap<std::uint64_t, int> shape_of_hash;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const TriangleMesh& mesh = *meshes[i];
    const Bounds bounds = mesh.bounds();
    if (!mesh.vertices.empty()) out.offset_of[i] = bounds.min;
    std::vector<std::int64_t> grid = RelativeGrid(mesh, bounds, grid_bits);
    const std::uint64_t hash = ShapeHash(grid, mesh);
    int shape = -1;
    for (auto [it, end] = shape_of_hash.equal_range(hash); it != end && shape < 0; ++it) {
      if (first_grid[it->second] == grid &&
          meshes[out.first_of[it->second]]->triangles == mesh.triangles) {
        shape = it->second;
      }
    }
    if (shape < 0) {
      shape = static_cast<int>(out.first_of.size());
      shape_of_hash.emplace(hash, shape);
      out.first_of.push_back(static_cast<int>(i));
      first_grid.push_back(std::move(grid));
    }
    out.shape_of[i] = shape;
  }
  return out;
}

}  // namespace archimedes
