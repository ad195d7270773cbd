// Contacts between two parts: near-coincident, opposed surface regions within a tolerance,
// found with Embree point queries, grouped into patches, each with clustered normals, an area
// estimate and a type from the seed's table 1.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "archimedes/kernels/embree_scene.h"
#include "archimedes/kernels/geometry_types.h"
#include "archimedes/kernels/surface_fit.h"

namespace archimedes::kernels {

enum class ContactType : unsigned char {
  kPlanePlane = 0,
  kPlaneCylinder = 1,
  kPlaneSphere = 2,
  kCylinderCylinder = 3,
  kOther = 4,
  // Only from a B-rep's faces (two tessellations of one exact surface):
  kConeCone = 5,
  kSphereSphere = 6,
  kTorusTorus = 7,
};
const char* ContactTypeName(ContactType type);

enum class SurfaceKind : unsigned char { kPlane, kCylinder, kSphere, kOther, kCone, kTorus };

// Two faces' exact surfaces that are one surface, within a distance and an angle: coplanar
// planes, coaxial cylinders of equal radius, coaxial cones of equal angle opening the same
// way, concentric spheres of equal radius, coincident tori; the contact type, or kOther.
ContactType CoincidentSurfaces(const AnalyticSurface& a, const AnalyticSurface& b,
                               double tolerance, double angle);

struct ContactRequest {
  double tolerance = 0.0;          // surfaces closer than this are in contact
  // When both parts come from a B-rep: their faces' surfaces and each triangle's face. A patch
  // whose faces are one exact surface is classified from it (ContactPatch::exact).
  std::span<const AnalyticSurface> surfaces_a, surfaces_b;
  std::span<const std::int32_t> surface_of_a, surface_of_b;
  double surface_angle = 0.0175;   // 1 degree
  double opposed_angle = 0.1745;   // normals must be opposed within this (10 degrees)
  int samples_per_box_edge = 16;   // sample spacing = overlap-box diagonal / this
  int max_subdivisions = 24;       // per triangle edge
  double cluster_angle = 0.0349;   // normals within 2 degrees share a cluster
};

struct NormalCluster {
  Vec3 normal = Vec3::Zero();  // unit, from a into b
  double area = 0.0;
};

struct ContactPatch {
  ContactType type = ContactType::kOther;
  SurfaceKind kind_a = SurfaceKind::kOther, kind_b = SurfaceKind::kOther;
  Vec3 normal = Vec3::Zero();   // area-weighted mean, from a into b (unit; zero if it cancels)
  Vec3 axis = Vec3::Zero();     // cylinder (cone, torus) axis when a side has one, else zero
  // Classified from the faces' exact surfaces (type, kinds, axis and a plane's normal are the
  // B-rep's), not fitted to the mesh.
  bool exact = false;
  // Mesh input: both sides lie within the tolerance of one least-squares primitive (plane,
  // cylinder, cone, sphere), which gives the type, axis and normals as `exact` would.
  bool fitted = false;
  // When exact or fitted: the surface the contact lies on (a's face, or the fit); `normals`
  // are then its normals at the samples, not the facets'.
  AnalyticSurface surface;
  Vec3 centroid = Vec3::Zero();
  double area = 0.0;
  std::vector<NormalCluster> normals;  // every contact normal of the patch, clustered
  // A few of its points with their normals (from a into b): in each group of normals within
  // kSupportAngle of its first, the farthest along kSupportDirections directions around it,
  // of its samples and the corners of each touching facet pair's region. Static equilibrium puts
  // the contact forces there (DESIGN.md section 12): a subset of the real contact, so what stands
  // on them stands.
  struct SupportPoint {
    Vec3 point = Vec3::Zero();
    Vec3 normal = Vec3::Zero();
  };
  std::vector<SupportPoint> support;
  static constexpr double kSupportAngle = 0.5236;
  static constexpr int kSupportDirections = 6;
};

// Greedy clusters of unit normals in order: each joins the first cluster whose normal is
// within the angle (dot >= cos_cluster), adding its area, else starts one (ContactPatch::
// normals). Deterministic.
std::vector<NormalCluster> ClusterNormals(std::span<const Vec3> normals,
                                          std::span<const double> areas, double cos_cluster);

// The support points of a patch from candidate points and their normals, in order
// (ContactPatch::support).
std::vector<ContactPatch::SupportPoint> SupportPoints(std::span<const Vec3> points,
                                                      std::span<const Vec3> normals);

// The patch moved by `shift` (its centroid, support points and surface), as found between
// copies of its two parts moved together.
void TranslatePatch(ContactPatch& patch, const Vec3& shift);

struct PairContacts {
  std::vector<ContactPatch> patches;  // largest area first
  bool empty() const { return patches.empty(); }
};

PairContacts FindContacts(const TriangleScene& a, const TriangleScene& b,
                          const ContactRequest& request);

}  // namespace archimedes::kernels
