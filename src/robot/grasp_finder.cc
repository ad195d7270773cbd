#include "archimedes/robot/grasp_finder.h"

#include "archimedes/planning/orientation.h"

#include <memory>

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "archimedes/core/error.h"
#include "archimedes/robot/program.h"
#include <Eigen/Geometry>
#include <cmath>

namespace archimedes::robot {

namespace {

constexpr double kParallel = 0.9962;  // cos 5 degrees

struct FaceCluster {
  Vec3 normal = Vec3::Zero();  // area-weighted, unit
  double area = 0.0;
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
      clusters.push_back(FaceCluster{n, 0, Vec3::Zero(), {}});
      it = clusters.end() - 1;
    }
    const double total = it->area + area;
    it->normal = (it->normal * it->area + n * area).normalized();
    it->centroid = (it->centroid * it->area + c * area) / total;
    it->area = total;
    it->triangles.push_back(t);
  }
  return clusters;
}

// The lowest and highest points of a face cluster.
std::pair<double, double> HeightRange(const TriangleMesh& mesh, const FaceCluster& face) {
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (std::uint32_t t : face.triangles) {
    for (std::uint32_t k : mesh.triangles[t]) {
      low = std::min(low, mesh.vertices[k].z());
      high = std::max(high, mesh.vertices[k].z());
    }
  }
  return {low, high};
}

// Every grasp of the query's part of one kind, each with the obstacles (indices into
// q.obstacles; null entries are skipped) that would be in the gripper's way.
std::vector<GraspCandidate> Candidates(const GraspQuery& q, bool vacuum) {
  const std::vector<FaceCluster> clusters = Clusters(*q.part);
  const Bounds b = q.part->bounds();
  const double top = b.max.z() + q.clearance + 1.0;
  // Obstacles hit by any of the rays going straight down from `top` for their lengths.
  auto blockers_of = [&](const std::vector<std::pair<Vec3, double>>& rays) {
    std::vector<int> out;
    for (int p = 0; p < static_cast<int>(q.obstacles.size()); ++p) {
      if (!q.obstacles[p]) continue;
      for (const auto& [from, length] : rays) {
        if (q.obstacles[p]->FirstHit(from, Vec3(0, 0, -1), 0.0, length).hit) {
          out.push_back(p);
          break;
        }
      }
    }
    return out;
  };
  std::vector<GraspCandidate> out;
  if (vacuum) {
    for (const FaceCluster& f : clusters) {
      if (f.normal.z() < kParallel || f.area < q.min_face_area) continue;
      // The cup goes on the face: the face triangle nearest the face's centroid (on a ring,
      // the centroid is in the hole).
      double nearest = std::numeric_limits<double>::infinity();
      Vec3 cup = f.centroid;
      for (std::uint32_t t : f.triangles) {
        const Triangle& tri = q.part->triangles[t];
        const Vec3 c = (q.part->vertices[tri[0]] + q.part->vertices[tri[1]] + q.part->vertices[tri[2]]) / 3.0;
        if ((c - f.centroid).squaredNorm() < nearest) {
          nearest = (c - f.centroid).squaredNorm();
          cup = c;
        }
      }
      out.push_back({FoundGrasp{"vacuum", f.normal, cup, 0.0, f.area},
                     blockers_of({{Vec3(cup.x(), cup.y(), top), top - cup.z() - 1e-9}})});
    }
    return out;
  }
  std::vector<GraspCandidate> top_grasps;  // after the mid-height ones
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    const FaceCluster& f = clusters[i];
    if (std::abs(f.normal.z()) > 0.0872) continue;  // jaws close horizontally
    for (std::size_t j = 0; j < clusters.size(); ++j) {
      const FaceCluster& g = clusters[j];
      if (j == i || f.normal.dot(g.normal) > -kParallel) continue;
      // The jaws touch the outermost points of the two faces along the jaw axis.
      double outer = -std::numeric_limits<double>::infinity(), inner = std::numeric_limits<double>::infinity();
      for (std::uint32_t t : f.triangles) {
        for (std::uint32_t k : q.part->triangles[t]) outer = std::max(outer, q.part->vertices[k].dot(f.normal));
      }
      for (std::uint32_t t : g.triangles) {
        for (std::uint32_t k : q.part->triangles[t]) inner = std::min(inner, q.part->vertices[k].dot(f.normal));
      }
      const double width = outer - inner;
      if (width <= 0 || width < q.min_width || width > q.max_width) continue;
      // The jaws come down outside both faces, to the faces' mid-height; on a long part also
      // just into the top of the faces (a rod is held by its end when the rest is inside).
      const Vec3 mid = 0.5 * (f.centroid + g.centroid);
      const auto grasp_at = [&](const Vec3& at, bool near_top) {
        std::vector<std::pair<Vec3, double>> rays;
        for (const double side : {1.0, -1.0}) {
          const Vec3 jaw = at + side * (0.5 * width + q.clearance) * f.normal;
          rays.push_back({Vec3(jaw.x(), jaw.y(), top), top - at.z()});
        }
        FoundGrasp grasp{"parallel_jaw", f.normal, at, width, std::min(f.area, g.area)};
        grasp.near_top = near_top;
        return GraspCandidate{grasp, blockers_of(rays)};
      };
      out.push_back(grasp_at(mid, false));
      const auto [f_low, f_high] = HeightRange(*q.part, f);
      const auto [g_low, g_high] = HeightRange(*q.part, g);
      const double high = std::min(f_high, g_high), low = std::max(f_low, g_low);
      const double depth = std::min(0.5 * (high - low), std::max(width, q.clearance));
      if (high - depth > mid.z() + q.clearance) top_grasps.push_back(grasp_at(Vec3(mid.x(), mid.y(), high - depth), true));
    }
  }
  out.insert(out.end(), top_grasps.begin(), top_grasps.end());
  return out;
}

// The free candidate with the largest face.
std::optional<FoundGrasp> Best(const std::vector<GraspCandidate>& candidates) {
  std::optional<FoundGrasp> best;
  for (const GraspCandidate& c : candidates) {
    if (c.blockers.empty() && (!best || c.grasp.area > best->area)) best = c.grasp;
  }
  return best;
}

// The part as the cell holds it; turning is a rotation, so windings stay outward.
TriangleMesh Oriented(const TriangleMesh& mesh, int orientation) {
  TriangleMesh copy = mesh;
  for (Vec3& v : copy.vertices) v = planning::InOrientation(v, orientation);
  return copy;
}

}  // namespace

std::optional<FoundGrasp> FindParallelJawGrasp(const GraspQuery& q) { return Best(Candidates(q, false)); }
std::optional<FoundGrasp> FindVacuumGrasp(const GraspQuery& q) { return Best(Candidates(q, true)); }

std::vector<GraspCandidate> GraspCandidates(const TriangleMesh& part, int self,
                                            const std::vector<const kernels::TriangleScene*>& scenes,
                                            const std::string& gripper, double min_width, double max_width) {
  const Bounds b = part.bounds();
  GraspQuery q;
  q.part = &part;
  q.obstacles = scenes;
  if (self >= 0 && self < static_cast<int>(q.obstacles.size())) q.obstacles[self] = nullptr;
  q.min_width = min_width;
  q.max_width = max_width;
  q.clearance = 0.05 * b.diagonal();
  q.min_face_area = 0.05 * b.size().x() * b.size().y();
  return Candidates(q, gripper == "vacuum");
}

std::string GraspLabel(const FoundGrasp& g) {
  if (g.kind.empty()) return "";
  if (g.kind == "vacuum") return fmt::format("vacuum at ({:.4f}, {:.4f})", g.point.x() + 0.0, g.point.y() + 0.0);
  return fmt::format("{} {:.4f} across ({:.3g}, {:.3g}, {:.3g}){}", g.kind, g.width, g.normal.x() + 0.0,
                     g.normal.y() + 0.0, g.normal.z() + 0.0, g.near_top ? " near the top" : "");
}

namespace {

// The parts as the cell holds them, with a scene each.
struct OrientedParts {
  std::vector<TriangleMesh> meshes;
  std::vector<std::unique_ptr<kernels::TriangleScene>> owned;
  std::vector<const kernels::TriangleScene*> scenes;
};

OrientedParts Orient(const std::vector<const TriangleMesh*>& meshes, int orientation,
                     const kernels::EmbreeDevice& device) {
  OrientedParts out;
  for (const TriangleMesh* m : meshes) out.meshes.push_back(Oriented(*m, orientation));
  for (const TriangleMesh& m : out.meshes) {
    out.owned.push_back(std::make_unique<kernels::TriangleScene>(device, m.vertices, m.triangles));
    out.scenes.push_back(out.owned.back().get());
  }
  return out;
}

// The jaw opening the workcell file allows a gripper (unbounded where it says nothing).
std::pair<double, double> GripRange(const Workcell* workcell, const std::string& gripper) {
  double lo = 0, hi = std::numeric_limits<double>::infinity();
  if (workcell) {
    if (const WorkcellEntry* e = workcell->Find(gripper, "grip_minimum"); e && e->length) lo = *e->length;
    if (const WorkcellEntry* e = workcell->Find(gripper, "grip_maximum"); e && e->length) hi = *e->length;
  }
  return {lo, hi};
}

}  // namespace

std::vector<std::vector<GraspCandidate>> ComputeGraspCandidates(const GraspOptionsInput& input,
                                                                const kernels::EmbreeDevice& device,
                                                                int orientation) {
  const OrientedParts parts = Orient(input.meshes, orientation, device);
  std::vector<std::vector<GraspCandidate>> out(parts.meshes.size());
  for (std::size_t p = 0; p < parts.meshes.size(); ++p) {
    const std::string& gripper = input.gripper_of_part[p];
    if (gripper.empty()) {
      out[p].push_back(GraspCandidate{});  // no gripper declared: nothing to check
      continue;
    }
    const auto [lo, hi] = GripRange(input.workcell, gripper);
    out[p] = GraspCandidates(parts.meshes[p], static_cast<int>(p), parts.scenes, gripper, lo, hi);
  }
  return out;
}

GraspTable FindPlanGrasps(const std::vector<PlanOperation>& plan, const std::vector<std::string>& names,
                          const std::vector<const TriangleMesh*>& meshes, const Workcell& workcell,
                          const kernels::EmbreeDevice& device, const std::string& plan_file) {
  const std::vector<int> orientations = PlanOrientations(plan, plan_file);
  std::map<int, OrientedParts> oriented;  // built for the orientations the plan uses
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < names.size(); ++i) index[names[i]] = static_cast<int>(i);
  GraspTable table;
  table.file = "auto";
  std::vector<bool> present(names.size(), false);
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const PlanOperation& op = plan[i];
    if (op.verb != PlanVerb::kMate) continue;
    const auto it = index.find(op.moving.front());
    if (it == index.end()) throw InputError(plan_file, op.line, fmt::format("the plan names '{}', which is not a part", op.moving.front()));
    const int part = it->second;
    auto [slot, fresh] = oriented.try_emplace(orientations[i]);
    if (fresh) slot->second = Orient(meshes, orientations[i], device);
    const OrientedParts& cell = slot->second;
    // Only the parts present can be in the way.
    std::vector<const kernels::TriangleScene*> obstacles(names.size(), nullptr);
    for (std::size_t p = 0; p < names.size(); ++p) {
      if (present[p]) obstacles[p] = cell.scenes[p];
    }
    const std::string gripper = op.gripper.empty() ? "parallel_jaw" : op.gripper;
    const auto [lo, hi] = GripRange(&workcell, op.gripper);
    const std::optional<FoundGrasp> found = Best(GraspCandidates(cell.meshes[part], part, obstacles, gripper, lo, hi));
    if (!found) {
      throw InputError(plan_file, op.line,
                       fmt::format("no feasible {} grasp for '{}' with the parts present at this step ({})",
                                   gripper, names[part], op.text));
    }
    const Bounds b = cell.meshes[part].bounds();
    Grasp g;
    g.part = names[part];
    g.gripper = gripper;
    g.width = found->width;
    const Vec3 centre = (b.min + b.max) / 2;
    g.offset = Vec3(found->point.x() - centre.x(), found->point.y() - centre.y(), 0);
    g.where = SourceLocation{plan_file, op.line};
    table.entries.push_back(std::move(g));
    for (const std::string& n : op.moving) {
      if (const auto m = index.find(n); m != index.end()) present[m->second] = true;
    }
  }
  return table;
}

}  // namespace archimedes::robot
