#include "display_mesh.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace archimedes::reports {
namespace {

void AppendPosition(const Vec3& v, std::vector<float>& positions) {
  positions.insert(positions.end(), {static_cast<float>(v.x()), static_cast<float>(v.y()),
                                     static_cast<float>(v.z())});
}

}  // namespace

DisplayMesh ToDisplayMesh(const TriangleMesh& mesh, const Vec3& origin) {
  DisplayMesh out;
  out.positions.reserve(mesh.vertices.size() * 3);
  for (const Vec3& v : mesh.vertices) AppendPosition(v - origin, out.positions);
  out.indices.reserve(mesh.triangles.size() * 3);
  for (const Triangle& t : mesh.triangles) out.indices.insert(out.indices.end(), {t[0], t[1], t[2]});
  return out;
}

DisplayMesh Simplified(const TriangleMesh& mesh, int cells, const Vec3& origin) {
  const Bounds b = mesh.bounds();
  const double side = std::max(b.size().maxCoeff(), 1e-12);
  const double cell = side / std::max(cells, 1);
  std::unordered_map<std::uint64_t, std::uint32_t> cluster_of_key;
  std::vector<std::uint32_t> cluster(mesh.vertices.size());
  std::vector<Vec3> sum;
  std::vector<int> members;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3 q = ((mesh.vertices[i] - b.min) / cell).array().floor();
    const std::uint64_t key = (static_cast<std::uint64_t>(q.x()) << 42) ^
                              (static_cast<std::uint64_t>(q.y()) << 21) ^
                              static_cast<std::uint64_t>(q.z());
    const auto [it, inserted] = cluster_of_key.try_emplace(key, static_cast<std::uint32_t>(sum.size()));
    if (inserted) {
      sum.push_back(Vec3::Zero());
      members.push_back(0);
    }
    cluster[i] = it->second;
    sum[it->second] += mesh.vertices[i];
    ++members[it->second];
  }
  DisplayMesh out;
  for (std::size_t c = 0; c < sum.size(); ++c)
    AppendPosition(sum[c] / members[c] - origin, out.positions);
  for (const Triangle& t : mesh.triangles) {
    const std::uint32_t a = cluster[t[0]], c1 = cluster[t[1]], c2 = cluster[t[2]];
    if (a == c1 || c1 == c2 || a == c2) continue;
    out.indices.insert(out.indices.end(), {a, c1, c2});
  }
  return out;
}

DisplayShapes InstancedDisplayMeshes(const std::vector<const TriangleMesh*>& meshes,
                                     std::size_t budget) {
  DisplayShapes out;
  const TranslatedShapes shapes = FindTranslatedShapes(meshes, 20);
  out.shape_of = shapes.shape_of;
  out.offset_of = shapes.offset_of;
  std::vector<const TriangleMesh*> first;
  for (const int m : shapes.first_of) first.push_back(meshes[m]);
  std::vector<std::size_t> instances(first.size(), 0);
  for (const int shape : shapes.shape_of) ++instances[shape];

  std::size_t total = 0;
  for (std::size_t s = 0; s < first.size(); ++s) total += first[s]->triangles.size() * instances[s];
  out.simplified = total > budget;
  for (std::size_t s = 0; s < first.size(); ++s) {
    const TriangleMesh& mesh = *first[s];
    const Vec3 origin = mesh.vertices.empty() ? Vec3::Zero() : mesh.bounds().min;
    if (!out.simplified) {
      out.shapes.push_back(ToDisplayMesh(mesh, origin));
    } else {
      const std::size_t share = std::max<std::size_t>(
          12,
          static_cast<std::size_t>(static_cast<double>(mesh.triangles.size()) * budget / total));
      // The finest grid whose result fits the shape's share (grids from 256 cells down).
      DisplayMesh best;
      for (int cells = 256; cells >= 2; cells /= 2) {
        best = Simplified(mesh, cells, origin);
        if (best.indices.size() / 3 <= share) break;
      }
      out.shapes.push_back(std::move(best));
    }
    out.shown_triangles += out.shapes.back().indices.size() / 3 * instances[s];
  }
  return out;
}

}  // namespace archimedes::reports
