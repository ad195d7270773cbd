// Real-CAD effects on generated STEP cases whose exact relation is known: curved contacts
// tessellated apart (a cone, a shaft, a spigot), undeclared interference, a collision smaller
// than a raster pixel. Each case is planned as a user runs it, at several tessellations, and
// every (direction, pair) entry of /blocking is compared with the exact answer.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <set>

#include "archimedes/datasets/generators.h"
#include "archimedes/datasets/primitives.h"
#include "archimedes/kernels/embree_scene.h"
#include "archimedes/kernels/ray_sweep.h"
#include "archimedes/pipelines/plan.h"
#include "archimedes/planning/plan.h"
#include "test_support.h"

namespace archimedes {
namespace {

// The exact answer for a direction: is part 0 blocked by part 1 moving along d, and part 1 by
// part 0?
using ExactRelation = std::function<std::pair<bool, bool>(const Vec3& d)>;

pipelines::PlanOutcome Plan(const std::filesystem::path& input, double deflection_mm,
                            const std::filesystem::path& out, DirectionSpec directions = {},
                            bool infer = true) {
  pipelines::PlanRequest request;
  request.infer = infer;
  request.removability.directions = directions;
  request.load.input = input;
  request.load.tessellation.linear_deflection_mm = deflection_mm;
  request.out_dir = out;
  request.write_report = false;
  request.threads = 2;
  return pipelines::RunPlan(request);
}

// Plans the case at each deflection (0: the default) and checks every entry.
void ExpectExactRelation(const datasets::GeneratedAssembly& generated,
                         const std::vector<double>& deflections, const ExactRelation& exact,
                         DirectionSpec directions = {}, bool infer = true) {
  testing::ScratchDir out;
  for (const double deflection : deflections) {
    const pipelines::PlanOutcome outcome =
        Plan(generated.entry, deflection, out / fmt::format("t{}", deflection), directions, infer);
    const RemovabilityResult& r = outcome.removability;
    ASSERT_EQ(outcome.assembly.parts.size(), 2u);
    EXPECT_EQ(outcome.assembly.parts[0].name, generated.part_names[0]);
    for (int d = 0; d < static_cast<int>(r.directions.size()); ++d) {
      const Vec3& dir = r.directions[d];
      const auto [first, second] = exact(dir);
      EXPECT_EQ(r.blocking.Get(d, 0, 1), first)
          << generated.entry.filename() << " at deflection " << deflection << " (tolerance "
          << outcome.validation.contact_tolerance << "): " << generated.part_names[0]
          << " moving along (" << dir.transpose() << ") against " << generated.part_names[1];
      EXPECT_EQ(r.blocking.Get(d, 1, 0), second)
          << generated.entry.filename() << " at deflection " << deflection << " (tolerance "
          << outcome.validation.contact_tolerance << "): " << generated.part_names[1]
          << " moving along (" << dir.transpose() << ") against " << generated.part_names[0];
    }
  }
}

double DegreesFrom(const Vec3& d, const Vec3& axis) {
  return std::acos(std::clamp(d.dot(axis), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

// Deflections from far finer than the default to far coarser (mm): a part's own is capped at
// 0.5% of its diagonal and its neighbours', so the coarsest requests end at that cap.
const std::vector<double> kDeflections = {0.0, 0.01, 0.05, 0.1, 0.2, 0.5, 2.0, 20.0};

TEST(RealCad, ConeSleevesSeparateOnlyOnTheOpeningSide) {
  testing::ScratchDir dir;
  const double half_angle = datasets::kConeSleeveHalfAngleDegrees;
  const ExactRelation exact = [&](const Vec3& d) {
    return std::pair{!(DegreesFrom(d, Vec3::UnitZ()) < half_angle),
                     !(DegreesFrom(d, -Vec3::UnitZ()) < half_angle)};
  };
  const datasets::GeneratedAssembly sleeves = datasets::GenerateConeSleeves(dir.path());
  ExpectExactRelation(sleeves, kDeflections, exact);
  // 1,000 more directions, some a fraction of a degree outside the cone's opening: the
  // contact's normals are the B-rep's, so the facets' tilt (up to a degree at 0.5 mm) never
  // lets a motion that presses into the cone pass.
  ExpectExactRelation(sleeves, {0.5, 2.0}, exact, {DirectionSpec::Kind::kFibonacci, 1000});
}

// The contacts of the nested cases come from the B-rep's faces: their types and axes are
// the exact surfaces', not fitted to the facets.
TEST(RealCad, CurvedContactsAreClassifiedFromTheBrep) {
  testing::ScratchDir dir;
  struct Case {
    datasets::GeneratedAssembly generated;
    std::multiset<std::string> types;
  };
  const std::vector<Case> cases = {
      {datasets::GenerateConeSleeves(dir / "cone"), {"cone-cone", "plane-plane"}},
      {datasets::GenerateShaftInBore(dir / "shaft"), {"cylinder-cylinder"}},
      {datasets::GenerateSpigotInBore(dir / "spigot"),
       {"cylinder-cylinder", "plane-plane", "plane-plane"}}};
  for (const Case& c : cases) {
    for (const double deflection : {0.0, 0.5}) {
      const pipelines::PlanOutcome outcome = Plan(c.generated.entry, deflection, dir / "plan");
      std::multiset<std::string> types;
      for (const Contact& contact : outcome.removability.contacts) {
        types.insert(kernels::ContactTypeName(contact.patch.type));
        EXPECT_TRUE(contact.patch.exact) << c.generated.entry.filename();
        if (contact.patch.type == kernels::ContactType::kPlanePlane) {
          EXPECT_NEAR(std::abs(contact.patch.normal.z()), 1.0, 1e-12);
        } else {
          // The cone's axis points to its opening side (+z); a cylinder's has +z by convention.
          EXPECT_TRUE(contact.patch.axis.isApprox(Vec3::UnitZ(), 1e-12))
              << contact.patch.axis.transpose();
        }
      }
      EXPECT_EQ(types, c.types) << c.generated.entry.filename() << " at deflection " << deflection;
    }
  }
}

// The same tessellations read as plain meshes (a directory of OBJ files, no B-rep, no stated
// deflection), fine and coarse, give the STEP's relation: the deflection is measured on the
// meshes' smooth edges, so the tolerance covers the slivers of their curved contacts, and the
// contacts are fitted with the B-rep's primitives.
TEST(RealCad, MeshesOfTheCasesGiveTheStepRelation) {
  testing::ScratchDir dir;
  for (const auto& [generated, deflection] : std::vector<std::pair<datasets::GeneratedAssembly, double>>{
           {datasets::GenerateConeSleeves(dir / "cone"), 0.0},
           {datasets::GenerateConeSleeves(dir / "cone-coarse"), 2.0},
           {datasets::GenerateShaftInBore(dir / "shaft"), 0.0},
           {datasets::GenerateShaftInBore(dir / "shaft-coarse"), 2.0},
           {datasets::GenerateSpigotInBore(dir / "spigot"), 0.0},
           {datasets::GenerateSpigotInBore(dir / "spigot-coarse"), 2.0}}) {
    SCOPED_TRACE(fmt::format("{} at deflection {}", generated.entry.filename().string(), deflection));
    const pipelines::PlanOutcome step = Plan(generated.entry, deflection, dir / "step-plan");
    const std::filesystem::path meshes =
        dir / "meshes" / fmt::format("{}-{}", generated.entry.stem().string(), deflection);
    for (const Part& part : step.assembly.parts) {
      datasets::WriteMesh(part.mesh, meshes / (part.name + ".obj"), datasets::MeshFormat::kObj);
    }
    const pipelines::PlanOutcome mesh = Plan(meshes, 0.0, dir / "mesh-plan");
    ASSERT_EQ(mesh.assembly.parts.size(), 2u);
    EXPECT_GT(mesh.assembly.tessellation_tolerance(), 0.0);  // measured on the meshes
    EXPECT_GE(mesh.validation.contact_tolerance, 2 * mesh.assembly.tessellation_tolerance());
    const auto index_in_mesh = [&](int step_part) {
      return mesh.assembly.FindPart(step.assembly.parts[step_part].name);
    };
    const RemovabilityResult &rs = step.removability, &rm = mesh.removability;
    // The contacts are the STEP's, fitted to the facets: same types, same axes within a
    // fraction of a degree, and every one fitted.
    std::multiset<std::string> step_types, mesh_types;
    for (const Contact& c : rs.contacts) step_types.insert(kernels::ContactTypeName(c.patch.type));
    for (const Contact& c : rm.contacts) {
      mesh_types.insert(kernels::ContactTypeName(c.patch.type));
      EXPECT_TRUE(c.patch.fitted) << generated.entry.filename() << ": a "
                                  << kernels::ContactTypeName(c.patch.type) << " contact";
      EXPECT_FALSE(c.patch.exact);
      if (!c.patch.axis.isZero()) {
        EXPECT_LT(DegreesFrom(c.patch.axis, Vec3::UnitZ()), 0.1) << c.patch.axis.transpose();
      }
    }
    EXPECT_EQ(mesh_types, step_types) << generated.entry.filename();
    int compared = 0;
    for (int d = 0; d < static_cast<int>(rs.directions.size()); ++d) {
      int e = -1;
      for (int k = 0; k < static_cast<int>(rm.directions.size()); ++k) {
        if (rm.directions[k].dot(rs.directions[d]) > 1 - 1e-9) e = k;
      }
      if (e < 0) continue;
      for (int a = 0; a < 2; ++a) {
        EXPECT_EQ(rm.blocking.Get(e, index_in_mesh(a), index_in_mesh(1 - a)),
                  rs.blocking.Get(d, a, 1 - a))
            << generated.entry.filename() << ": " << step.assembly.parts[a].name << " along ("
            << rs.directions[d].transpose() << ")";
      }
      ++compared;
    }
    EXPECT_GE(compared, 26);
  }
}

TEST(RealCad, ShaftInBoreSlidesAlongItsAxis) {
  testing::ScratchDir dir;
  ExpectExactRelation(datasets::GenerateShaftInBore(dir.path()), kDeflections, [](const Vec3& d) {
    const bool along_axis = std::abs(std::abs(d.z()) - 1.0) < 1e-9;
    return std::pair{!along_axis, !along_axis};
  });
}

TEST(RealCad, SpigotInBlindBoreLeavesUpOnly) {
  testing::ScratchDir dir;
  ExpectExactRelation(datasets::GenerateSpigotInBore(dir.path()), kDeflections, [](const Vec3& d) {
    return std::pair{!(d.z() > 1.0 - 1e-9), !(d.z() < -1.0 + 1e-9)};
  });
}

// Interference beyond the tolerance with no fit declared: stuck both ways in every direction
// (up to deflection 0.2 mm, whose tolerance 0.4 mm stays under the 0.5 mm interference).
// Without inference (plan --no-infer) an undeclared press fit is two solids through each other.
TEST(RealCad, UndeclaredPressFitBlocksEveryDirection) {
  testing::ScratchDir dir;
  ExpectExactRelation(
      datasets::GeneratePressFit(dir.path()), {0.0, 0.01, 0.05, 0.1, 0.2},
      [](const Vec3&) { return std::pair{true, true}; }, {}, false);
}

// With inference (the default) it is the press fit a designer declares: the pin goes down its
// axis into the block (it stands out of both faces as far), so it leaves along +z only and the
// block leaves it along -z only; inferred.anf has the line with its evidence, and no warning.
TEST(RealCad, UndeclaredPressFitIsInferred) {
  testing::ScratchDir dir;
  const auto generated = datasets::GeneratePressFit(dir.path());
  ExpectExactRelation(generated, {0.0, 0.01, 0.05, 0.1, 0.2}, [](const Vec3& d) {
    const double within = std::cos(RemovabilityOptions{}.direction_angle);
    return std::pair{!(d.z() >= within), !(-d.z() >= within)};
  });
  const pipelines::PlanOutcome outcome = Plan(generated.entry, 0.0, dir / "plan");
  EXPECT_TRUE(outcome.sequences.feasible);
  EXPECT_TRUE(outcome.diagnostics.warnings().empty());
  EXPECT_TRUE(outcome.validation.interpenetrations.empty());
  ASSERT_EQ(outcome.inferred.size(), 1u);
  EXPECT_EQ(outcome.inferred[0].kind, FitKind::kPressfit);
  EXPECT_NEAR(outcome.inferred[0].interference, 0.5, 0.02);
  const std::string text = testing::ReadFile(dir / "plan" / "inferred.anf");
  EXPECT_NE(text.find("\npressfit pin_01 block_02 0 0 -1  # press fit: interference 0.5"),
            std::string::npos)
      << text;
  EXPECT_EQ(testing::ReadStrings(dir / "plan" / "result.h5", "/declarations/inferred/kind"),
            std::vector<std::string>{"pressfit"});
}

// A 3 mm nut on a 20 m plate: the model's tolerance (2.8 mm at the default, far more when
// coarser) would swallow it; its own keeps the contact, and a warning names it.
TEST(RealCad, TinyPartOnAHugeOneKeepsItsContact) {
  testing::ScratchDir dir;
  const auto generated = datasets::GenerateTinyOnHuge(dir.path());
  ExpectExactRelation(generated, {0.0, 1.0, 50.0}, [](const Vec3& d) {
    return std::pair{d.z() > 1e-9, d.z() < -1e-9};  // the plate rises into the nut; the nut sinks
  });
  const pipelines::PlanOutcome outcome = Plan(generated.entry, 0.0, dir / "plan");
  EXPECT_EQ(outcome.diagnostics.CountOf("small-part"), 1);
  ASSERT_EQ(outcome.validation.part_tolerances.size(), 2u);
  EXPECT_EQ(outcome.validation.part_tolerances[0], outcome.validation.contact_tolerance);
  EXPECT_LT(outcome.validation.part_tolerances[1], 0.01 * 4.7);  // 1% of the nut's diagonal
  EXPECT_LE(outcome.assembly.parts[1].deflection, 0.005 * 4.7);
}

// Two tiny parts on a huge one: each pair with a tiny part is rastered at that part's own
// pixel (the plate only around its footprint), and agrees with a brute-force sweep (every
// sample of both, 0.03 mm apart, up to 32 a triangle edge) in every direction; the nut rising meets
// the cap, and the witness says where.
TEST(RealCad, TinyPartsOnAHugeOneAreRasteredAtTheirOwnPixel) {
  testing::ScratchDir dir;
  const auto generated = datasets::GenerateTinyPairOnHuge(dir.path());
  const pipelines::PlanOutcome outcome = Plan(generated.entry, 0.0, dir / "plan");
  const Assembly& a = outcome.assembly;
  ASSERT_EQ(a.parts.size(), 3u);
  const RemovabilityResult& r = outcome.removability;
  EXPECT_GT(r.raster.CoarsestPixel(), 40.0);  // mm: the plate's pixel, far more than the nut across
  EXPECT_LT(r.raster.FinestPixel(), 0.25);    // the cap's: 2 mm across, 8 pixels or more
  kernels::EmbreeDevice device;
  ParallelContext parallel(2);
  const PartScenes scenes = BuildPartScenes(a.parts, device, parallel);
  const int nut = 1, cap = 2;
  const double tol =
      std::min(outcome.validation.part_tolerances[nut], outcome.validation.part_tolerances[cap]);
  for (int d = 0; d < static_cast<int>(r.directions.size()); ++d) {
    kernels::SweepRequest brute;
    brute.direction = r.directions[d];
    brute.inset = 0.75 * tol;
    brute.spacing = 0.03;
    brute.max_subdivisions = 32;
    for (const auto& [x, y] : {std::pair{nut, cap}, std::pair{cap, nut}}) {
      EXPECT_EQ(r.blocking.Get(d, x, y), kernels::SweepBlocked(*scenes[x], *scenes[y], brute))
          << a.parts[x].name << " moving along (" << r.directions[d].transpose() << ") against "
          << a.parts[y].name;
    }
    // The nut on the plate: it sinks into it, or not.
    EXPECT_EQ(r.blocking.Get(d, nut, 0), r.directions[d].z() < -1e-9)
        << r.directions[d].transpose();
  }
  const int up = 4;
  ASSERT_TRUE(r.directions[up].isApprox(Vec3::UnitZ()));
  EXPECT_TRUE(r.blocking.Get(up, nut, cap));
  RemovabilityOptions options;
  options.contact_tolerance = outcome.validation.contact_tolerance;
  options.part_tolerances = outcome.validation.part_tolerances;
  const BlockingWitness w = ExplainBlocking(a, options, r, scenes, up, nut, cap);
  EXPECT_EQ(w.reason, BlockingWitness::Reason::kCollision);
  EXPECT_NEAR(w.point.z(), 3.0, 1e-6);  // the cap's underside
  EXPECT_NEAR(w.depth, 1.0, 1e-6);      // its height
}

// Exact answer for two boxes: P moving along d passes through Q's interior iff the ray t d,
// t > 0, meets the open box (Q.min - P.max, Q.max - P.min) (their Minkowski difference).
bool BoxSweepHits(const Bounds& p, const Bounds& q, const Vec3& d) {
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const double lo = q.min[k] - p.max[k], hi = q.max[k] - p.min[k];
    if (std::abs(d[k]) < 1e-12) {
      if (!(lo < 0 && 0 < hi)) return false;
      continue;
    }
    const double a = lo / d[k], b = hi / d[k];
    t0 = std::max(t0, std::min(a, b));
    t1 = std::min(t1, std::max(a, b));
  }
  return t0 < t1 - 1e-9;
}

// A collision 22 mm ahead whose projected overlap (1 mm across, 1.2 mm or 20 mm along z) is
// narrower than the raster pixel (3.6 mm): found at every deflection whose tolerance leaves
// the overlap wider than twice it (up to 0.2 mm deflection: tolerance 0.4 mm), and nothing
// else is blocked.
void ExpectSubPixelCollisionFound(double overlap_z_mm) {
  testing::ScratchDir dir;
  const auto generated = datasets::GenerateSubPixelCollision(dir.path(), overlap_z_mm);
  const double root2 = std::sqrt(2.0), u = 100.0 * root2 - 1.0;
  const double x0 = (u - 22.0) / root2, y0 = (u + 22.0) / root2, z0 = 100.0 - overlap_z_mm;
  Bounds mover, obstacle;
  mover.Extend(Vec3::Zero());
  mover.Extend(Vec3::Constant(100));
  obstacle.Extend(Vec3(x0, y0, z0));
  obstacle.Extend(Vec3(x0 + 100, y0 + 100, z0 + 100));
  const Vec3 ahead = Vec3(-1, 1, 0).normalized();
  bool checked_the_diagonal = false;
  ExpectExactRelation(generated, {0.0, 0.01, 0.05, 0.1, 0.2}, [&](const Vec3& d) {
    checked_the_diagonal |= d.dot(ahead) > 1 - 1e-9;
    return std::pair{BoxSweepHits(mover, obstacle, d), BoxSweepHits(obstacle, mover, d)};
  });
  EXPECT_TRUE(checked_the_diagonal);
  EXPECT_TRUE(BoxSweepHits(mover, obstacle, ahead));
}

TEST(RealCad, CollisionSmallerThanAPixelIsFound) { ExpectSubPixelCollisionFound(1.2); }

TEST(RealCad, CollisionNarrowerThanAPixelAlongAStripIsFound) { ExpectSubPixelCollisionFound(20.0); }

// Shared S1 model: the rear body sweeping diagonally meets the front feet. The exact solids
// (OpenCASCADE's Boolean common of the rear body moved along (0, -1, -1)/sqrt(2) with
// FOOT_FRONT_000_08) overlap by 0.04 mm^3 after 6.5 mm, 1.36 mm^3 after 7 mm and 6.1 mm^3
// after 8 mm; likewise for the other foot and the other diagonals. The raster leaves it to
// a handful of partly covered pixels; counted with the one-pixel ring a sweep grows around
// them they passed the split limit, and all four were missed.
TEST(RealCad, SharedS1DiagonalCollisionsWithTheFeetAreFound) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  testing::ScratchDir dir;
  const pipelines::PlanOutcome outcome = Plan(shared / "step" / "trj3_s1-ct-214.stp", 0.0, dir / "plan");
  const RemovabilityResult& r = outcome.removability;
  const auto part = [&](const std::string& name) {
    for (std::size_t i = 0; i < outcome.assembly.parts.size(); ++i) {
      if (outcome.assembly.parts[i].name == name) return static_cast<int>(i);
    }
    ADD_FAILURE() << "no part " << name;
    return 0;
  };
  const auto direction = [&](const Vec3& d) {
    for (int i = 0; i < static_cast<int>(r.directions.size()); ++i) {
      if (r.directions[i].dot(d.normalized()) > 1 - 1e-9) return i;
    }
    ADD_FAILURE() << "no direction " << d.transpose();
    return 0;
  };
  const int body = part("MAINBODY_BACK_07"), foot_a = part("FOOT_FRONT_000_08"),
            foot_b = part("FOOT_FRONT_000_10");
  EXPECT_TRUE(r.blocking.Get(direction({0, -1, -1}), body, foot_a));
  EXPECT_TRUE(r.blocking.Get(direction({0, 1, -1}), body, foot_b));
  EXPECT_TRUE(r.blocking.Get(direction({0, 1, 1}), foot_a, body));
  EXPECT_TRUE(r.blocking.Get(direction({0, -1, 1}), foot_b, body));
}

// The generated bearing's 18 balls (3 mm radius, 0.27 mm apart) against each other, in every
// direction: exactly, ball a moving along d meets ball b when b's centre is ahead and the
// line of a's centre passes within 6 mm of it (neighbours overlap 0.126 mm deep along the
// axes, 0.133 mm along body diagonals). At a fine tessellation (0.01 mm) the clear cases
// must agree: deeper than the sweeps' inset plus both balls' deflection, or no overlap.
TEST(RealCad, BearingBallsBlockEachOtherExactlyAsSpheres) {
  testing::ScratchDir dir;
  const auto generated = datasets::GenerateBearingPump(dir.path());
  const pipelines::PlanOutcome outcome = Plan(generated.entry, 0.01, dir / "plan");
  const RemovabilityResult& r = outcome.removability;
  const double tol = outcome.validation.contact_tolerance;
  std::vector<int> balls;
  for (std::size_t i = 0; i < outcome.assembly.parts.size(); ++i) {
    if (outcome.assembly.parts[i].name.starts_with("ball")) balls.push_back(static_cast<int>(i));
  }
  ASSERT_EQ(balls.size(), 18u);
  constexpr double kRadius = 3.0;
  int clear_blocks = 0, checked = 0;
  for (int d = 0; d < static_cast<int>(r.directions.size()); ++d) {
    const Vec3& dir_d = r.directions[d];
    for (int a : balls) {
      for (int b : balls) {
        if (a == b) continue;
        const Bounds& ba = outcome.assembly.parts[a].bounds;
        const Bounds& bb = outcome.assembly.parts[b].bounds;
        const Vec3 between = 0.5 * (bb.min + bb.max) - 0.5 * (ba.min + ba.max);
        const double along = between.dot(dir_d);
        const double apart = (between - along * dir_d).norm();
        const double overlap = along > 0 ? 2 * kRadius - apart : -1.0;
        if (overlap > 1.75 * tol) {  // inset 0.75 tolerances, deflection at most half of one
          ++clear_blocks;
          ++checked;
          EXPECT_TRUE(r.blocking.Get(d, a, b)) << outcome.assembly.parts[a].name << " by "
                                                << outcome.assembly.parts[b].name << " along "
                                                << dir_d.transpose() << ": overlap " << overlap;
        } else if (overlap < 0) {
          ++checked;
          EXPECT_FALSE(r.blocking.Get(d, a, b)) << outcome.assembly.parts[a].name << " by "
                                                 << outcome.assembly.parts[b].name << " along "
                                                 << dir_d.transpose();
        }
      }
    }
  }
  EXPECT_GE(clear_blocks, 6);
  EXPECT_GT(checked, 7000);
}

// The mixed-scale motor: 1.2 mm pins and 4 mm screws beside a 520 mm housing, each pair
// seen at its finer part's pixel. Exactly: each pin leaves the box's floor only along +x, the
// lid stops it there; each screw leaves its hole only outwards along its axis; and the pins,
// parallel cylinders 8 mm apart along y, meet a neighbour moving along d when some offset
// t d overlaps both their lengths (15 mm along x) and their discs (1.2 mm across). Only clear
// cases are compared (overlaps deeper than 0.3 mm, or apart by as much).
TEST(RealCad, MixedScaleMotorSeesItsSmallPartsAtTheirOwnScale) {
  testing::ScratchDir dir;
  const auto generated = datasets::GenerateMixedScaleMotor(dir.path());
  const pipelines::PlanOutcome outcome = Plan(generated.entry, 0.0, dir / "plan");
  const Assembly& a = outcome.assembly;
  const RemovabilityResult& r = outcome.removability;
  ASSERT_EQ(a.parts.size(), 34u);
  EXPECT_TRUE(outcome.sequences.feasible);
  EXPECT_LT(r.raster.FinestPixel(), 0.05 * r.raster.CoarsestPixel());
  std::vector<int> pins, front_screws, back_screws, lid_screws;
  for (int i = 0; i < static_cast<int>(a.parts.size()); ++i) {
    const Part& p = a.parts[i];
    if (p.name.starts_with("terminal pin")) pins.push_back(i);
    if (p.name.starts_with("cap screw"))
      (p.bounds.min.z() < 0 ? front_screws : back_screws).push_back(i);
    if (p.name.starts_with("lid screw")) lid_screws.push_back(i);
  }
  ASSERT_EQ(pins.size(), 6u);
  ASSERT_EQ(front_screws.size(), 8u);
  ASSERT_EQ(back_screws.size(), 8u);
  ASSERT_EQ(lid_screws.size(), 4u);
  const int housing = a.FindPart("motor housing_01"), box = a.FindPart("terminal box_07"),
            lid = a.FindPart("box lid_08");
  ASSERT_GE(housing, 0);
  ASSERT_GE(box, 0);
  ASSERT_GE(lid, 0);
  const auto centre = [&](int p) { return 0.5 * (a.parts[p].bounds.min + a.parts[p].bounds.max); };
  int clear_pin_pairs = 0, pin_blocks = 0;
  for (int d = 0; d < static_cast<int>(r.directions.size()); ++d) {
    const Vec3& dir_d = r.directions[d];
    const auto only_along = [&](const Vec3& axis) { return dir_d.dot(axis) > 1 - 1e-9; };
    const auto say = [&](int mover, int obstacle) {
      return fmt::format("{} along ({:.3f}, {:.3f}, {:.3f}) against {}", a.parts[mover].name,
                         dir_d.x(), dir_d.y(), dir_d.z(), a.parts[obstacle].name);
    };
    for (int pin : pins) {
      EXPECT_EQ(r.blocking.Get(d, pin, box), !only_along(Vec3::UnitX())) << say(pin, box);
      if (only_along(Vec3::UnitX())) {
        EXPECT_TRUE(r.blocking.Get(d, pin, lid)) << say(pin, lid);
      }
      if (dir_d.x() < 1e-9) {
        EXPECT_FALSE(r.blocking.Get(d, pin, lid)) << say(pin, lid);
      }
      for (int other : pins) {
        if (other == pin) continue;
        const Vec3 between = centre(other) - centre(pin);  // along y only
        double deepest = -std::numeric_limits<double>::infinity();
        for (double t = 0; t < 200; t += 0.002) {
          const double along_x = 15.0 - std::abs(t * dir_d.x());
          const double across = 1.2 - std::hypot(t * dir_d.y() - between.y(), t * dir_d.z());
          deepest = std::max(deepest, std::min(along_x, across));
        }
        if (std::abs(deepest) < 0.3) continue;
        ++clear_pin_pairs;
        pin_blocks += deepest > 0;
        EXPECT_EQ(r.blocking.Get(d, pin, other), deepest > 0)
            << say(pin, other) << ": overlap " << deepest;
      }
    }
    for (int screw : front_screws) {
      EXPECT_EQ(r.blocking.Get(d, screw, housing), !only_along(-Vec3::UnitZ()))
          << say(screw, housing);
    }
    for (int screw : back_screws) {
      EXPECT_EQ(r.blocking.Get(d, screw, housing), !only_along(Vec3::UnitZ()))
          << say(screw, housing);
    }
    for (int screw : lid_screws) {
      EXPECT_EQ(r.blocking.Get(d, screw, box), !only_along(Vec3::UnitX())) << say(screw, box);
    }
  }
  EXPECT_GT(clear_pin_pairs, 600);
  EXPECT_GE(pin_blocks, 24);  // +-y and the xy diagonals, neighbours only
}

// The proof names the pair and why: an interference with no fit declared.
TEST(RealCad, UndeclaredPressFitProofSaysWhy) {
  testing::ScratchDir dir;
  const auto generated = datasets::GeneratePressFit(dir.path());
  const pipelines::PlanOutcome outcome = Plan(generated.entry, 0.0, dir / "plan", {}, false);
  ASSERT_FALSE(outcome.sequences.feasible);
  const std::string text = testing::ReadFile(outcome.plan_path);
  EXPECT_NE(text.find("# no assembly plan exists: the subassembly {pin_01 block_02}"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("# pin_01 and block_02: they interpenetrate by up to 0.5"), std::string::npos)
      << text;
  EXPECT_NE(text.find("and no fit is declared, so each blocks the other in every direction"),
            std::string::npos)
      << text;
}

// Without inference, the run suggests the fit, with its direction, as a line the .anf reader takes; accepted
// into the STEP file's sibling .anf, the next run plans (pin down its axis into the block)
// and the stale suggestion goes.
TEST(RealCad, UndeclaredPressFitSuggestionIsAcceptedAsWritten) {
  testing::ScratchDir dir;
  const auto generated = datasets::GeneratePressFit(dir.path());
  pipelines::PlanOutcome outcome = Plan(generated.entry, 0.0, dir / "plan", {}, false);
  ASSERT_FALSE(outcome.sequences.feasible);
  ASSERT_EQ(outcome.suggestions, 1);
  const std::string suggested = testing::ReadFile(outcome.suggested_path);
  EXPECT_NE(suggested.find("\npressfit pin_01 block_02 0 0 -1  # interference 0.5"), std::string::npos)
      << suggested;
  const std::vector<Warning>& warnings = outcome.diagnostics.warnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].message.find("declare it in the .anf: 'pressfit pin_01 block_02 0 0 -1'"),
            std::string::npos)
      << warnings[0].message;
  testing::WriteFile(generated.entry.parent_path() / "press_fit.anf", suggested);
  outcome = Plan(generated.entry, 0.0, dir / "plan", {}, false);
  EXPECT_TRUE(outcome.sequences.feasible);
  EXPECT_EQ(outcome.suggestions, 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "plan" / "suggested.anf"));
  ASSERT_EQ(outcome.assembly.declarations.fits.size(), 1u);
  EXPECT_TRUE(outcome.assembly.declarations.fits[0].direction.isApprox(-Vec3::UnitZ()));
}

// --- inferred declarations ---------------------------------------------------------------

struct InferredLine {
  std::string kind, part, onto;
  Vec3 direction;
};

// The run's inferred fits are exactly these (any order; directions within 1e-6).
void ExpectInferred(const pipelines::PlanOutcome& outcome, const std::vector<InferredLine>& expected) {
  const Assembly& a = outcome.assembly;
  std::vector<std::string> found;
  for (const InferredFit& f : outcome.inferred) {
    found.push_back(fmt::format("{} {} {}", FitKindName(f.kind), a.parts[f.part].name, a.parts[f.onto].name));
    const auto it = std::find_if(expected.begin(), expected.end(), [&](const InferredLine& e) {
      return e.kind == FitKindName(f.kind) && e.part == a.parts[f.part].name && e.onto == a.parts[f.onto].name;
    });
    if (it != expected.end()) {
      EXPECT_GT(f.direction.dot(it->direction), 1 - 1e-6) << found.back() << ": " << f.direction.transpose();
    }
  }
  std::vector<std::string> wanted;
  for (const InferredLine& e : expected) wanted.push_back(fmt::format("{} {} {}", e.kind, e.part, e.onto));
  std::sort(found.begin(), found.end());
  std::sort(wanted.begin(), wanted.end());
  EXPECT_EQ(found, wanted);
}

// In the best plan every inferred thread's nut (or screw) goes in after its bolt (or block).
void ExpectThreadsAfterTheirBolts(const pipelines::PlanOutcome& outcome) {
  ASSERT_FALSE(outcome.sequences.ranked.empty());
  const std::vector<int> order = planning::AssemblyOrder(outcome.sequences.ranked.front());
  const auto position = [&](int p) { return std::find(order.begin(), order.end(), p) - order.begin(); };
  for (const InferredFit& f : outcome.inferred) {
    if (f.kind != FitKind::kThreaded) continue;
    EXPECT_GT(position(f.part), position(f.onto))
        << outcome.assembly.parts[f.part].name << " before " << outcome.assembly.parts[f.onto].name;
  }
}

// Plates held by a hex bolt and nut (a round washer under the nut), a threaded rod with a nut
// at each end, and a cap screw in a tapped blind hole, with no .anf: the four threads a
// designer declares and nothing else (not the washer, nor the shanks in the plates' holes),
// from the STEP at two tessellations and from its meshes (fitted cylinders).
TEST(RealCad, BoltsNutsAndATappedHoleInferTheirThreads) {
  testing::ScratchDir dir;
  const auto generated = datasets::GenerateBoltedPlates(dir / "in");
  const std::vector<InferredLine> expected = {
      {"threaded", "hex nut_05", "hex bolt_03", Vec3(0, 0, 1)},
      {"threaded", "rod nut top_07", "threaded rod_06", Vec3(0, 0, -1)},
      {"threaded", "rod nut bottom_08", "threaded rod_06", Vec3(0, 0, 1)},
      {"threaded", "cap screw_10", "tapped block_09", Vec3(0, 0, -1)}};
  for (const double deflection : {0.0, 0.5}) {
    SCOPED_TRACE(fmt::format("deflection {}", deflection));
    const pipelines::PlanOutcome step = Plan(generated.entry, deflection, dir / "plan");
    ASSERT_EQ(step.assembly.parts.size(), 10u);
    ExpectInferred(step, expected);
    EXPECT_TRUE(step.sequences.feasible);
    ExpectThreadsAfterTheirBolts(step);
    const std::string text = testing::ReadFile(dir / "plan" / "inferred.anf");
    EXPECT_NE(text.find("\nthreaded \"hex nut_05\" \"hex bolt_03\" 0 0 1  # nut: a 6-sided prism 16 mm across flats"),
              std::string::npos)
        << text;
    const std::filesystem::path meshes = dir / fmt::format("meshes-{}", deflection);
    for (const Part& part : step.assembly.parts) {
      datasets::WriteMesh(part.mesh, meshes / (part.name + ".obj"), datasets::MeshFormat::kObj);
    }
    const pipelines::PlanOutcome mesh = Plan(meshes, 0.0, dir / "mesh-plan");
    ExpectInferred(mesh, expected);
    ExpectThreadsAfterTheirBolts(mesh);
  }
  // Off, the nuts slide on and off as if unthreaded, and no file is left.
  const pipelines::PlanOutcome off = Plan(generated.entry, 0.0, dir / "plan", {}, false);
  EXPECT_TRUE(off.inferred.empty());
  EXPECT_FALSE(std::filesystem::exists(dir / "plan" / "inferred.anf"));
}

// A pin 0.1 mm over its hub's bore is pressed in (from the side it stands out of); one 0.2 mm
// under its hub's bore slides: no fit is taken for a clearance.
TEST(RealCad, APressedPinIsInferredAndASlidingOneIsNot) {
  testing::ScratchDir dir;
  const auto generated = datasets::GeneratePinsInHubs(dir / "in");
  const pipelines::PlanOutcome outcome = Plan(generated.entry, 0.0, dir / "plan");
  ExpectInferred(outcome, {{"pressfit", "press pin_03", "press hub_02", Vec3(0, 0, -1)}});
  EXPECT_NEAR(outcome.inferred.at(0).interference, 0.1, 0.02);
  EXPECT_NEAR(outcome.inferred.at(0).radius, 6.0, 0.1);
  EXPECT_TRUE(outcome.diagnostics.warnings().empty());
  EXPECT_TRUE(outcome.sequences.feasible);
}

// A pump-like rotor: its shaft pressed into a flange, a gland pressed into a cover, and a ball
// bearing (18 balls in grooves of the shaft and an outer ring, 0.1 mm clearance) that no
// translation splits. The run infers the two press fits and suggests the bearing as a unit;
// accepted as written (the file becomes the STEP's sibling .anf), the next run plans.
TEST(RealCad, BearingPumpPlansAfterItsSuggestionIsAccepted) {
  testing::ScratchDir dir;
  const auto generated = datasets::GenerateBearingPump(dir / "in");
  pipelines::PlanOutcome outcome = Plan(generated.entry, 0.0, dir / "plan");
  ASSERT_EQ(outcome.assembly.parts.size(), 24u);
  ExpectInferred(outcome, {{"pressfit", "Rotor.Assembly 1.2.2_02", "Product 1.1.3.1_01", Vec3(0, 0, -1)},
                           {"pressfit", "gland_06", "cover_05", Vec3(0, 0, -1)}});
  ASSERT_FALSE(outcome.sequences.feasible);
  ASSERT_EQ(outcome.suggestions, 1);
  const std::string suggested = testing::ReadFile(outcome.suggested_path);
  std::string bearing = "unit \"stuck group 1\" \"Rotor.Assembly 1.2.2_02\" \"outer ring_03\"";
  for (int ball = 7; ball <= 24; ++ball) bearing += fmt::format(" \"ball 1.1_{:02d}\"", ball);
  EXPECT_NE(suggested.find("\n" + bearing + "  # no translation"), std::string::npos) << suggested;
  testing::WriteFile(generated.entry.parent_path() / "bearing pump.anf", suggested);
  outcome = Plan(generated.entry, 0.0, dir / "plan");
  EXPECT_TRUE(outcome.sequences.feasible);
  EXPECT_EQ(outcome.assembly.parts.size(), 5u);  // flange, bearing, housing, cover, gland
  EXPECT_FALSE(std::filesystem::exists(dir / "plan" / "suggested.anf"));
  // The bearing, one part now, is pressed into the flange from its ring's side.
  ExpectInferred(outcome, {{"pressfit", "stuck group 1", "Product 1.1.3.1_01", Vec3(0, 0, -1)},
                           {"pressfit", "gland_06", "cover_05", Vec3(0, 0, -1)}});
}

}  // namespace
}  // namespace archimedes

namespace archimedes {
namespace {

// The seed's pattern wheel without figure 2's fits (wheels.anf removed): the run infers them
// exactly, each pin pressed into a3 along +z and into a2 along -z (the pins are modelled
// 0.002 in over their holes), with no warning, and the relation is the declared run's.
TEST(RealCad, PatternWheelInfersFigureTwosFits) {
  testing::ScratchDir dir;
  const auto declared_input = datasets::GeneratePatternWheel(dir / "declared");
  const pipelines::PlanOutcome declared = Plan(declared_input.entry, 0.0, dir / "declared-plan");
  EXPECT_TRUE(declared.inferred.empty());  // every interfering pair is declared
  const auto input = datasets::GeneratePatternWheel(dir / "undeclared");
  std::filesystem::remove(input.entry.parent_path() / "wheels.anf");
  const pipelines::PlanOutcome inferred = Plan(input.entry, 0.0, dir / "inferred-plan");
  std::vector<InferredLine> figure_two;
  for (const std::string pin : {"alpin_02", "alpin_03", "alpin_04", "unpin_05", "hipin_06"}) {
    figure_two.push_back({"pressfit", pin, "a3_07", Vec3(0, 0, 1)});
    figure_two.push_back({"pressfit", pin, "a2_01", Vec3(0, 0, -1)});
  }
  ExpectInferred(inferred, figure_two);
  EXPECT_TRUE(inferred.diagnostics.warnings().empty());
  const RemovabilityResult &a = declared.removability, &b = inferred.removability;
  ASSERT_EQ(a.directions.size(), b.directions.size());
  int differing = 0;
  for (int d = 0; d < a.blocking.directions(); ++d) {
    EXPECT_TRUE(a.directions[d].isApprox(b.directions[d], 1e-12));
    for (int p = 0; p < a.blocking.parts(); ++p) {
      for (int q = 0; q < a.blocking.parts(); ++q) differing += a.blocking.Get(d, p, q) != b.blocking.Get(d, p, q);
    }
  }
  EXPECT_EQ(differing, 0);
  EXPECT_EQ(inferred.sequences.counts.linear.decimal, declared.sequences.counts.linear.decimal);
}

}  // namespace
}  // namespace archimedes

namespace archimedes {
namespace {

// Square pins pressed into a plate with no .anf (the overlap is no cylinder, so nothing is
// inferred): every warning names a complete line, the pin going down its axis into the plate,
// and accepting suggested.anf as written makes the plan; a mesh through another with no axis
// gets a unit line instead.
TEST(RealCad, EveryInterferenceWarningNamesALineTheReaderTakes) {
  testing::ScratchDir dir;
  const auto generated = datasets::GeneratePinsInPlate(dir / "in", 3, false);
  pipelines::PlanOutcome outcome = Plan(generated.entry, 0.0, dir / "plan");
  EXPECT_TRUE(outcome.inferred.empty());
  ASSERT_FALSE(outcome.sequences.feasible);
  ASSERT_EQ(outcome.diagnostics.CountOf("interpenetration"), 3);
  for (const Warning& w : outcome.diagnostics.warnings()) {
    EXPECT_NE(w.message.find("declare it in the .anf: 'pressfit pin_0"), std::string::npos) << w.message;
    EXPECT_NE(w.message.find(" plate_01 0 0 -1'"), std::string::npos) << w.message;
  }
  testing::WriteFile(generated.entry.parent_path() / (generated.entry.stem().string() + ".anf"),
                     testing::ReadFile(outcome.suggested_path));
  outcome = Plan(generated.entry, 0.0, dir / "plan");
  EXPECT_TRUE(outcome.sequences.feasible);
  EXPECT_EQ(outcome.assembly.declarations.fits.size(), 3u);
  EXPECT_EQ(outcome.diagnostics.CountOf("interpenetration"), 0);

  // A sphere through a cube: no axis, so the warning's line is a unit of the two.
  datasets::WriteMesh(datasets::BoxMesh(Vec3::Zero(), Vec3::Ones()), dir / "blob" / "cube one.obj",
                      datasets::MeshFormat::kObj);
  TriangleMesh ball;
  const int rings = 12, segments = 24;
  for (int i = 0; i <= rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      const double t = std::numbers::pi * i / rings, p = 2 * std::numbers::pi * j / segments;
      ball.vertices.push_back(Vec3(1, 1, 1) + 0.4 * Vec3(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)));
    }
  }
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      const auto v = [&](int a, int b) { return static_cast<std::uint32_t>(a * segments + (b % segments)); };
      ball.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      ball.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  }
  datasets::WriteMesh(ball, dir / "blob" / "ball.obj", datasets::MeshFormat::kObj);
  outcome = Plan(dir / "blob", 0.0, dir / "blob-plan");
  ASSERT_EQ(outcome.diagnostics.CountOf("interpenetration"), 1);
  const std::string message = outcome.diagnostics.warnings().back().message;
  EXPECT_NE(message.find("declare them a unit in the .anf: 'unit \"ball+cube one\" ball \"cube one\"'"),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace archimedes
