// From plan to robot program: the seed's cell state machine, reading plans back, the
// pattern wheel's V+ program against a reviewed golden file, and the errors a user meets.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "archimedes/core/names.h"
#include "archimedes/datasets/generators.h"
#include "archimedes/planning/orientation.h"
#include "archimedes/robot/grasp_finder.h"
#include "archimedes/robot/program.h"
#include "archimedes/robot/task_library.h"
#include "test_support.h"

namespace archimedes::robot {
namespace {

namespace fs = std::filesystem;

TEST(CellStateMachine, EveryTransition) {
  // Figure 4 of the seed: the verb decides the next state, from any state.
  for (CellState from : {CellState::kPlace, CellState::kWeld, CellState::kFlip}) {
    EXPECT_EQ(NextState(from, PlanVerb::kMate), CellState::kPlace) << CellStateName(from);
    EXPECT_EQ(NextState(from, PlanVerb::kWeld), CellState::kWeld) << CellStateName(from);
    EXPECT_EQ(NextState(from, PlanVerb::kInvert), CellState::kFlip) << CellStateName(from);
  }
  EXPECT_STREQ(CellStateName(CellState::kFlip), "flip");
}

TEST(PlanText, ReadsTheSeedsFormatBack) {
  const std::vector<PlanOperation> plan = ParsePlanText(
      "(mate alpin_02 with fixture by (0, 0, -1) using parallel_jaw)\n"
      "(mate a2_01 with hipin_06 alpin_02 by (0, 0, -1) using vacuum)\n"
      "(weld a2_01 to alpin_02 at 0.3365, -0, -0)\n"
      "(invert SubAssemblySet: a2_01 alpin_02)\n"
      "(mate SubAssemblySet: p0 p1 with p3 by (0, -1, 0))\n",
      "plan.txt");
  ASSERT_EQ(plan.size(), 5u);
  EXPECT_EQ(plan[0].verb, PlanVerb::kMate);
  EXPECT_EQ(plan[0].moving, std::vector<std::string>{"alpin_02"});
  EXPECT_EQ(plan[1].gripper, "vacuum");
  EXPECT_EQ(plan[2].verb, PlanVerb::kWeld);
  EXPECT_EQ(plan[2].weld_other, "alpin_02");
  EXPECT_DOUBLE_EQ(plan[2].point.x(), 0.3365);
  EXPECT_EQ(plan[3].verb, PlanVerb::kInvert);
  EXPECT_EQ(plan[3].moving, (std::vector<std::string>{"a2_01", "alpin_02"}));
  EXPECT_EQ(plan[4].moving, (std::vector<std::string>{"p0", "p1"}));
  EXPECT_EQ(plan[4].gripper, "");
  EXPECT_EQ(plan[4].direction, Vec3(0, -1, 0));
  EXPECT_NE(testing::InputErrorOf([] { ParsePlanText("(mate a with b by (0, 0, -1))\n(place x)\n", "p.txt"); })
                .find("p.txt:2: not a plan step"),
            std::string::npos);
}

// Names with spaces, quotes, parentheses, '#' or one of the steps' own words are quoted, and
// read back as themselves whatever they hold.
TEST(PlanText, QuotedNamesReadBack) {
  const std::vector<PlanOperation> plan = ParsePlanText(
      "(mate \"base plate_01\" with fixture by (0, 0, -1) using \"jaw #2\")\n"
      "(mate SubAssemblySet: \"cap \\\"A\\\" (2)_02\" \"with\" with \"base plate_01\" by (0, 0, -1))\n"
      "(weld \"cap \\\"A\\\" (2)_02\" to \"base plate_01\" at 1, 2, 3)\n"
      "(turn SubAssemblySet: \"base plate_01\" \"to\" from (0, 0, 1) up to (1, 0, 0) up)\n",
      "plan.txt");
  ASSERT_EQ(plan.size(), 4u);
  EXPECT_EQ(plan[0].moving, std::vector<std::string>{"base plate_01"});
  EXPECT_EQ(plan[0].gripper, "jaw #2");
  EXPECT_EQ(plan[1].moving, (std::vector<std::string>{"cap \"A\" (2)_02", "with"}));
  EXPECT_EQ(plan[2].weld_part, "cap \"A\" (2)_02");
  EXPECT_EQ(plan[2].weld_other, "base plate_01");
  EXPECT_EQ(plan[3].moving, (std::vector<std::string>{"base plate_01", "to"}));
  EXPECT_EQ(plan[3].turn_to, planning::OrientationWithUp(Vec3(1, 0, 0)));
  // A bare name with a parenthesis is not a name (the writer quotes it).
  EXPECT_EQ(testing::InputErrorOf([] { ParsePlanText("(mate cap(2) with fixture by (0, 0, -1))\n", "p.txt"); }),
            "p.txt:1: not a plan step ('(' where a name was expected (quote names holding it)): "
            "'(mate cap(2) with fixture by (0, 0, -1))'");
  EXPECT_EQ(testing::InputErrorOf([] { ParsePlanText("(mate \"a b with fixture by (0, 0, -1))\n", "p.txt"); }),
            "p.txt:1: not a plan step (column 7: a quoted name is not closed with '\"'): "
            "'(mate \"a b with fixture by (0, 0, -1))'");
}

TEST(PlanText, TurnsGiveTheOrientationOfEveryStep) {
  const std::string text =
      "(mate a with fixture by (0, 0, -1))\n"
      "(invert SubAssemblySet: a)\n"
      "(mate b with a by (0, 0, -1))\n"
      "(turn SubAssemblySet: a b from (0, 0, 1) up to (1, 0, 0) up)\n"
      "(mate c with a by (0, 0, -1))\n"
      "(turn SubAssemblySet: a b c from (1, 0, 0) up to (0, -1, 0) up)\n"
      "(turn SubAssemblySet: a b c from (0, -1, 0) up to (0, 0, 1) up)\n";
  const std::vector<PlanOperation> plan = ParsePlanText(text, "plan.txt");
  ASSERT_EQ(plan.size(), 7u);
  EXPECT_EQ(plan[3].verb, PlanVerb::kInvert);
  EXPECT_EQ(plan[3].turn_from, planning::kUpright);
  EXPECT_EQ(plan[3].turn_to, planning::OrientationWithUp(Vec3(1, 0, 0)));
  EXPECT_EQ(plan[3].moving, (std::vector<std::string>{"a", "b"}));
  // One inversion before the first turn, which starts upright: the plan starts inverted.
  EXPECT_EQ(PlanOrientations(plan, "plan.txt"),
            (std::vector<int>{planning::kInverted, planning::kUpright, planning::kUpright, 2, 2, 5, planning::kUpright}));
  // A turn from another pose than the product's, an inversion while turned, a turn to no axis.
  const auto error_of = [](const std::string& t) {
    return testing::InputErrorOf([&] { PlanOrientations(ParsePlanText(t, "p.txt"), "p.txt"); });
  };
  EXPECT_EQ(error_of("(turn SubAssemblySet: a from (0, 0, 1) up to (1, 0, 0) up)\n"
                     "(turn SubAssemblySet: a from (0, 0, 1) up to (0, 1, 0) up)\n"),
            "p.txt:2: this turn starts from (0, 0, 1) up, but the product has (1, 0, 0) up here: "
            "'(turn SubAssemblySet: a from (0, 0, 1) up to (0, 1, 0) up)'");
  EXPECT_EQ(error_of("(turn SubAssemblySet: a from (0, 0, 1) up to (1, 0, 0) up)\n(invert SubAssemblySet: a)\n"),
            "p.txt:2: an inversion needs the product upright or inverted, but it has (1, 0, 0) up here: "
            "'(invert SubAssemblySet: a)'");
  EXPECT_NE(error_of("(turn SubAssemblySet: a from (0, 0, 1) up to (1, 1, 0) up)\n").find("p.txt:1: the second axis up"),
            std::string::npos);
}

TEST(TaskLibrary, OneTableOfSignatures) {
  EXPECT_EQ(Routine("pj.pick.place").parameters,
            (std::vector<std::string>{"pick", "place", "approach", "depart", "width"}));
  EXPECT_EQ(Routine("vac.pick.place").parameters.back(), "offset.y");
  EXPECT_EQ(Routine("invert").parameters, (std::vector<std::string>{"x.off", "y.off", "theta.off"}));
  EXPECT_EQ(Routine("turn").parameters,
            (std::vector<std::string>{"x.off", "y.off", "theta.off", "about.x", "about.y"}));
  EXPECT_THROW(Routine("teleport"), std::out_of_range);
}

TEST(GraspFinder, BlocksPinsAndRings) {
  kernels::EmbreeDevice device;
  const TriangleMesh box = datasets::BoxMesh(Vec3(0, 0, 0), Vec3(1, 2, 3));
  GraspQuery q;
  q.part = &box;
  q.min_width = 0.5;
  q.max_width = 1.5;
  q.clearance = 0.05;
  // Across x (1 wide); across y (2) is beyond the range.
  std::optional<FoundGrasp> g = FindParallelJawGrasp(q);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->width, 1.0, 1e-9);
  EXPECT_NEAR(std::abs(g->normal.x()), 1.0, 1e-9);
  EXPECT_NEAR(g->point.z(), 1.5, 1e-9);
  q.max_width = 2.5;
  g = FindParallelJawGrasp(q);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->width, 1.0, 1e-9);  // the larger faces (2 x 3 against 1 x 3) win
  // A wall just beside the +x face: the jaw cannot come down there; across y it can.
  const TriangleMesh wall = datasets::BoxMesh(Vec3(1.01, -1, 0), Vec3(1.3, 3, 4));
  const kernels::TriangleScene wall_scene(device, wall.vertices, wall.triangles);
  q.obstacles = {&wall_scene};
  g = FindParallelJawGrasp(q);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->width, 2.0, 1e-9);
  EXPECT_NEAR(std::abs(g->normal.y()), 1.0, 1e-9);
  // Too narrow a gripper for either pair.
  q.obstacles.clear();
  q.min_width = 0.1;
  q.max_width = 0.5;
  EXPECT_FALSE(FindParallelJawGrasp(q));

  // A pin (32-sided cylinder of radius 0.5): opposite facets are parallel, 2 r cos(pi / 32) apart.
  const TriangleMesh pin = datasets::CylinderMesh(Vec3::Zero(), 0.5, 2.0, 32);
  GraspQuery p;
  p.part = &pin;
  p.min_width = 0.5;
  p.max_width = 1.5;
  g = FindParallelJawGrasp(p);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->width, std::cos(M_PI / 32), 1e-9);
  EXPECT_NEAR(std::abs(g->normal.z()), 0.0, 1e-9);

  // A rod standing in a sleeve that hides all but its top 1.5: held by the top of its faces.
  const TriangleMesh rod = datasets::CylinderMesh(Vec3::Zero(), 0.5, 10.0, 32);
  const TriangleMesh sleeve = datasets::BoxMesh(Vec3(-2, -2, 0), Vec3(2, 2, 8.5));
  const kernels::TriangleScene sleeve_scene(device, sleeve.vertices, sleeve.triangles);
  const std::vector<const kernels::TriangleScene*> sleeve_only = {&sleeve_scene};
  const std::vector<GraspCandidate> rod_grasps = GraspCandidates(rod, -1, sleeve_only, "parallel_jaw", 0.5, 1.5);
  ASSERT_FALSE(rod_grasps.empty());
  EXPECT_FALSE(rod_grasps.front().grasp.near_top);
  EXPECT_EQ(rod_grasps.front().blockers, std::vector<int>{0});  // at mid-height the sleeve is in the way
  const auto top = std::find_if(rod_grasps.begin(), rod_grasps.end(),
                                [](const GraspCandidate& c) { return c.grasp.near_top && c.blockers.empty(); });
  ASSERT_NE(top, rod_grasps.end());
  EXPECT_NEAR(top->grasp.point.z(), 10.0 - std::cos(M_PI / 32), 1e-9);  // one width into the top
  EXPECT_NE(GraspLabel(top->grasp).find(" near the top"), std::string::npos);

  // Vacuum: the box's top face; a ring's cup lands on the ring, not in its hole.
  GraspQuery v;
  v.part = &box;
  v.min_face_area = 1.0;
  g = FindVacuumGrasp(v);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->point.z(), 3.0, 1e-9);
  EXPECT_NEAR(g->area, 2.0, 1e-9);
  v.min_face_area = 2.5;
  EXPECT_FALSE(FindVacuumGrasp(v));
  const TriangleMesh ring = datasets::VoxelSurfaceMesh({3, 3, 1}, 1.0, Vec3::Zero(), [](int i, int j, int) { return !(i == 1 && j == 1); });
  GraspQuery r;
  r.part = &ring;
  g = FindVacuumGrasp(r);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->point.z(), 1.0, 1e-9);
  EXPECT_FALSE(g->point.x() > 1 && g->point.x() < 2 && g->point.y() > 1 && g->point.y() < 2) << g->point.transpose();
  // Something above the face: no vacuum grasp.
  const TriangleMesh lid = datasets::BoxMesh(Vec3(-1, -1, 3.5), Vec3(3, 3, 3.6));
  const kernels::TriangleScene lid_scene(device, lid.vertices, lid.triangles);
  v.min_face_area = 1.0;
  v.obstacles = {&lid_scene};
  EXPECT_FALSE(FindVacuumGrasp(v));
}

class PatternWheelProgram : public ::testing::Test {
 protected:
  void SetUp() override {
    datasets::GeneratePatternWheel(dir_ / "in");
    const auto r = testing::RunCli({"plan", (dir_ / "in" / "pattern_wheel.asm").string(), "--out", (dir_ / "plan").string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  testing::CommandResult Program(const fs::path& grasps, const fs::path& locations, const std::string& target = "vplus") {
    return testing::RunCli({"program", (dir_ / "plan").string(), "--workcell", (dir_ / "in" / "pattern_wheel.workcell").string(),
                            "--locations", locations.string(), "--grasps", grasps.string(), "--target", target});
  }
  fs::path In(const std::string& name) const { return dir_ / "in" / name; }
  testing::ScratchDir dir_;
};

// A robot releases each part where the plan places it: a plan not checked to stand under
// gravity is refused, and nothing is written.
TEST_F(PatternWheelProgram, APlanNotCheckedToStandIsRefused) {
  auto r = testing::RunCli({"plan", In("pattern_wheel.asm").string(), "--no-stability", "--out",
                            (dir_ / "unchecked").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = testing::RunCli({"program", (dir_ / "unchecked").string(), "--workcell",
                       In("pattern_wheel.workcell").string(), "--locations",
                       In("pattern_wheel.locations").string(), "--grasps",
                       In("pattern_wheel.grasps").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(
      r.output.find(
          "unchecked/result.h5: the plan was not checked to stand under gravity (planned with "
          "--no-stability"),
      std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "unchecked" / "program.v2"));
}

TEST_F(PatternWheelProgram, VPlusEqualsTheReviewedGoldenFile) {
  const auto r = Program(In("pattern_wheel.grasps"), In("pattern_wheel.locations"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("30 plan steps -> 34 calls: invert x1 pj.pick.place x9 tool.change x4 vac.pick.place x4 weld x16"),
            std::string::npos)
      << r.output;
  const std::string golden = testing::ReadFile(fs::path(ARCHIMEDES_SOURCE_DIR) / "tests" / "golden" / "pattern_wheel.v2");
  EXPECT_EQ(testing::ReadFile(dir_ / "plan" / "program.v2"), golden);
  const auto json = Program(In("pattern_wheel.grasps"), In("pattern_wheel.locations"), "json");
  ASSERT_EQ(json.exit_code, 0) << json.output;
  const std::string tasks = testing::ReadFile(dir_ / "plan" / "program.json");
  EXPECT_NE(tasks.find("\"routine\": \"invert\""), std::string::npos);
  EXPECT_NE(tasks.find("\"state\": \"flip\""), std::string::npos);
}

TEST_F(PatternWheelProgram, ErrorsNameTheFileAndLine) {
  // A part with no grasp.
  std::string grasps = testing::ReadFile(In("pattern_wheel.grasps"));
  testing::WriteFile(dir_ / "no_shaft.grasps", grasps.substr(0, grasps.find("shaft")) + grasps.substr(grasps.find("a2 ")));
  auto r = Program(dir_ / "no_shaft.grasps", In("pattern_wheel.locations"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no_shaft.grasps: no grasp for part 'shaft_13'"), std::string::npos) << r.output;
  // A grasp wider than the gripper opens (7.1 cm = 2.795 in).
  testing::WriteFile(dir_ / "wide.grasps", grasps + "shaft_13 parallel_jaw 3.0\n");
  r = Program(dir_ / "wide.grasps", In("pattern_wheel.locations"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("wide.grasps:11: part 'shaft_13' needs a grasp 3.0000 inch wide, outside parallel_jaw's range 0.0591 to 2.7953 inch"),
            std::string::npos)
      << r.output;
  // A location that is missing.
  testing::WriteFile(dir_ / "no_inverter.locations", "fixture 12 0 1\ntray 0 8 0.5\n");
  r = Program(In("pattern_wheel.grasps"), dir_ / "no_inverter.locations");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no_inverter.locations: no location 'inverter' (needed by"), std::string::npos) << r.output;
  testing::WriteFile(dir_ / "bad.locations", "fixture 12 0\n");
  r = Program(In("pattern_wheel.grasps"), dir_ / "bad.locations");
  EXPECT_NE(r.output.find("bad.locations:1: a location is NAME x y z [theta]"), std::string::npos) << r.output;
  // A weld between parts that no 2-part-tool joins (the tools come from result.h5).
  std::string plan = testing::ReadFile(dir_ / "plan" / "plan.txt");
  const std::size_t weld = plan.find("(weld a2_01 to alpin_02");
  ASSERT_NE(weld, std::string::npos);
  const int line = 1 + static_cast<int>(std::count(plan.begin(), plan.begin() + static_cast<long>(weld), '\n'));
  plan.replace(weld, 23, "(weld a2_01 to spacer_08");
  testing::WriteFile(dir_ / "plan" / "plan.txt", plan);
  r = Program(In("pattern_wheel.grasps"), In("pattern_wheel.locations"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(fmt::format("plan.txt:{}: no 2-part-tool operation is declared between 'a2_01' and 'spacer_08'", line)),
            std::string::npos)
      << r.output;
}

TEST_F(PatternWheelProgram, GraspsFoundFromTheGeometry) {
  auto r = testing::RunCli({"program", (dir_ / "plan").string(), "--workcell", In("pattern_wheel.workcell").string(),
                            "--locations", In("pattern_wheel.locations").string(), "--grasps", "auto"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string found = testing::ReadFile(dir_ / "plan" / "grasps.auto");
  // The pins across their 0.063 in diameter; the wheels by vacuum off their centre hole.
  EXPECT_NE(found.find("alpin_02 parallel_jaw 0.0630\n"), std::string::npos) << found;
  EXPECT_NE(found.find("shaft_13 parallel_jaw 0.1250\n"), std::string::npos) << found;
  EXPECT_NE(found.find("a2_01 vacuum "), std::string::npos) << found;
  EXPECT_NE(testing::ReadFile(dir_ / "plan" / "program.v2").find(", 0.0630)"), std::string::npos);  // the jaw width used
  // A parallel jaw that cannot close below 0.1 in cannot hold a pin.
  std::string cell = testing::ReadFile(In("pattern_wheel.workcell"));
  cell.replace(cell.find("grip_minimum = .15 cm"), 21, "grip_minimum = .1 inch");
  testing::WriteFile(dir_ / "wide_jaws.workcell", cell);
  r = testing::RunCli({"program", (dir_ / "plan").string(), "--workcell", (dir_ / "wide_jaws.workcell").string(),
                       "--locations", In("pattern_wheel.locations").string(), "--grasps", "auto"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("plan.txt:1: no feasible parallel_jaw grasp for 'alpin_02'"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace archimedes::robot

namespace archimedes::robot {
namespace {

// A block with four walls around it on a base: once the walls stand, the jaws cannot reach the
// block's sides, so a plan that checks grasps puts the block in before them.
fs::path WriteWalledBlock(const fs::path& dir) {
  fs::create_directories(dir);
  struct Box {
    const char* name;
    Vec3 min, max;
  };
  const Box boxes[] = {{"base", {0, 0, 0}, {10, 10, 1}}, {"wall", {3, 4, 1}, {4, 6, 3}}, {"wall", {6, 4, 1}, {7, 6, 3}},
                       {"wall", {4, 3, 1}, {6, 4, 3}},  {"wall", {4, 6, 1}, {6, 7, 3}}, {"block", {4, 4, 1}, {6, 6, 3}}};
  std::string asm_text;
  int n = 0;
  for (const Box& b : boxes) {
    const std::string file = fmt::format("{}{}.obj", b.name, ++n);
    datasets::WriteMesh(datasets::BoxMesh(b.min, b.max), dir / file, datasets::MeshFormat::kObj);
    asm_text += file + " 1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1\n";
  }
  testing::WriteFile(dir / "walled.asm", asm_text);
  testing::WriteFile(dir / "walled.anf", "gripper vacuum base1\ngripper parallel_jaw wall2 wall3 wall4 wall5 block6\n");
  testing::WriteFile(dir / "walled.workcell",
                     "parallel_jaw grip_minimum = 0.5 mm\nparallel_jaw grip_maximum = 5 mm\n"
                     "vacuum grip_minimum = 0 mm\nvacuum grip_maximum = 100 mm\n");
  testing::WriteFile(dir / "walled.locations", "fixture 100 0 0\ntray 0 50 0\n");
  return dir / "walled.asm";
}

TEST(GraspChecks, ThePlannerPutsTheBlockInBeforeItsWalls) {
  testing::ScratchDir dir;
  const fs::path input = WriteWalledBlock(dir / "in");
  auto order = [&](const fs::path& out) {
    std::vector<std::string> names;
    std::istringstream plan(testing::ReadFile(out / "plan.txt"));
    for (std::string line; std::getline(plan, line);) names.push_back(line.substr(6, line.find(' ', 6) - 6));
    return names;
  };
  auto r = testing::RunCli({"plan", input.string(), "--out", (dir / "free").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<std::string> free = order(dir / "free");
  ASSERT_EQ(free.size(), 6u);
  EXPECT_EQ(free.back(), "block6_06");  // equal costs keep the input order
  r = testing::RunCli({"plan", input.string(), "--out", (dir / "checked").string(), "--grasps", "auto"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<std::string> checked = order(dir / "checked");
  ASSERT_EQ(checked.size(), 6u);
  const auto block = std::find(checked.begin(), checked.end(), "block6_06") - checked.begin();
  EXPECT_LE(block, 3) << "the block must go in before a pair of facing walls closes around it";
  // The plan records the grasp it chose for each part.
  const std::string chosen = testing::ReadStrings(dir / "checked" / "result.h5", "/sequences/ranked/grasps")[0];
  EXPECT_NE(chosen.find("block6_06: parallel_jaw 2.0000 across ("), std::string::npos) << chosen;
  EXPECT_NE(chosen.find("base1_01: vacuum at ("), std::string::npos) << chosen;
  EXPECT_EQ(testing::ReadStrings(dir / "free" / "result.h5", "/sequences/ranked/grasps")[0], "");
  // The robot program agrees: grasps exist at every step of the checked plan, not of the other.
  auto program = [&](const fs::path& plan_dir) {
    return testing::RunCli({"program", plan_dir.string(), "--workcell", (dir / "in" / "walled.workcell").string(),
                            "--locations", (dir / "in" / "walled.locations").string(), "--grasps", "auto"});
  };
  r = program(dir / "checked");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = program(dir / "free");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("plan.txt:6: no feasible parallel_jaw grasp for 'block6_06'"), std::string::npos) << r.output;
}

// program --grasps auto finds its grasps on the geometry as planned: a coarser tessellation
// than the default (fewer facets on the pins) gives narrower pins, in the plan and in the
// program alike.
TEST(GraspChecks, ProgramTessellatesAsThePlanDid) {
  testing::ScratchDir dir;
  datasets::GeneratePatternWheel(dir / "in");
  auto r = testing::RunCli({"plan", (dir / "in" / "pattern_wheel.asm").string(), "--out", (dir / "plan").string(),
                            "--tessellation-tolerance", "0.5", "--grasps", "auto"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string chosen = testing::ReadStrings(dir / "plan" / "result.h5", "/sequences/ranked/grasps")[0];
  const std::size_t at = chosen.find("alpin_02: parallel_jaw ");
  ASSERT_NE(at, std::string::npos) << chosen;
  const std::string width = chosen.substr(at + 23, 6);
  EXPECT_NE(width, "0.0630");  // the default tessellation's width: this plan's pins are coarser
  r = testing::RunCli({"program", (dir / "plan").string(), "--workcell", (dir / "in" / "pattern_wheel.workcell").string(),
                       "--locations", (dir / "in" / "pattern_wheel.locations").string(), "--grasps", "auto"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(testing::ReadFile(dir / "plan" / "grasps.auto").find("alpin_02 parallel_jaw " + width + "\n"), std::string::npos)
      << width;
}

// AS1 (CAx-IF): its rod and the nuts on it go in along x. The seed's inverter (upright or
// inverted) cannot present that; a positioner that can put any product axis up can. On a flat
// fixture no plan stands (a bolt reaches below the plate, and the plate tips on it); with a
// fixture that holds the plate, the plan, its grasps and its robot program go through end to
// end, every state standing.
TEST(As1Cell, APositionerTurnsTheProductForTheRodAndEveryStepHasAGrasp) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  testing::ScratchDir dir;
  const fs::path input = shared / "step" / "as1-oc-214.stp";
  testing::WriteFile(dir / "as1.anf", "gripper parallel_jaw nut bolt rod l-bracket\ngripper vacuum plate\n");
  const std::string cell = "parallel_jaw grip_minimum = 2 mm\nparallel_jaw grip_maximum = 71 mm\n";
  testing::WriteFile(dir / "inverter.workcell", cell);
  testing::WriteFile(dir / "flat.workcell", cell + "inverter orientations = 6\n");
  testing::WriteFile(dir / "positioner.workcell",
                     cell + "inverter orientations = 6\nfixture holds plate\n");
  testing::WriteFile(dir / "as1.locations", "fixture 600 0 100\ntray 0 400 20\ninverter 900 300 150 90\n");
  auto plan = [&](const std::string& workcell, const fs::path& out) {
    return testing::RunCli({"plan", input.string(), "--anf", (dir / "as1.anf").string(), "--workcell",
                            (dir / workcell).string(), "--grasps", "auto", "--out", out.string()});
  };
  auto r = plan("inverter.workcell", dir / "inverter");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no sequence meets the workcell's rules"), std::string::npos) << r.output;
  r = plan("flat.workcell", dir / "flat");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sequences  NOT feasible"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no plan stands in every state under gravity (friction 0.5)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(
      r.output.find(
          "(mate bolt_04 with plate_11 l-bracket_10 by (0, 0, -1) using parallel_jaw), bolt_04 "
          "would reach below the fixture with the product's (0, 0, 1) up"),
      std::string::npos)
      << r.output;
  // Not only the cheapest: no sequence stands, counted exactly.
  EXPECT_NE(r.output.find(", linear standing 0, trees standing"), std::string::npos) << r.output;
  r = plan("positioner.workcell", dir / "positioner");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("  stability  every state stands under gravity (friction 0.5)"),
            std::string::npos)
      << r.output;
  // Cheapest, with the eight inferred threads (each nut after its bolt or rod): plate by
  // vacuum, then one tool change for the rest; the bolts go down, the six nuts on them up (the
  // product inverted), the rod along x and its two nuts from opposite ends (x up, then x
  // down), and the product upright again: 1 tool change and 4 turns.
  EXPECT_NE(r.output.find("best plan  cost 5 (tool_changes 1, inversions 4,"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(", optimizer, optimal"), std::string::npos) << r.output;
  const std::vector<PlanOperation> ops = ParsePlanText(testing::ReadFile(dir / "positioner" / "plan.txt"), "plan.txt");
  const std::vector<int> orientations = PlanOrientations(ops, "plan.txt");
  ASSERT_EQ(orientations.back(), planning::kUpright);
  int mates = 0;
  for (std::size_t i = 0; i < ops.size(); ++i) {
    if (ops[i].verb != PlanVerb::kMate) continue;
    ++mates;
    EXPECT_EQ(ops[i].direction, Vec3(0, 0, -1)) << ops[i].text;  // always straight down in the cell
    // The rod goes in with its axis (x) up.
    if (ops[i].moving.front() == "rod_03") {
      EXPECT_EQ(std::abs(planning::UpAxis(orientations[i]).x()), 1.0) << ops[i].text;
    }
  }
  EXPECT_EQ(mates, 18);
  r = testing::RunCli({"program", (dir / "positioner").string(), "--workcell", (dir / "positioner.workcell").string(),
                       "--locations", (dir / "as1.locations").string(), "--grasps", "auto"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string program = testing::ReadFile(dir / "positioner" / "program.v2");
  std::size_t picks = 0;
  for (std::size_t at = program.find(".pick.place("); at != std::string::npos; at = program.find(".pick.place(", at + 1)) ++picks;
  EXPECT_EQ(picks, 18u);
  EXPECT_NE(program.find("CALL turn("), std::string::npos);
  EXPECT_NE(testing::ReadFile(dir / "positioner" / "grasps.auto").find("rod_03 parallel_jaw 10.0000\n"), std::string::npos);
}

// Parts whose file names hold spaces, quotes, parentheses, '#' and non-ASCII letters, named so
// in the .asm and the .anf (quoted), plan and program as any other: plan.txt quotes them, the
// program reads it back and finds their grasps.
TEST(QuotedNames, PlanAndProgramTakeAnyName) {
  testing::ScratchDir dir;
  const fs::path in = dir / "in";
  fs::create_directories(in);
  struct Box {
    std::string file;
    Vec3 min, max;
  };
  const std::vector<Box> boxes = {{"base plate.obj", {0, 0, 0}, {10, 10, 1}},
                                  {"cap \"A\" (2).obj", {4, 4, 1}, {6, 6, 3}},
                                  {"Gr\xc3\xb6\xc3\x9f" "e#7.obj", {1, 1, 1}, {3, 3, 2}}};
  std::string asm_text;
  for (const Box& b : boxes) {
    datasets::WriteMesh(datasets::BoxMesh(b.min, b.max), in / b.file, datasets::MeshFormat::kObj);
    asm_text += QuoteName(b.file) + " 1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1\n";
  }
  testing::WriteFile(in / "named.asm", asm_text);
  testing::WriteFile(in / "named.anf",
                     "gripper vacuum \"base plate\"\n"
                     "gripper parallel_jaw \"cap \\\"A\\\" (2)\" \"Gr\xc3\xb6\xc3\x9f" "e#7\"\n");
  testing::WriteFile(in / "named.workcell",
                     "parallel_jaw grip_minimum = 0.5 mm\nparallel_jaw grip_maximum = 5 mm\n"
                     "vacuum grip_minimum = 0 mm\nvacuum grip_maximum = 100 mm\n");
  testing::WriteFile(in / "named.locations", "fixture 100 0 0\ntray 0 50 0\n");
  auto r = testing::RunCli({"plan", (in / "named.asm").string(), "--out", (dir / "plan").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = testing::ReadFile(dir / "plan" / "plan.txt");
  EXPECT_NE(text.find("(mate \"base plate_01\" with fixture by (0, 0, -1) using vacuum)"), std::string::npos) << text;
  EXPECT_NE(text.find("(mate \"cap \\\"A\\\" (2)_02\" with \"base plate_01\" by (0, 0, -1) using parallel_jaw)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("(mate \"Gr\xc3\xb6\xc3\x9f" "e#7_03\" with \"base plate_01\""), std::string::npos) << text;
  std::vector<std::string> placed;
  for (const PlanOperation& op : ParsePlanText(text, "plan.txt")) placed.insert(placed.end(), op.moving.begin(), op.moving.end());
  std::sort(placed.begin(), placed.end());
  EXPECT_EQ(placed, (std::vector<std::string>{"Gr\xc3\xb6\xc3\x9f" "e#7_03", "base plate_01", "cap \"A\" (2)_02"}));
  r = testing::RunCli({"program", (dir / "plan").string(), "--workcell", (in / "named.workcell").string(),
                       "--locations", (in / "named.locations").string(), "--grasps", "auto"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // The grasps it found are written with the names quoted, and read back.
  const GraspTable grasps = ReadGrasps(dir / "plan" / "grasps.auto");
  ASSERT_EQ(grasps.entries.size(), 3u);
  EXPECT_NE(grasps.Find("cap \"A\" (2)_02"), nullptr);
  // A batch over the same input plans it alike.
  r = testing::RunCli({"batch", (in / "named.asm").string(), "--out", (dir / "batch").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 planned, 0 failed, 1 feasible"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace archimedes::robot
