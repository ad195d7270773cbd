#include "archimedes/kernels/embree_scene.h"

#include <embree3/rtcore.h>

#include <Eigen/Geometry>
#include <array>
#include <new>
#include <stdexcept>
#include <string>

#include "archimedes/kernels/closest_point.h"

namespace archimedes::kernels {

EmbreeDevice::EmbreeDevice() {
  device_ = rtcNewDevice("verbose=0");
  if (!device_) {
    const RTCError error = rtcGetDeviceError(nullptr);
    if (error == RTC_ERROR_OUT_OF_MEMORY) throw std::bad_alloc();  // a memory bound reached
    throw std::runtime_error("Embree could not create a device (error " + std::to_string(error) + ")");
  }
}

EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(device_); }

TriangleScene::TriangleScene(const EmbreeDevice& device, std::span<const Vec3> vertices,
                             std::span<const Triangle> triangles)
    : vertices_(vertices.begin(), vertices.end()), triangles_(triangles.begin(), triangles.end()) {
  normals_.reserve(triangles_.size());
  triangle_spheres_.reserve(triangles_.size());
  for (const Triangle& t : triangles_) {
    const Vec3 &a = vertices_[t[0]], &b = vertices_[t[1]], &c = vertices_[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double length = n.norm();
    normals_.push_back(length > 0 ? Vec3(n / length) : Vec3::Zero());
    const Vec3 mid = (a + b + c) / 3.0;
    triangle_spheres_.push_back(
        {mid, std::max({(a - mid).norm(), (b - mid).norm(), (c - mid).norm()})});
  }
  bounds_ = Bounds::Of(vertices_);
  bounding_sphere_.centre = 0.5 * (bounds_.min + bounds_.max);
  for (const Vec3& p : vertices_) {
    bounding_sphere_.radius =
        std::max(bounding_sphere_.radius, (p - bounding_sphere_.centre).norm());
  }
  // Past a hit by some float ulps of the coordinates (Embree works in float).
  const double magnitude = vertices_.empty() ? 0.0
                                             : std::max(bounds_.min.cwiseAbs().maxCoeff(),
                                                        bounds_.max.cwiseAbs().maxCoeff());
  hit_step_ = 1e-6 * std::max(magnitude, 1e-30);
  scene_ = rtcNewScene(device.handle());
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geometry = rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                         RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                         vertices_.size()));
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(vertices_[i][k]);
  }
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0,
                                                            RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                            triangles_.size()));
  for (std::size_t i = 0; i < triangles_.size(); ++i) {
    for (int k = 0; k < 3; ++k) ib[3 * i + k] = triangles_[i][k];
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
}

TriangleScene::~TriangleScene() { Release(); }

void TriangleScene::Release() {
  if (scene_) rtcReleaseScene(scene_);
  scene_ = nullptr;
}

TriangleScene::TriangleScene(TriangleScene&& other) noexcept
    : scene_(other.scene_),
      vertices_(std::move(other.vertices_)),
      triangles_(std::move(other.triangles_)),
      normals_(std::move(other.normals_)),
      triangle_spheres_(std::move(other.triangle_spheres_)),
      bounds_(other.bounds_),
      bounding_sphere_(other.bounding_sphere_),
      hit_step_(other.hit_step_) {
  other.scene_ = nullptr;
}

TriangleScene& TriangleScene::operator=(TriangleScene&& other) noexcept {
  if (this != &other) {
    Release();
    scene_ = other.scene_;
    other.scene_ = nullptr;
    vertices_ = std::move(other.vertices_);
    triangles_ = std::move(other.triangles_);
    normals_ = std::move(other.normals_);
    triangle_spheres_ = std::move(other.triangle_spheres_);
    bounds_ = other.bounds_;
    bounding_sphere_ = other.bounding_sphere_;
    hit_step_ = other.hit_step_;
  }
  return *this;
}

RayHit TriangleScene::FirstHit(const Vec3& origin, const Vec3& direction, double t_near,
                               double t_far) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(direction.x());
  rh.ray.dir_y = static_cast<float>(direction.y());
  rh.ray.dir_z = static_cast<float>(direction.z());
  rh.ray.tnear = static_cast<float>(t_near);
  rh.ray.tfar = t_far == std::numeric_limits<double>::infinity()
                    ? std::numeric_limits<float>::infinity()
                    : static_cast<float>(t_far);
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &context, &rh);
  RayHit out;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
  out.hit = true;
  out.distance = rh.ray.tfar;
  out.triangle = rh.hit.primID;
  out.exit_cosine = normals_[rh.hit.primID].dot(direction);
  return out;
}

namespace {

struct ClosestQueryState {
  const TriangleScene* scene;
  Vec3 p;
  ClosestPoint best;
};

bool ClosestCallback(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<ClosestQueryState*>(args->userPtr);
  const Triangle& t = state->scene->triangles()[args->primID];
  const auto v = state->scene->vertices();
  const Vec3 q = ClosestPointOnTriangle(state->p, v[t[0]], v[t[1]], v[t[2]]);
  const double d = (q - state->p).norm();
  if (d < state->best.distance) {
    state->best = ClosestPoint{true, d, q, args->primID};
    // Shrink the query sphere (in float, rounded up so the true nearest stays inside).
    args->query->radius = static_cast<float>(d) * (1.0f + 1e-6f) + 1e-30f;
    return true;
  }
  return false;
}

}  // namespace

ClosestPoint TriangleScene::Closest(const Vec3& p, double max_distance) const {
  RTCPointQuery query;
  query.x = static_cast<float>(p.x());
  query.y = static_cast<float>(p.y());
  query.z = static_cast<float>(p.z());
  query.radius = max_distance == std::numeric_limits<double>::infinity()
                     ? std::numeric_limits<float>::infinity()
                     : static_cast<float>(max_distance);
  query.time = 0.0f;
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  ClosestQueryState state{this, p, {}};
  rtcPointQuery(scene_, &query, &context, ClosestCallback, &state);
  if (state.best.found && state.best.distance > max_distance) state.best = ClosestPoint{};
  return state.best;
}

bool TriangleScene::Contains(const Vec3& p) const {
  constexpr int kMaxCrossings = 1 << 16;
  // Skew directions avoid grazing the axis-aligned edges and faces common in CAD models.
  static const std::array<Vec3, 3> kDirections = {
      Vec3(0.5773502691896258, 0.5773502691896258, 0.5773502691896258) +
          Vec3(0.0123, -0.0311, 0.0188),
      Vec3(-0.6421, 0.2917, 0.7089), Vec3(0.3011, -0.8877, -0.3484)};
  // The winding number along each ray (exits minus entries over every crossing), not the
  // side of the first hit: a tessellation whose surface folds through itself (seen in real
  // CAD) shows its back to points outside.
  int inside_votes = 0;
  for (const Vec3& raw : kDirections) {
    const Vec3 direction = raw.normalized();
    int winding = 0;
    double t = 0.0;
    for (int crossings = 0; crossings < kMaxCrossings; ++crossings) {
      const RayHit hit = FirstHit(p, direction, t);
      if (!hit.hit) break;
      if (hit.exit_cosine > 0) ++winding;
      if (hit.exit_cosine < 0) --winding;
      t = hit.distance + hit_step_;
    }
    if (winding > 0) ++inside_votes;
  }
  return inside_votes >= 2;
}

}  // namespace archimedes::kernels
