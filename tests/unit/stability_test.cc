// Static equilibrium (kernels/static_equilibrium.h) on bodies whose answers are worked out by
// hand: friction and tipping limits, incline angles, supports that carry a bar.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "archimedes/kernels/contacts.h"
#include "archimedes/kernels/polygon.h"
#include "archimedes/kernels/static_equilibrium.h"

namespace archimedes::kernels {
namespace {

// The four bottom corners of a box [x0, x1] x [y0, y1] resting at height z on `below`
// (-1: the ground), as contacts pushing `body` up.
void AddFootprint(std::vector<EquilibriumContact>& out, int below, int body, double x0, double x1,
                  double y0, double y1, double z) {
  for (double x : {x0, x1}) {
    for (double y : {y0, y1}) out.push_back({below, body, Vec3(x, y, z), Vec3(0, 0, 1)});
  }
}

EquilibriumRequest Request(const std::vector<EquilibriumBody>& bodies,
                           const std::vector<EquilibriumContact>& contacts) {
  EquilibriumRequest r;
  r.bodies = bodies;
  r.contacts = contacts;
  r.length_scale = 4.0;
  return r;
}

TEST(StaticEquilibrium, ABlockStandsOnTheGroundAndSlidesPastTheFrictionCoefficient) {
  const std::vector<EquilibriumBody> bodies = {{1.0, Vec3(0, 0, 0.5), false}};
  std::vector<EquilibriumContact> contacts;
  AddFootprint(contacts, -1, 0, -0.5, 0.5, -0.5, 0.5, 0.0);
  const EquilibriumRequest r = Request(bodies, contacts);
  const EquilibriumResult result = SolveEquilibrium(r);
  ASSERT_TRUE(result.solved);
  EXPECT_TRUE(result.stands);
  // The ground carries the weight: the forces sum to +z, one weight.
  Vec3 sum = Vec3::Zero();
  for (const Vec3& f : result.forces) sum += f;
  EXPECT_NEAR(sum.z(), 1.0, 1e-6);
  EXPECT_NEAR(sum.head<2>().norm(), 0.0, 1e-6);
  // Sideways: it slides at mu = 0.5 g before it tips (at 0.5 / 0.5 = 1 g).
  EXPECT_NEAR(SidewaysMargin(r), 0.5, 1e-6);
  EquilibriumRequest grippy = r;
  grippy.friction = 2.0;
  EXPECT_NEAR(SidewaysMargin(grippy), 1.0, 1e-6);  // capped
  grippy.friction = 1.5;
  EXPECT_NEAR(SidewaysMargin(grippy, 5.0), 1.0, 1e-6);  // tips at half-width over height
}

TEST(StaticEquilibrium, ABlockOnAnInclineSteeperThanTheFrictionAngleSlides) {
  const std::vector<EquilibriumBody> bodies = {{1.0, Vec3(0, 0, 0.5), false}};
  std::vector<EquilibriumContact> contacts;
  AddFootprint(contacts, -1, 0, -0.5, 0.5, -0.5, 0.5, 0.0);
  // Tilting gravity by theta about y is the incline; the block slides where tan(theta) > mu.
  for (const double slope : {0.4, 0.6}) {
    EquilibriumRequest r = Request(bodies, contacts);
    r.gravity = Vec3(slope, 0, -1).normalized();
    const EquilibriumResult result = SolveEquilibrium(r);
    ASSERT_TRUE(result.solved);
    EXPECT_EQ(result.stands, slope < r.friction) << "slope " << slope;
    if (!result.stands) {
      EXPECT_EQ(result.worst_body, 0);
      EXPECT_GT(result.net_force.x(), 0.0) << "it goes down the slope";
      EXPECT_DOUBLE_EQ(SidewaysMargin(r), 0.0);
    }
  }
}

TEST(StaticEquilibrium, ABarAcrossTwoSupportsStandsOnlyOnBoth) {
  // A bar from x = -2 to 2 with its centre at (0, 0, 1.25); supports at x = -1.5 and 1.5.
  const std::vector<EquilibriumBody> bodies = {{1.0, Vec3(0, 0, 1.25), false}};
  std::vector<EquilibriumContact> one, both;
  AddFootprint(one, -1, 0, -1.6, -1.4, -0.25, 0.25, 1.0);
  both = one;
  AddFootprint(both, -1, 0, 1.4, 1.6, -0.25, 0.25, 1.0);
  const EquilibriumResult on_one = SolveEquilibrium(Request(bodies, one));
  ASSERT_TRUE(on_one.solved);
  EXPECT_FALSE(on_one.stands);
  EXPECT_EQ(on_one.worst_body, 0);
  EXPECT_GT(on_one.net_moment.norm(), 0.0) << "it tips off the one support";
  const EquilibriumResult on_both = SolveEquilibrium(Request(bodies, both));
  EXPECT_TRUE(on_both.stands);
  // Both supports carry it (friction under the centre of mass, above the contacts, lets the
  // share differ a little from half each: the bar is statically indeterminate).
  double left = 0, right = 0;
  for (std::size_t c = 0; c < both.size(); ++c)
    (both[c].point.x() < 0 ? left : right) += on_both.forces[c].z();
  EXPECT_NEAR(left + right, 1.0, 1e-6);
  EXPECT_GT(left, 0.25);
  EXPECT_GT(right, 0.25);
}

TEST(StaticEquilibrium, AnOverhangingTopBlockFallsAndIsNamed) {
  // Body 0 on the ground, body 1 on body 0, shifted by `shift` in x; each a unit cube.
  for (const double shift : {0.3, 0.7}) {
    const std::vector<EquilibriumBody> bodies = {{1.0, Vec3(0, 0, 0.5), false},
                                                 {1.0, Vec3(shift, 0, 1.5), false}};
    std::vector<EquilibriumContact> contacts;
    AddFootprint(contacts, -1, 0, -0.5, 0.5, -0.5, 0.5, 0.0);
    AddFootprint(contacts, 0, 1, shift - 0.5, 0.5, -0.5, 0.5, 1.0);  // the overlap of the faces
    const EquilibriumResult result = SolveEquilibrium(Request(bodies, contacts));
    ASSERT_TRUE(result.solved);
    EXPECT_EQ(result.stands, shift < 0.5) << "shift " << shift;
    if (!result.stands) {
      EXPECT_EQ(result.worst_body, 1);
    }
  }
}

TEST(StaticEquilibrium, AFixedBodyNeedsNoSupportAndHoldsWhatRestsOnIt) {
  const std::vector<EquilibriumBody> bodies = {{1.0, Vec3(0, 0, 5), true},
                                               {1.0, Vec3(0, 0, 6.5), false}};
  std::vector<EquilibriumContact> contacts;
  AddFootprint(contacts, 0, 1, -0.5, 0.5, -0.5, 0.5, 6.0);
  EXPECT_TRUE(SolveEquilibrium(Request(bodies, contacts)).stands);
  // Turned upside down (gravity up), body 1 hangs off nothing.
  EquilibriumRequest upside = Request(bodies, contacts);
  upside.gravity = Vec3(0, 0, 1);
  const EquilibriumResult falls = SolveEquilibrium(upside);
  EXPECT_FALSE(falls.stands);
  EXPECT_EQ(falls.worst_body, 1);
  EXPECT_NEAR(falls.net_force.z(), 1.0, 1e-6) << "its whole weight, unbalanced";
  // No free body: nothing to balance.
  const std::vector<EquilibriumBody> held = {{1.0, Vec3(0, 0, 5), true}};
  EXPECT_TRUE(SolveEquilibrium(Request(held, {})).stands);
}

TEST(StaticEquilibrium, APegInAHorizontalBoreRestsOnItsSides) {
  // A peg along x in a fixed bore, gravity -z: radial contacts around it carry it with no
  // friction at all; along the axis, gravity has no component.
  const std::vector<EquilibriumBody> bodies = {{1.0, Vec3(0, 0, 0), false}};
  std::vector<EquilibriumContact> contacts;
  for (double x : {-1.0, 1.0}) {
    for (int k = 0; k < 12; ++k) {
      const double a = 2 * 3.14159265358979 * k / 12;
      const Vec3 radial(0, std::cos(a), std::sin(a));
      contacts.push_back({0, -1, Vec3(x, 0, 0) + 0.5 * radial, radial});  // from the peg out
    }
  }
  EquilibriumRequest r = Request(bodies, contacts);
  r.friction = 0.0;
  EXPECT_TRUE(SolveEquilibrium(r).stands);
  // Stood on end (gravity along the axis) it slides out without friction.
  r.gravity = Vec3(-1, 0, 0);
  EXPECT_FALSE(SolveEquilibrium(r).stands);
}

// A patch's support points: per group of like normals, points of its outline, each with its own
// normal (a subset of the samples, so the forces act where the contact is).
TEST(SupportPoints, EachGroupOfNormalsKeepsPointsOfItsOutline) {
  std::vector<Vec3> points, normals;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 4; ++j) {
      points.emplace_back(i, j, 0);  // a square facing +z
      normals.emplace_back(0, 0, 1);
      points.emplace_back(10, i, j);  // a square facing +x
      normals.emplace_back(1, 0, 0);
    }
  }
  const auto support = SupportPoints(points, normals);
  int up = 0, side = 0;
  for (const ContactPatch::SupportPoint& s : support) {
    if (s.normal.z() == 1) {
      ++up;
      EXPECT_EQ(s.point.z(), 0);
      EXPECT_TRUE(s.point.x() == 0 || s.point.x() == 4 || s.point.y() == 0 || s.point.y() == 4)
          << s.point.transpose() << " is inside the square";
    } else {
      ++side;
      EXPECT_EQ(s.normal, Vec3(1, 0, 0));
      EXPECT_EQ(s.point.x(), 10);
    }
  }
  EXPECT_GE(up, 3);
  EXPECT_LE(up, ContactPatch::kSupportDirections);
  EXPECT_GE(side, 3);
  EXPECT_LE(side, ContactPatch::kSupportDirections);
}

// A support polygon: the hull drops interior and collinear points, and a centre of mass is
// over it (0) or at its distance to the nearest edge or corner.
TEST(Polygon, HullAndDistanceOutside) {
  const std::vector<Eigen::Vector2d> hull =
      ConvexHull({{0, 0}, {2, 0}, {1, 0}, {2, 2}, {0, 2}, {1, 1}, {0.5, 1.5}, {2, 0}});
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_EQ(hull[0], Eigen::Vector2d(0, 0));
  EXPECT_EQ(hull[1], Eigen::Vector2d(2, 0));  // counter-clockwise
  EXPECT_DOUBLE_EQ(DistanceOutside(hull, {1, 1}), 0.0);
  EXPECT_DOUBLE_EQ(DistanceOutside(hull, {2, 1}), 0.0);  // on an edge
  EXPECT_DOUBLE_EQ(DistanceOutside(hull, {5, 1}), 3.0);  // beyond an edge
  EXPECT_DOUBLE_EQ(DistanceOutside(hull, {5, 6}), 5.0);  // beyond a corner (3, 4, 5)
  // Two points are a segment, one a point.
  EXPECT_DOUBLE_EQ(DistanceOutside(ConvexHull({{0, 0}, {4, 0}}), {2, 3}), 3.0);
  EXPECT_DOUBLE_EQ(DistanceOutside(ConvexHull({{1, 1}}), {4, 5}), 5.0);
  // Collinear corners (a triangle seen edge-on) are their segments: a point on their line
  // beyond them is outside, one between them on it.
  const std::vector<Eigen::Vector2d> edge_on = {{0, 0}, {1, 0}, {3, 0}};
  EXPECT_DOUBLE_EQ(DistanceOutside(edge_on, {5, 0}), 2.0);
  EXPECT_DOUBLE_EQ(DistanceOutside(edge_on, {2, 0}), 0.0);
  EXPECT_DOUBLE_EQ(DistanceOutside(edge_on, {2, 1}), 1.0);
}

// Many points (the case where the points inside the extremes' octagon are dropped first): the
// hull's corners are input points, it turns left at each, and it holds every point, so it is
// the hull. Clouds in a disc, on a circle (every point a corner), and on a grid (collinear).
TEST(Polygon, HullOfManyPointsHoldsThemAllWithCornersAmongThem) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<std::vector<Eigen::Vector2d>> clouds(3);
  while (clouds[0].size() < 2000) {
    const Eigen::Vector2d q(unit(random), unit(random));
    if (q.norm() <= 1) clouds[0].push_back(3 * q + Eigen::Vector2d(5, -2));
  }
  for (int i = 0; i < 500; ++i) {
    const double a = 2 * std::numbers::pi * i / 500;
    clouds[1].emplace_back(std::cos(a), std::sin(a));
  }
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 20; ++j) clouds[2].emplace_back(i, j);
  }
  const std::size_t corners[3] = {0, 500, 4};
  for (int c = 0; c < 3; ++c) {
    const std::vector<Eigen::Vector2d>& points = clouds[c];
    const std::vector<Eigen::Vector2d> hull = ConvexHull(points);
    ASSERT_GE(hull.size(), 3u);
    if (corners[c] > 0) {
      EXPECT_EQ(hull.size(), corners[c]);
    }
    for (std::size_t i = 0; i < hull.size(); ++i) {
      EXPECT_NE(std::find(points.begin(), points.end(), hull[i]), points.end());
      const Eigen::Vector2d& o = hull[i];
      const Eigen::Vector2d& a = hull[(i + 1) % hull.size()];
      const Eigen::Vector2d& b = hull[(i + 2) % hull.size()];
      EXPECT_GT((a - o).x() * (b - o).y() - (a - o).y() * (b - o).x(), 0);
    }
    for (const Eigen::Vector2d& q : points) EXPECT_LE(DistanceOutside(hull, q), 1e-12);
  }
}

// A triangle clipped by another's inner sides (either orientation) and by a half-plane: the
// overlap of the triangles (0,0),(4,0),(0,4) and (1,1),(5,1),(1,5) is the triangle (1,1),(3,1),
// (1,3) of area 2; cut at x <= 2, the trapezoid of area 1.5; a side all outside leaves none.
TEST(Polygon, TrianglesClippedByHalfPlanes) {
  const Eigen::Vector2d other[3] = {{1, 1}, {1, 5}, {5, 1}};  // clockwise
  for (bool reversed : {false, true}) {
    SmallPolygon polygon;
    const Eigen::Vector2d mine[3] = {{0, 0}, {4, 0}, {0, 4}};
    for (int i = 0; i < 3; ++i) polygon.vertex[polygon.size++] = mine[reversed ? 2 - i : i];
    for (const Affine2& side : InnerSides(other)) ClipPolygon(polygon, side);
    EXPECT_NEAR(PolygonArea(polygon), 2.0, 1e-12);
    for (int i = 0; i < polygon.size; ++i) {
      EXPECT_GE(polygon.vertex[i].x(), 1 - 1e-12);
      EXPECT_GE(polygon.vertex[i].y(), 1 - 1e-12);
      EXPECT_LE(polygon.vertex[i].x() + polygon.vertex[i].y(), 4 + 1e-12);
    }
    ClipPolygon(polygon, {2, -1, 0});  // 2 - x >= 0
    EXPECT_NEAR(PolygonArea(polygon), 1.5, 1e-12);
    ClipPolygon(polygon, {-10, 1, 0});  // x >= 10: nothing
    EXPECT_EQ(polygon.size, 0);
  }
}

}  // namespace
}  // namespace archimedes::kernels
