#include "archimedes/kernels/contacts.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <unordered_map>

#include "archimedes/kernels/directions.h"
#include "archimedes/kernels/polygon.h"
#include "archimedes/kernels/triangle_samples.h"

namespace archimedes::kernels {

const char* ContactTypeName(ContactType type) {
  switch (type) {
    case ContactType::kPlanePlane: return "plane-plane";
    case ContactType::kPlaneCylinder: return "plane-cylinder";
    case ContactType::kPlaneSphere: return "plane-sphere";
    case ContactType::kCylinderCylinder: return "cylinder-cylinder";
    case ContactType::kOther: return "other";
    case ContactType::kConeCone: return "cone-cone";
    case ContactType::kSphereSphere: return "sphere-sphere";
    case ContactType::kTorusTorus: return "torus-torus";
  }
  return "other";
}

ContactType CoincidentSurfaces(const AnalyticSurface& a, const AnalyticSurface& b,
                               double tolerance, double angle) {
  using Kind = AnalyticSurface::Kind;
  if (a.kind != b.kind) return ContactType::kOther;
  const double cos_angle = std::cos(angle);
  const bool parallel = std::abs(a.axis.dot(b.axis)) >= cos_angle;
  // Distance from b's origin to a's axis line.
  const Vec3 offset = b.origin - a.origin;
  const double off_axis = (offset - offset.dot(a.axis) * a.axis).norm();
  switch (a.kind) {
    case Kind::kPlane:
      return parallel && std::abs(offset.dot(a.axis)) <= tolerance ? ContactType::kPlanePlane
                                                                    : ContactType::kOther;
    case Kind::kCylinder:
      return parallel && off_axis <= tolerance && std::abs(a.radius - b.radius) <= tolerance
                 ? ContactType::kCylinderCylinder
                 : ContactType::kOther;
    case Kind::kCone: {
      if (!(a.axis.dot(b.axis) >= cos_angle) || off_axis > tolerance ||
          std::abs(a.half_angle - b.half_angle) > angle) {
        return ContactType::kOther;
      }
      // a's radius where b's is b.radius, compared across the surface (normal to it).
      const double radius_there = a.radius + offset.dot(a.axis) * std::tan(a.half_angle);
      return std::abs(radius_there - b.radius) * std::cos(a.half_angle) <= tolerance
                 ? ContactType::kConeCone
                 : ContactType::kOther;
    }
    case Kind::kSphere:
      return offset.norm() <= tolerance && std::abs(a.radius - b.radius) <= tolerance
                 ? ContactType::kSphereSphere
                 : ContactType::kOther;
    case Kind::kTorus:
      return parallel && offset.norm() <= tolerance && std::abs(a.radius - b.radius) <= tolerance &&
                     std::abs(a.minor_radius - b.minor_radius) <= tolerance
                 ? ContactType::kTorusTorus
                 : ContactType::kOther;
    case Kind::kOther: break;
  }
  return ContactType::kOther;
}

namespace {

struct Sample {
  Vec3 point;
  Vec3 normal_a;  // a's outward normal: from a into b
  Vec3 normal_b;  // b's outward normal
  double area;
  std::uint32_t triangle_a, triangle_b;
};

// Samples `surface` in `box`, keeping points within tolerance of `other` whose normals oppose.
void Collect(const TriangleScene& surface, const TriangleScene& other, const Bounds& box,
             double spacing, const ContactRequest& request, bool surface_is_a,
             AreaSamplePatterns& patterns, std::vector<Sample>& out) {
  const auto v = surface.vertices();
  const double cos_opposed = std::cos(request.opposed_angle);
  const auto triangles = surface.triangles();
  for (std::uint32_t ti = 0; ti < triangles.size(); ++ti) {
    const Triangle& t = triangles[ti];
    Bounds tb;
    for (std::uint32_t i : t) tb.Extend(v[i]);
    if (!tb.Overlaps(box)) continue;
    const Vec3& n = surface.normals()[ti];
    if (n.isZero()) continue;
    ForEachAreaSample(v[t[0]], v[t[1]], v[t[2]], spacing, patterns,
                      [&](const Vec3& p, double area) {
                        if (!box.Contains(p)) return;
                        const ClosestPoint q = other.Closest(p, request.tolerance);
                        if (!q.found) return;
                        const Vec3& m = other.normals()[q.triangle];
                        if (n.dot(m) > -cos_opposed) return;
                        if (surface_is_a) {
                          out.push_back({p, n, m, area, ti, q.triangle});
                        } else {
                          out.push_back({q.point, m, n, area, q.triangle, ti});
                        }
                      });
  }
}

// The corners of the region of a's triangle `ta` that lies over b's triangle `tb` (seen along
// ta's normal) and within `tolerance` of it: where that facet pair touches, to its edges.
void AddPairRegionCorners(const TriangleScene& a, std::uint32_t ta, const TriangleScene& b,
                          std::uint32_t tb, double tolerance, std::vector<Vec3>& out) {
  const Vec3& na = a.normals()[ta];
  const Vec3& nb = b.normals()[tb];
  const double facing = std::abs(na.dot(nb));
  if (!(facing > 0)) return;
  Vec3 u, v;
  OrthonormalFrame(na, u, v);
  const auto va = a.vertices();
  const auto vb = b.vertices();
  const Vec3& origin = va[a.triangles()[ta][0]];
  const auto plane = [&](const Vec3& p) {
    return Eigen::Vector2d((p - origin).dot(u), (p - origin).dot(v));
  };
  SmallPolygon polygon;
  for (std::uint32_t i : a.triangles()[ta]) polygon.vertex[polygon.size++] = plane(va[i]);
  Eigen::Vector2d corner[3];
  for (int k = 0; k < 3; ++k) corner[k] = plane(vb[b.triangles()[tb][k]]);
  if (Turn(corner) == 0) return;
  for (const Affine2& side : InnerSides(corner)) {
    if (polygon.size > 0) ClipPolygon(polygon, side);
  }
  // The distance along ta's normal to tb's plane, within the tolerance either way.
  const Vec3& on_b = vb[b.triangles()[tb][0]];
  const double height = nb.dot(origin - on_b);
  const double gx = nb.dot(u), gy = nb.dot(v);
  if (polygon.size > 0) ClipPolygon(polygon, {tolerance * facing - height, -gx, -gy});
  if (polygon.size > 0) ClipPolygon(polygon, {tolerance * facing + height, gx, gy});
  for (int i = 0; i < polygon.size; ++i) {
    out.push_back(origin + polygon.vertex[i].x() * u + polygon.vertex[i].y() * v);
  }
}

// Clusters past this many are found through a grid rather than a scan (see ClusterNormals).
constexpr std::size_t kClusterScanLimit = 32;

// The clusters' normals in a grid over their (x, y), with cells one chord of the cluster angle
// wide: every cluster within the angle of a normal lies in the 3 x 3 cells around it.
class ClusterGrid {
 public:
  explicit ClusterGrid(double cos_cluster) {
    // Widened past the rounding of unit normals' dot products; at most 1,024 cells a side (any
    // cell at least a chord wide will do).
    cell_ = std::max(2 * std::sqrt(std::max(0.0, 0.5 * (1 - cos_cluster))) * (1 + 1e-6) + 1e-12,
                     2.0 / 1023);
    side_ = static_cast<int>(std::ceil(2.0 / cell_)) + 1;
    head_.assign(static_cast<std::size_t>(side_) * side_, -1);
    tail_.assign(head_.size(), -1);
  }
  void Insert(int i, const Vec3& n) {
    const std::size_t cell = static_cast<std::size_t>(Cell(n.x())) * side_ + Cell(n.y());
    next_.resize(static_cast<std::size_t>(i) + 1, -1);
    (tail_[cell] < 0 ? head_[cell] : next_[tail_[cell]]) = i;
    tail_[cell] = i;
  }
  // The least index of a cluster within the angle of n, or -1.
  int First(std::span<const NormalCluster> clusters, const Vec3& n, double cos_cluster) const {
    int best = -1;
    const int cx = Cell(n.x()), cy = Cell(n.y());
    for (int x = std::max(0, cx - 1); x <= std::min(side_ - 1, cx + 1); ++x) {
      for (int y = std::max(0, cy - 1); y <= std::min(side_ - 1, cy + 1); ++y) {
        // Each cell's list ascends, so its first match is its least.
        for (int i = head_[static_cast<std::size_t>(x) * side_ + y];
             i >= 0 && (best < 0 || i < best); i = next_[i]) {
          if (clusters[i].normal.dot(n) >= cos_cluster) {
            best = i;
            break;
          }
        }
      }
    }
    return best;
  }

 private:
  int Cell(double coordinate) const {
    return std::clamp(static_cast<int>(std::floor((coordinate + 1) / cell_)), 0, side_ - 1);
  }
  double cell_;
  int side_;
  std::vector<int> head_, tail_, next_;  // per cell, a list of clusters in ascending order
};

// Union-find over sample indices.
struct Groups {
  std::vector<int> parent;
  explicit Groups(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void Join(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

SurfaceKind Classify(const std::vector<Vec3>& normals, const std::vector<double>& weights,
                     const std::vector<Vec3>& points, Vec3& axis) {
  constexpr double kFlat = 0.0523;  // 3 degrees
  Vec3 mean = Vec3::Zero();
  for (std::size_t i = 0; i < normals.size(); ++i) mean += weights[i] * normals[i];
  if (mean.norm() > 0) mean.normalize();
  double worst = 0;
  for (const Vec3& n : normals) worst = std::max(worst, std::acos(std::clamp(n.dot(mean), -1.0, 1.0)));
  if (worst <= kFlat && mean.norm() > 0) return SurfaceKind::kPlane;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  double total = 0;
  for (std::size_t i = 0; i < normals.size(); ++i) {
    scatter += weights[i] * normals[i] * normals[i].transpose();
    total += weights[i];
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter / std::max(total, 1e-300));
  // All normals nearly perpendicular to one axis: a cylinder (or cone-free revolution).
  double off_axis = 0;
  for (const Vec3& n : normals) off_axis = std::max(off_axis, std::abs(n.dot(eig.eigenvectors().col(0))));
  if (off_axis <= std::sin(kFlat)) {
    axis = CanonicalAxis(eig.eigenvectors().col(0).normalized());
    return SurfaceKind::kCylinder;
  }
  // Normal lines through a common centre: a sphere. Least-squares point nearest every line.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Vec3 rhs = Vec3::Zero();
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const Eigen::Matrix3d proj = Eigen::Matrix3d::Identity() - normals[i] * normals[i].transpose();
    A += proj;
    rhs += proj * points[i];
  }
  const Vec3 centre = A.ldlt().solve(rhs);
  double radius = 0, spread = 0;
  for (const Vec3& p : points) radius += (p - centre).norm();
  radius /= std::max<std::size_t>(1, points.size());
  for (const Vec3& p : points) spread = std::max(spread, std::abs((p - centre).norm() - radius));
  if (std::isfinite(radius) && radius > 0 && spread <= 0.05 * radius) return SurfaceKind::kSphere;
  return SurfaceKind::kOther;
}

ContactType PairType(SurfaceKind a, SurfaceKind b) {
  if (a > b) std::swap(a, b);
  if (a == SurfaceKind::kPlane && b == SurfaceKind::kPlane) return ContactType::kPlanePlane;
  if (a == SurfaceKind::kPlane && b == SurfaceKind::kCylinder) return ContactType::kPlaneCylinder;
  if (a == SurfaceKind::kPlane && b == SurfaceKind::kSphere) return ContactType::kPlaneSphere;
  if (a == SurfaceKind::kCylinder && b == SurfaceKind::kCylinder) return ContactType::kCylinderCylinder;
  return ContactType::kOther;
}

SurfaceKind KindOf(AnalyticSurface::Kind kind) {
  switch (kind) {
    case AnalyticSurface::Kind::kPlane: return SurfaceKind::kPlane;
    case AnalyticSurface::Kind::kCylinder: return SurfaceKind::kCylinder;
    case AnalyticSurface::Kind::kCone: return SurfaceKind::kCone;
    case AnalyticSurface::Kind::kSphere: return SurfaceKind::kSphere;
    case AnalyticSurface::Kind::kTorus: return SurfaceKind::kTorus;
    case AnalyticSurface::Kind::kOther: break;
  }
  return SurfaceKind::kOther;
}

// A patch whose face pairs (each with a twentieth of its area or more) all lie on one exact
// surface takes its type, kinds and axis from the B-rep.
void ClassifyFromSurfaces(const std::vector<Sample>& samples, const std::vector<int>& indices,
                          const ContactRequest& request, ContactPatch& patch) {
  if (request.surface_of_a.empty() || request.surface_of_b.empty()) return;
  std::map<std::pair<std::int32_t, std::int32_t>, double> area;
  double total = 0;
  for (int i : indices) {
    const Sample& s = samples[i];
    area[{request.surface_of_a[s.triangle_a], request.surface_of_b[s.triangle_b]}] += s.area;
    total += s.area;
  }
  std::pair<std::int32_t, std::int32_t> main{-1, -1};
  double main_area = -1;
  for (const auto& [faces, a] : area) {
    if (a < 0.05 * total) continue;
    if (faces.first < 0 || faces.second < 0) return;
    const AnalyticSurface& sa = request.surfaces_a[faces.first];
    const AnalyticSurface& sb = request.surfaces_b[faces.second];
    const ContactType type = CoincidentSurfaces(sa, sb, request.tolerance, request.surface_angle);
    if (type == ContactType::kOther) return;
    if (main.first >= 0) {
      const AnalyticSurface& ma = request.surfaces_a[main.first];
      if (CoincidentSurfaces(ma, sa, request.tolerance, request.surface_angle) != type) return;
    }
    if (a > main_area) {
      main = faces;
      main_area = a;
    }
  }
  if (main.first < 0) return;
  patch.exact = true;
  patch.type = CoincidentSurfaces(request.surfaces_a[main.first], request.surfaces_b[main.second],
                                  request.tolerance, request.surface_angle);
  patch.surface = request.surfaces_a[main.first];
}

ContactType CoincidentType(AnalyticSurface::Kind kind) {
  switch (kind) {
    case AnalyticSurface::Kind::kPlane: return ContactType::kPlanePlane;
    case AnalyticSurface::Kind::kCylinder: return ContactType::kCylinderCylinder;
    case AnalyticSurface::Kind::kCone: return ContactType::kConeCone;
    case AnalyticSurface::Kind::kSphere: return ContactType::kSphereSphere;
    case AnalyticSurface::Kind::kTorus: return ContactType::kTorusTorus;
    case AnalyticSurface::Kind::kOther: break;
  }
  return ContactType::kOther;
}

// A mesh patch whose two sides are one kind (or neither is a plane, cylinder or sphere: a
// cone, perhaps) and lie within the tolerance of one fitted primitive is classified from it.
void ClassifyFromFit(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                     const std::vector<double>& weights, const ContactRequest& request,
                     ContactPatch& patch) {
  if (patch.kind_a != patch.kind_b) return;
  const SurfaceFit fit = FitSurface(points, normals, weights, {.max_distance = request.tolerance});
  if (!fit.found) return;
  patch.fitted = true;
  patch.type = CoincidentType(fit.surface.kind);
  patch.surface = fit.surface;
}

// The patch lies on `patch.surface`: its kinds, axis and normals are that surface's, each
// sample's normal the surface's at the sample, turned from a into b as the mesh saw it.
void TakeSurface(const std::vector<Sample>& samples, const std::vector<int>& indices,
                 const std::vector<Vec3>& mesh_normals, double cos_cluster, ContactPatch& patch) {
  const AnalyticSurface& surface = patch.surface;
  patch.kind_a = patch.kind_b = KindOf(surface.kind);
  patch.axis = Vec3::Zero();
  switch (surface.kind) {
    case AnalyticSurface::Kind::kPlane: break;
    case AnalyticSurface::Kind::kCylinder:
    case AnalyticSurface::Kind::kTorus: {
      patch.axis = CanonicalAxis(surface.axis);  // as for a fitted axis
      break;
    }
    case AnalyticSurface::Kind::kCone: patch.axis = surface.axis; break;  // the opening side
    default: break;
  }
  if (surface.kind == AnalyticSurface::Kind::kPlane) {
    patch.normal = surface.axis.dot(patch.normal) >= 0 ? surface.axis : Vec3(-surface.axis);
    patch.normals.assign(1, NormalCluster{patch.normal, patch.area});
    return;
  }
  std::vector<Vec3> normals(indices.size());
  std::vector<double> areas(indices.size());
  Vec3 mean = Vec3::Zero();
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const Sample& s = samples[indices[k]];
    Vec3 n = surface.NormalAt(s.point);
    if (n.isZero()) n = mesh_normals[k];
    if (n.dot(mesh_normals[k]) < 0) n = -n;
    mean += s.area * n;
    normals[k] = n;
    areas[k] = s.area;
  }
  patch.normals = ClusterNormals(normals, areas, cos_cluster);
  for (NormalCluster& c : patch.normals) c.area *= 0.5;
  patch.normal = mean.norm() > 1e-12 ? Vec3(mean.normalized()) : Vec3::Zero();
}

}  // namespace

std::vector<NormalCluster> ClusterNormals(std::span<const Vec3> normals,
                                          std::span<const double> areas, double cos_cluster) {
  std::vector<NormalCluster> clusters;
  std::optional<ClusterGrid> grid;
  int last = -1;  // the previous normal's cluster, which an equal one joins
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const Vec3& n = normals[i];
    if (last < 0 || n != normals[i - 1]) {
      last = -1;
      if (grid) {
        last = grid->First(clusters, n, cos_cluster);
      } else {
        for (int c = 0; c < static_cast<int>(clusters.size()) && last < 0; ++c) {
          if (clusters[c].normal.dot(n) >= cos_cluster) last = c;
        }
      }
      if (last < 0) {
        last = static_cast<int>(clusters.size());
        clusters.push_back({n, 0.0});
        if (grid) {
          grid->Insert(last, n);
        } else if (clusters.size() > kClusterScanLimit) {
          grid.emplace(cos_cluster);
          for (int c = 0; c < static_cast<int>(clusters.size()); ++c)
            grid->Insert(c, clusters[c].normal);
        }
      }
    }
    clusters[last].area += areas[i];
  }
  return clusters;
}

std::vector<ContactPatch::SupportPoint> SupportPoints(std::span<const Vec3> points,
                                                      std::span<const Vec3> normals) {
  // Greedy groups of normals in sample order (deterministic), each keeping as it goes its
  // farthest point (the first of equals) along each direction around its lead.
  constexpr int k = ContactPatch::kSupportDirections;
  struct Group {
    Vec3 lead;
    std::array<Vec3, k> direction;
    std::array<int, k> best;
    std::array<double, k> reach;
  };
  const double cos_group = std::cos(ContactPatch::kSupportAngle);
  std::vector<Group> groups;
  std::size_t last = 0;  // the group of the previous normal, which an equal one joins
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    std::size_t g = 0;
    if (i > 0 && normals[i] == normals[i - 1]) {
      g = last;
    } else {
      while (g < groups.size() && groups[g].lead.dot(normals[i]) < cos_group) ++g;
    }
    last = g;
    if (g == groups.size()) {
      Group& group = groups.emplace_back();
      group.lead = normals[i];
      Vec3 t1, t2;
      OrthonormalFrame(group.lead, t1, t2);
      for (int d = 0; d < k; ++d) {
        const double angle = 2.0 * 3.14159265358979323846 * d / k;
        group.direction[d] = std::cos(angle) * t1 + std::sin(angle) * t2;
        group.best[d] = i;
        group.reach[d] = points[i].dot(group.direction[d]);
      }
      continue;
    }
    Group& group = groups[g];
    for (int d = 0; d < k; ++d) {
      const double reach = points[i].dot(group.direction[d]);
      if (reach > group.reach[d]) {
        group.best[d] = i;
        group.reach[d] = reach;
      }
    }
  }
  std::vector<ContactPatch::SupportPoint> out;
  for (const Group& group : groups) {
    std::array<int, k> chosen{};
    int count = 0;
    for (int i : group.best) {
      if (std::find(chosen.begin(), chosen.begin() + count, i) == chosen.begin() + count) {
        chosen[count++] = i;
      }
    }
    for (int c = 0; c < count; ++c) out.push_back({points[chosen[c]], normals[chosen[c]]});
  }
  return out;
}

void TranslatePatch(ContactPatch& patch, const Vec3& shift) {
  patch.centroid += shift;
  patch.surface.origin += shift;
  for (ContactPatch::SupportPoint& s : patch.support) s.point += shift;
}

PairContacts FindContacts(const TriangleScene& a, const TriangleScene& b,
                          const ContactRequest& request) {
  PairContacts out;
  const Bounds box = Bounds::Of(a.vertices())
                         .Inflated(request.tolerance)
                         .Intersection(Bounds::Of(b.vertices()).Inflated(request.tolerance));
  if (box.empty()) return out;
  const double spacing = std::max(box.diagonal() / request.samples_per_box_edge, 1e-12);
  std::vector<Sample> samples;
  AreaSamplePatterns patterns(request.max_subdivisions);
  Collect(a, b, box, spacing, request, true, patterns, samples);
  Collect(b, a, box, spacing, request, false, patterns, samples);
  if (samples.empty()) return out;

  // Patches: connected regions of contact triangles. Nodes are the triangles of a (first) and
  // of b (offset by a's count); a sample joins its two triangles, and contact triangles of one
  // part that share a vertex join when their normals differ by less than 40 degrees (so a
  // tessellated cylinder stays one patch and a box's faces do not).
  const auto na = static_cast<std::uint32_t>(a.triangles().size());
  // Node numbers in ascending id order, over the ids the samples use.
  const std::size_t ids = na + b.triangles().size();
  std::vector<int> node_index(ids, -1);
  for (const Sample& smp : samples) node_index[smp.triangle_a] = node_index[na + smp.triangle_b] = 0;
  std::vector<std::uint32_t> nodes;
  for (std::uint32_t id = 0; id < ids; ++id) {
    if (node_index[id] < 0) continue;
    node_index[id] = static_cast<int>(nodes.size());
    nodes.push_back(id);
  }
  const auto node_of = [&](std::uint32_t id) { return node_index[id]; };
  Groups groups(nodes.size());
  for (const Sample& smp : samples) groups.Join(node_of(smp.triangle_a), node_of(na + smp.triangle_b));
  const double cos_link = std::cos(0.698);
  const auto link_side = [&](const TriangleScene& scene, std::uint32_t offset) {
    std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> by_vertex;
    for (std::uint32_t id : nodes) {
      if (id < offset || id >= offset + scene.triangles().size()) continue;
      for (std::uint32_t vtx : scene.triangles()[id - offset]) by_vertex[vtx].push_back(id - offset);
    }
    for (const auto& [vtx, list] : by_vertex) {
      for (std::size_t i = 0; i < list.size(); ++i) {
        const Vec3& ni = scene.normals()[list[i]];
        for (std::size_t j = i + 1; j < list.size(); ++j) {
          if (ni.dot(scene.normals()[list[j]]) >= cos_link) {
            groups.Join(node_of(offset + list[i]), node_of(offset + list[j]));
          }
        }
      }
    }
  };
  link_side(a, 0);
  link_side(b, na);
  // Samples by patch root, roots ascending.
  std::vector<std::vector<int>> by_root(nodes.size());
  for (int i = 0; i < static_cast<int>(samples.size()); ++i) {
    by_root[groups.Find(node_of(samples[i].triangle_a))].push_back(i);
  }

  const double cos_cluster = std::cos(request.cluster_angle);
  for (const std::vector<int>& indices : by_root) {
    if (indices.empty()) continue;
    ContactPatch patch;
    std::vector<Vec3> normals_a, normals_b, normals_ab, points;
    std::vector<double> weights;
    for (int i : indices) {
      const Sample& s = samples[i];
      Vec3 n = s.normal_a - s.normal_b;
      n = n.norm() > 0 ? Vec3(n.normalized()) : s.normal_a;
      patch.area += s.area;
      patch.normal += s.area * n;
      patch.centroid += s.area * s.point;
      normals_a.push_back(s.normal_a);
      normals_b.push_back(s.normal_b);
      normals_ab.push_back(n);
      points.push_back(s.point);
      weights.push_back(s.area);
    }
    patch.normals = ClusterNormals(normals_ab, weights, cos_cluster);
    // Both sides of a contact see the same region once: the two sampling passes double it.
    patch.area *= 0.5;
    for (NormalCluster& c : patch.normals) c.area *= 0.5;
    patch.centroid /= std::max(2.0 * patch.area, 1e-300);
    if (patch.normal.norm() > 1e-12) patch.normal.normalize();
    Vec3 axis_a = Vec3::Zero(), axis_b = Vec3::Zero();
    patch.kind_a = Classify(normals_a, weights, points, axis_a);
    patch.kind_b = Classify(normals_b, weights, points, axis_b);
    patch.type = PairType(patch.kind_a, patch.kind_b);
    patch.axis = patch.kind_a == SurfaceKind::kCylinder ? axis_a : axis_b;
    ClassifyFromSurfaces(samples, indices, request, patch);
    if (!patch.exact) ClassifyFromFit(points, normals_ab, weights, request, patch);
    if (patch.exact || patch.fitted) TakeSurface(samples, indices, normals_ab, cos_cluster, patch);
    if (patch.exact && patch.surface.kind == AnalyticSurface::Kind::kPlane) {
      std::fill(normals_ab.begin(), normals_ab.end(), patch.normal);
    }
    // The support points from the extent of each facet pair in contact (the corners of its
    // region), not only from the samples, which lie up to half a cell inside it.
    std::vector<Vec3> extent_points, extent_normals;
    // Each facet pair once, at its first sample: the heads of runs of one pair (a triangle's
    // samples come in a row), sorted by (pair, position).
    const auto pair_of = [&](std::size_t k) {
      const Sample& s = samples[indices[k]];
      return (std::uint64_t{s.triangle_a} << 32) | s.triangle_b;
    };
    std::vector<std::pair<std::uint64_t, std::uint32_t>> by_pair;
    for (std::size_t k = 0; k < indices.size(); ++k) {
      const std::uint64_t pair = pair_of(k);
      if (k == 0 || pair != by_pair.back().first)
        by_pair.emplace_back(pair, static_cast<std::uint32_t>(k));
    }
    std::sort(by_pair.begin(), by_pair.end());
    std::vector<char> first_of_pair(indices.size(), 0);
    for (std::size_t j = 0; j < by_pair.size(); ++j) {
      if (j == 0 || by_pair[j].first != by_pair[j - 1].first) first_of_pair[by_pair[j].second] = 1;
    }
    for (std::size_t k = 0; k < indices.size(); ++k) {
      if (!first_of_pair[k]) continue;
      const Sample& s = samples[indices[k]];
      AddPairRegionCorners(a, s.triangle_a, b, s.triangle_b, request.tolerance, extent_points);
      extent_normals.resize(extent_points.size(), normals_ab[k]);
    }
    extent_points.insert(extent_points.end(), points.begin(), points.end());
    extent_normals.insert(extent_normals.end(), normals_ab.begin(), normals_ab.end());
    patch.support = SupportPoints(extent_points, extent_normals);
    out.patches.push_back(std::move(patch));
  }
  std::stable_sort(out.patches.begin(), out.patches.end(),
                   [](const ContactPatch& x, const ContactPatch& y) { return x.area > y.area; });
  return out;
}

}  // namespace archimedes::kernels
