#include "archimedes/robot/grasp_finder.h"

#include <algorithm>
#include <Eigen/Geometry>
#include <cmath>

namespace archimedes::robot {

namespace {

constexpr double kParallel = 0.9962;  // cos 5 degrees

struct FaceCluster {
  Vec3 normal = Vec3::Zero();  // area-weighted, unit
  double area = 0.0;
  double offset = 0.0;         // area-weighted mean of centroid . normal
  Vec3 centroid = Vec3::Zero();
  std::vector<std::uint32_t> triangles;
};

// Triangles grouped by normal (within 5 degrees of their cluster's).
std::vector<FaceCluster> Clusters(const TriangleMesh& mesh) {
  std::vector<FaceCluster> clusters;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const Triangle& tri = mesh.triangles[t];
    const Vec3& a = mesh.vertices[tri[0]];
    const Vec3 cross = (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a);
    const double area = 0.5 * cross.norm();
    if (area <= 0) continue;
    const Vec3 n = cross.normalized();
    const Vec3 c = (a + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0;
    auto it = std::find_if(clusters.begin(), clusters.end(),
                           [&](const FaceCluster& f) { return f.normal.dot(n) > kParallel; });
    if (it == clusters.end()) {
      clusters.push_back(FaceCluster{n, 0, 0, Vec3::Zero(), {}});
      it = clusters.end() - 1;
    }
    const double total = it->area + area;
    it->normal = (it->normal * it->area + n * area).normalized();
    it->offset = (it->offset * it->area + c.dot(n) * area) / total;
    it->centroid = (it->centroid * it->area + c * area) / total;
    it->area = total;
    it->triangles.push_back(t);
  }
  return clusters;
}

bool Clear(const GraspQuery& q, const Vec3& from, const Vec3& direction, double length) {
  for (const kernels::TriangleScene* s : q.obstacles) {
    if (s->FirstHit(from, direction, 0.0, length).hit) return false;
  }
  return true;
}

}  // namespace

std::optional<FoundGrasp> FindParallelJawGrasp(const GraspQuery& q) {
  const std::vector<FaceCluster> clusters = Clusters(*q.part);
  const Bounds b = q.part->bounds();
  std::optional<FoundGrasp> best;
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    const FaceCluster& f = clusters[i];
    if (std::abs(f.normal.z()) > 0.0872) continue;  // jaws close horizontally
    for (std::size_t j = 0; j < clusters.size(); ++j) {
      const FaceCluster& g = clusters[j];
      if (j == i || f.normal.dot(g.normal) > -kParallel) continue;
      const double width = f.offset + g.offset;  // g's offset is along -normal
      if (width <= 0 || width < q.min_width || width > q.max_width) continue;
      const double area = std::min(f.area, g.area);
      if (best && area <= best->area) continue;
      // The jaws come down outside both faces, at the faces' mid-height.
      const Vec3 mid = 0.5 * (f.centroid + g.centroid);
      const double top = b.max.z() + q.clearance + 1.0;
      bool reachable = true;
      for (const double side : {1.0, -1.0}) {
        const Vec3 jaw = mid + side * (0.5 * width + q.clearance) * f.normal;
        reachable = reachable && Clear(q, Vec3(jaw.x(), jaw.y(), top), Vec3(0, 0, -1), top - mid.z());
      }
      if (!reachable) continue;
      best = FoundGrasp{"parallel_jaw", f.normal, mid, width, area};
    }
  }
  return best;
}

std::optional<FoundGrasp> FindVacuumGrasp(const GraspQuery& q) {
  const std::vector<FaceCluster> clusters = Clusters(*q.part);
  const Bounds b = q.part->bounds();
  std::optional<FoundGrasp> best;
  for (const FaceCluster& f : clusters) {
    if (f.normal.z() < kParallel || f.area < q.min_face_area) continue;
    if (best && f.area <= best->area) continue;
    // The cup goes on the face: the face triangle nearest the face's centroid (on a ring,
    // the centroid is in the hole).
    double nearest = std::numeric_limits<double>::infinity();
    Vec3 cup = f.centroid;
    for (std::uint32_t t : f.triangles) {
      const Triangle& tri = q.part->triangles[t];
      const Vec3 c = (q.part->vertices[tri[0]] + q.part->vertices[tri[1]] + q.part->vertices[tri[2]]) / 3.0;
      const double d = (c - f.centroid).squaredNorm();
      if (d < nearest) {
        nearest = d;
        cup = c;
      }
    }
    const double top = b.max.z() + q.clearance + 1.0;
    if (!Clear(q, Vec3(cup.x(), cup.y(), top), Vec3(0, 0, -1), top - cup.z() - 1e-9)) continue;
    best = FoundGrasp{"vacuum", f.normal, cup, 0.0, f.area};
  }
  return best;
}

}  // namespace archimedes::robot
