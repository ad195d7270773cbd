// The removability stage on generated cases with exact expected relations, on the
// interlocking puzzles against a voxel reference, and the raster against the Embree sweeps.
#include "archimedes/blocking/removability.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "archimedes/blocking/tool_access.h"
#include "archimedes/checks/validate.h"
#include "archimedes/datasets/generators.h"
#include "archimedes/datasets/primitives.h"
#include "archimedes/io/assembly_loader.h"
#include "archimedes/kernels/depth_raster.h"
#include "archimedes/kernels/directions.h"
#include "archimedes/kernels/embree_scene.h"
#include "archimedes/kernels/ray_sweep.h"
#include "archimedes/model/part_scenes.h"
#include "archimedes/motions/multi_move.h"
#include "exact_clipping.h"
#include "test_support.h"

namespace archimedes {
namespace {

using datasets::BoxMesh;
using datasets::VoxelSurfaceMesh;

Part MakePart(const std::string& name, TriangleMesh mesh) {
  Part p;
  p.name = name;
  p.base_name = name;
  p.source = name + ".test";
  p.mesh = std::move(mesh);
  p.bounds = p.mesh.bounds();
  return p;
}

Assembly MakeAssembly(std::vector<Part> parts) {
  Assembly a;
  a.input = "test";
  a.parts = std::move(parts);
  a.declarations.gripper_of_part.assign(a.parts.size(), "");
  return a;
}

void Rotate(Assembly& a, const Eigen::Matrix3d& r) {
  Pose pose = MakePose(r, Vec3::Zero());
  for (Part& p : a.parts) {
    p.mesh.Transform(pose);
    p.bounds = p.mesh.bounds();
    p.transform = pose;
  }
}

Assembly Load(const std::filesystem::path& input) {
  ParallelContext parallel(2);
  io::LoadRequest request;
  request.input = input;
  return io::LoadAssembly(request, parallel).assembly;
}

RemovabilityResult Analyse(const Assembly& a, DirectionSpec::Kind kind = DirectionSpec::Kind::kDefault,
                       int threads = 2, int count = 0) {
  kernels::EmbreeDevice device;
  ParallelContext parallel(threads);
  RemovabilityOptions options;
  options.directions = {kind, count};
  options.contact_tolerance = 1e-4 * a.bounds().diagonal();
  return ComputeRemovability(a, options, device, parallel);
}

// Checks every direction and ordered pair against `expected(d, a, b)`.
void ExpectRelation(const RemovabilityResult& r,
                    const std::function<bool(const Vec3&, int, int)>& expected,
                    const std::vector<std::string>& names) {
  int mismatches = 0;
  for (int d = 0; d < r.blocking.directions(); ++d) {
    for (int a = 0; a < r.blocking.parts(); ++a) {
      for (int b = 0; b < r.blocking.parts(); ++b) {
        if (a == b) continue;
        const bool want = expected(r.directions[d], a, b);
        if (r.blocking.Get(d, a, b) != want && ++mismatches <= 20) {
          ADD_FAILURE() << names[a] << " moving along (" << r.directions[d].transpose()
                        << ") blocked by " << names[b] << ": expected " << want;
        }
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
}

std::vector<std::string> NamesOf(const Assembly& a) {
  std::vector<std::string> names;
  for (const Part& p : a.parts) names.push_back(p.name);
  return names;
}

constexpr double kSlack = 1e-3;

TEST(DirectionSets, AxesDefaultAndFibonacci) {
  EXPECT_EQ(kernels::AxisDirections().size(), 6u);
  EXPECT_EQ(kernels::AxisDirections()[1], -Vec3::UnitX());
  const auto n = kernels::NeighbourhoodDirections();
  ASSERT_EQ(n.size(), 26u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(n[i], kernels::AxisDirections()[i]);
  const auto f = kernels::FibonacciDirections(100);
  ASSERT_EQ(f.size(), 100u);
  for (const Vec3& d : f) EXPECT_NEAR(d.norm(), 1.0, 1e-12);
  std::vector<Vec3> set = n;
  kernels::AppendDistinct(set, std::vector<Vec3>{Vec3(1, 1e-5, 0), Vec3(0, 0, 0), Vec3(2, 2, 2)}, 0.0175);
  EXPECT_EQ(set.size(), 26u);  // near +x, zero, and the (1,1,1) diagonal are all known
  EXPECT_EQ(DirectionSpec::Parse("axes").kind, DirectionSpec::Kind::kAxes);
  EXPECT_EQ(DirectionSpec::Parse("40").count, 40);
  EXPECT_THROW(DirectionSpec::Parse("lots"), InputError);
  EXPECT_THROW(DirectionSpec::Parse("-3"), InputError);
}

TEST(Removability, AxesGiveExactlySixDirectionsInOrder) {
  const Assembly a = MakeAssembly({MakePart("a", BoxMesh(Vec3::Zero(), Vec3::Ones())),
                                   MakePart("b", BoxMesh(Vec3(0, 0, 1), Vec3(1, 1, 2)))});
  const RemovabilityResult r = Analyse(a, DirectionSpec::Kind::kAxes);
  EXPECT_EQ(r.directions, kernels::AxisDirections());
}

TEST(Removability, StackedBlocks) {
  const Assembly a = MakeAssembly({MakePart("bottom", BoxMesh(Vec3::Zero(), Vec3::Ones())),
                                   MakePart("top", BoxMesh(Vec3(0, 0, 1), Vec3(1, 1, 2)))});
  const RemovabilityResult r = Analyse(a);
  ExpectRelation(r, [](const Vec3& d, int m, int) { return m == 1 ? d.z() < -kSlack : d.z() > kSlack; },
                 NamesOf(a));
  ASSERT_EQ(r.liaisons.size(), 1u);
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].patch.type, kernels::ContactType::kPlanePlane);
  EXPECT_TRUE(r.contacts[0].patch.normal.isApprox(Vec3::UnitZ(), 1e-9));
  EXPECT_NEAR(r.contacts[0].patch.area, 1.0, 0.05);
}

TEST(Removability, TouchingSideBySideBlocksMaySlide) {
  const Assembly a = MakeAssembly({MakePart("left", BoxMesh(Vec3::Zero(), Vec3::Ones())),
                                   MakePart("right", BoxMesh(Vec3(1, 0, 0), Vec3(2, 1, 1)))});
  for (auto kind : {DirectionSpec::Kind::kAxes, DirectionSpec::Kind::kDefault}) {
    const RemovabilityResult r = Analyse(a, kind);
    ExpectRelation(r, [](const Vec3& d, int m, int) { return m == 0 ? d.x() > kSlack : d.x() < -kSlack; },
                   NamesOf(a));
  }
}

// A plate of 3 x 3 cells with the centre cell open (a square hole) or closed at the bottom
// (a pocket), and a peg filling it and standing out above.
Assembly PegInPlate(bool through) {
  const double c = 1.0;
  TriangleMesh plate = VoxelSurfaceMesh({3, 3, 2}, c, Vec3::Zero(), [&](int i, int j, int k) {
    return !(i == 1 && j == 1 && (through || k == 1));
  });
  const double bottom = through ? -1.0 : 1.0;
  return MakeAssembly({MakePart("plate", plate), MakePart("peg", BoxMesh(Vec3(1, 1, bottom), Vec3(2, 2, 4)))});
}

TEST(Removability, PegInAThroughHoleIsFreeAlongTheAxisOnly) {
  const Assembly a = PegInPlate(true);
  const RemovabilityResult r = Analyse(a);
  const auto axial = [](const Vec3& d) { return std::abs(d.z()) > 1 - 1e-9; };
  ExpectRelation(r, [&](const Vec3& d, int, int) { return !axial(d); }, NamesOf(a));
}

TEST(Removability, PegFreeOnlyAlongADiagonal) {
  // A peg in a pocket, the whole assembly turned so the pocket opens along (1, 1, 1).
  Assembly a = PegInPlate(false);
  const Vec3 axis = Vec3(1, 1, 1).normalized();
  Rotate(a, Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis).toRotationMatrix());
  const RemovabilityResult r = Analyse(a);
  ASSERT_GE(kernels::FindDirection(r.directions, axis, 1e-6), 0);
  ExpectRelation(r,
                 [&](const Vec3& d, int m, int) {
                   const Vec3 out = m == 1 ? axis : Vec3(-axis);  // the peg leaves along +axis
                   return d.dot(out) < 1 - 1e-9;
                 },
                 NamesOf(a));
  const RemovabilityResult axes = Analyse(a, DirectionSpec::Kind::kAxes);
  EXPECT_EQ(axes.blocking.Count(), 12u);  // blocked both ways along all six axes
}

TEST(Removability, PinThroughTwoPlates) {
  TriangleMesh lower = VoxelSurfaceMesh({3, 3, 1}, 1.0, Vec3::Zero(), [](int i, int j, int) { return !(i == 1 && j == 1); });
  TriangleMesh upper = VoxelSurfaceMesh({3, 3, 1}, 1.0, Vec3(0, 0, 1), [](int i, int j, int) { return !(i == 1 && j == 1); });
  const Assembly a = MakeAssembly({MakePart("lower", lower), MakePart("upper", upper),
                                   MakePart("pin", BoxMesh(Vec3(1, 1, -0.5), Vec3(2, 2, 2.5)))});
  const RemovabilityResult r = Analyse(a);
  ExpectRelation(r,
                 [](const Vec3& d, int m, int b) {
                   const bool axial = std::abs(d.z()) > 1 - 1e-9;
                   if (m == 2 || b == 2) return !axial;  // the pin and either plate
                   // lower (0) under upper (1): lower can leave downward only, upper upward.
                   if (m == 0) return d.z() > kSlack;
                   return d.z() < -kSlack;
                 },
                 NamesOf(a));
}

TEST(Removability, PartInsideAClosedBoxIsBlockedEverywhere) {
  TriangleMesh shell = VoxelSurfaceMesh({3, 3, 3}, 1.0, Vec3::Zero(), [](int i, int j, int k) {
    return !(i == 1 && j == 1 && k == 1);
  });
  const Assembly a = MakeAssembly({MakePart("box", shell), MakePart("inside", BoxMesh(Vec3::Ones(), Vec3::Constant(2)))});
  for (auto kind : {DirectionSpec::Kind::kAxes, DirectionSpec::Kind::kDefault, DirectionSpec::Kind::kFibonacci}) {
    const RemovabilityResult r = Analyse(a, kind, 2, 50);
    ExpectRelation(r, [](const Vec3&, int, int) { return true; }, NamesOf(a));
  }
}

TEST(Removability, ThinPlateBetweenTwoBlocks) {
  const double t = 0.02;
  const Assembly a = MakeAssembly({MakePart("below", BoxMesh(Vec3::Zero(), Vec3::Ones())),
                                   MakePart("plate", BoxMesh(Vec3(0, 0, 1), Vec3(1, 1, 1 + t))),
                                   MakePart("above", BoxMesh(Vec3(0, 0, 1 + t), Vec3(1, 1, 2 + t)))});
  const RemovabilityResult r = Analyse(a);
  // Everything is stacked in z: a part is blocked by every part above it moving up and by
  // every part below it moving down, including parts that do not touch it.
  ExpectRelation(r, [](const Vec3& d, int m, int b) { return b > m ? d.z() > kSlack : d.z() < -kSlack; },
                 NamesOf(a));
}

TEST(Removability, DeclaredFitsReplaceGeometry) {
  Assembly a = PegInPlate(true);
  // The peg is 0.05 wider than its hole (interference) and declared press-fitted from above.
  a.parts[1] = MakePart("peg", BoxMesh(Vec3(0.95, 0.95, -1), Vec3(2.05, 2.05, 4)));
  a.declarations.fits.push_back(ResolvedFit{FitKind::kPressfit, 1, 0, Vec3(0, 0, -1), false, {}});
  const RemovabilityResult r = Analyse(a);
  // peg approaches plate along -z: the peg leaves along +z only; the plate leaves along -z.
  ExpectRelation(r,
                 [](const Vec3& d, int m, int) {
                   return m == 1 ? d.dot(Vec3::UnitZ()) < 1 - 1e-9 : d.dot(-Vec3::UnitZ()) < 1 - 1e-9;
                 },
                 NamesOf(a));
}

TEST(Removability, BlockingDoesNotDependOnTheThreadCount) {
  testing::ScratchDir dir;
  const auto generated = datasets::GeneratePatternWheel(dir.path());
  Assembly a = Load(generated.entry);
  const RemovabilityResult one = Analyse(a, DirectionSpec::Kind::kDefault, 1);
  const RemovabilityResult two = Analyse(a, DirectionSpec::Kind::kDefault, 2);
  EXPECT_EQ(one.directions, two.directions);
  EXPECT_TRUE(one.blocking == two.blocking);
  EXPECT_EQ(one.contacts.size(), two.contacts.size());
  EXPECT_EQ(one.liaisons, two.liaisons);
  EXPECT_GT(one.blocking.Count(), 0u);
}

// The exact sweeps settle what the raster cannot decide, so the relation must not depend on
// the raster's resolution: coarser (6 pixels across a part, a level coarser) or finer (150)
// than the default (24).
void ExpectResolutionIndependent(const Assembly& a) {
  kernels::EmbreeDevice device;
  ParallelContext parallel(2);
  RemovabilityOptions normal;  // the tolerances a run gives: the model's, each part's
  normal.contact_tolerance = ContactTolerance(a, ValidationOptions{});
  normal.part_tolerances = PartTolerances(a, normal.contact_tolerance, ValidationOptions{});
  const RemovabilityResult rn = ComputeRemovability(a, normal, device, parallel);
  for (const int resolution : {6, 150}) {
    RemovabilityOptions other = normal;
    other.part_resolution = resolution;
    const RemovabilityResult ro = ComputeRemovability(a, other, device, parallel);
    ASSERT_EQ(rn.directions, ro.directions);
    if (resolution > normal.part_resolution) {
      EXPECT_LT(ro.raster.CoarsestPixel(), 0.5 * rn.raster.CoarsestPixel());
    } else {
      EXPECT_GT(ro.raster.CoarsestPixel(), 2 * rn.raster.CoarsestPixel());
    }
    for (int d = 0; d < rn.blocking.directions(); ++d) {
      for (int i = 0; i < rn.blocking.parts(); ++i) {
        for (int j = 0; j < rn.blocking.parts(); ++j) {
          EXPECT_EQ(rn.blocking.Get(d, i, j), ro.blocking.Get(d, i, j))
              << a.input << " at " << resolution << " pixels a part: " << a.parts[i].name
              << " along (" << rn.directions[d].transpose() << ") against " << a.parts[j].name;
        }
      }
    }
  }
}

// A plate is coarser than the pins on it: in each direction it is rendered at the pins' pixel
// around them, and windows that overlap (pins one behind another) merge: 78 such pairs take 33
// windows. A window whose pairs its outline settles (a pin leaving the plate upwards: the plate
// lies wholly behind it) is never rendered. The relation with the merged windows is the
// exact check's (ExactClipping below: these pins and the bolted plates, whose plates are
// rendered around their bolts).
TEST(Removability, ACoarsePartIsRenderedOnceForNearbyFinerParts) {
  testing::ScratchDir dir;
  const Assembly a = Load(datasets::GenerateByName("pins-on-plate", dir.path(), 6).entry);
  kernels::EmbreeDevice device;
  ParallelContext parallel(2);
  RemovabilityOptions options;
  options.contact_tolerance = ContactTolerance(a, ValidationOptions{});
  options.part_tolerances = PartTolerances(a, options.contact_tolerance, ValidationOptions{});
  const RemovabilityResult r = ComputeRemovability(a, options, device, parallel);
  ASSERT_GT(r.raster.Levels(), 1);
  EXPECT_GT(r.stats.window_pairs, 0u);
  EXPECT_LT(2 * (r.stats.window_renders + r.stats.windows_outlined), r.stats.window_pairs);
  EXPECT_GT(r.stats.windows_outlined, 0u);
}

// A window is rendered only for the pairs its outline and probe rays leave open: the relation
// is the one every window rendered gives. The pump's housing and shaft are coarser than the
// bearings, bolts and balls they hold (probe rays meet most of their blocked movers); the
// motor's housing coarser than its pins and screws.
TEST(Removability, WindowsSettledEarlyGiveTheRelationOfEveryWindowRendered) {
  testing::ScratchDir dir;
  kernels::EmbreeDevice device;
  ParallelContext parallel(2);
  for (const std::string name : {"bearing-pump", "mixed-scale-motor", "pins-on-plate"}) {
    const Assembly a = Load(datasets::GenerateByName(name, dir.path() / name, 6).entry);
    RemovabilityOptions early;
    early.contact_tolerance = ContactTolerance(a, ValidationOptions{});
    early.part_tolerances = PartTolerances(a, early.contact_tolerance, ValidationOptions{});
    RemovabilityOptions every = early;
    every.settle_windows_early = false;
    const PartScenes scenes = BuildPartScenes(a.parts, device, parallel);
    const RemovabilityResult re = ComputeRemovability(a, early, scenes, parallel);
    const RemovabilityResult rv = ComputeRemovability(a, every, scenes, parallel);
    EXPECT_TRUE(re.blocking == rv.blocking) << name;
    EXPECT_GT(re.blocking.Count(), 0u);
    EXPECT_EQ(rv.stats.windows_outlined, 0u);
    EXPECT_EQ(rv.stats.blocked_by_probes, 0u);
    EXPECT_GT(re.stats.windows_outlined, 0u) << name;
    EXPECT_EQ(re.stats.window_renders + re.stats.windows_outlined, rv.stats.window_renders);
    if (name != "pins-on-plate") {
      EXPECT_GT(re.stats.blocked_by_probes, 0u) << name;
    }
  }
}

TEST(Removability, PatternWheelDoesNotDependOnTheRasterResolution) {
  testing::ScratchDir dir;
  const auto generated = datasets::GeneratePatternWheel(dir.path());
  ExpectResolutionIndependent(Load(generated.entry));
}

TEST(Removability, MixedScaleMotorDoesNotDependOnTheRasterResolution) {
  testing::ScratchDir dir;
  const auto generated = datasets::GenerateMixedScaleMotor(dir.path());
  // At 6 pixels a part the pins (1.2 mm across) are thinner than a pixel.
  ExpectResolutionIndependent(Load(generated.entry));
}

TEST(Removability, As1DoesNotDependOnTheRasterResolution) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  ExpectResolutionIndependent(Load(shared / "step" / "as1-oc-214.stp"));
}

// Copies of a pair moved together share one contact search and one test per direction; the
// contacts and the relation must be the ones each pair's own search and test give. The grid's
// blocks and pins repeat at many relative placements (a neighbour, the next but one, ...) whose
// answers differ, so a key that merged placements would change it. The pump's 18 balls are one
// tessellated sphere moved round the shaft; the bolted plates' two plates are one shape, but no two
// of its pairs are placed alike.
TEST(Removability, TranslatedCopiesOfAPairShareTheirContactsAndTestsWithoutChangingThem) {
  testing::ScratchDir dir;
  struct Case {
    std::filesystem::path input;
    bool shares_tests, shares_contacts;
  };
  std::vector<Case> cases = {
      {datasets::GenerateBlockGrid(dir.path() / "grid", 5, 5, 2).entry, true, true},
      {datasets::GenerateByName("pins-on-plate", dir.path() / "pins", 6).entry, true, false},
      {datasets::GenerateByName("bearing-pump", dir.path() / "pump", 1).entry, true, false},
      {datasets::GenerateByName("bolted-plates", dir.path() / "bolted", 1).entry, false, false},
      {datasets::GenerateByName("shaft-bore", dir.path() / "shaft", 1).entry, false, false}};
  if (const auto shared = testing::SharedDatasets(); !shared.empty()) {
    cases.push_back({shared / "step" / "as1-oc-214.stp", true, true});  // bolts in nuts alike
  }
  kernels::EmbreeDevice device;
  ParallelContext parallel(2);
  for (const Case& c : cases) {
    const Assembly a = Load(c.input);
    RemovabilityOptions own;
    own.contact_tolerance = ContactTolerance(a, ValidationOptions{});
    own.part_tolerances = PartTolerances(a, own.contact_tolerance, ValidationOptions{});
    own.share_translated_pairs = false;
    RemovabilityOptions shared_tests = own;
    shared_tests.share_translated_pairs = true;
    const PartScenes scenes = BuildPartScenes(a.parts, device, parallel);
    const RemovabilityResult ro = ComputeRemovability(a, own, scenes, parallel);
    const RemovabilityResult rs = ComputeRemovability(a, shared_tests, scenes, parallel);
    EXPECT_EQ(ro.stats.shared_pair_tests, 0u);
    EXPECT_EQ(rs.stats.pair_tests + rs.stats.shared_pair_tests, ro.stats.pair_tests) << c.input;
    EXPECT_EQ(rs.stats.shared_pair_tests > 0, c.shares_tests) << c.input;
    EXPECT_EQ(ro.stats.shared_contact_pairs, 0u);
    EXPECT_EQ(rs.stats.shared_contact_pairs > 0, c.shares_contacts) << c.input;
    // Contacts taken from a copy are its contacts moved: equal to the digits rounding leaves.
    EXPECT_EQ(ro.liaisons, rs.liaisons);
    ASSERT_EQ(ro.contacts.size(), rs.contacts.size()) << c.input;
    const double length = a.bounds().diagonal();
    for (std::size_t i = 0; i < ro.contacts.size(); ++i) {
      const kernels::ContactPatch &po = ro.contacts[i].patch, &ps = rs.contacts[i].patch;
      ASSERT_EQ(ro.contacts[i].part_a, rs.contacts[i].part_a);
      ASSERT_EQ(ro.contacts[i].part_b, rs.contacts[i].part_b);
      EXPECT_EQ(po.type, ps.type);
      EXPECT_EQ(po.exact, ps.exact);
      EXPECT_NEAR(po.area, ps.area, 1e-9 * po.area);
      EXPECT_LT((po.centroid - ps.centroid).norm(), 1e-9 * length);
      // The mean normal of a patch round a whole cylinder nearly cancels: its direction is
      // rounding. A plane's gives a direction of motion (BuildDirections).
      if (po.kind_a == kernels::SurfaceKind::kPlane || po.kind_b == kernels::SurfaceKind::kPlane) {
        EXPECT_LT((po.normal - ps.normal).norm(), 1e-9);
      }
      EXPECT_LT((po.surface.origin - ps.surface.origin).norm(), 1e-9 * length);
      ASSERT_EQ(po.normals.size(), ps.normals.size());
      // Support points are the extreme samples and facet-pair corners, and on a flat patch many
      // tie: which one a search keeps is rounding's choice. Each kept is a contact point of the
      // copy's own parts.
      const int pa = rs.contacts[i].part_a, pb = rs.contacts[i].part_b;
      for (const auto& support : ps.support) {
        EXPECT_LT(scenes[pa]->Closest(support.point).distance, 1e-9 * length);
        EXPECT_LE(scenes[pb]->Closest(support.point).distance,
                  1.000001 * own.PairTolerance(pa, pb));
      }
    }
    ASSERT_EQ(ro.directions, rs.directions);
    EXPECT_GT(ro.blocking.Count(), 0u);
    for (int d = 0; d < ro.blocking.directions(); ++d) {
      for (int i = 0; i < ro.blocking.parts(); ++i) {
        for (int j = 0; j < ro.blocking.parts(); ++j) {
          EXPECT_EQ(ro.blocking.Get(d, i, j), rs.blocking.Get(d, i, j))
              << c.input << ": " << a.parts[i].name << " along (" << ro.directions[d].transpose()
              << ") against " << a.parts[j].name;
        }
      }
    }
  }
}

// Validation checks each placement of an interfering pair once: four plates, each pierced by
// a pin, at spacings no binary fraction gives exactly. The copies take the first pair's
// interference, moved, and find what their own checks find.
TEST(Validation, TranslatedCopiesOfAnInterferingPairShareOneCheck) {
  std::vector<Part> parts;
  for (int copy = 0; copy < 4; ++copy) {
    const Vec3 at(2.7 * copy, 0.1 * copy, 0.0);
    parts.push_back(MakePart(fmt::format("plate_{}", copy), BoxMesh(at, at + Vec3(2, 2, 0.5))));
    parts.push_back(MakePart(fmt::format("pin_{}", copy),
                             datasets::CylinderMesh(at + Vec3(1, 1, -0.5), 0.3, 1.5, 24)));
  }
  kernels::EmbreeDevice device;
  ParallelContext parallel(2);
  const auto validate = [&](bool share) {
    Assembly a = MakeAssembly(parts);
    ValidationOptions options;
    options.share_translated_pairs = share;
    Diagnostics diagnostics;
    return std::pair{ValidateAssembly(a, options, device, parallel, diagnostics),
                     diagnostics.CountOf("interpenetration")};
  };
  const auto [own, own_warnings] = validate(false);
  const auto [shared, shared_warnings] = validate(true);
  EXPECT_EQ(own.pairs_checked, 4u);
  EXPECT_EQ(own.pairs_shared, 0u);
  EXPECT_EQ(shared.pairs_checked, 4u);
  EXPECT_EQ(shared.pairs_shared, 3u);
  EXPECT_EQ(own_warnings, 4);
  EXPECT_EQ(shared_warnings, 4);
  ASSERT_EQ(own.interpenetrations.size(), 4u);
  ASSERT_EQ(shared.interpenetrations.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const Interpenetration &o = own.interpenetrations[i], &s = shared.interpenetrations[i];
    EXPECT_EQ(o.part_a, 2 * i);
    EXPECT_EQ(o.part_b, 2 * i + 1);
    EXPECT_EQ(s.part_a, o.part_a);
    EXPECT_EQ(s.part_b, o.part_b);
    EXPECT_NEAR(s.max_depth, o.max_depth, 1e-9);
    EXPECT_NEAR(s.area, o.area, 1e-9);
    EXPECT_EQ(s.fit_part, 2 * i + 1);  // the pin goes into its plate
    EXPECT_EQ(s.fit_onto, 2 * i);
    EXPECT_LT((s.fit_direction - o.fit_direction).norm(), 1e-9);
    EXPECT_NEAR(s.fit_radius, o.fit_radius, 1e-9);
    // On the copy's own pin axis, not the first pin's.
    const Vec3 axis = 0.5 * (parts[2 * i + 1].bounds.min + parts[2 * i + 1].bounds.max);
    EXPECT_NEAR(s.fit_axis_point.x(), axis.x(), 1e-6);
    EXPECT_NEAR(s.fit_axis_point.y(), axis.y(), 1e-6);
    EXPECT_TRUE(parts[2 * i].bounds.Inflated(1e-9).Contains(s.deepest_point));
  }
}

TEST(Removability, PinsInTheStepAssemblyAreFreeAlongTheirAxesOnly) {
  testing::ScratchDir dir;
  const auto generated = datasets::GenerateStepAssembly(dir.path());
  ParallelContext parallel(2);
  const Assembly a = Load(generated.entry);
  kernels::EmbreeDevice device;
  RemovabilityOptions options;
  options.contact_tolerance = ContactTolerance(a, ValidationOptions{});
  const RemovabilityResult r = ComputeRemovability(a, options, device, parallel);
  int cylinders = 0;
  for (const Contact& c : r.contacts) {
    if (c.patch.type == kernels::ContactType::kCylinderCylinder) {
      ++cylinders;
      EXPECT_NEAR(std::abs(c.patch.axis.z()), 1.0, 1e-6);
    }
  }
  EXPECT_EQ(cylinders, 4);
  for (int pin = 1; pin <= 4; ++pin) {
    for (int d = 0; d < r.blocking.directions(); ++d) {
      const bool axial = std::abs(r.directions[d].z()) > 1 - 1e-9;
      EXPECT_EQ(r.blocking.Get(d, pin, 0), !axial) << "pin " << pin << " d " << r.directions[d].transpose();
      EXPECT_EQ(r.blocking.Get(d, 0, pin), !axial);
    }
  }
}

TEST(SharedRemovability, AsapBeamComesApartFromTheTop) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  ParallelContext parallel(2);
  const Assembly a = Load(shared / "asap_beam");
  kernels::EmbreeDevice device;
  RemovabilityOptions options;
  options.contact_tolerance = ContactTolerance(a, ValidationOptions{});
  const RemovabilityResult r = ComputeRemovability(a, options, device, parallel);
  // The directions in which each part is blocked by no other part: the top beams lift off
  // their posts' pegs, the base slides down off the posts, the posts are held between.
  const std::map<std::string, std::vector<Vec3>> expected = {
      {"0", {Vec3::UnitZ()}}, {"1", {Vec3::UnitZ()}}, {"2", {}}, {"3", {}}, {"6", {-Vec3::UnitZ()}}};
  for (const auto& [name, free] : expected) {
    const int i = a.FindPart(name);
    std::vector<Vec3> actual;
    for (int d = 0; d < r.blocking.directions(); ++d) {
      bool blocked = false;
      for (int j = 0; j < r.blocking.parts(); ++j) blocked |= r.blocking.Get(d, i, j);
      if (!blocked) actual.push_back(r.directions[d]);
    }
    ASSERT_EQ(actual.size(), free.size()) << "part " << name;
    for (std::size_t k = 0; k < free.size(); ++k) EXPECT_TRUE(actual[k].isApprox(free[k], 1e-9)) << name;
  }
}

// ---- Interlocking puzzles: /blocking along the axes equals the voxel grid's relation. ----

struct Puzzle {
  std::array<int, 3> dims{};
  Vec3 voxel = Vec3::Zero();
  std::vector<int> labels;
  int Label(int i, int j, int k) const { return labels[(k * dims[1] + j) * dims[0] + i]; }
};

Puzzle ReadPuz(const std::filesystem::path& path) {
  // Lines starting with '#' are comments (one puzzle has a "# 2.052" header).
  std::ifstream file(path);
  std::stringstream in;
  for (std::string line; std::getline(file, line);) {
    if (!line.starts_with("#")) in << line << "\n";
  }
  Puzzle p;
  in >> p.dims[0] >> p.dims[1] >> p.dims[2] >> p.voxel.x() >> p.voxel.y() >> p.voxel.z();
  p.labels.resize(static_cast<std::size_t>(p.dims[0]) * p.dims[1] * p.dims[2]);
  for (int& l : p.labels) in >> l;
  return p;
}

// Piece a moving along axis `axis` (0..5 as AxisDirections) is blocked by b iff some voxel of
// b lies beyond a voxel of a on the same grid line.
bool VoxelBlocked(const Puzzle& p, int axis, int a, int b) {
  const int dim = axis / 2;
  const int sign = axis % 2 == 0 ? 1 : -1;
  const int u = (dim + 1) % 3, v = (dim + 2) % 3;
  for (int iu = 0; iu < p.dims[u]; ++iu) {
    for (int iv = 0; iv < p.dims[v]; ++iv) {
      bool seen_a = false;
      for (int s = 0; s < p.dims[dim]; ++s) {
        const int t = sign > 0 ? s : p.dims[dim] - 1 - s;
        int idx[3];
        idx[dim] = t;
        idx[u] = iu;
        idx[v] = iv;
        const int label = p.Label(idx[0], idx[1], idx[2]);
        if (label == a) seen_a = true;
        if (label == b && seen_a) return true;
      }
    }
  }
  return false;
}

std::vector<std::filesystem::path> PuzzleDirs(const std::filesystem::path& shared) {
  std::vector<std::filesystem::path> dirs;
  for (const auto& group : std::filesystem::directory_iterator(shared / "puzzles")) {
    for (const auto& dir : std::filesystem::directory_iterator(group.path())) dirs.push_back(dir.path());
  }
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

// The puzzle's voxel grid: its folder's one .puz file.
std::filesystem::path PuzFile(const std::filesystem::path& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".puz") return e.path();
  }
  ADD_FAILURE() << dir << " has no .puz file";
  return {};
}

TEST(Puzzles, AxesBlockingEqualsTheVoxelReference) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  int checked = 0;
  for (const auto& dir : PuzzleDirs(shared)) {
    const Puzzle p = ReadPuz(PuzFile(dir));
    const Assembly a = Load(dir);
    // piece<L>.obj is label L: check the mapping on the bounds before trusting it.
    const Vec3 origin = -0.5 * Vec3(p.dims[0] * p.voxel.x(), p.dims[1] * p.voxel.y(), p.dims[2] * p.voxel.z());
    for (std::size_t i = 0; i < a.parts.size(); ++i) {
      const int label = std::stoi(a.parts[i].name.substr(5));
      Bounds voxels;
      for (int z = 0; z < p.dims[2]; ++z) {
        for (int y = 0; y < p.dims[1]; ++y) {
          for (int x = 0; x < p.dims[0]; ++x) {
            if (p.Label(x, y, z) != label) continue;
            voxels.Extend(origin + Vec3(x, y, z).cwiseProduct(p.voxel));
            voxels.Extend(origin + Vec3(x + 1, y + 1, z + 1).cwiseProduct(p.voxel));
          }
        }
      }
      ASSERT_LT((voxels.min - a.parts[i].bounds.min).norm(), 1e-5) << dir << " " << a.parts[i].name << " " << voxels.min.transpose() << " vs " << a.parts[i].bounds.min.transpose();
      ASSERT_LT((voxels.max - a.parts[i].bounds.max).norm(), 1e-5) << dir << " " << a.parts[i].name << " " << voxels.max.transpose() << " vs " << a.parts[i].bounds.max.transpose();
    }
    const RemovabilityResult r = Analyse(a, DirectionSpec::Kind::kAxes);
    for (int d = 0; d < 6; ++d) {
      for (std::size_t i = 0; i < a.parts.size(); ++i) {
        for (std::size_t j = 0; j < a.parts.size(); ++j) {
          if (i == j) continue;
          const int li = std::stoi(a.parts[i].name.substr(5)), lj = std::stoi(a.parts[j].name.substr(5));
          EXPECT_EQ(r.blocking.Get(d, static_cast<int>(i), static_cast<int>(j)), VoxelBlocked(p, d, li, lj))
              << dir.filename() << " " << a.parts[i].name << " along axis " << d << " by " << a.parts[j].name;
        }
      }
    }
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(Puzzles, NoGroupOfPiecesLeavesTheRestByOneTranslation) {
  // The puzzles' known answer: every separation needs several moves, so along every direction
  // (the default set and 40 more) every proper group of pieces is blocked by the rest.
  ARCHIMEDES_REQUIRE_SHARED(shared);
  for (const auto& dir : PuzzleDirs(shared)) {
    const Assembly a = Load(dir);
    const RemovabilityResult r = Analyse(a, DirectionSpec::Kind::kFibonacci, 2, 40);
    const int n = r.blocking.parts();
    for (int d = 0; d < r.blocking.directions(); ++d) {
      for (unsigned group = 1; group + 1 < (1u << n); ++group) {
        bool blocked = false;
        for (int i = 0; i < n && !blocked; ++i) {
          for (int j = 0; j < n && !blocked; ++j) {
            blocked = (group >> i & 1) && !(group >> j & 1) && r.blocking.Get(d, i, j);
          }
        }
        EXPECT_TRUE(blocked) << dir.filename() << ": pieces " << group << " leave along ("
                             << r.directions[d].transpose() << ")";
      }
    }
  }
}

// Two solids already passing through each other cannot slide apart as if they did not: a pair
// validation found interpenetrating is blocked both ways in every direction, here two boxes
// whose geometry alone would let them part along +-x, +-y and +-z.
TEST(Removability, InterpenetratingPairsBlockEveryDirection) {
  Assembly a = MakeAssembly({MakePart("left", BoxMesh(Vec3::Zero(), Vec3::Ones())),
                             MakePart("right", BoxMesh(Vec3(1, 0, 0), Vec3(2, 1, 1))),
                             MakePart("apart", BoxMesh(Vec3(5, 0, 0), Vec3(6, 1, 1)))});
  kernels::EmbreeDevice device;
  ParallelContext parallel(2);
  RemovabilityOptions options;
  options.contact_tolerance = 1e-4;
  const RemovabilityResult free_pair = ComputeRemovability(a, options, device, parallel);
  options.interpenetrating = {{0, 1, 0.1, Vec3(1, 0.5, 0.5), -1}};
  const RemovabilityResult stuck = ComputeRemovability(a, options, device, parallel);
  const int up = 4;  // +z: sliding along the shared face
  ASSERT_TRUE(stuck.directions[up].isApprox(Vec3::UnitZ()));
  EXPECT_FALSE(free_pair.blocking.Get(up, 0, 1));
  for (int d = 0; d < stuck.blocking.directions(); ++d) {
    EXPECT_TRUE(stuck.blocking.Get(d, 0, 1)) << stuck.directions[d].transpose();
    EXPECT_TRUE(stuck.blocking.Get(d, 1, 0)) << stuck.directions[d].transpose();
    // The rest of the relation is the geometry's.
    for (int x : {0, 1}) {
      EXPECT_EQ(stuck.blocking.Get(d, x, 2), free_pair.blocking.Get(d, x, 2));
      EXPECT_EQ(stuck.blocking.Get(d, 2, x), free_pair.blocking.Get(d, 2, x));
    }
  }
  EXPECT_EQ(stuck.liaisons, (std::vector<std::pair<int, int>>{{0, 1}}));
}

// The witness of an entry: where the mover meets the obstacle and how deep it runs there (a
// box under a slab it would hit rising), the contact normal a motion presses into, or the
// interference the stage was told of.
TEST(Removability, WitnessesSayWhereAndHowDeep) {
  Assembly a = MakeAssembly({MakePart("box", BoxMesh(Vec3::Zero(), Vec3::Ones())),
                             MakePart("slab", BoxMesh(Vec3(0.25, 0.25, 3), Vec3(2, 2, 3.5))),
                             MakePart("floor", BoxMesh(Vec3(-1, -1, -1), Vec3(2, 2, 0)))});
  kernels::EmbreeDevice device;
  ParallelContext parallel(2);
  RemovabilityOptions options;
  options.contact_tolerance = 1e-4;
  options.interpenetrating = {{1, 2, 0.2, Vec3(1, 1, 1), -1}};  // as if validation said so
  const PartScenes scenes = BuildPartScenes(a.parts, device, parallel);
  const RemovabilityResult r = ComputeRemovability(a, options, scenes, parallel);
  const int up = 4, down = 5;
  ASSERT_TRUE(r.directions[up].isApprox(Vec3::UnitZ()));
  ASSERT_TRUE(r.directions[down].isApprox(-Vec3::UnitZ()));
  using Reason = BlockingWitness::Reason;
  const BlockingWitness hit = ExplainBlocking(a, options, r, scenes, up, 0, 1);
  EXPECT_EQ(hit.reason, Reason::kCollision);
  EXPECT_NEAR(hit.point.z(), 3.0, 1e-6);  // on the slab's underside
  EXPECT_GE(hit.point.x(), 0.25);         // where both are
  EXPECT_LE(hit.point.x(), 1.0);
  EXPECT_NEAR(hit.depth, 0.5, 1e-6);      // the slab's thickness
  const BlockingWitness contact = ExplainBlocking(a, options, r, scenes, down, 0, 2);
  EXPECT_EQ(contact.reason, Reason::kContact);
  EXPECT_TRUE(contact.normal.isApprox(-Vec3::UnitZ(), 1e-6));
  EXPECT_NEAR(contact.point.z(), 0.0, 1e-6);
  const BlockingWitness stuck = ExplainBlocking(a, options, r, scenes, up, 2, 1);
  EXPECT_EQ(stuck.reason, Reason::kInterpenetration);
  EXPECT_EQ(stuck.depth, 0.2);
  EXPECT_EQ(ExplainBlocking(a, options, r, scenes, up, 1, 0).reason, Reason::kNone);  // free
}

// ---- The raster against the Embree sweeps, on every pair and direction. ----

struct Agreement {
  int blocked = 0, free = 0, ambiguous = 0, disagreements = 0;
};

// For each default direction and each pair: a decided raster verdict must equal the full
// Embree sweep (no window); ambiguous verdicts are what the sweep settles.
Agreement CheckRasterAgainstRays(const Assembly& a) {
  Agreement out;
  kernels::EmbreeDevice device;
  ParallelContext parallel(2);
  RemovabilityOptions options;
  options.contact_tolerance = ContactTolerance(a, ValidationOptions{});
  const RemovabilityResult r = ComputeRemovability(a, options, device, parallel);
  const double tol = options.contact_tolerance;
  const RasterLevels& levels = r.raster;
  const PartScenes scenes = BuildPartScenes(a.parts, device, parallel);
  const int n = static_cast<int>(a.parts.size());
  // Each pair at its pixel, as the stage compares it, from whole images at that pixel.
  std::vector<double> pair_pixel;
  for (const Vec3& d : r.directions) {
    std::map<int, std::vector<kernels::DepthImage>> images;  // by level
    const auto images_at = [&](int level) -> const std::vector<kernels::DepthImage>& {
      auto [it, inserted] = images.try_emplace(level);
      if (inserted) {
        const double pixel = levels.LevelPixel(level);
        const auto frame = kernels::MakeRasterFrame(d, a.bounds(), pixel);
        for (const Part& p : a.parts) {
          it->second.push_back(kernels::RenderDepth(frame, p.mesh.vertices, p.mesh.triangles,
                                                    RasterMargin(tol, pixel)));
        }
      }
      return it->second;
    };
    std::vector<std::array<int, 3>> work;  // (a, b, verdict of a moving)
    pair_pixel.clear();
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const double pixel = levels.PairPixel(i, j);
        const auto& at = images_at(std::min(levels.level[i], levels.level[j]));
        const auto cmp =
            kernels::CompareDepthImages(at[i], at[j], tol, 0.99 * SettlingSweep(tol, pixel).inset);
        work.push_back({i, j, static_cast<int>(cmp.a_moves)});
        work.push_back({j, i, static_cast<int>(cmp.b_moves)});
        pair_pixel.push_back(pixel);
        pair_pixel.push_back(pixel);
      }
    }
    std::vector<int> exact(work.size());
    parallel.ParallelFor(work.size(), 1, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) {
        if (static_cast<kernels::RasterVerdict>(work[k][2]) == kernels::RasterVerdict::kAmbiguous) continue;
        kernels::SweepRequest sweep = SettlingSweep(tol, pair_pixel[k]);
        sweep.direction = d;
        exact[k] = kernels::SweepBlocked(*scenes[work[k][0]], *scenes[work[k][1]], sweep);
      }
    });
    for (std::size_t k = 0; k < work.size(); ++k) {
      const auto verdict = static_cast<kernels::RasterVerdict>(work[k][2]);
      if (verdict == kernels::RasterVerdict::kAmbiguous) {
        ++out.ambiguous;
        continue;
      }
      const bool raster = verdict == kernels::RasterVerdict::kBlocked;
      (raster ? out.blocked : out.free)++;
      if (raster != static_cast<bool>(exact[k])) {
        ++out.disagreements;
        ADD_FAILURE() << a.input << ": " << a.parts[work[k][0]].name << " moving along ("
                      << d.transpose() << ") against " << a.parts[work[k][1]].name
                      << ": raster says " << (raster ? "blocked" : "free") << ", the exact sweep "
                      << (exact[k] ? "blocked" : "free");
      }
    }
  }
  return out;
}

TEST(RasterAgainstRays, PatternWheel) {
  testing::ScratchDir dir;
  const auto generated = datasets::GeneratePatternWheel(dir.path());
  const Agreement agreement = CheckRasterAgainstRays(Load(generated.entry));
  EXPECT_EQ(agreement.disagreements, 0);
  EXPECT_GT(agreement.blocked, 0);
  EXPECT_GT(agreement.free, 0);
}

TEST(RasterAgainstRays, As1AndThePuzzles) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  std::vector<std::filesystem::path> inputs = {shared / "step" / "as1-oc-214.stp"};
  for (const auto& dir : PuzzleDirs(shared)) inputs.push_back(dir);
  for (const auto& input : inputs) {
    const Agreement agreement = CheckRasterAgainstRays(Load(input));
    EXPECT_EQ(agreement.disagreements, 0) << input;
    RecordProperty(input.filename().string(), fmt::format("{} blocked, {} free, {} ambiguous",
                                                          agreement.blocked, agreement.free, agreement.ambiguous));
  }
}

// ---- Multi-move disassembly of the puzzles, replayed on their voxel grids. ----

// Replays the motions on the puzzle's voxels, a voxel at a time: each move along an axis by a
// whole number of voxels (to within the contact tolerance), into no voxel of another piece still in
// its group; each removal clear of its group's other pieces (whose group it then leaves). Returns
// the failures.
std::vector<std::string> ReplayOnVoxels(const Puzzle& p, const Assembly& a,
                                        const MultiMoveResult& r, const std::vector<Vec3>& axes,
                                        double tol) {
  std::vector<std::string> failures;
  const int n = static_cast<int>(a.parts.size());
  std::vector<int> label(n);
  for (int i = 0; i < n; ++i) label[i] = std::stoi(a.parts[i].name.substr(5));
  std::vector<std::array<int, 3>> offset(n, {0, 0, 0});
  std::vector<int> group(n, 0);
  int groups = 1;
  // Occupancy of piece i's voxels at its offset plus `extra`, against every other piece of
  // its group at theirs.
  const auto collides = [&](const std::vector<int>& moving, std::array<int, 3> extra) {
    std::map<std::array<int, 3>, int> at;
    for (int z = 0; z < p.dims[2]; ++z) {
      for (int y = 0; y < p.dims[1]; ++y) {
        for (int x = 0; x < p.dims[0]; ++x) {
          const int l = p.Label(x, y, z);
          for (int i = 0; i < n; ++i) {
            if (label[i] != l || group[i] != group[moving[0]]) continue;
            const bool moves = std::find(moving.begin(), moving.end(), i) != moving.end();
            std::array<int, 3> cell = {x + offset[i][0], y + offset[i][1], z + offset[i][2]};
            if (moves) {
              for (int c = 0; c < 3; ++c) cell[c] += extra[c];
            }
            const auto [it, fresh] = at.emplace(cell, i);
            if (!fresh) return true;
          }
        }
      }
    }
    return false;
  };
  const int span = std::max({p.dims[0], p.dims[1], p.dims[2]});
  for (const Motion& m : r.motions) {
    const Vec3& d = axes[m.direction];
    int axis = 0;
    d.cwiseAbs().maxCoeff(&axis);
    const int sign = d[axis] > 0 ? 1 : -1;
    const double voxels = m.distance / p.voxel[axis];
    const int steps = m.removal ? 2 * span + 1 : static_cast<int>(std::lround(voxels));
    // A move to contact stops within the contact tolerance of the voxel boundary (the pieces'
    // meshes may stand a hair apart).
    if (!m.removal && (steps < 1 || std::abs(voxels - steps) > tol / p.voxel[axis] + 1e-9)) {
      failures.push_back(fmt::format("a move of {} voxels is not a whole number", voxels));
    }
    for (int s = 1; s <= steps; ++s) {
      std::array<int, 3> extra = {0, 0, 0};
      extra[axis] = sign * s;
      if (collides(m.parts, extra)) {
        failures.push_back(
            fmt::format("piece {} moving {} voxels along axis {} passes through another",
                        label[m.parts[0]], s * sign, axis));
        break;
      }
    }
    for (int i : m.parts) offset[i][axis] += sign * (m.removal ? 2 * span + 1 : steps);
    if (m.removal) {
      for (int i : m.parts) group[i] = groups;
      ++groups;
    }
  }
  if (groups != n) failures.push_back(fmt::format("{} groups at the end, not {}", groups, n));
  return failures;
}

// Generated parts made of axis-aligned boxes, and a replay of motions on the boxes: a move's
// swept boxes enter no box of another part still in its group (by more than `tol` on every
// axis), and a removal's clears them all. An exact check for boxes moving along the axes,
// independent of the planner's geometry.
struct BoxPart {
  std::string name;
  std::vector<std::pair<Vec3, Vec3>> boxes;
};

Assembly BoxAssembly(const std::vector<BoxPart>& parts) {
  std::vector<Part> out;
  for (const BoxPart& b : parts) {
    TriangleMesh mesh;
    for (const auto& [lo, hi] : b.boxes) mesh.Append(datasets::BoxMesh(lo, hi));
    out.push_back(MakePart(b.name, std::move(mesh)));
  }
  return MakeAssembly(std::move(out));
}

std::vector<std::string> ReplayOnBoxes(std::vector<BoxPart> parts, const MultiMoveResult& r,
                                       const std::vector<Vec3>& axes, double tol) {
  std::vector<std::string> failures;
  const int n = static_cast<int>(parts.size());
  std::vector<int> group(n, 0);
  int groups = 1;
  for (const Motion& m : r.motions) {
    const Vec3 d = axes[m.direction].normalized();
    const double t = m.removal ? 1e3 : m.distance;
    for (int i : m.parts) {
      for (int j = 0; j < n; ++j) {
        if (group[j] != group[i] || std::find(m.parts.begin(), m.parts.end(), j) != m.parts.end())
          continue;
        for (const auto& [lo, hi] : parts[i].boxes) {
          // The box swept over the move.
          const Vec3 swept_lo = lo.cwiseMin(lo + t * d), swept_hi = hi.cwiseMax(hi + t * d);
          for (const auto& [olo, ohi] : parts[j].boxes) {
            const Vec3 overlap = swept_hi.cwiseMin(ohi) - swept_lo.cwiseMax(olo);
            if ((overlap.array() > tol).all()) {
              failures.push_back(fmt::format("{} moving {} along ({}, {}, {}) passes through {}",
                                             parts[i].name, t, d.x(), d.y(), d.z(), parts[j].name));
            }
          }
        }
      }
    }
    for (int i : m.parts) {
      for (auto& [lo, hi] : parts[i].boxes) {
        lo += t * d;
        hi += t * d;
      }
    }
    if (m.removal) {
      for (int i : m.parts) group[i] = groups;
      ++groups;
    }
  }
  if (groups != n) failures.push_back(fmt::format("{} groups at the end, not {}", groups, n));
  return failures;
}

MultiMoveResult PlanBoxes(const std::vector<BoxPart>& parts) {
  MultiMoveRequest request;
  request.directions = kernels::AxisDirections();
  request.tolerance = 1e-6;
  return PlanMultiMove(BoxAssembly(parts), request);
}

// A base with side walls, a stop and a lip: the slider under the lip's end must slide back
// (to the stop, or just clear of the lip) before it can lift: two moves.
std::vector<BoxPart> Latch() {
  const BoxPart base{"base",
                     {{Vec3(0, 0, 0), Vec3(10, 4, 1)},
                      {Vec3(0, 0, 1), Vec3(10, 1, 2)},
                      {Vec3(0, 3, 1), Vec3(10, 4, 2)},
                      {Vec3(4, 1, 1), Vec3(5, 3, 2)},
                      {Vec3(9, 1, 1), Vec3(10, 3, 2)},
                      {Vec3(7, 0, 2), Vec3(10, 4, 3)}}};
  return {base, BoxPart{"slider", {{Vec3(5.5, 1, 1), Vec3(7.4, 3, 2)}}}};
}

TEST(MultiMove, ALatchSlidesThenLifts) {
  const std::vector<BoxPart> parts = Latch();
  const MultiMoveResult r = PlanBoxes(parts);
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.optimal);
  EXPECT_EQ(r.first_removal_moves, 2);
  ASSERT_EQ(r.motions.size(), 2u);
  EXPECT_FALSE(r.motions[0].removal);
  EXPECT_LT(r.motions[0].distance, 0.5 + 1e-9);  // back, at most to the stop
  EXPECT_TRUE(r.motions[1].removal);
  for (const std::string& failure : ReplayOnBoxes(parts, r, kernels::AxisDirections(), 1e-6))
    ADD_FAILURE() << failure;
}

// The same latch with a two-piece slider, the upper piece in a notch of the lower: neither
// moves alone, so the first move is of the two together.
TEST(MultiMove, AGroupMovesTogetherFirst) {
  std::vector<BoxPart> parts = Latch();
  parts[1] = BoxPart{"carrier",
                     {{Vec3(5.5, 1, 1), Vec3(7.4, 3, 1.5)},
                      {Vec3(5.5, 1, 1.5), Vec3(5.8, 3, 2)},
                      {Vec3(7.1, 1, 1.5), Vec3(7.4, 3, 2)}}};
  parts.push_back(BoxPart{"block", {{Vec3(5.8, 1, 1.5), Vec3(7.1, 3, 2)}}});
  const MultiMoveResult r = PlanBoxes(parts);
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.optimal);
  EXPECT_EQ(r.first_removal_moves, 2);
  ASSERT_GE(r.motions.size(), 3u);
  EXPECT_EQ(r.motions[0].parts, (std::vector<int>{1, 2}));
  EXPECT_FALSE(r.motions[0].removal);
  for (const std::string& failure : ReplayOnBoxes(parts, r, kernels::AxisDirections(), 1e-6))
    ADD_FAILURE() << failure;
}

// Every shared puzzle comes apart completely along the axes, every move and removal valid on
// its voxel grid, with the fewest moves to the first removal equal to the L in its name.
TEST(MultiMove, ThePuzzlesComeApartAtTheirLevel) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  int solved = 0;
  for (const auto& dir : PuzzleDirs(shared)) {
    const Puzzle p = ReadPuz(PuzFile(dir));
    const Assembly a = Load(dir);
    const std::string name = dir.filename().string();
    const int level = std::stoi(name.substr(name.rfind("_L") + 2));
    MultiMoveRequest request;
    request.directions = kernels::AxisDirections();
    request.tolerance = ContactTolerance(a, ValidationOptions{});
    request.max_seconds = 120;
    const MultiMoveResult r = PlanMultiMove(a, request);
    ASSERT_TRUE(r.found) << name << ": " << r.stopped_by << ", " << r.states << " states";
    EXPECT_TRUE(r.optimal) << name;
    EXPECT_EQ(r.first_removal_moves, level) << name;
    for (const std::string& failure :
         ReplayOnVoxels(p, a, r, request.directions, request.tolerance))
      ADD_FAILURE() << name << ": " << failure;
    RecordProperty(name, fmt::format("level {}, {} moves, {} states", r.first_removal_moves,
                                     r.motions.size(), r.states));
    ++solved;
  }
  EXPECT_GE(solved, 16);  // the shared 16, and any held-back ones beside them
}

// ---- The relation against an exact check by projected-triangle clipping. ----

// The triples (direction, mover, obstacle) where the stage and the exact check differ: those
// only the stage sets (a declared or inferred fit, a contact or an interference it holds) and
// those only the exact check sets (a collision the stage missed: each is a failure).
struct ExactDifferences {
  std::size_t stage_only = 0, exact_only = 0, blocked = 0;
};

ExactDifferences CompareWithExactClipping(const Assembly& a) {
  kernels::EmbreeDevice device;
  ParallelContext parallel(2);
  RemovabilityOptions options;
  options.contact_tolerance = ContactTolerance(a, ValidationOptions{});
  const RemovabilityResult r = ComputeRemovability(a, options, device, parallel);
  const reference::ExactRelation exact =
      reference::ExactClippingRelation(a, r.directions, options.contact_tolerance, parallel);
  ExactDifferences out;
  const int n = static_cast<int>(a.parts.size());
  for (int d = 0; d < static_cast<int>(r.directions.size()); ++d) {
    for (int x = 0; x < n; ++x) {
      for (int y = 0; y < n; ++y) {
        if (x == y) continue;
        const bool ours = r.blocking.Get(d, x, y), theirs = exact.Get(d, x, y);
        out.blocked += theirs;
        out.stage_only += ours && !theirs;
        if (theirs && !ours) {
          ++out.exact_only;
          ADD_FAILURE() << a.input << ": " << a.parts[x].name << " moving along ("
                        << r.directions[d].transpose() << ") hits " << a.parts[y].name
                        << " by the exact check; the stage says free";
        }
      }
    }
  }
  return out;
}

// Flat faces, flush everywhere, and no fits: a grid of blocks and pins, plates bolted together
// (generated STEP), a shaft in its bore and pins standing on a plate (the plate seen at the
// pins' pixel in merged windows): the relation is exactly the exact check's. (Not on
// curved flush contacts: two tessellations of one cone differ by more than the tolerance,
// which the check on the meshes takes for an overlap and the stage, from the STEP surfaces,
// does not; nor where fits are declared, which the stage holds blocked by rule.)
TEST(ExactClipping, TheRelationIsTheExactChecksOnGeneratedCases) {
  testing::ScratchDir dir;
  for (const auto& input : {datasets::GenerateBlockGrid(dir / "grid", 3, 3, 2).entry,
                            datasets::GenerateByName("bolted-plates", dir / "bolted", 1).entry,
                            datasets::GenerateByName("shaft-bore", dir / "shaft", 1).entry,
                            datasets::GenerateByName("pins-on-plate", dir / "pins", 6).entry}) {
    const ExactDifferences differences = CompareWithExactClipping(Load(input));
    EXPECT_EQ(differences.stage_only, 0u) << input;
    EXPECT_EQ(differences.exact_only, 0u) << input;
    EXPECT_GT(differences.blocked, 0u) << input;
  }
}

// AS1 (bolts flush in their holes, no clearance) and the 16 interlocking puzzles: equal.
TEST(ExactClipping, As1AndThePuzzlesAreTheExactChecks) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  std::vector<std::filesystem::path> inputs = {shared / "step" / "as1-oc-214.stp"};
  for (const auto& dir : PuzzleDirs(shared)) inputs.push_back(dir);
  ASSERT_GE(inputs.size(), 17u);  // AS1 and the 16 puzzles at least
  for (const auto& input : inputs) {
    const ExactDifferences differences = CompareWithExactClipping(Load(input));
    EXPECT_EQ(differences.stage_only, 0u) << input;
    EXPECT_EQ(differences.exact_only, 0u) << input;
    EXPECT_GT(differences.blocked, 0u) << input;
  }
}

}  // namespace
}  // namespace archimedes

namespace archimedes {
namespace {

TEST(ToolAccess, ARayOrASweptCylinderOfTheToolsRadius) {
  // A weld on top of a plate at x = 0.5, approached from above; a post stands 0.3 away.
  Assembly a = MakeAssembly({MakePart("plate", BoxMesh(Vec3(-2, -2, -0.2), Vec3(2, 2, 0))),
                             MakePart("post", BoxMesh(Vec3(0.8, -0.2, 0), Vec3(1.2, 0.2, 3))),
                             MakePart("lid", BoxMesh(Vec3(-2, -2, 5), Vec3(2, 2, 5.2)))});
  a.declarations.tools.push_back(ResolvedTool{"laser", 0, 1, Vec3(0.5, 0, 0), Vec3(0, 0, -1), {}});
  kernels::EmbreeDevice device;
  ParallelContext parallel(2);
  const PartScenes scenes = BuildPartScenes(a.parts, device, parallel);
  // A ray: only the lid, far above, is in the way.
  std::vector<ToolAccess> access = ComputeToolAccess(a, scenes, 1e-3);
  ASSERT_EQ(access.size(), 1u);
  EXPECT_EQ(access[0].occluders, std::vector<int>{2});
  EXPECT_EQ(access[0].radius, 0.0);
  // A tool of radius 0.4 sweeps into the post as well; one of 0.2 does not.
  for (const auto& [radius, expected] : {std::pair{0.4, std::vector<int>{1, 2}}, std::pair{0.2, std::vector<int>{2}}}) {
    a.workcell.entries = {WorkcellEntry{"laser", "radius", "", radius, "in", radius, "", {}}};
    access = ComputeToolAccess(a, scenes, 1e-3);
    EXPECT_EQ(access[0].radius, radius);
    EXPECT_EQ(access[0].occluders, expected) << "radius " << radius;
  }
}

}  // namespace
}  // namespace archimedes
