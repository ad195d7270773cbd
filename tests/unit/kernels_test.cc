#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>
#include <opencv2/core.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "archimedes/datasets/primitives.h"
#include "archimedes/kernels/closest_point.h"
#include "archimedes/kernels/coaxial.h"
#include "archimedes/kernels/contacts.h"
#include "archimedes/kernels/depth_raster.h"
#include "archimedes/kernels/directions.h"
#include "archimedes/kernels/embree_scene.h"
#include "archimedes/kernels/interference.h"
#include "archimedes/kernels/mesh_topology.h"
#include "archimedes/kernels/polygon.h"
#include "archimedes/kernels/ray_sweep.h"
#include "archimedes/kernels/surface_fit.h"
#include "archimedes/kernels/translation_gap.h"
#include "archimedes/kernels/triangle_samples.h"

namespace archimedes {
namespace {

using datasets::BoxMesh;

// The distance to contact under translation, against what the geometry gives by hand: a gap,
// touching ahead and behind, a box that passes beside, a tilted one meeting edge to edge, and
// a surface wound inward.
TEST(TranslationGap, DistanceToContactIsExact) {
  const auto distance = [](const TriangleMesh& moving, const TriangleMesh& still, const Vec3& d,
                           const Vec3& offset = Vec3::Zero()) {
    Vec3 u, v;
    const Vec3 n = d.normalized();
    kernels::OrthonormalFrame(n, u, v);
    const kernels::ProjectedSurface a =
        kernels::ProjectSurface(moving.vertices, moving.triangles, n, u, v, 10);
    const kernels::ProjectedSurface b =
        kernels::ProjectSurface(still.vertices, still.triangles, n, u, v, 10);
    return kernels::ContactDistance(a, Eigen::Vector3d(offset.dot(u), offset.dot(v), offset.dot(n)),
                                    b, 1e-6);
  };
  const TriangleMesh low = datasets::BoxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const TriangleMesh high = datasets::BoxMesh(Vec3(0.5, 0.2, 3), Vec3(2, 1.5, 4));
  EXPECT_NEAR(distance(low, high, Vec3(0, 0, 1)), 2.0, 1e-12);
  EXPECT_EQ(distance(low, high, Vec3(0, 0, -1)), std::numeric_limits<double>::infinity());
  EXPECT_NEAR(distance(high, low, Vec3(0, 0, -1)), 2.0, 1e-12);
  // Displaced 1.5 up first, half a unit is left.
  EXPECT_NEAR(distance(low, high, Vec3(0, 0, 1), Vec3(0, 0, 1.5)), 0.5, 1e-12);
  // Touching ahead: no move; touching behind: free.
  const TriangleMesh above = datasets::BoxMesh(Vec3(0, 0, 1), Vec3(1, 1, 2));
  EXPECT_EQ(distance(low, above, Vec3(0, 0, 1)), 0.0);
  EXPECT_EQ(distance(above, low, Vec3(0, 0, 1)), std::numeric_limits<double>::infinity());
  // Side by side, flush: sliding up passes it.
  const TriangleMesh beside = datasets::BoxMesh(Vec3(1, 0, 0), Vec3(2, 1, 5));
  EXPECT_EQ(distance(low, beside, Vec3(0, 0, 1)), std::numeric_limits<double>::infinity());
  // Diagonally: the unit cube moving along (1, 1, 0)/sqrt2 meets the box at x >= 2, y in [0, 1]
  // once its corner (1, 1) reaches x = 2, after sqrt2.
  const TriangleMesh wall = datasets::BoxMesh(Vec3(2, -5, 0), Vec3(3, 5, 1));
  EXPECT_NEAR(distance(low, wall, Vec3(1, 1, 0)), std::sqrt(2.0), 1e-9);
  // A wedge (its slanted face) meeting a box's edge: edge to edge, not at a vertex of either.
  TriangleMesh wedge;
  wedge.vertices = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 0, 1),
                    Vec3(0, 1, 0), Vec3(2, 1, 0), Vec3(0, 1, 1)};
  wedge.triangles = {{0, 2, 1}, {3, 4, 5}, {0, 1, 4}, {0, 4, 3},
                     {0, 3, 5}, {0, 5, 2}, {1, 2, 5}, {1, 5, 4}};
  const TriangleMesh bar = datasets::BoxMesh(Vec3(1, -1, 2), Vec3(1.5, 2, 3));
  // The slanted face z = 1 - x/2 under the bar's bottom edge x = 1: its height there is 0.5.
  EXPECT_NEAR(distance(wedge, bar, Vec3(0, 0, 1)), 1.5, 1e-9);
  // The same box wound inward gives the same distances.
  TriangleMesh inward = high;
  for (Triangle& t : inward.triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(distance(low, inward, Vec3(0, 0, 1)), 2.0, 1e-12);
}

// Two projected triangles that meet at one point only (from two blocks of a grid meeting at an
// edge, seen along a cube diagonal): no overlap. Summed about the origin, the clipped
// polygon's area was rounding noise ~1e-17, larger than its perimeter times the tolerance.
TEST(TranslationGap, TrianglesMeetingAtAPointDoNotOverlap) {
  const auto triangle = [](std::array<Eigen::Vector2d, 3> corners) {
    kernels::ProjectedTriangle t;
    for (int k = 0; k < 3; ++k) t.corner[k] = corners[k];
    t.lo = corners[0].cwiseMin(corners[1]).cwiseMin(corners[2]);
    t.hi = corners[0].cwiseMax(corners[1]).cwiseMax(corners[2]);
    return t;
  };
  const kernels::ProjectedTriangle a =
      triangle({Eigen::Vector2d(-0.23570224634656634, 0.95257933630451563),
                Eigen::Vector2d(-0.94280902753311391, 0.54433104584065262),
                Eigen::Vector2d(-0.70710678118654757, 0.40824829046386302)});
  const kernels::ProjectedTriangle b =
      triangle({Eigen::Vector2d(0, 0.54433107017414695),
                Eigen::Vector2d(-0.70710678118654757, 0.40824829046386307),
                Eigen::Vector2d(-0.70710678118654757, 0.13608277971028387)});
  double least = 0, most = 0;
  EXPECT_FALSE(kernels::OverlapGaps(a, Eigen::Vector2d::Zero(), 0, b, 1e-3, least, most));
  // Moved onto b by a tenth, they overlap.
  EXPECT_TRUE(kernels::OverlapGaps(a, Eigen::Vector2d(0.1, -0.1), 0, b, 1e-3, least, most));
}

// The triangles of one flat face share a plane id; no two faces of different planes do.
TEST(DepthRaster, TrianglesOfOnePlaneShareAnId) {
  const auto distinct = [](const std::vector<int>& ids) {
    return std::set<int>(ids.begin(), ids.end()).size();
  };
  const TriangleMesh box = BoxMesh(Vec3(-1, 2, 0), Vec3(3, 5, 1));
  const std::vector<int> box_planes = kernels::TrianglePlanes(box.vertices, box.triangles);
  ASSERT_EQ(box_planes.size(), 12u);
  EXPECT_EQ(distinct(box_planes), 6u);
  for (std::size_t i = 0; i < box.triangles.size(); ++i) {
    for (std::size_t j = 0; j < box.triangles.size(); ++j) {
      const auto normal = [&](std::size_t t) {
        const auto& v = box.vertices;
        const auto& tri = box.triangles[t];
        return Vec3((v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]).normalized());
      };
      EXPECT_EQ(box_planes[i] == box_planes[j], normal(i).dot(normal(j)) > 1 - 1e-12)
          << i << " " << j;
    }
  }
  // A cylinder of 16 facets: each side facet's two triangles, and each cap's 16.
  const TriangleMesh cylinder = datasets::CylinderMesh(Vec3(0, 0, -2), 1.5, 4, 16);
  const std::vector<int> cylinder_planes =
      kernels::TrianglePlanes(cylinder.vertices, cylinder.triangles);
  EXPECT_EQ(distinct(cylinder_planes), 18u);
  // Two boxes side by side: their bottoms lie in one plane (one id), their tops in another.
  TriangleMesh two = BoxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const TriangleMesh other = BoxMesh(Vec3(2, 0, 0), Vec3(3, 1, 1));
  const auto offset = static_cast<std::uint32_t>(two.vertices.size());
  two.vertices.insert(two.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (Triangle t : other.triangles)
    two.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  // Planes z = 0, z = 1, y = 0, y = 1, and x = 0, 1, 2, 3 (each its own).
  EXPECT_EQ(distinct(kernels::TrianglePlanes(two.vertices, two.triangles)), 8u);
}

// The hulls' overlap (the least over both hulls' edge normals of the projections' overlap)
// against every axis's projections computed in full, on random hulls apart, touching and
// overlapping.
TEST(DepthRaster, FootprintHullOverlapMatchesProjectingEveryVertexOnEveryAxis) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto hull_of = [&](const Eigen::Vector2d& centre, double radius, int points) {
    std::vector<Eigen::Vector2d> cloud;
    for (int i = 0; i < points; ++i)
      cloud.push_back(centre + radius * Eigen::Vector2d(unit(random), unit(random)));
    return kernels::ConvexHull(std::move(cloud));
  };
  const auto brute = [](const std::vector<Eigen::Vector2d>& a,
                        const std::vector<Eigen::Vector2d>& b) {
    double smallest = std::numeric_limits<double>::infinity();
    for (const auto* hull : {&a, &b}) {
      for (std::size_t i = 0; i < hull->size(); ++i) {
        const Eigen::Vector2d edge = (*hull)[(i + 1) % hull->size()] - (*hull)[i];
        const Eigen::Vector2d axis = Eigen::Vector2d(-edge.y(), edge.x()) / edge.norm();
        double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
        for (const auto& p : a)
          amin = std::min(amin, p.dot(axis)), amax = std::max(amax, p.dot(axis));
        for (const auto& p : b)
          bmin = std::min(bmin, p.dot(axis)), bmax = std::max(bmax, p.dot(axis));
        smallest = std::min(smallest, std::min(amax, bmax) - std::max(amin, bmin));
      }
    }
    return smallest;
  };
  int apart = 0, overlapping = 0;
  for (int trial = 0; trial < 500; ++trial) {
    kernels::DepthImage a, b;
    a.hull = hull_of(Eigen::Vector2d::Zero(), 1.0, 3 + trial % 200);
    b.hull = hull_of(Eigen::Vector2d(2.5 * unit(random), 2.5 * unit(random)),
                     0.3 + 0.7 * (unit(random) + 1), 3 + (trial * 7) % 150);
    const double expected = brute(a.hull, b.hull);
    EXPECT_NEAR(kernels::FootprintHullOverlap(a, b), expected, 1e-12) << trial;
    EXPECT_NEAR(kernels::FootprintHullOverlap(b, a), expected, 1e-12) << trial;
    (expected > 0 ? overlapping : apart) += 1;
  }
  EXPECT_GT(apart, 50);
  EXPECT_GT(overlapping, 50);
}

// A render's outline (before its pixels) is the rendered image's: its corner, depth range and
// hull, with a window and without; empty where nothing reaches the window.
TEST(DepthRaster, AnOutlineIsTheRenderedImagesWithoutItsPixels) {
  const TriangleMesh cylinder = datasets::CylinderMesh(Vec3(0, 0, -2), 1.5, 4, 16);
  const std::vector<int> planes = kernels::TrianglePlanes(cylinder.vertices, cylinder.triangles);
  Bounds scene;
  for (const Vec3& p : cylinder.vertices) scene.Extend(p);
  const kernels::RasterFrame frame =
      kernels::MakeRasterFrame(Vec3(0.3, 1, 0.2).normalized(), scene, 0.05);
  const kernels::PixelRect whole =
      kernels::FootprintRect(frame, cylinder.vertices, cylinder.triangles);
  const kernels::PixelRect corner{whole.x0, whole.y0, whole.x0 + 12, whole.y0 + 9};
  const kernels::PixelRect beyond{whole.x1 + 5, whole.y0, whole.x1 + 20, whole.y1};
  for (const std::optional<kernels::PixelRect>& window :
       {std::optional<kernels::PixelRect>(), std::optional(corner), std::optional(beyond)}) {
    kernels::DepthRender render(frame, cylinder.vertices, cylinder.triangles, planes, 2, window);
    const kernels::DepthImage outline = render.outline();
    const kernels::DepthImage image = std::move(render).Rasterize();
    EXPECT_TRUE(outline.front.empty());
    EXPECT_EQ(outline.x0, image.x0);
    EXPECT_EQ(outline.y0, image.y0);
    EXPECT_EQ(outline.depth_min, image.depth_min);
    EXPECT_EQ(outline.depth_max, image.depth_max);
    EXPECT_EQ(outline.hull, image.hull);
    EXPECT_EQ(image.front.empty(), window.has_value() && window->x0 == beyond.x0);
    EXPECT_EQ(outline.hull.empty(), image.front.empty());
  }
  // The window's outline is of the triangles reaching it: a narrower hull than the whole one.
  const kernels::DepthImage all =
      kernels::DepthRender(frame, cylinder.vertices, cylinder.triangles, planes, 2).outline();
  const kernels::DepthImage part =
      kernels::DepthRender(frame, cylinder.vertices, cylinder.triangles, planes, 2, corner)
          .outline();
  const auto area = [](const std::vector<Eigen::Vector2d>& hull) {
    double doubled = 0;
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const Eigen::Vector2d& p = hull[i];
      const Eigen::Vector2d& q = hull[(i + 1) % hull.size()];
      doubled += p.x() * q.y() - q.x() * p.y();
    }
    return 0.5 * doubled;
  };
  EXPECT_GT(area(part.hull), 0);
  EXPECT_LT(area(part.hull), 0.5 * area(all.hull));
}

TEST(MeshTopology, ClosedBoxHasNoBoundaryAndConsistentOrientation) {
  const TriangleMesh box = BoxMesh(Vec3::Zero(), Vec3::Ones());
  const auto topo = kernels::AnalyzeEdges(box.vertices, box.triangles, 1e-9);
  EXPECT_EQ(topo.edges, 18u);  // 12 box edges + 6 face diagonals
  EXPECT_EQ(topo.boundary_edges, 0u);
  EXPECT_EQ(topo.non_manifold_edges, 0u);
  EXPECT_EQ(topo.inconsistent_edges, 0u);
}

TEST(MeshTopology, RemovingATriangleOpensThreeEdges) {
  TriangleMesh box = BoxMesh(Vec3::Zero(), Vec3::Ones());
  box.triangles.pop_back();
  const auto topo = kernels::AnalyzeEdges(box.vertices, box.triangles, 1e-9);
  EXPECT_EQ(topo.boundary_edges, 3u);
}

TEST(MeshTopology, EdgeTouchingVoxelsAreNonManifold) {
  // Two cubes that share only the edge x = 1, y = 1.
  const TriangleMesh mesh = datasets::VoxelSurfaceMesh(
      {2, 2, 1}, 1.0, Vec3::Zero(), [](int i, int j, int) { return i == j; });
  const auto topo = kernels::AnalyzeEdges(mesh.vertices, mesh.triangles, 1e-9);
  EXPECT_EQ(topo.non_manifold_edges, 1u);
  EXPECT_EQ(topo.boundary_edges, 0u);
}

TEST(MeshTopology, SeparatelyTessellatedFacesJoinWithinWeldTolerance) {
  // Each face of a box with its own vertex copies, as STEP tessellation produces.
  const TriangleMesh box = BoxMesh(Vec3::Zero(), Vec3::Ones());
  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;
  for (const Triangle& t : box.triangles) {
    const auto base = static_cast<std::uint32_t>(vertices.size());
    // Copies differ in the last bits, as independently computed face boundaries do.
    const double jitter = 1e-13 * static_cast<double>(1 + base);
    for (std::uint32_t i : t) vertices.push_back(box.vertices[i] + Vec3::Constant(jitter));
    triangles.push_back({base, base + 1, base + 2});
  }
  EXPECT_EQ(kernels::AnalyzeEdges(vertices, triangles, 0).boundary_edges, 36u);
  EXPECT_EQ(kernels::AnalyzeEdges(vertices, triangles, 1e-9).boundary_edges, 0u);
}

TEST(MeshTopology, WeldMergesOnlyBitwiseEqualVertices) {
  const std::vector<Vec3> vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0),
                                      Vec3(1, 0, 0), Vec3(-0.0, 1, 0), Vec3(1 + 1e-15, 0, 0)};
  const std::vector<Triangle> triangles = {{0, 1, 2}, {3, 4, 5}};
  const auto welded = kernels::WeldExactVertices(vertices, triangles);
  EXPECT_EQ(welded.vertices.size(), 4u);
  EXPECT_EQ(welded.triangles[1][0], welded.triangles[0][1]);  // (1,0,0) shared
  EXPECT_EQ(welded.triangles[1][1], welded.triangles[0][2]);  // -0.0 welds with +0.0
  EXPECT_NE(welded.triangles[1][2], welded.triangles[0][1]);  // 1 + 1e-15 stays apart
}

// A regular N-gon prism stands r (1 - cos(pi / N)) off its cylinder; a box, nothing.
TEST(MeshTopology, ChordalDeflectionOfATessellatedCylinder) {
  for (const int segments : {12, 24, 96}) {
    const TriangleMesh cylinder = datasets::CylinderMesh(Vec3::Zero(), 2.0, 5.0, segments);
    const double sagitta = 2.0 * (1 - std::cos(std::acos(-1.0) / segments));
    EXPECT_NEAR(kernels::EstimateChordalDeflection(cylinder.vertices, cylinder.triangles, 1e-9), sagitta,
                0.05 * sagitta)
        << segments;
  }
  const TriangleMesh box = datasets::BoxMesh(Vec3::Zero(), Vec3(3, 2, 1));
  EXPECT_EQ(kernels::EstimateChordalDeflection(box.vertices, box.triangles, 1e-9), 0.0);
}

TEST(MeshTopology, DegenerateTrianglesAreFound) {
  const std::vector<Vec3> vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(2, 0, 0)};
  const std::vector<Triangle> triangles = {{0, 1, 2}, {0, 0, 1}, {0, 1, 3}};
  std::vector<bool> flags;
  EXPECT_EQ(kernels::FindDegenerateTriangles(vertices, triangles, 1e-12, flags), 2u);
  EXPECT_EQ(flags, (std::vector<bool>{false, true, true}));
}

TEST(ClosestPoint, AgreesWithDenseSamplingOfTheTriangle) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3 p(u(rng), u(rng), u(rng));
    const double exact = (kernels::ClosestPointOnTriangle(p, a, b, c) - p).norm();
    double sampled = std::numeric_limits<double>::infinity();
    const int n = 200;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n - i; ++j) {
        const Vec3 q = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
        sampled = std::min(sampled, (q - p).norm());
      }
    }
    EXPECT_LE(exact, sampled + 1e-12);
    EXPECT_NEAR(exact, sampled, 0.05);
  }
}

class EmbreeSceneTest : public ::testing::Test {
 protected:
  kernels::EmbreeDevice device_;
};

TEST_F(EmbreeSceneTest, RayHitsTheNearFaceAtTheRightDistance) {
  const TriangleMesh box = BoxMesh(Vec3::Zero(), Vec3::Ones());
  const kernels::TriangleScene scene(device_, box.vertices, box.triangles);
  const auto hit = scene.FirstHit(Vec3(-2, 0.5, 0.5), Vec3::UnitX());
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.distance, 2.0, 1e-6);
  EXPECT_LT(hit.exit_cosine, 0);  // entering through the outside of the face
  const auto from_inside = scene.FirstHit(Vec3(0.5, 0.5, 0.5), Vec3::UnitX());
  ASSERT_TRUE(from_inside.hit);
  EXPECT_NEAR(from_inside.distance, 0.5, 1e-6);
  EXPECT_GT(from_inside.exit_cosine, 0);
  EXPECT_FALSE(scene.FirstHit(Vec3(-2, 0.5, 0.5), -Vec3::UnitX()).hit);
  EXPECT_FALSE(scene.FirstHit(Vec3(-2, 0.5, 0.5), Vec3::UnitX(), 0, 1.5).hit);
}

TEST_F(EmbreeSceneTest, ClosestPointAndContainment) {
  const TriangleMesh box = BoxMesh(Vec3::Zero(), Vec3(2, 1, 1));
  const kernels::TriangleScene scene(device_, box.vertices, box.triangles);
  const auto outside = scene.Closest(Vec3(3, 0.5, 0.5));
  ASSERT_TRUE(outside.found);
  EXPECT_NEAR(outside.distance, 1.0, 1e-12);
  EXPECT_NEAR(scene.Closest(Vec3(1.0, 0.5, 0.9)).distance, 0.1, 1e-12);
  EXPECT_NEAR(scene.Closest(Vec3(3, 2, 0.5)).distance, std::sqrt(2.0), 1e-12);  // edge
  EXPECT_FALSE(scene.Closest(Vec3(3, 0.5, 0.5), 0.5).found);
  EXPECT_TRUE(scene.Contains(Vec3(1.0, 0.5, 0.5)));
  EXPECT_TRUE(scene.Contains(Vec3(0.01, 0.01, 0.99)));
  EXPECT_FALSE(scene.Contains(Vec3(2.01, 0.5, 0.5)));
  EXPECT_FALSE(scene.Contains(Vec3(-5, -5, -5)));
}

// A closed surface that passes through itself (two overlapping boxes in one mesh, as real
// CAD tessellations sometimes are): a point inside the big box whose rays first cross the
// slab's faces from outside is still inside (winding 1), and a point in both has winding 2.
TEST_F(EmbreeSceneTest, ContainmentCountsTheWindingOfSelfOverlappingSurfaces) {
  TriangleMesh mesh = BoxMesh(Vec3::Zero(), Vec3(10, 10, 10));
  const TriangleMesh slab = BoxMesh(Vec3(-1, -1, 7), Vec3(11, 11, 8));
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), slab.vertices.begin(), slab.vertices.end());
  for (const Triangle& t : slab.triangles) mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  const kernels::TriangleScene scene(device_, mesh.vertices, mesh.triangles);
  // Two of the three skew rays from here reach the slab (z = 7) before leaving the box.
  EXPECT_TRUE(scene.Contains(Vec3(5, 5, 5)));
  EXPECT_TRUE(scene.Contains(Vec3(5, 5, 7.5)));   // in both
  EXPECT_TRUE(scene.Contains(Vec3(-0.5, 5, 7.5)));  // in the slab only
  EXPECT_FALSE(scene.Contains(Vec3(5, 5, 12)));
  EXPECT_FALSE(scene.Contains(Vec3(5, 5, -3)));  // below: its rays cross the box and the slab
}

TEST_F(EmbreeSceneTest, ClosestPointMatchesBruteForceOnACylinder) {
  const TriangleMesh cylinder = datasets::CylinderMesh(Vec3::Zero(), 1.0, 2.0, 24);
  const kernels::TriangleScene scene(device_, cylinder.vertices, cylinder.triangles);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2, 3);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 p(u(rng), u(rng), u(rng));
    double brute = std::numeric_limits<double>::infinity();
    for (const Triangle& t : cylinder.triangles) {
      const Vec3 q = kernels::ClosestPointOnTriangle(p, cylinder.vertices[t[0]],
                                                     cylinder.vertices[t[1]],
                                                     cylinder.vertices[t[2]]);
      brute = std::min(brute, (q - p).norm());
    }
    EXPECT_NEAR(scene.Closest(p).distance, brute, 1e-9) << p.transpose();
  }
}

TEST_F(EmbreeSceneTest, SweepsHitWhatLiesAheadAndSlideAlongTouchingFaces) {
  const TriangleMesh low = BoxMesh(Vec3::Zero(), Vec3::Ones());
  const TriangleMesh high = BoxMesh(Vec3(0.5, 0.5, 3), Vec3(1.5, 1.5, 4));  // ahead, off to a side
  const TriangleMesh beside = BoxMesh(Vec3(1, 0, 0), Vec3(2, 1, 1));        // touching at x = 1
  const kernels::TriangleScene sl(device_, low.vertices, low.triangles);
  const kernels::TriangleScene sh(device_, high.vertices, high.triangles);
  const kernels::TriangleScene sb(device_, beside.vertices, beside.triangles);
  kernels::SweepRequest request;
  request.inset = 0.01;
  request.spacing = 0.05;
  request.direction = Vec3::UnitZ();
  EXPECT_TRUE(kernels::SweepBlocked(sl, sh, request));   // far away, still in the path
  EXPECT_FALSE(kernels::SweepBlocked(sh, sl, request));  // moving away
  EXPECT_FALSE(kernels::SweepBlocked(sl, sb, request));  // sliding along the shared face
  request.direction = Vec3::UnitX();
  EXPECT_TRUE(kernels::SweepBlocked(sl, sb, request));
  EXPECT_FALSE(kernels::SweepBlocked(sl, sh, request));
  request.direction = Vec3(1, 1, 3).normalized();
  EXPECT_TRUE(kernels::SweepBlocked(sl, sh, request));
}

// A probe ray meets what lies ahead, and its hits are collisions the full sweep finds too; it
// proves nothing where it misses. Moving away, sliding along a shared face and a sample of a
// part thinner than the inset (dropped, as the sweep drops it) never hit.
TEST_F(EmbreeSceneTest, ProbeRaysMeetWhatLiesAheadAndNothingElse) {
  const TriangleMesh low = BoxMesh(Vec3::Zero(), Vec3::Ones());
  const TriangleMesh high = BoxMesh(Vec3(0.5, 0.5, 3), Vec3(1.5, 1.5, 4));
  const TriangleMesh beside = BoxMesh(Vec3(1, 0, 0), Vec3(2, 1, 1));
  const TriangleMesh thin = BoxMesh(Vec3(0.6, 0.6, 0), Vec3(0.9, 0.9, 0.005));
  const kernels::TriangleScene sl(device_, low.vertices, low.triangles);
  const kernels::TriangleScene sh(device_, high.vertices, high.triangles);
  const kernels::TriangleScene sb(device_, beside.vertices, beside.triangles);
  const kernels::TriangleScene st(device_, thin.vertices, thin.triangles);
  const double inset = 0.01;
  const std::vector<std::uint32_t> all = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  const auto probe = [&](const kernels::TriangleScene& a, const kernels::TriangleScene& b,
                         const Vec3& d, std::span<const std::uint32_t> triangles) {
    return kernels::ProbeSweepHit(a, b, d, inset, triangles);
  };
  const std::optional<kernels::SweepHit> up = probe(sl, sh, Vec3::UnitZ(), all);
  ASSERT_TRUE(up.has_value());
  EXPECT_NEAR(up->point.z(), 3.0, 1e-6);  // on high's bottom face, over low (Embree: floats)
  EXPECT_GE(up->point.x(), 0.5);
  EXPECT_LE(up->point.x(), 1.0);
  EXPECT_NEAR(up->depth, 1.0, 1e-6);  // through high, to its top
  EXPECT_FALSE(probe(sl, sh, -Vec3::UnitZ(), all));
  EXPECT_FALSE(probe(sl, sb, Vec3::UnitZ(), all));
  EXPECT_TRUE(probe(sl, sb, Vec3::UnitX(), all));
  EXPECT_FALSE(probe(st, sh, Vec3::UnitZ(), all));
  // Only the triangles listed cast: low's bottom (z = 0) lies under high too, its side x = 0
  // does not.
  std::vector<std::uint32_t> bottom, side;
  for (std::uint32_t i = 0; i < low.triangles.size(); ++i) {
    const Triangle& t = low.triangles[i];
    const Vec3 centre = (low.vertices[t[0]] + low.vertices[t[1]] + low.vertices[t[2]]) / 3.0;
    if (centre.z() == 0 && centre.x() > 0.5 && centre.y() > 0.5) bottom.push_back(i);
    if (centre.x() == 0) side.push_back(i);
  }
  ASSERT_FALSE(bottom.empty());
  ASSERT_EQ(side.size(), 2u);
  EXPECT_TRUE(probe(sl, sh, Vec3::UnitZ(), bottom));
  EXPECT_FALSE(probe(sl, sh, Vec3::UnitZ(), side));
  // Against the full sweep, on random boxes and directions: every probe hit is a sweep's.
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  kernels::SweepRequest request;
  request.inset = inset;
  request.spacing = 0.02;
  int hits = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Vec3 corner(1.5 * unit(random), 1.5 * unit(random), 1.5 * unit(random));
    const TriangleMesh other =
        BoxMesh(corner, corner + Vec3(0.6, 0.7, 0.8) + 0.3 * Vec3::Ones() * unit(random));
    const kernels::TriangleScene so(device_, other.vertices, other.triangles);
    request.direction = Vec3(unit(random), unit(random), unit(random)).normalized();
    if (probe(sl, so, request.direction, all)) {
      ++hits;
      EXPECT_TRUE(kernels::SweepBlocked(sl, so, request)) << trial;
    }
  }
  EXPECT_GT(hits, 10);
}

TEST_F(EmbreeSceneTest, PointVisibilityRays) {
  // A weld site above a plate: visible from above, hidden from below, and a ray shorter than
  // the gap does not reach the plate.
  const TriangleMesh plate = BoxMesh(Vec3(-1, -1, -0.1), Vec3(1, 1, 0));
  const kernels::TriangleScene scene(device_, plate.vertices, plate.triangles);
  const Vec3 site(0.2, 0.3, 0.5);
  EXPECT_FALSE(kernels::RayBlocked(scene, site, Vec3::UnitZ()));
  EXPECT_TRUE(kernels::RayBlocked(scene, site, -Vec3::UnitZ()));
  EXPECT_FALSE(kernels::RayBlocked(scene, site, -Vec3::UnitZ(), 0.4));
  EXPECT_FALSE(kernels::RayBlocked(scene, Vec3(1.5, 0, 0.5), -Vec3::UnitZ()));
}

TEST_F(EmbreeSceneTest, OverlappingBoxesInterfereByTheOverlapDepth) {
  const TriangleMesh a = BoxMesh(Vec3::Zero(), Vec3::Ones());
  const TriangleMesh b = BoxMesh(Vec3(0.9, 0.2, 0.2), Vec3(2, 0.8, 0.8));
  const kernels::TriangleScene sa(device_, a.vertices, a.triangles);
  const kernels::TriangleScene sb(device_, b.vertices, b.triangles);
  kernels::InterferenceRequest request;
  request.tolerance = 0.01;
  const auto result = kernels::MeasureInterference(sa, sb, request);
  EXPECT_TRUE(result.interferes);
  // b's left face lies 0.1 inside a; a's right face lies inside b, up to 0.1 from b's faces.
  EXPECT_GT(result.max_depth, 0.05);
  EXPECT_LE(result.max_depth, 0.1 + 1e-9);
  // Surface inside the other part: b's left face (0.36) + a's right face patch (0.36) + the
  // strips of b's side faces inside a (4 x 0.6 x 0.1), less what the tolerance excludes.
  EXPECT_GT(result.area_inside, 0.4);
  EXPECT_LT(result.area_inside, 0.97);
}

TEST_F(EmbreeSceneTest, TouchingAndNearlyTouchingBoxesDoNotInterfere) {
  const TriangleMesh a = BoxMesh(Vec3::Zero(), Vec3::Ones());
  kernels::InterferenceRequest request;
  request.tolerance = 0.01;
  for (double gap : {0.0, 0.005, -0.005}) {  // -0.005: overlap within the tolerance
    const TriangleMesh b = BoxMesh(Vec3(1 + gap, 0, 0), Vec3(2, 1, 1));
    const kernels::TriangleScene sa(device_, a.vertices, a.triangles);
    const kernels::TriangleScene sb(device_, b.vertices, b.triangles);
    EXPECT_FALSE(kernels::MeasureInterference(sa, sb, request).interferes) << gap;
  }
}

TEST_F(EmbreeSceneTest, AContainedPartInterferes) {
  const TriangleMesh outer = BoxMesh(Vec3::Zero(), Vec3::Constant(3));
  const TriangleMesh inner = BoxMesh(Vec3::Ones(), Vec3::Constant(2));
  const kernels::TriangleScene so(device_, outer.vertices, outer.triangles);
  const kernels::TriangleScene si(device_, inner.vertices, inner.triangles);
  kernels::InterferenceRequest request;
  request.tolerance = 0.01;
  const auto result = kernels::MeasureInterference(so, si, request);
  EXPECT_TRUE(result.interferes);
  EXPECT_NEAR(result.max_depth, 1.0, 0.2);
  EXPECT_TRUE(result.b_inside_a);
  EXPECT_FALSE(result.a_inside_b);
  // Flush with one face of the outer box, still wholly inside; poking out of it, not.
  const TriangleMesh flush = BoxMesh(Vec3(1, 1, 1), Vec3(3, 2, 2));
  const kernels::TriangleScene sf(device_, flush.vertices, flush.triangles);
  EXPECT_TRUE(kernels::MeasureInterference(sf, so, request).a_inside_b);
  const TriangleMesh poking = BoxMesh(Vec3(1, 1, 1), Vec3(3.5, 2, 2));
  const kernels::TriangleScene sp(device_, poking.vertices, poking.triangles);
  const auto poke = kernels::MeasureInterference(sp, so, request);
  EXPECT_TRUE(poke.interferes);
  EXPECT_FALSE(poke.a_inside_b);
  EXPECT_FALSE(poke.b_inside_a);
}

// Area samples: inside the triangle, weights summing to its area, every point of it within a
// cell's reach of a sample, and a sliver cut along its length only (its count grows with its
// area, as a subdivision by the longest edge would not).
TEST(TriangleSamples, CoverTheTriangleWithCellsAtMostTheSpacingAlongEitherEdge) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 a(coordinate(random), coordinate(random), coordinate(random));
    const Vec3 b(coordinate(random), coordinate(random), coordinate(random));
    const Vec3 c(coordinate(random), coordinate(random), coordinate(random));
    const double spacing = 0.05 + 0.3 * (coordinate(random) + 1);
    const Vec3 normal = (b - a).cross(c - a);
    const double area = 0.5 * normal.norm();
    std::vector<Vec3> points;
    double total = 0;
    kernels::ForEachAreaSample(a, b, c, spacing, 1000, [&](const Vec3& p, double w) {
      points.push_back(p);
      total += w;
      EXPECT_GT(w, 0);
    });
    ASSERT_FALSE(points.empty());
    EXPECT_NEAR(total, area, 1e-12 * std::max(1.0, area));
    for (const Vec3& p : points) {
      // Barycentric coordinates all positive: strictly inside.
      const double u = (b - p).cross(c - p).dot(normal) / normal.squaredNorm();
      const double v = (c - p).cross(a - p).dot(normal) / normal.squaredNorm();
      EXPECT_GT(u, 0);
      EXPECT_GT(v, 0);
      EXPECT_GT(1 - u - v, 0);
    }
    // Any point of the triangle lies within a cell (two spacings across) of some sample.
    std::uniform_real_distribution<double> unit(0, 1);
    for (int k = 0; k < 50; ++k) {
      double s = unit(random), r = unit(random);
      if (s + r > 1) {
        s = 1 - s;
        r = 1 - r;
      }
      const Vec3 q = a + s * (b - a) + r * (c - a);
      double nearest = std::numeric_limits<double>::infinity();
      for (const Vec3& p : points) nearest = std::min(nearest, (p - q).norm());
      EXPECT_LE(nearest, 2 * spacing);
    }
  }
  // A cylinder's facet, 10 long and 0.1 wide, at spacing 1: 10 cells, not 66.
  int count = 0;
  kernels::ForEachAreaSample(Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(10, 0.1, 0), 1.0, 24,
                             [&](const Vec3&, double) { ++count; });
  EXPECT_EQ(count, 10);
}

// One set of cell patterns serves many triangles: each gets the samples, in order, it gets alone
// (the patterns are kept by grid size, and the one asked for last is reused).
TEST(TriangleSamples, SharedPatternsGiveEachTriangleItsOwnSamples) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> coordinate(-1, 1);
  kernels::AreaSamplePatterns shared(24);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 a(coordinate(random), coordinate(random), coordinate(random));
    const Vec3 b(coordinate(random), coordinate(random), coordinate(random));
    const Vec3 c(coordinate(random), coordinate(random), coordinate(random));
    // Runs of one spacing, then another: patterns met again after others.
    const double spacing = 0.02 + 0.1 * ((trial / 3) % 7);
    std::vector<std::pair<Vec3, double>> alone, with_shared;
    kernels::ForEachAreaSample(a, b, c, spacing, 24,
                               [&](const Vec3& p, double w) { alone.emplace_back(p, w); });
    kernels::ForEachAreaSample(a, b, c, spacing, shared,
                               [&](const Vec3& p, double w) { with_shared.emplace_back(p, w); });
    ASSERT_EQ(alone, with_shared) << "triangle " << trial;
  }
}

// Greedy normal clusters against the plain scan that defines them, on normals spread over the
// sphere in runs of equal ones: past a few dozen clusters they are found through a grid, which
// must pick the same (first) cluster every time.
TEST(ContactNormals, ClustersAreTheFirstWithinTheAngleAsAScanFindsThem) {
  std::mt19937 random(5);
  std::normal_distribution<double> gaussian;
  for (const double angle : {0.0349, 0.2, 0.9}) {
    const double cos_cluster = std::cos(angle);
    std::vector<Vec3> normals;
    std::vector<double> areas;
    while (normals.size() < 6000) {
      const Vec3 n = Vec3(gaussian(random), gaussian(random), gaussian(random)).normalized();
      for (int run = 1 + static_cast<int>(normals.size() % 3); run > 0; --run) {
        normals.push_back(n);
        areas.push_back(0.5 + (normals.size() % 7));
      }
    }
    std::vector<kernels::NormalCluster> expected;
    for (std::size_t i = 0; i < normals.size(); ++i) {
      auto it = std::find_if(expected.begin(), expected.end(), [&](const auto& c) {
        return c.normal.dot(normals[i]) >= cos_cluster;
      });
      if (it == expected.end()) it = expected.insert(expected.end(), {normals[i], 0.0});
      it->area += areas[i];
    }
    const std::vector<kernels::NormalCluster> clusters =
        kernels::ClusterNormals(normals, areas, cos_cluster);
    ASSERT_EQ(clusters.size(), expected.size()) << "angle " << angle;
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      EXPECT_EQ(clusters[c].normal, expected[c].normal) << "cluster " << c;
      EXPECT_EQ(clusters[c].area, expected[c].area) << "cluster " << c;
    }
    if (angle < 0.1) {
      EXPECT_GT(clusters.size(), 1000u);  // far past the scan
    }
  }
}

// Support points against their definition computed plainly: greedy groups of normals within
// kSupportAngle of their first, and in each the farthest point (the first of equals) along each
// of kSupportDirections directions around the group's first normal, each point once.
TEST(ContactNormals, SupportPointsAreEachGroupsFarthestAsDefined) {
  std::mt19937 random(9);
  std::normal_distribution<double> gaussian;
  std::uniform_int_distribution<int> grid(-3, 3);
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Vec3> points, normals;
    for (int i = 0; i < 400; ++i) {
      // Coarse coordinates make ties along a direction common.
      points.emplace_back(grid(random), grid(random), 0.5 * grid(random));
      normals.push_back(
          i % 4 != 0 && !normals.empty()
              ? normals.back()
              : Vec3(gaussian(random), gaussian(random), gaussian(random)).normalized());
    }
    const double cos_group = std::cos(kernels::ContactPatch::kSupportAngle);
    constexpr int k = kernels::ContactPatch::kSupportDirections;
    std::vector<std::vector<int>> groups;
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
      std::size_t g = 0;
      while (g < groups.size() && normals[groups[g][0]].dot(normals[i]) < cos_group) ++g;
      if (g == groups.size()) groups.emplace_back();
      groups[g].push_back(i);
    }
    std::vector<std::pair<Vec3, Vec3>> expected;
    for (const std::vector<int>& group : groups) {
      Vec3 t1, t2;
      kernels::OrthonormalFrame(normals[group[0]], t1, t2);
      std::vector<int> chosen;
      for (int d = 0; d < k; ++d) {
        const double turn = 2.0 * std::numbers::pi * d / k;
        const Vec3 dir = std::cos(turn) * t1 + std::sin(turn) * t2;
        int best = group[0];
        for (int i : group) {
          if (points[i].dot(dir) > points[best].dot(dir)) best = i;
        }
        if (std::find(chosen.begin(), chosen.end(), best) == chosen.end()) chosen.push_back(best);
      }
      for (int i : chosen) expected.emplace_back(points[i], normals[i]);
    }
    const auto support = kernels::SupportPoints(points, normals);
    ASSERT_EQ(support.size(), expected.size()) << "trial " << trial;
    for (std::size_t i = 0; i < support.size(); ++i) {
      EXPECT_EQ(support[i].point, expected[i].first) << "trial " << trial << ", point " << i;
      EXPECT_EQ(support[i].normal, expected[i].second) << "trial " << trial << ", point " << i;
    }
  }
}

// A block resting on a plate past its edge: the patch's support points reach the corners of
// the region that touches (its hull is that region, not one inset by the sampling) and lie in it.
TEST_F(EmbreeSceneTest, ContactSupportPointsReachTheEdgesOfTheTouchingRegion) {
  const TriangleMesh plate = BoxMesh(Vec3(-1.3, -1, 0), Vec3(1.5, 3, 1));
  const TriangleMesh block = BoxMesh(Vec3(0, 0, 1), Vec3(2, 1, 2));
  const kernels::TriangleScene sp(device_, plate.vertices, plate.triangles);
  const kernels::TriangleScene sb(device_, block.vertices, block.triangles);
  kernels::ContactRequest request;
  request.tolerance = 1e-3;
  const kernels::PairContacts contacts = kernels::FindContacts(sb, sp, request);
  ASSERT_EQ(contacts.patches.size(), 1u);
  const kernels::ContactPatch& patch = contacts.patches.front();
  EXPECT_NEAR(patch.area, 1.5, 0.05);  // sampled: the cells across its edge count whole
  std::vector<Eigen::Vector2d> outline;
  for (const kernels::ContactPatch::SupportPoint& s : patch.support) {
    EXPECT_NEAR(s.point.z(), 1, 1e-12);
    EXPECT_GE(s.point.x(), -1e-12);
    EXPECT_LE(s.point.x(), 1.5 + 1e-12);
    EXPECT_GE(s.point.y(), -1e-12);
    EXPECT_LE(s.point.y(), 1 + 1e-12);
    EXPECT_TRUE(s.normal.isApprox(-Vec3::UnitZ(), 1e-12)) << s.normal.transpose();
    outline.emplace_back(s.point.x(), s.point.y());
  }
  const std::vector<Eigen::Vector2d> hull = kernels::ConvexHull(outline);
  double twice = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d &p = hull[i], &q = hull[(i + 1) % hull.size()];
    twice += p.x() * q.y() - q.x() * p.y();
  }
  EXPECT_NEAR(0.5 * twice, 1.5, 1e-9);
}

// Coincident analytic surfaces, within a distance and an angle; anything else is not one.
TEST(Contacts, CoincidentSurfacesWithinTolerance) {
  using Kind = AnalyticSurface::Kind;
  const auto make = [](Kind kind, Vec3 origin, Vec3 axis, double radius, double angle = 0) {
    AnalyticSurface s;
    s.kind = kind;
    s.origin = origin;
    s.axis = axis.normalized();
    s.radius = radius;
    s.half_angle = angle;
    return s;
  };
  const double tol = 0.01, angle = 0.0175;
  using kernels::ContactType;
  using kernels::CoincidentSurfaces;
  const auto shaft = make(Kind::kCylinder, Vec3::Zero(), Vec3::UnitZ(), 10);
  EXPECT_EQ(CoincidentSurfaces(shaft, make(Kind::kCylinder, Vec3(0, 0, 50), -Vec3::UnitZ(), 10.005), tol, angle),
            ContactType::kCylinderCylinder);  // same axis line, either sense
  EXPECT_EQ(CoincidentSurfaces(shaft, make(Kind::kCylinder, Vec3::Zero(), Vec3::UnitZ(), 10.5), tol, angle),
            ContactType::kOther);  // a press fit's radii differ
  EXPECT_EQ(CoincidentSurfaces(shaft, make(Kind::kCylinder, Vec3(0.1, 0, 0), Vec3::UnitZ(), 10), tol, angle),
            ContactType::kOther);  // off axis
  EXPECT_EQ(CoincidentSurfaces(shaft, make(Kind::kCylinder, Vec3::Zero(), Vec3(0.05, 0, 1), 10), tol, angle),
            ContactType::kOther);  // tilted by 2.9 degrees
  // A cone described from two reference points of one surface is one cone; opening the other
  // way or at another angle it is not.
  const double a10 = 10 * std::acos(-1.0) / 180;
  const auto cone = make(Kind::kCone, Vec3::Zero(), Vec3::UnitZ(), 10, a10);
  EXPECT_EQ(CoincidentSurfaces(cone, make(Kind::kCone, Vec3(0, 0, 40), Vec3::UnitZ(), 10 + 40 * std::tan(a10), a10), tol, angle),
            ContactType::kConeCone);
  EXPECT_EQ(CoincidentSurfaces(cone, make(Kind::kCone, Vec3::Zero(), -Vec3::UnitZ(), 10, a10), tol, angle),
            ContactType::kOther);
  EXPECT_EQ(CoincidentSurfaces(cone, make(Kind::kCone, Vec3::Zero(), Vec3::UnitZ(), 10, 2 * a10), tol, angle),
            ContactType::kOther);
  const auto plane = make(Kind::kPlane, Vec3::Zero(), Vec3::UnitZ(), 0);
  EXPECT_EQ(CoincidentSurfaces(plane, make(Kind::kPlane, Vec3(5, 3, 0.005), -Vec3::UnitZ(), 0), tol, angle),
            ContactType::kPlanePlane);
  EXPECT_EQ(CoincidentSurfaces(plane, make(Kind::kPlane, Vec3(5, 3, 0.02), Vec3::UnitZ(), 0), tol, angle),
            ContactType::kOther);
  EXPECT_EQ(CoincidentSurfaces(make(Kind::kSphere, Vec3::Ones(), Vec3::UnitZ(), 3),
                               make(Kind::kSphere, Vec3::Ones(), Vec3::UnitX(), 3.001), tol, angle),
            ContactType::kSphereSphere);
  EXPECT_EQ(CoincidentSurfaces(shaft, plane, tol, angle), ContactType::kOther);
}


// Facet samples of a tessellated surface of revolution about +z: a profile of (radius,
// height) points swept over [0, arc] in `segments` flat quads, each sampled at points of its
// two triangles with the triangle's normal (outward), then moved by `pose`.
struct FacetSamples {
  std::vector<Vec3> points, normals;
  std::vector<double> weights;
};
FacetSamples RevolvedFacets(const std::vector<std::pair<double, double>>& profile, double arc,
                            int segments, const Eigen::Isometry3d& pose) {
  FacetSamples out;
  const auto at = [&](int j, int i) {
    const double t = arc * i / segments;
    return Vec3(profile[j].first * std::cos(t), profile[j].first * std::sin(t), profile[j].second);
  };
  const auto add = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    Vec3 n = (b - a).cross(c - a);
    const double area = 0.5 * n.norm();
    if (area < 1e-12) return;
    n.normalize();
    if (n.dot((a + b + c) / 3 - Vec3(0, 0, ((a + b + c) / 3).z())) < 0) n = -n;  // outward
    for (const Vec3& w : {Vec3(Vec3::Constant(1.0 / 3)), Vec3(0.6, 0.2, 0.2), Vec3(0.2, 0.6, 0.2), Vec3(0.2, 0.2, 0.6)}) {
      out.points.push_back(pose * (w[0] * a + w[1] * b + w[2] * c));
      out.normals.push_back(pose.linear() * n);
      out.weights.push_back(area / 4);
    }
  };
  for (std::size_t j = 0; j + 1 < profile.size(); ++j) {
    for (int i = 0; i < segments; ++i) {
      add(at(j, i), at(j, i + 1), at(j + 1, i + 1));
      add(at(j, i), at(j + 1, i + 1), at(j + 1, i));
    }
  }
  return out;
}

double AngleDegrees(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(std::abs(a.normalized().dot(b.normalized())), 0.0, 1.0)) * 180 /
         std::acos(-1.0);
}

// Tessellations of a cylinder, a cone and a sphere (partial arcs, coarse, in a skew pose) fit
// the primitive they approximate, within the chordal deflection; a bend of two planes and a
// surface held to less than its deflection fit nothing.
// About a skew axis: a solid hexagonal prism (a 6-sided faceted cylinder) shows its six flats
// and their distance; a finely faceted round cylinder shows none (no facet strip holds 2% of
// its side) and is a shank on its own radius, a bore turned inside out; the axis crosses each
// end once however many facets meet there.
TEST(Coaxial, FlatsShankOrBoreAndAxisCrossings) {
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Vec3 shift(3, -4, 5);
  const auto placed = [&](TriangleMesh mesh) {
    for (Vec3& v : mesh.vertices) v = turn * v + shift;
    return mesh;
  };
  kernels::CoaxialRequest request;
  request.origin = shift;
  request.axis = turn * Vec3::UnitZ();
  request.tolerance = 0.01;

  const TriangleMesh hex = placed(datasets::CylinderMesh(Vec3::Zero(), 5.0, 8.0, 6));
  request.radius = 2.0;
  const kernels::CoaxialProfile h = kernels::ProfileAboutAxis(hex.vertices, hex.triangles, request);
  EXPECT_EQ(h.side_planes, 6);
  EXPECT_NEAR(h.side_plane_share, 1.0, 1e-12);
  EXPECT_NEAR(h.side_plane_distance, 5.0 * std::cos(std::numbers::pi / 6), 1e-9);
  EXPECT_NEAR(h.radial_max, 5.0, 1e-9);
  EXPECT_NEAR(h.axial_min, 0.0, 1e-9);
  EXPECT_NEAR(h.axial_max, 8.0, 1e-9);
  EXPECT_TRUE(h.HasWide());
  ASSERT_EQ(h.axis_crossings.size(), 2u);
  EXPECT_NEAR(h.axis_crossings[0], 0.0, 1e-9);
  EXPECT_NEAR(h.axis_crossings[1], 8.0, 1e-9);
  EXPECT_EQ(h.outward_area + h.inward_area, 0.0);  // nothing on a cylinder of radius 2

  TriangleMesh round = placed(datasets::CylinderMesh(Vec3::Zero(), 5.0, 8.0, 64));
  const kernels::CoaxialProfile flats = kernels::ProfileAboutAxis(round.vertices, round.triangles, request);
  EXPECT_EQ(flats.side_planes, 0);
  EXPECT_EQ(flats.side_plane_share, 0.0);
  request.radius = 5.0;
  const kernels::CoaxialProfile shank = kernels::ProfileAboutAxis(round.vertices, round.triangles, request);
  EXPECT_TRUE(shank.Shank());
  EXPECT_FALSE(shank.Bore());
  EXPECT_NEAR(shank.outward_area, 64 * 8.0 * 2 * 5.0 * std::sin(std::numbers::pi / 64), 1e-9);
  EXPECT_NEAR(shank.cylinder_min, 0.0, 1e-9);
  EXPECT_NEAR(shank.cylinder_max, 8.0, 1e-9);
  EXPECT_FALSE(shank.HasWide());
  for (Triangle& t : round.triangles) std::swap(t[1], t[2]);
  const kernels::CoaxialProfile bore = kernels::ProfileAboutAxis(round.vertices, round.triangles, request);
  EXPECT_TRUE(bore.Bore());
  EXPECT_FALSE(bore.Shank());
}

TEST(SurfaceFit, TessellatedPrimitivesFitTheirSurfaces) {
  const double pi = std::acos(-1.0);
  const Eigen::Isometry3d pose =
      Eigen::Translation3d(3, -7, 11) * Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized());
  const Vec3 axis = pose.linear() * Vec3::UnitZ(), centre = pose * Vec3::Zero();
  const int segments = 18;
  const double arc = 2 * pi / 3, sagitta = 10 * (1 - std::cos(arc / segments / 2));
  const kernels::SurfaceFitRequest request{.max_distance = 2 * sagitta};
  using Kind = AnalyticSurface::Kind;

  const FacetSamples cylinder = RevolvedFacets({{10, 0}, {10, 25}}, arc, segments, pose);
  kernels::SurfaceFit fit = kernels::FitSurface(cylinder.points, cylinder.normals, cylinder.weights, request);
  ASSERT_TRUE(fit.found);
  EXPECT_EQ(fit.surface.kind, Kind::kCylinder);
  EXPECT_LT(AngleDegrees(fit.surface.axis, axis), 0.01);
  EXPECT_NEAR(fit.surface.radius, 10, sagitta);
  EXPECT_NEAR(fit.surface.DistanceTo(centre + 10 * (pose.linear() * Vec3::UnitX())), 0, sagitta);

  const double half_angle = 10 * pi / 180;
  const FacetSamples cone =
      RevolvedFacets({{10, 0}, {10 + 40 * std::tan(half_angle), 40}}, arc, segments, pose);
  fit = kernels::FitSurface(cone.points, cone.normals, cone.weights, request);
  ASSERT_TRUE(fit.found);
  EXPECT_EQ(fit.surface.kind, Kind::kCone);
  EXPECT_GT(fit.surface.axis.dot(axis), 0.9999);  // the opening side
  EXPECT_NEAR(fit.surface.half_angle, half_angle, 1e-3);
  EXPECT_NEAR(fit.surface.DistanceTo(centre + 10 * (pose.linear() * Vec3::UnitX())), 0, sagitta);

  std::vector<std::pair<double, double>> meridian;
  for (int k = 0; k <= 8; ++k) {
    const double t = -pi / 2 + pi * k / 8;
    meridian.push_back({10 * std::cos(t), 10 * std::sin(t)});
  }
  const FacetSamples sphere = RevolvedFacets(meridian, arc, segments, pose);
  fit = kernels::FitSurface(sphere.points, sphere.normals, sphere.weights,
                            {.max_distance = 10 * (1 - std::cos(pi / 16))});
  ASSERT_TRUE(fit.found);
  EXPECT_EQ(fit.surface.kind, Kind::kSphere);
  EXPECT_LT((fit.surface.origin - centre).norm(), 0.05);
  EXPECT_NEAR(fit.surface.radius, 10, 10 * (1 - std::cos(pi / 16)));

  // A bend: two planes at 90 degrees, 20 across.
  const FacetSamples bend = RevolvedFacets({{0, 20}, {20, 20}, {20, 0}}, pi / 2, 1, pose);
  EXPECT_FALSE(kernels::FitSurface(bend.points, bend.normals, bend.weights, request).found);
  // Held to a tenth of its deflection, the cylinder's facets are not a cylinder.
  EXPECT_FALSE(kernels::FitSurface(cylinder.points, cylinder.normals, cylinder.weights,
                                   {.max_distance = sagitta / 10})
                   .found);
  // A flat patch is a plane whatever its pose.
  const FacetSamples disc = RevolvedFacets({{0, 5}, {10, 5}}, arc, segments, pose);
  fit = kernels::FitSurface(disc.points, disc.normals, disc.weights, request);
  ASSERT_TRUE(fit.found);
  EXPECT_EQ(fit.surface.kind, Kind::kPlane);
  EXPECT_LT(AngleDegrees(fit.surface.axis, axis), 1e-9);
}


// A window of split pixels (all marked 2) over the projections of both scenes along d.
kernels::SweepRequest SplitWindow(const Vec3& d, const std::vector<Vec3>& points, double pixel, int cells) {
  kernels::SweepRequest request;
  request.direction = d;
  request.inset = 0.05;
  request.spacing = 2 * pixel;
  kernels::SweepRequest::Window w;
  kernels::OrthonormalFrame(d, w.u, w.v);
  if (d == Vec3::UnitZ()) {
    w.u = Vec3::UnitX();
    w.v = Vec3::UnitY();
  }
  w.pixel = pixel;
  double lo_u = 1e300, hi_u = -1e300, lo_v = 1e300, hi_v = -1e300;
  for (const Vec3& p : points) {
    lo_u = std::min(lo_u, p.dot(w.u));
    hi_u = std::max(hi_u, p.dot(w.u));
    lo_v = std::min(lo_v, p.dot(w.v));
    hi_v = std::max(hi_v, p.dot(w.v));
  }
  w.x0 = static_cast<int>(std::floor(lo_u / pixel)) - 2;
  w.y0 = static_cast<int>(std::floor(lo_v / pixel)) - 2;
  const int cols = static_cast<int>(std::ceil(hi_u / pixel)) + 2 - w.x0;
  const int rows = static_cast<int>(std::ceil(hi_v / pixel)) + 2 - w.y0;
  w.mask = cv::Mat1b(rows, cols, static_cast<unsigned char>(2));
  w.cells = cells;
  request.window = std::move(w);
  return request;
}

std::vector<Vec3> Joined(const TriangleMesh& a, const TriangleMesh& b) {
  std::vector<Vec3> points = a.vertices;
  points.insert(points.end(), b.vertices.begin(), b.vertices.end());
  return points;
}

// A sweep over every sample, with no window.
kernels::SweepRequest PlainSweep(const Vec3& d, double inset, double spacing) {
  kernels::SweepRequest request;
  request.direction = d;
  request.inset = inset;
  request.spacing = spacing;
  return request;
}

// What a proof that settles a pair implies: `hit` (the plain sweep's) is false, and so is the
// sweep with every pixel of a window (of `pixel`) split into cells. The trial and the proof's
// `what` (its centre or normal, `at`) name the case.
void ExpectNoSweepHit(bool hit, const kernels::TriangleScene& a, const kernels::TriangleScene& b,
                      const TriangleMesh& mesh_a, const TriangleMesh& mesh_b, const Vec3& d,
                      double pixel, int trial, const char* what, const Vec3& at) {
  std::ostringstream named;
  named << "trial " << trial << ": direction " << d.transpose() << ", " << what << " "
        << at.transpose();
  const std::string context = named.str();
  EXPECT_FALSE(hit) << context;
  const kernels::SweepRequest split = SplitWindow(d, Joined(mesh_a, mesh_b), pixel, 4);
  EXPECT_FALSE(kernels::FirstSweepHit(a, b, split).has_value()) << context;
}

// A box above another, overlapping half of it across z: moving up, only the pixels over the
// overlap (x in [0.5, 1]) can hit; side by side (a seam of sliding faces), none can.
TEST_F(EmbreeSceneTest, SplitPixelFilterKeepsOnlyWhereAPartIsAhead) {
  const TriangleMesh below = BoxMesh(Vec3::Zero(), Vec3::Ones());
  const TriangleMesh above = BoxMesh(Vec3(0.5, 0, 2), Vec3(1.5, 1, 3));
  const TriangleMesh beside = BoxMesh(Vec3(1, 0, 0), Vec3(2, 1, 1));
  const kernels::TriangleScene a(device_, below.vertices, below.triangles);
  const kernels::TriangleScene b(device_, above.vertices, above.triangles);
  const kernels::TriangleScene c(device_, beside.vertices, beside.triangles);
  kernels::SweepRequest request = SplitWindow(Vec3::UnitZ(), Joined(below, above), 0.25, 4);
  cv::Mat1b& mask = request.window->mask;
  EXPECT_EQ(kernels::KeepSplitPixelsThatCanHit(a, b, request, mask), 8);
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      const double u = (request.window->x0 + x) * 0.25, v = (request.window->y0 + y) * 0.25;
      const bool over_overlap = u >= 0.5 - 1e-9 && u + 0.25 <= 1 + 1e-9 && v >= -1e-9 && v + 0.25 <= 1 + 1e-9;
      EXPECT_EQ(mask(y, x), over_overlap ? 2 : 0) << "pixel at u " << u << ", v " << v;
    }
  }
  // Moving down, nothing of the other lies ahead of either.
  request = SplitWindow(-Vec3::UnitZ(), Joined(below, above), 0.25, 4);
  EXPECT_EQ(kernels::KeepSplitPixelsThatCanHit(a, b, request, request.window->mask), 0);
  request = SplitWindow(Vec3::UnitZ(), Joined(below, beside), 0.25, 4);
  EXPECT_EQ(kernels::KeepSplitPixelsThatCanHit(a, c, request, request.window->mask), 0);
  request = SplitWindow(Vec3::UnitY(), Joined(below, beside), 0.25, 4);
  EXPECT_EQ(kernels::KeepSplitPixelsThatCanHit(a, c, request, request.window->mask), 0);
}

// Each triangle split in four, `times` times (a finer mesh of the same surface).
TriangleMesh Subdivided(TriangleMesh mesh, int times) {
  for (int round = 0; round < times; ++round) {
    std::vector<Triangle> finer;
    for (const Triangle& t : mesh.triangles) {
      unsigned mid[3];
      for (int e = 0; e < 3; ++e) {
        mid[e] = static_cast<unsigned>(mesh.vertices.size());
        mesh.vertices.push_back(0.5 * (mesh.vertices[t[e]] + mesh.vertices[t[(e + 1) % 3]]));
      }
      finer.push_back({t[0], mid[0], mid[2]});
      finer.push_back({mid[0], t[1], mid[1]});
      finer.push_back({mid[2], mid[1], t[2]});
      finer.push_back({mid[0], mid[1], mid[2]});
    }
    mesh.triangles = std::move(finer);
  }
  return mesh;
}

// The filter only drops pixels where the split sweep finds nothing: over random pairs of
// boxes (one of them, every other trial, of triangles too small to sample but at their
// incentres) and directions, every pixel where the sweep over that pixel alone hits (the
// brute force) is kept.
TEST_F(EmbreeSceneTest, SplitPixelFilterKeepsEveryPixelWhereTheSweepHits) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int hit_pixels = 0, dropped = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Vec3 corner(unit(random), unit(random), unit(random));
    const Vec3 size = Vec3(1.2, 1.2, 1.2) + 0.6 * Vec3(unit(random), unit(random), unit(random));
    const TriangleMesh first = Subdivided(BoxMesh(Vec3::Zero(), Vec3::Ones()), trial % 2 ? 3 : 0);
    TriangleMesh second = BoxMesh(2 * corner, 2 * corner + size);
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(0.5 * unit(random), Vec3(unit(random), unit(random), 1).normalized()).toRotationMatrix();
    for (Vec3& p : second.vertices) p = turn * p;
    const kernels::TriangleScene a(device_, first.vertices, first.triangles);
    const kernels::TriangleScene b(device_, second.vertices, second.triangles);
    const Vec3 d = Vec3(unit(random), unit(random), unit(random)).normalized();
    const kernels::SweepRequest all = SplitWindow(d, Joined(first, second), 0.4, 4);
    cv::Mat1b kept = all.window->mask.clone();
    kernels::KeepSplitPixelsThatCanHit(a, b, all, kept);
    for (int y = 0; y < kept.rows; ++y) {
      for (int x = 0; x < kept.cols; ++x) {
        kernels::SweepRequest one = all;
        one.window->mask = cv::Mat1b(kept.rows, kept.cols, static_cast<unsigned char>(0));
        one.window->mask(y, x) = 2;
        const bool hits = kernels::FirstSweepHit(a, b, one).has_value();
        hit_pixels += hits;
        dropped += kept(y, x) == 0;
        EXPECT_TRUE(!hits || kept(y, x) == 2) << "trial " << trial << ": direction " << d.transpose()
                                               << ", pixel (" << x << ", " << y << ") dropped";
      }
    }
  }
  // Both occur: pixels that hit, and pixels dropped.
  EXPECT_GT(hit_pixels, 100);
  EXPECT_GT(dropped, 1000);
}

TEST_F(EmbreeSceneTest, AContactPlaneSettlesSweepsOnlyWhereNoSampleCanHit) {
  const TriangleMesh plate = BoxMesh(Vec3::Zero(), Vec3(4, 4, 1));
  const TriangleMesh block = BoxMesh(Vec3(1, 1, 1), Vec3(3, 3, 2));   // resting on the plate
  const TriangleMesh sunk = BoxMesh(Vec3(1, 1, 0.9), Vec3(3, 3, 2));  // 2 insets into it
  const kernels::TriangleScene sp(device_, plate.vertices, plate.triangles);
  const kernels::TriangleScene sb(device_, block.vertices, block.triangles);
  const kernels::TriangleScene ss(device_, sunk.vertices, sunk.triangles);
  const double inset = 0.05;
  const Vec3 up = Vec3::UnitZ();  // from the plate's side to the block's
  const Vec3 lift = Vec3(1, 0, 1).normalized(), slide = Vec3::UnitX(),
             press = Vec3(1, 0, -1).normalized();
  EXPECT_TRUE(kernels::PlaneSeparatesSweeps(sb, sp, lift, inset, up));
  EXPECT_TRUE(kernels::PlaneSeparatesSweeps(sb, sp, slide, inset, up));
  EXPECT_TRUE(kernels::PlaneSeparatesSweeps(sp, sb, -lift, inset, -up));  // the plate leaving
  EXPECT_FALSE(kernels::PlaneSeparatesSweeps(sb, sp, press, inset, up));  // into the plate
  EXPECT_FALSE(kernels::PlaneSeparatesSweeps(sb, sp, lift, inset, -up));  // the wrong side
  EXPECT_FALSE(kernels::PlaneSeparatesSweeps(ss, sp, lift, inset, up));   // deeper than the inset
  EXPECT_FALSE(kernels::PlaneSeparatesSweeps(ss, sp, slide, inset, up));
  // Whenever a plane settles a pair, neither sweep hits, with or without a window of split
  // pixels: random boxes near each other, random directions, and their faces' normals.
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int settled = 0, hits = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const TriangleMesh first = Subdivided(BoxMesh(Vec3::Zero(), Vec3::Ones()), trial % 2 ? 2 : 0);
    const Vec3 corner(unit(random), unit(random), unit(random));
    TriangleMesh second =
        BoxMesh(Vec3::Zero(), Vec3(1, 1, 1) + 0.3 * Vec3(unit(random), unit(random), unit(random)));
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(0.3 * unit(random), Vec3(unit(random), unit(random), 1).normalized())
            .toRotationMatrix();
    // Its bottom face on the first box's top, tilted a little, and shifted across it.
    for (Vec3& p : second.vertices)
      p = turn * p + Vec3(corner.x(), corner.y(), 1 + 0.06 * corner.z());
    const kernels::TriangleScene a(device_, first.vertices, first.triangles);
    const kernels::TriangleScene b(device_, second.vertices, second.triangles);
    const Vec3 d = Vec3(unit(random), unit(random), unit(random)).normalized();
    const bool hit = kernels::FirstSweepHit(b, a, PlainSweep(d, inset, 0.05)).has_value();
    hits += hit;
    const Vec3 normals[] = {turn.col(2), Vec3::UnitZ(), -turn.col(2), Vec3::UnitX()};
    for (const Vec3& n : normals) {
      if (!kernels::PlaneSeparatesSweeps(b, a, d, inset, n)) continue;
      ++settled;
      ExpectNoSweepHit(hit, b, a, second, first, d, 0.2, trial, "normal", n);
    }
  }
  // Both occur: pairs a plane settles, and pairs the sweeps find blocked.
  EXPECT_GT(settled, 40);
  EXPECT_GT(hits, 40);
}

// A plate 9 x 9 x 2 about the z axis with a square hole through it, half a side 1.5.
TriangleMesh PlateWithSquareHole() {
  return datasets::VoxelSurfaceMesh({9, 9, 2}, 1.0, Vec3(-4.5, -4.5, 0), [](int i, int j, int) {
    return !(i >= 3 && i < 6 && j >= 3 && j < 6);
  });
}

// A pin in a plate's square hole (half a side 1.5), along the hole's axis.
TEST_F(EmbreeSceneTest, ACircleAboutABoreSettlesSweepsOnlyWhereNoSampleCanHit) {
  const TriangleMesh plate = PlateWithSquareHole();
  const auto pin = [](double radius, bool head) {
    TriangleMesh mesh = datasets::CylinderMesh(Vec3(0, 0, -1), radius, 3.0, 24);
    if (head) {  // resting on the plate, wider than the hole
      const TriangleMesh cap = datasets::BoxMesh(Vec3(-2.5, -2.5, 2), Vec3(2.5, 2.5, 3));
      const auto offset = static_cast<std::uint32_t>(mesh.vertices.size());
      mesh.vertices.insert(mesh.vertices.end(), cap.vertices.begin(), cap.vertices.end());
      for (Triangle t : cap.triangles)
        mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    }
    return mesh;
  };
  const double inset = 0.05;
  const kernels::TriangleScene sp(device_, plate.vertices, plate.triangles);
  const TriangleMesh loose = pin(1.2, false), headed = pin(1.2, true), tight = pin(1.6, false);
  const kernels::TriangleScene sl(device_, loose.vertices, loose.triangles);
  const kernels::TriangleScene sh(device_, headed.vertices, headed.triangles);
  const kernels::TriangleScene st(device_, tight.vertices, tight.triangles);
  const Vec3 up = Vec3::UnitZ(), axis = Vec3::Zero();
  EXPECT_TRUE(kernels::CircleSeparatesSweeps(sl, sp, up, inset, axis));
  EXPECT_TRUE(kernels::CircleSeparatesSweeps(sl, sp, -up, inset, axis));
  EXPECT_TRUE(kernels::CircleSeparatesSweeps(sp, sl, up, inset, axis));    // the plate moving
  EXPECT_TRUE(kernels::CircleSeparatesSweeps(sh, sp, up, inset, axis));    // head first
  EXPECT_FALSE(kernels::CircleSeparatesSweeps(sh, sp, -up, inset, axis));  // the head into it
  EXPECT_FALSE(kernels::CircleSeparatesSweeps(st, sp, up, inset, axis));   // wider than the hole
  EXPECT_FALSE(kernels::CircleSeparatesSweeps(sl, sp, up, inset, Vec3(1.4, 0, 0)));  // off the axis
  // Whenever a circle settles a pair, neither sweep hits, with or without a window of split
  // pixels: pins of random radius, placed and tilted at random, about random centres.
  std::mt19937 random(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int settled = 0, hits = 0;
  for (int trial = 0; trial < 160; ++trial) {
    TriangleMesh moved = pin(1.35 + 0.3 * unit(random), trial % 3 == 0);
    const Vec3 shift(0.2 * unit(random), 0.2 * unit(random), 0.1 * unit(random));
    for (Vec3& p : moved.vertices) p += shift;
    const kernels::TriangleScene a(device_, moved.vertices, moved.triangles);
    const Vec3 d = (Vec3::UnitZ() + 0.02 * Vec3(unit(random), unit(random), 0)).normalized() *
                   (unit(random) < 0 ? -1.0 : 1.0);
    const Vec3 centre(0.15 * unit(random), 0.15 * unit(random), unit(random));
    const bool hit = kernels::FirstSweepHit(a, sp, PlainSweep(d, inset, 0.15)).has_value();
    hits += hit;
    if (!kernels::CircleSeparatesSweeps(a, sp, d, inset, centre)) continue;
    ++settled;
    ExpectNoSweepHit(hit, a, sp, moved, plate, d, 0.25, trial, "centre", centre);
  }
  // Both occur: pairs a circle settles, and pairs the sweeps find blocked.
  EXPECT_GT(settled, 20);
  EXPECT_GT(hits, 20);
}

// A ball in a plate's square hole (half a side 1.5) that it does not touch: leaving it along
// the hole's axis it is free without a ray, as the plate leaving the ball is.
TEST_F(EmbreeSceneTest, ABoundingSphereSettlesSweepsOnlyWhereNoSampleCanHit) {
  const TriangleMesh plate = PlateWithSquareHole();
  const auto ball = [](const Vec3& centre, double radius) {
    TriangleMesh mesh = Subdivided(BoxMesh(-Vec3::Ones(), Vec3::Ones()), 3);
    for (Vec3& p : mesh.vertices) p = centre + radius * p.normalized();
    return mesh;
  };
  const double inset = 0.05;
  const TriangleMesh loose = ball(Vec3(0, 0, 1), 1.3), snug = ball(Vec3(0, 0, 1), 1.47);
  const kernels::TriangleScene sp(device_, plate.vertices, plate.triangles);
  const kernels::TriangleScene sl(device_, loose.vertices, loose.triangles);
  const kernels::TriangleScene ss(device_, snug.vertices, snug.triangles);
  const Vec3 up = Vec3::UnitZ();
  EXPECT_TRUE(kernels::SphereSeparatesSweeps(sl, sp, up, inset));
  EXPECT_TRUE(kernels::SphereSeparatesSweeps(sl, sp, -up, inset));
  EXPECT_TRUE(kernels::SphereSeparatesSweeps(sp, sl, up, inset));  // the plate leaving the ball
  EXPECT_FALSE(kernels::SphereSeparatesSweeps(sl, sp, Vec3::UnitX(), inset));  // into the wall
  EXPECT_FALSE(kernels::SphereSeparatesSweeps(sl, sp, Vec3(1, 0, 1).normalized(), inset));
  EXPECT_FALSE(
      kernels::SphereSeparatesSweeps(ss, sp, up, inset));  // nearer the wall than the inset
  // Whenever a sphere settles a pair, neither sweep hits, with or without a window of split
  // pixels: balls of random size and place in and above the hole, random directions.
  std::mt19937 random(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int settled = 0, hits = 0;
  for (int trial = 0; trial < 160; ++trial) {
    const Vec3 centre(0.4 * unit(random), 0.4 * unit(random), 1 + 1.5 * unit(random));
    const TriangleMesh moved = ball(centre, 1.2 + 0.25 * unit(random));
    const kernels::TriangleScene a(device_, moved.vertices, moved.triangles);
    const Vec3 d = trial % 2 == 0 ? Vec3(unit(random), unit(random), unit(random)).normalized()
                                  : (up + 0.1 * Vec3(unit(random), unit(random), 0)).normalized() *
                                        (unit(random) < 0 ? -1.0 : 1.0);
    const bool hit = kernels::FirstSweepHit(a, sp, PlainSweep(d, inset, 0.15)).has_value();
    hits += hit;
    const bool ball_moving = trial % 3 != 0;  // else the plate, the other way
    if (!(ball_moving ? kernels::SphereSeparatesSweeps(a, sp, d, inset)
                      : kernels::SphereSeparatesSweeps(sp, a, -d, inset))) {
      continue;
    }
    ++settled;
    ExpectNoSweepHit(hit, a, sp, moved, plate, d, 0.25, trial, "centre", centre);
  }
  // Both occur: pairs a sphere settles, and pairs the sweeps find blocked.
  EXPECT_GT(settled, 20);
  EXPECT_GT(hits, 20);
}

}  // namespace
}  // namespace archimedes
