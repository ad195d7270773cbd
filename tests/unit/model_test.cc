#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "archimedes/core/diagnostics.h"
#include "archimedes/core/error.h"
#include "archimedes/core/parallel.h"
#include "archimedes/model/mesh.h"
#include "archimedes/model/pose.h"
#include "archimedes/model/units.h"
#include "io/obj_file.h"
#include "io/text_lines.h"

namespace archimedes {
namespace {

// The plain OBJ reader takes one object of triangles (a vertex per corner, relative and
// slashed indices, floats) and leaves everything else to Assimp.
TEST(PlainObj, ReadsOneObjectOfTrianglesAndLeavesTheRestToAssimp) {
  const auto read = [](const std::string& text) { return io::ReadPlainObj(io::SplitLines(text)); };
  const auto mesh = read("o tet\nv 0 0 0\nv 1.1 0 0\nv 0 1.3 0\nvn 0 0 1\ns off\nf 1 3/1 -2//1\nf 2/1/1 3 1\n");
  ASSERT_TRUE(mesh.has_value());
  EXPECT_EQ(mesh->triangles, (std::vector<Triangle>{{0, 1, 2}, {3, 4, 5}}));
  // -2 is the second vertex of three.
  EXPECT_EQ(mesh->vertices, (std::vector<Vec3>{Vec3(0, 0, 0), Vec3(0, static_cast<float>(1.3), 0),
                                               Vec3(static_cast<float>(1.1), 0, 0),
                                               Vec3(static_cast<float>(1.1), 0, 0),
                                               Vec3(0, static_cast<float>(1.3), 0), Vec3(0, 0, 0)}));
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  for (const std::string& other : {v + "f 1 2 3 4\n", v + "f 1 2 3\nl 1 2\n", v + "usemtl m\nf 1 2 3\n",
                                   "o a\n" + v + "f 1 2 3\no b\nf 1 2 4\n", v + "f 0 1 2\n", v + "f 1 2 5\n",
                                   v + "f -5 1 2\n", v + "f 1 2 \\\n 3\n", "v 1e39 0 0\n" + v + "f 2 3 4\n", v}) {
    EXPECT_FALSE(read(other).has_value()) << other;
  }
}

TEST(Pose, RigidMotionsAreAccepted) {
  EXPECT_FALSE(WhyNotRigid(Pose::Identity()));
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_FALSE(WhyNotRigid(MakePose(r, Vec3(10, -20, 30))));
}

TEST(Pose, ScaleShearMirrorProjectionAndNaNAreRejected) {
  Pose scaled = Pose::Identity();
  scaled(0, 0) = 2;
  EXPECT_TRUE(WhyNotRigid(scaled));
  Pose sheared = Pose::Identity();
  sheared(0, 1) = 0.1;
  EXPECT_TRUE(WhyNotRigid(sheared));
  Pose mirrored = Pose::Identity();
  mirrored(2, 2) = -1;
  ASSERT_TRUE(WhyNotRigid(mirrored));
  EXPECT_NE(WhyNotRigid(mirrored)->find("mirror"), std::string::npos);
  Pose projective = Pose::Identity();
  projective(3, 0) = 0.5;
  ASSERT_TRUE(WhyNotRigid(projective));
  EXPECT_NE(WhyNotRigid(projective)->find("last row"), std::string::npos);
  Pose nan = Pose::Identity();
  nan(1, 3) = std::nan("");
  EXPECT_TRUE(WhyNotRigid(nan));
}

TEST(Pose, ExtrinsicXyzMatchesScipyConvention) {
  // scipy: R.from_euler('xyz', [a, b, c]) rotates about fixed x by a, then fixed y by b, then
  // fixed z by c: R = Rz(c) Ry(b) Rx(a). Check on basis vectors with quarter turns.
  const double q = std::numbers::pi / 2;
  const Eigen::Matrix3d rx = RotationFromExtrinsicXyz(q, 0, 0);
  EXPECT_TRUE((rx * Vec3::UnitY()).isApprox(Vec3::UnitZ(), 1e-12));
  // x-quarter then z-quarter: y -> z (by x) -> z (z fixes it); x -> x -> y.
  const Eigen::Matrix3d xz = RotationFromExtrinsicXyz(q, 0, q);
  EXPECT_TRUE((xz * Vec3::UnitY()).isApprox(Vec3::UnitZ(), 1e-12));
  EXPECT_TRUE((xz * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-12));
  // scipy.spatial.transform.Rotation.from_euler('xyz', [0.3, -0.5, 1.2]).as_matrix()[0]
  const Eigen::Matrix3d r = RotationFromExtrinsicXyz(0.3, -0.5, 1.2);
  const double c3 = std::cos(1.2), s3 = std::sin(1.2), c2 = std::cos(-0.5), s2 = std::sin(-0.5),
               c1 = std::cos(0.3), s1 = std::sin(0.3);
  EXPECT_NEAR(r(0, 0), c3 * c2, 1e-12);
  EXPECT_NEAR(r(0, 1), c3 * s2 * s1 - s3 * c1, 1e-12);
  EXPECT_NEAR(r(2, 0), -s2, 1e-12);
  EXPECT_NEAR(r(2, 2), c2 * c1, 1e-12);
}

TEST(Units, KnownNamesConvert) {
  EXPECT_DOUBLE_EQ(*MillimetresPerUnit("inch"), 25.4);
  EXPECT_DOUBLE_EQ(*MillimetresPerUnit("IN"), 25.4);
  EXPECT_DOUBLE_EQ(*MillimetresPerUnit("cm"), 10.0);
  EXPECT_DOUBLE_EQ(*MillimetresPerUnit("metre"), 1000.0);
  EXPECT_EQ(CanonicalUnitName("Inches"), "inch");
  EXPECT_EQ(CanonicalUnitName("millimetre"), "mm");
  EXPECT_FALSE(MillimetresPerUnit("furlong"));
  EXPECT_EQ(CanonicalUnitName("furlong"), "furlong");
}

TEST(Bounds, IntersectionAndOverlap) {
  Bounds a, b;
  a.Extend(Vec3(0, 0, 0));
  a.Extend(Vec3(1, 1, 1));
  b.Extend(Vec3(0.5, 0.5, 0.5));
  b.Extend(Vec3(2, 2, 2));
  EXPECT_TRUE(a.Overlaps(b));
  EXPECT_TRUE(a.Intersection(b).min.isApprox(Vec3::Constant(0.5)));
  Bounds c;
  c.Extend(Vec3(1.1, 0, 0));
  c.Extend(Vec3(2, 1, 1));
  EXPECT_FALSE(a.Overlaps(c));
  EXPECT_TRUE(a.Overlaps(c, 0.2));
  EXPECT_TRUE(Bounds().empty());
}

TEST(TextLines, TokensCommentsAndNumbers) {
  const auto lines = io::SplitLines("# comment\n\n  a  b\tc # trailing\nlast");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].number, 3);
  EXPECT_EQ(lines[0].tokens.size(), 3u);
  EXPECT_EQ(lines[1].number, 4);
  EXPECT_EQ(*io::ParseNumber(".3365"), 0.3365);
  EXPECT_EQ(*io::ParseNumber("+2"), 2.0);
  EXPECT_EQ(*io::ParseNumber("-1e-3"), -1e-3);
  EXPECT_FALSE(io::ParseNumber("1.0x"));
  EXPECT_FALSE(io::ParseNumber("abc"));
  EXPECT_TRUE(std::isnan(*io::ParseNumber("nan")));
}

TEST(Diagnostics, MergeKeepsOrder) {
  Diagnostics a, b;
  a.Warn("x", "first");
  b.Warn("y", "second", 5);
  a.Merge(b);
  ASSERT_EQ(a.warnings().size(), 2u);
  EXPECT_EQ(a.warnings()[1].count, 5);
  EXPECT_EQ(a.CountOf("y"), 1);
}

TEST(InputError, MessageNamesFileAndLine) {
  EXPECT_STREQ(InputError("a.anf", 7, "bad").what(), "a.anf:7: bad");
  EXPECT_STREQ(InputError("a.stl", 0, "bad").what(), "a.stl: bad");
}

TEST(ParallelContext, CoversEveryIndexOnceAndHonoursCancel) {
  for (int threads : {1, 2}) {
    ParallelContext parallel(threads);
    EXPECT_EQ(parallel.threads(), threads);
    std::vector<int> hits(1000, 0);
    std::size_t last_done = 0;
    parallel.set_progress([&](std::size_t done, std::size_t total) {
      EXPECT_EQ(total, 1000u);
      EXPECT_GT(done, last_done);
      last_done = done;
    });
    EXPECT_TRUE(parallel.ParallelFor(hits.size(), 7, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) ++hits[i];
    }));
    EXPECT_EQ(last_done, 1000u);
    for (int h : hits) EXPECT_EQ(h, 1);
  }
  ParallelContext parallel(2);
  parallel.Cancel();
  int ran = 0;
  EXPECT_FALSE(parallel.ParallelFor(100, 10, [&](std::size_t, std::size_t) { ++ran; }));
  EXPECT_EQ(ran, 0);
}

TEST(ParallelContext, RethrowsAChunkException) {
  ParallelContext parallel(2);
  EXPECT_THROW(parallel.ParallelFor(100, 1,
                                    [&](std::size_t b, std::size_t) {
                                      if (b == 42) throw std::runtime_error("chunk 42");
                                    }),
               std::runtime_error);
}

}  // namespace
}  // namespace archimedes
