#include "archimedes/robot/grasp_finder.h"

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
      // The jaws come down outside both faces, to the faces' mid-height.
      const Vec3 mid = 0.5 * (f.centroid + g.centroid);
      std::vector<std::pair<Vec3, double>> rays;
      for (const double side : {1.0, -1.0}) {
        const Vec3 jaw = mid + side * (0.5 * width + q.clearance) * f.normal;
        rays.push_back({Vec3(jaw.x(), jaw.y(), top), top - mid.z()});
      }
      out.push_back({FoundGrasp{"parallel_jaw", f.normal, mid, width, std::min(f.area, g.area)}, blockers_of(rays)});
    }
  }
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

// The part as the cell holds it; inverting is a rotation, so windings stay outward.
TriangleMesh Oriented(const TriangleMesh& mesh, bool inverted) {
  TriangleMesh copy = mesh;
  if (inverted) {
    for (Vec3& v : copy.vertices) v = Vec3(v.x(), -v.y(), -v.z());
  }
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
  return fmt::format("{} {:.4f} across ({:.3g}, {:.3g}, {:.3g})", g.kind, g.width, g.normal.x() + 0.0,
                     g.normal.y() + 0.0, g.normal.z() + 0.0);
}

namespace {

// The parts as the cell holds them, with a scene each.
struct OrientedParts {
  std::vector<TriangleMesh> meshes;
  std::vector<std::unique_ptr<kernels::TriangleScene>> owned;
  std::vector<const kernels::TriangleScene*> scenes;
};

OrientedParts Orient(const std::vector<const TriangleMesh*>& meshes, bool inverted,
                     const kernels::EmbreeDevice& device) {
  OrientedParts out;
  for (const TriangleMesh* m : meshes) out.meshes.push_back(Oriented(*m, inverted));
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
  const OrientedParts parts = Orient(input.meshes, orientation != 0, device);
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
  const OrientedParts oriented[2] = {Orient(meshes, false, device), Orient(meshes, true, device)};
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < names.size(); ++i) index[names[i]] = static_cast<int>(i);
  bool flipped = std::count_if(plan.begin(), plan.end(), [](const PlanOperation& op) { return op.verb == PlanVerb::kInvert; }) % 2;
  GraspTable table;
  table.file = "auto";
  std::vector<bool> present(names.size(), false);
  for (const PlanOperation& op : plan) {
    if (op.verb == PlanVerb::kInvert) flipped = !flipped;
    if (op.verb != PlanVerb::kMate) continue;
    const auto it = index.find(op.moving.front());
    if (it == index.end()) throw InputError(plan_file, op.line, fmt::format("the plan names '{}', which is not a part", op.moving.front()));
    const int part = it->second;
    const OrientedParts& cell = oriented[flipped ? 1 : 0];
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
