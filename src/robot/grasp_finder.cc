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

std::vector<GraspCandidate> GraspCandidates(const TriangleMesh& part, int self,
                                            const std::vector<const kernels::TriangleScene*>& scenes,
                                            const std::string& gripper, double min_width, double max_width) {
  const std::vector<FaceCluster> clusters = Clusters(part);
  const Bounds b = part.bounds();
  const double clearance = 0.05 * b.diagonal();
  const double top = b.max.z() + clearance + 1.0;
  auto blockers_of = [&](const std::vector<std::pair<Vec3, double>>& rays) {
    std::vector<int> out;
    for (int p = 0; p < static_cast<int>(scenes.size()); ++p) {
      if (p == self || !scenes[p]) continue;
      for (const auto& [from, length] : rays) {
        if (scenes[p]->FirstHit(from, Vec3(0, 0, -1), 0.0, length).hit) {
          out.push_back(p);
          break;
        }
      }
    }
    return out;
  };
  std::vector<GraspCandidate> out;
  if (gripper == "vacuum") {
    for (const FaceCluster& f : clusters) {
      if (f.normal.z() < kParallel || f.area < 0.05 * b.size().x() * b.size().y()) continue;
      double nearest = std::numeric_limits<double>::infinity();
      Vec3 cup = f.centroid;
      for (std::uint32_t t : f.triangles) {
        const Triangle& tri = part.triangles[t];
        const Vec3 c = (part.vertices[tri[0]] + part.vertices[tri[1]] + part.vertices[tri[2]]) / 3.0;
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
    if (std::abs(f.normal.z()) > 0.0872) continue;
    for (std::size_t j = 0; j < clusters.size(); ++j) {
      const FaceCluster& g = clusters[j];
      if (j == i || f.normal.dot(g.normal) > -kParallel) continue;
      double outer = -std::numeric_limits<double>::infinity(), inner = std::numeric_limits<double>::infinity();
      for (std::uint32_t t : f.triangles) {
        for (std::uint32_t k : part.triangles[t]) outer = std::max(outer, part.vertices[k].dot(f.normal));
      }
      for (std::uint32_t t : g.triangles) {
        for (std::uint32_t k : part.triangles[t]) inner = std::min(inner, part.vertices[k].dot(f.normal));
      }
      const double width = outer - inner;
      if (width <= 0 || width < min_width || width > max_width) continue;
      const Vec3 mid = 0.5 * (f.centroid + g.centroid);
      std::vector<std::pair<Vec3, double>> rays;
      for (const double side : {1.0, -1.0}) {
        const Vec3 jaw = mid + side * (0.5 * width + clearance) * f.normal;
        rays.push_back({Vec3(jaw.x(), jaw.y(), top), top - mid.z()});
      }
      out.push_back({FoundGrasp{"parallel_jaw", f.normal, mid, width, std::min(f.area, g.area)}, blockers_of(rays)});
    }
  }
  return out;
}

std::string GraspLabel(const FoundGrasp& g) {
  if (g.kind.empty()) return "";
  if (g.kind == "vacuum") return fmt::format("vacuum at ({:.4f}, {:.4f})", g.point.x() + 0.0, g.point.y() + 0.0);
  return fmt::format("{} {:.4f} across ({:.3g}, {:.3g}, {:.3g})", g.kind, g.width, g.normal.x() + 0.0,
                     g.normal.y() + 0.0, g.normal.z() + 0.0);
}

std::vector<std::vector<GraspCandidate>> ComputeGraspCandidates(const GraspOptionsInput& input,
                                                                const kernels::EmbreeDevice& device,
                                                                int orientation) {
  std::vector<TriangleMesh> meshes;
  for (const TriangleMesh* m : input.meshes) {
    TriangleMesh copy = *m;
    if (orientation) {
      for (Vec3& v : copy.vertices) v = Vec3(v.x(), -v.y(), -v.z());  // a rotation: windings stay
    }
    meshes.push_back(std::move(copy));
  }
  std::vector<std::unique_ptr<kernels::TriangleScene>> owned;
  std::vector<const kernels::TriangleScene*> scenes;
  for (const TriangleMesh& m : meshes) {
    owned.push_back(std::make_unique<kernels::TriangleScene>(device, m.vertices, m.triangles));
    scenes.push_back(owned.back().get());
  }
  std::vector<std::vector<GraspCandidate>> out(meshes.size());
  for (std::size_t p = 0; p < meshes.size(); ++p) {
    const std::string& gripper = input.gripper_of_part[p];
    if (gripper.empty()) {
      out[p].push_back(GraspCandidate{});  // no gripper declared: nothing to check
      continue;
    }
    double lo = 0, hi = std::numeric_limits<double>::infinity();
    if (input.workcell) {
      if (const WorkcellEntry* e = input.workcell->Find(gripper, "grip_minimum"); e && e->length) lo = *e->length;
      if (const WorkcellEntry* e = input.workcell->Find(gripper, "grip_maximum"); e && e->length) hi = *e->length;
    }
    out[p] = GraspCandidates(meshes[p], static_cast<int>(p), scenes, gripper, lo, hi);
  }
  return out;
}

GraspTable FindPlanGrasps(const std::vector<PlanOperation>& plan, const std::vector<std::string>& names,
                          const std::vector<const TriangleMesh*>& meshes, const Workcell& workcell,
                          const kernels::EmbreeDevice& device, const std::string& plan_file) {
  // The parts as the cell holds them, upright and inverted (180 degrees about x).
  std::vector<TriangleMesh> upright, inverted;
  for (const TriangleMesh* m : meshes) {
    upright.push_back(*m);
    TriangleMesh flipped = *m;
    for (Vec3& v : flipped.vertices) v = Vec3(v.x(), -v.y(), -v.z());  // a rotation: windings stay
    inverted.push_back(std::move(flipped));
  }
  std::vector<std::unique_ptr<kernels::TriangleScene>> scenes[2];
  for (int o = 0; o < 2; ++o) {
    for (const TriangleMesh& m : o ? inverted : upright) {
      scenes[o].push_back(std::make_unique<kernels::TriangleScene>(device, m.vertices, m.triangles));
    }
  }
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < names.size(); ++i) index[names[i]] = static_cast<int>(i);
  bool flipped = std::count_if(plan.begin(), plan.end(), [](const PlanOperation& op) { return op.verb == PlanVerb::kInvert; }) % 2;
  GraspTable table;
  table.file = "auto";
  std::vector<int> present;
  for (const PlanOperation& op : plan) {
    if (op.verb == PlanVerb::kInvert) flipped = !flipped;
    if (op.verb != PlanVerb::kMate) continue;
    const auto it = index.find(op.moving.front());
    if (it == index.end()) throw InputError(plan_file, op.line, fmt::format("the plan names '{}', which is not a part", op.moving.front()));
    const int part = it->second;
    GraspQuery q;
    q.part = &(flipped ? inverted : upright)[part];
    for (int p : present) q.obstacles.push_back(scenes[flipped][p].get());
    const Bounds b = q.part->bounds();
    q.clearance = 0.05 * b.diagonal();
    q.min_face_area = 0.05 * b.size().x() * b.size().y();
    const WorkcellEntry* low = workcell.Find(op.gripper, "grip_minimum");
    const WorkcellEntry* high = workcell.Find(op.gripper, "grip_maximum");
    if (low && low->length) q.min_width = *low->length;
    if (high && high->length) q.max_width = *high->length;
    const std::optional<FoundGrasp> found = op.gripper == "vacuum" ? FindVacuumGrasp(q) : FindParallelJawGrasp(q);
    if (!found) {
      throw InputError(plan_file, op.line,
                       fmt::format("no feasible {} grasp for '{}' with the parts present at this step ({})",
                                   op.gripper.empty() ? "parallel_jaw" : op.gripper, names[part], op.text));
    }
    Grasp g;
    g.part = names[part];
    g.gripper = op.gripper.empty() ? found->kind : op.gripper;
    g.width = found->width;
    const Vec3 centre = (b.min + b.max) / 2;
    g.offset = Vec3(found->point.x() - centre.x(), found->point.y() - centre.y(), 0);
    g.where = SourceLocation{plan_file, op.line};
    table.entries.push_back(std::move(g));
    for (const std::string& n : op.moving) {
      if (const auto m = index.find(n); m != index.end()) present.push_back(m->second);
    }
  }
  return table;
}

}  // namespace archimedes::robot
