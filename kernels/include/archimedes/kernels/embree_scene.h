// Embree BVHs over triangle meshes: first-hit rays, closest points and inside tests.
// A device is created by the caller and shared; scenes are immutable after construction and
// safe to query from many threads.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "archimedes/kernels/geometry_types.h"

// Embree's opaque handles, declared here so callers need not include rtcore.h.
typedef struct RTCDeviceTy* RTCDevice;
typedef struct RTCSceneTy* RTCScene;

namespace archimedes::kernels {

class EmbreeDevice {
 public:
  EmbreeDevice();  // throws std::runtime_error if Embree cannot start
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;
  RTCDevice handle() const { return device_; }

 private:
  RTCDevice device_ = nullptr;
};

struct RayHit {
  bool hit = false;
  double distance = std::numeric_limits<double>::infinity();
  std::uint32_t triangle = 0;
  // Cosine between the ray and the triangle's outward normal (right-hand rule on its
  // vertex order): > 0 means the ray leaves through the triangle, i.e. it started inside.
  double exit_cosine = 0.0;
};

struct ClosestPoint {
  bool found = false;
  double distance = std::numeric_limits<double>::infinity();
  Vec3 point = Vec3::Zero();
  std::uint32_t triangle = 0;
};

class TriangleScene {
 public:
  TriangleScene(const EmbreeDevice& device, std::span<const Vec3> vertices,
                std::span<const Triangle> triangles);
  ~TriangleScene();
  TriangleScene(TriangleScene&& other) noexcept;
  TriangleScene& operator=(TriangleScene&& other) noexcept;
  TriangleScene(const TriangleScene&) = delete;
  TriangleScene& operator=(const TriangleScene&) = delete;

  // First triangle hit along origin + t * direction for t in [t_near, t_far]; direction must
  // be unit length.
  RayHit FirstHit(const Vec3& origin, const Vec3& direction, double t_near = 0.0,
                  double t_far = std::numeric_limits<double>::infinity()) const;

  // Nearest surface point within max_distance (found = false if none).
  ClosestPoint Closest(const Vec3& p,
                       double max_distance = std::numeric_limits<double>::infinity()) const;

  // Inside test for closed, outward-oriented meshes: rays in three fixed skew directions vote
  // by their winding number (exits minus entries along the whole ray), so a surface that
  // folds through itself still tells inside from outside.
  bool Contains(const Vec3& p) const;

  std::span<const Vec3> vertices() const { return vertices_; }
  std::span<const Triangle> triangles() const { return triangles_; }
  // Unit outward normals by triangle (zero for a degenerate one).
  std::span<const Vec3> normals() const { return normals_; }
  // How far past a hit to look for the next one along the ray (some float ulps of the
  // coordinates: Embree works in float).
  double hit_step() const { return hit_step_; }
  const Bounds& bounds() const { return bounds_; }  // of its vertices
  struct Sphere {
    Vec3 centre = Vec3::Zero();
    double radius = 0.0;
  };
  // The sphere about the bounds' centre holding its vertices.
  const Sphere& bounding_sphere() const { return bounding_sphere_; }
  // Per triangle, the sphere about its centroid through its farthest corner.
  std::span<const Sphere> triangle_spheres() const { return triangle_spheres_; }

 private:
  void Release();
  RTCScene scene_ = nullptr;
  std::vector<Vec3> vertices_;       // double copies for exact distances and normals
  std::vector<Triangle> triangles_;
  std::vector<Vec3> normals_;
  std::vector<Sphere> triangle_spheres_;
  Bounds bounds_;
  Sphere bounding_sphere_;
  double hit_step_ = 0.0;  // how far past a hit the next one along a ray is looked for
};

}  // namespace archimedes::kernels
