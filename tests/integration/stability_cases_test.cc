// Stability under gravity (DESIGN.md section 12) on generated cases whose answers are worked
// out by hand (datasets/stability_cases.cc), through the pipeline and the CLI as a user runs it.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

#include "archimedes/datasets/generators.h"
#include "archimedes/pipelines/plan.h"
#include "archimedes/planning/separation.h"
#include "test_support.h"

namespace archimedes {
namespace {

namespace fs = std::filesystem;

pipelines::PlanOutcome Plan(const fs::path& input, const fs::path& out, bool stability = true,
                            std::optional<Vec3> gravity = std::nullopt, double friction = 0.5) {
  pipelines::PlanRequest request;
  request.load.input = input;
  request.out_dir = out;
  request.write_report = false;
  request.stability = stability;
  request.stability_options.gravity = gravity;
  request.stability_options.friction = friction;
  return pipelines::RunPlan(request);
}

planning::PartSet Parts(const planning::SequenceProblem& p,
                        std::initializer_list<const char*> names) {
  planning::PartSet set(p.words());
  for (const char* name : names) {
    for (int i = 0; i < p.parts; ++i) {
      if (p.names[i] == name) set.Set(i);
    }
  }
  return set;
}

std::vector<std::string> MatedParts(const planning::SequenceProblem& p,
                                    const planning::Plan& plan) {
  std::vector<std::string> out;
  for (const planning::PlanStep& step : plan.steps) {
    if (step.kind == planning::StepKind::kMate) out.push_back(p.names[step.moving.First()]);
  }
  return out;
}

// An independent necessary condition, sharing nothing with the stability model: after each
// step each part present is held by the fixture, held by the cell (after its mate, when the
// plan's next line is its `hold`, and through the hold), joined by a fit or tool operation to a
// present part, has its lowest vertex at the parts' lowest level, or touches a present part
// through a contact normal that can push it up within the friction cone. And on a flat fixture
// no part goes in below the lowest level of the parts present before it (through the fixture).
// The unsupported (step, part) pairs.
std::vector<std::string> UnsupportedParts(const pipelines::PlanOutcome& outcome,
                                          const planning::Plan& plan, double friction = 0.5) {
  const Assembly& a = outcome.assembly;
  const double tol = outcome.validation.contact_tolerance;
  const double lowest_cos = -std::sin(std::atan(friction));
  std::vector<std::string> out;
  planning::PartSet present(planning::WordsFor(static_cast<int>(a.parts.size())));
  for (std::size_t s = 0; s < plan.steps.size(); ++s) {
    const planning::PlanStep& step = plan.steps[s];
    if (step.kind == planning::StepKind::kMate) present |= step.moving;
    const bool held_next = s + 1 < plan.steps.size() &&
                           plan.steps[s + 1].kind == planning::StepKind::kHold &&
                           plan.steps[s + 1].moving == step.moving;
    const planning::PartSet held = held_next || step.kind == planning::StepKind::kHold
                                       ? step.moving
                                       : planning::PartSet(present.words());
    const Vec3 up = planning::UpAxis(step.orientation);
    const auto low = [&](int p) {
      double least = 1e300;
      for (const Vec3& v : a.parts[p].mesh.vertices) least = std::min(least, up.dot(v));
      return least;
    };
    double level = 1e300;
    present.ForEach([&](int p) { level = std::min(level, low(p)); });
    if (step.kind == planning::StepKind::kMate && a.workcell.fixture_parts.empty() &&
        present != step.moving) {
      double before = 1e300;
      present.Minus(step.moving).ForEach([&](int p) { before = std::min(before, low(p)); });
      step.moving.ForEach([&](int p) {
        if (low(p) < before - tol)
          out.push_back(fmt::format("step {} {} below the fixture", s + 1, a.parts[p].name));
      });
    }
    present.ForEach([&](int p) {
      if (std::find(a.workcell.fixture_parts.begin(), a.workcell.fixture_parts.end(), p) !=
          a.workcell.fixture_parts.end()) {
        return;
      }
      if (held.Test(p)) return;
      for (const ResolvedFit& f : a.declarations.fits) {
        if ((f.part_a == p && present.Test(f.part_b)) || (f.part_b == p && present.Test(f.part_a)))
          return;
      }
      for (const ResolvedTool& t : a.declarations.tools) {
        if ((t.part_a == p && present.Test(t.part_b)) || (t.part_b == p && present.Test(t.part_a)))
          return;
      }
      if (low(p) <= level + tol) return;
      for (const Contact& c : outcome.removability.contacts) {
        const int other = c.part_a == p ? c.part_b : c.part_b == p ? c.part_a : -1;
        if (other < 0 || !present.Test(other)) continue;
        for (const kernels::NormalCluster& n : c.patch.normals) {
          const Vec3 on_p =
              c.part_a == p ? Vec3(-n.normal) : n.normal;  // normals point from a into b
          if (on_p.dot(up) > lowest_cos + 1e-9) return;
        }
      }
      out.push_back(fmt::format("step {} {}", s + 1, a.parts[p].name));
    });
  }
  return out;
}

TEST(Stability, EveryPlanWrittenPassesAnIndependentSupportCheck) {
  testing::ScratchDir dir;
  std::vector<std::pair<std::string, pipelines::PlanOutcome>> runs;
  runs.emplace_back("pattern wheel",
                    Plan(datasets::GeneratePatternWheel(dir / "pw").entry, dir / "pw-out"));
  runs.emplace_back("block on plate",
                    Plan(datasets::GenerateBlockOnPlate(dir / "bp").entry, dir / "bp-out"));
  runs.emplace_back("bar on supports", Plan(datasets::GenerateBarOnSupports(dir / "bs").entry,
                                            dir / "bs-out", true, Vec3(0, 0, -1)));
  runs.emplace_back("nut under bridge",
                    Plan(datasets::GenerateNutUnderBridge(dir / "nb").entry, dir / "nb-out"));
  runs.emplace_back("leaning arch",
                    Plan(datasets::GenerateLeaningArch(dir / "la").entry, dir / "la-out"));
  if (const fs::path shared = testing::SharedDatasets(); !shared.empty()) {
    testing::WriteFile(dir / "as1.anf",
                       "gripper parallel_jaw nut bolt rod l-bracket\ngripper vacuum plate\n");
    testing::WriteFile(dir / "as1.workcell",
                       "parallel_jaw grip_minimum = 2 mm\nparallel_jaw grip_maximum = 71 mm\n"
                       "inverter orientations = 6\nfixture holds plate\n");
    pipelines::PlanRequest request;
    request.load.input = shared / "step" / "as1-oc-214.stp";
    request.load.anf = dir / "as1.anf";
    request.load.workcell = dir / "as1.workcell";
    request.check_grasps = true;
    request.out_dir = dir / "as1-out";
    request.write_report = false;
    runs.emplace_back("AS1", pipelines::RunPlan(request));
  }
  for (const auto& [name, outcome] : runs) {
    ASSERT_FALSE(outcome.sequences.ranked.empty()) << name;
    for (const planning::Plan& plan : outcome.sequences.ranked) {
      EXPECT_EQ(UnsupportedParts(outcome, plan), std::vector<std::string>{}) << name;
    }
  }
  // The check is not empty: the plan without the rule puts the bridge's legs through the flat
  // fixture under the nut, and leaves the nut hanging under the bridge.
  const auto free =
      Plan(datasets::GenerateNutUnderBridge(dir / "nb2").entry, dir / "nb2-out", false);
  EXPECT_EQ(UnsupportedParts(free, free.sequences.ranked.front()),
            (std::vector<std::string>{"step 2 bridge_01 below the fixture", "step 2 nut_03"}));
}

TEST(Stability, ABlockOnAPlateStandsWithTheFrictionAsItsMargin) {
  testing::ScratchDir dir;
  const auto g = datasets::GenerateBlockOnPlate(dir / "in");
  auto r = testing::RunCli({"plan", g.entry.string(), "--out", (dir / "on").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Each part slides at mu g sideways before it tips (its half-width over its height is 1 or
  // more), so every state's margin is the friction coefficient.
  EXPECT_NE(r.output.find("  stability  every state stands under gravity (friction 0.5); least "
                          "sideways margin 0.5 g, after step 1"),
            std::string::npos)
      << r.output;
  const fs::path h5 = dir / "on" / "result.h5";
  EXPECT_EQ(testing::ReadDoubles(h5, "/sequences/ranked/stable"), std::vector<double>{1});
  std::vector<unsigned long long> shape;
  const std::vector<double> margins = testing::ReadDoubles(h5, "/sequences/ranked/margins", &shape);
  ASSERT_EQ(shape, (std::vector<unsigned long long>{1, 2}));
  for (double m : margins) EXPECT_NEAR(m, 0.5, 1e-6);
  EXPECT_EQ(testing::ReadNumberAttribute(h5, "/sequences/stability"), 1);
  EXPECT_EQ(testing::ReadNumberAttribute(h5, "/sequences/friction"), 0.5);

  r = testing::RunCli(
      {"plan", g.entry.string(), "--no-stability", "--out", (dir / "off").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("  stability "), std::string::npos) << r.output;
  const fs::path off = dir / "off" / "result.h5";
  EXPECT_EQ(testing::ReadDoubles(off, "/sequences/ranked/stable"), std::vector<double>{0});
  for (double m : testing::ReadDoubles(off, "/sequences/ranked/margins"))
    EXPECT_TRUE(std::isnan(m));
  EXPECT_EQ(testing::ReadNumberAttribute(off, "/sequences/stability"), 0);
}

TEST(Stability, ABarOnOneSupportTipsAndOnBothStandsSoItGoesInLast) {
  testing::ScratchDir dir;
  const auto g = datasets::GenerateBarOnSupports(dir / "in");
  const auto outcome = Plan(g.entry, dir / "out", true, Vec3(0, 0, -1));
  const planning::SequenceResult& s = outcome.sequences;
  const planning::SequenceProblem& p = s.problem;
  ASSERT_TRUE(p.stability);
  for (const char* support : {"support_a_01", "support_b_02"}) {
    const planning::StateStability one =
        p.stability->Check(Parts(p, {support, "bar_03"}), 0, false);
    EXPECT_FALSE(one.stands) << support;
    EXPECT_EQ(p.names[one.part], "bar_03") << support;
    EXPECT_EQ(one.supports, (std::vector<int>{Parts(p, {support}).First()}));
    EXPECT_FALSE(one.on_fixture);
    EXPECT_GT(one.net_moment.norm(), 0.1) << "it tips about the support's edge";
    // Its centre (x = 25) lies 15 mm beyond the support's top (x 0 to 10, or 40 to 50); the
    // polygon is of the contact's sample points, up to a sample spacing inside it.
    EXPECT_GT(one.support_points, 0) << support;
    EXPECT_GE(one.outside_support, 15.0 - 1e-9) << support;
    EXPECT_LT(one.outside_support, 15.5) << support;
  }
  EXPECT_TRUE(p.stability->Stands(Parts(p, {"support_a_01", "support_b_02", "bar_03"}), 0));
  ASSERT_TRUE(s.feasible);
  ASSERT_FALSE(s.ranked.empty());
  EXPECT_EQ(MatedParts(p, s.ranked.front()).back(), "bar_03");
  // The geometry alone lets the bar go on after one support (the other slides in under it):
  // the rule, not the blocking, puts the bar last.
  const planning::SeparationOracle oracle(p);
  EXPECT_TRUE(
      oracle.Removable(Parts(p, {"support_b_02"}).First(), Parts(p, {"support_a_01", "bar_03"})));
}

TEST(Stability, ABlockOnAnInclineSteeperThanTheFrictionAngleSlides) {
  testing::ScratchDir dir;
  const auto steep = datasets::GenerateBlockOnIncline(dir / "steep", 0.7);
  auto r = testing::RunCli(
      {"plan", steep.entry.string(), "--gravity", "0", "0", "-1", "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sequences  NOT feasible"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no plan stands in every state under gravity (friction 0.5)"),
            std::string::npos)
      << r.output;
  // How many corners its support polygon has depends on the tessellation's triangles.
  EXPECT_NE(r.output.find(
                "block_02 cannot stand with the product's (0, 0, 1) up: it rests on wedge_01, its "
                "centre of mass over its support polygon ("),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(" points); a net force of 0.148 of its weight along (1, 0, 0)"),
            std::string::npos)
      << r.output;
  // A friction coefficient past the slope holds it.
  r = testing::RunCli({"plan", steep.entry.string(), "--gravity", "0", "0", "-1", "--friction", "1",
                       "--out", (dir / "grippy").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("  stability  every state stands under gravity (friction 1)"),
            std::string::npos)
      << r.output;
  // The friction cone is an inscribed pyramid of 8 edges: it holds up to a slope between
  // mu cos(22.5 degrees) and mu, as the slope meets its edges; below and above that band the
  // answer does not depend on how it is turned.
  for (const double slope : {0.3, 0.45, 0.55, 0.7}) {
    const auto g = datasets::GenerateBlockOnIncline(dir / ("slope" + std::to_string(slope)), slope);
    const auto outcome = Plan(g.entry, dir / ("o" + std::to_string(slope)), true, Vec3(0, 0, -1));
    const planning::SequenceProblem& p = outcome.sequences.problem;
    EXPECT_EQ(p.stability->Stands(p.AllParts(), 0), slope < 0.5 * std::cos(3.14159265358979 / 8))
        << "slope " << slope;
  }
}

TEST(Stability, ANutUnderABridgeStandsInvertedAndFallsUpright) {
  testing::ScratchDir dir;
  const auto g = datasets::GenerateNutUnderBridge(dir / "in");
  const auto outcome = Plan(g.entry, dir / "out");
  const planning::SequenceResult& s = outcome.sequences;
  const planning::SequenceProblem& p = s.problem;
  ASSERT_TRUE(p.stability);
  const planning::PartSet bridge_and_nut = Parts(p, {"bridge_01", "nut_03"});
  EXPECT_TRUE(p.stability->Stands(bridge_and_nut, planning::kInverted));
  const planning::StateStability upright =
      p.stability->Check(bridge_and_nut, planning::kUpright, false);
  EXPECT_FALSE(upright.stands);
  EXPECT_EQ(p.names[upright.part], "nut_03");
  EXPECT_NEAR(upright.net_force.z(), -1.0, 1e-6) << "its whole weight, down";
  // The plan that stands: inverted, the bolt on its head, the bridge over it, the nut; then
  // upright. One inversion, where the plan without the rule has none.
  ASSERT_TRUE(s.feasible);
  ASSERT_FALSE(s.ranked.empty());
  const planning::Plan& plan = s.ranked.front();
  EXPECT_EQ(MatedParts(p, plan), (std::vector<std::string>{"bolt_02", "bridge_01", "nut_03"}));
  EXPECT_EQ(plan.terms.inversions, 1);
  ASSERT_EQ(s.stability.size(), s.ranked.size());
  for (const planning::StateStability& state : s.stability.front()) EXPECT_TRUE(state.stands);
  const auto free = Plan(g.entry, dir / "free", false);
  const planning::Plan& cheapest = free.sequences.ranked.front();
  EXPECT_EQ(cheapest.terms.inversions, 0);
  EXPECT_EQ(MatedParts(p, cheapest), (std::vector<std::string>{"nut_03", "bridge_01", "bolt_02"}));
  const std::vector<planning::StateStability> states =
      planning::CheckPlanStability(*p.stability, cheapest.steps, false);
  ASSERT_EQ(states.size(), 3u);
  EXPECT_TRUE(states[0].stands);
  EXPECT_FALSE(states[1].stands) << "the bridge's legs reach below the nut on the fixture";
  EXPECT_TRUE(states[1].below_fixture);
  EXPECT_EQ(p.names[states[1].part], "bridge_01");
  EXPECT_TRUE(states[2].stands) << "the bolt in it";
}

TEST(Stability, ALeaningArchIsBuiltWithOneHalfHeldWhileTheOtherGoesIn) {
  testing::ScratchDir dir;
  const auto g = datasets::GenerateLeaningArch(dir / "in");
  auto r = testing::RunCli({"plan", g.entry.string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("  best plan  cost 1 (tool_changes 0, inversions 0, direction_changes 0, "
                          "subassembly_operations 0, distinct_directions 1, tree_depth 1, holds "
                          "1); 3 steps, optimizer, optimal"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(testing::ReadFile(dir / "out" / "plan.txt"),
            "(mate half_a_01 with fixture by (0, 0, -1) using parallel_jaw)\n"
            "(hold half_a_01 through the next step)\n"
            "(mate half_b_02 with half_a_01 by (0, 0, -1) using parallel_jaw)\n");
  const fs::path h5 = dir / "out" / "result.h5";
  EXPECT_EQ(testing::ReadDoubles(h5, "/sequences/ranked/stable"), std::vector<double>{1});
  EXPECT_EQ(testing::ReadDoubles(h5, "/sequences/ranked/terms"),
            (std::vector<double>{0, 0, 0, 0, 1, 1, 1}));

  // Each half alone tips inwards upright, and outwards inverted (on its knob); held, it
  // stands; the two together lean on each other and stand upright, not inverted.
  const auto outcome = Plan(g.entry, dir / "again");
  const planning::SequenceProblem& p = outcome.sequences.problem;
  ASSERT_TRUE(p.stability);
  for (const char* half : {"half_a_01", "half_b_02"}) {
    for (const int o : {planning::kUpright, planning::kInverted}) {
      const planning::StateStability alone = p.stability->Check(Parts(p, {half}), o, false);
      EXPECT_FALSE(alone.stands) << half << " " << o;
      EXPECT_TRUE(alone.on_fixture) << half;
      EXPECT_GT(alone.net_moment.norm(), 0.01) << half << ": it tips";
      // Upright its centre of mass (7.43 mm from the outer face) lies 1.43 mm beyond the foot.
      if (o == planning::kUpright) {
        EXPECT_GE(alone.outside_support, 30450.0 / 4100 - 6 - 1e-9) << half;
        EXPECT_LT(alone.outside_support, 30450.0 / 4100 - 6 + 0.5) << half;
      }
      EXPECT_TRUE(p.stability->Stands(Parts(p, {half}), o, Parts(p, {half}))) << half;
    }
  }
  EXPECT_TRUE(p.stability->Stands(p.AllParts(), planning::kUpright));
  EXPECT_FALSE(p.stability->Stands(p.AllParts(), planning::kInverted));
  // The states of the plan: the first half held (after its mate and through the hold), then
  // both standing on their own.
  const std::vector<planning::StateStability>& states = outcome.sequences.stability.front();
  ASSERT_EQ(states.size(), 3u);
  const std::vector<int> held_a{Parts(p, {"half_a_01"}).First()};
  EXPECT_EQ(states[0].held, held_a);
  EXPECT_EQ(states[1].held, held_a);
  EXPECT_EQ(states[2].held, std::vector<int>{});
  for (const planning::StateStability& state : states) EXPECT_TRUE(state.stands);

  // Without the rule nothing is held; with a hold dearer than an inversion, the plan still holds
  // (no state with one half stands in either orientation), at its weight.
  const auto free = Plan(g.entry, dir / "free", false);
  EXPECT_EQ(free.sequences.ranked.front().terms.holds, 0);
  EXPECT_EQ(free.sequences.ranked.front().steps.size(), 2u);
  testing::WriteFile(dir / "cost.toml", "hold = 3\n");
  r = testing::RunCli({"plan", g.entry.string(), "--cost", (dir / "cost.toml").string(), "--out",
                       (dir / "dear").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("  best plan  cost 3 ("), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("holds 1); 3 steps"), std::string::npos) << r.output;

  // The robot program arms the holder before the first half is placed and lets go once the
  // second is in.
  const auto run_program = [&] {
    return testing::RunCli({"program", (dir / "out").string(), "--workcell",
                            (dir / "in" / "leaning_arch.workcell").string(), "--locations",
                            (dir / "in" / "leaning_arch.locations").string(), "--grasps",
                            (dir / "in" / "leaning_arch.grasps").string(), "--target", "json"});
  };
  r = run_program();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string program = testing::ReadFile(dir / "out" / "program.json");
  std::vector<std::string> routines;
  for (std::size_t at = program.find("\"routine\": \""); at != std::string::npos;
       at = program.find("\"routine\": \"", at + 1)) {
    const std::size_t start = at + std::string("\"routine\": \"").size();
    routines.push_back(program.substr(start, program.find('"', start) - start));
  }
  EXPECT_EQ(routines, (std::vector<std::string>{"tool.change", "hold", "pj.pick.place",
                                                "pj.pick.place", "release"}));
  // A hold that does not follow its part's mate is refused, naming the line.
  testing::WriteFile(dir / "out" / "plan.txt",
                     "(hold half_a_01 through the next step)\n"
                     "(mate half_a_01 with fixture by (0, 0, -1) using parallel_jaw)\n"
                     "(mate half_b_02 with half_a_01 by (0, 0, -1) using parallel_jaw)\n");
  r = run_program();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("plan.txt:1: a hold follows the mate of the part it holds"),
            std::string::npos)
      << r.output;
}

// The standing sequences by brute force: every ordering of the parts, and for each a search
// over the orientation each part goes in in and whether it is held through the next step.
std::size_t StandingOrderingsByBruteForce(const pipelines::PlanOutcome& outcome) {
  const planning::SequenceProblem& p = outcome.sequences.problem;
  const planning::SeparationOracle oracle(p);
  // On a flat fixture no part goes in below the lowest vertex of the parts present.
  const Assembly& a = outcome.assembly;
  const auto low = [&](int part, int o) {
    double least = 1e300;
    const Vec3 up = p.stability->model().Up(o);
    for (const Vec3& v : a.parts[part].mesh.vertices) least = std::min(least, up.dot(v));
    return least;
  };
  const auto above_fixture = [&](int part, const planning::PartSet& before, int o) {
    if (!a.workcell.fixture_parts.empty() || before.Empty()) return true;
    double level = 1e300;
    before.ForEach([&](int q) { level = std::min(level, low(q, o)); });
    return low(part, o) >= level - outcome.validation.contact_tolerance;
  };
  const planning::StabilityChecker& checker = *p.stability;
  const int orientations = p.workcell ? p.orientations : 1;
  std::vector<int> order(p.parts);
  std::iota(order.begin(), order.end(), 0);
  std::size_t count = 0;
  do {
    // Can parts k.. go in, the state before part k as `previous_held` (-1: standing on its own,
    // else held in that orientation)?
    std::function<bool(int, const planning::PartSet&, int)> goes_on =
        [&](int k, const planning::PartSet& before, int previous_held) {
          if (k == p.parts) return checker.Stands(before, planning::kUpright);
          planning::PartSet after = before;
          after.Set(order[k]);
          planning::PartSet part(p.words());
          part.Set(order[k]);
          for (int o = 0; o < orientations; ++o) {
            if (previous_held >= 0 && o != previous_held) continue;
            if (previous_held < 0 && k > 0 && !checker.Stands(before, o)) continue;
            if (k > 0) {
              const bool enters = p.workcell ? oracle.CanLeave(order[k], before,
                                                               p.FindDirection(planning::UpAxis(o)))
                                             : oracle.Removable(order[k], before);
              if (!enters) continue;
            }
            if (!above_fixture(order[k], before, o)) continue;
            if (checker.Stands(after, o) && goes_on(k + 1, after, -1)) return true;
            if (previous_held < 0 && k + 1 < p.parts && checker.Stands(after, o, part) &&
                goes_on(k + 1, after, o))
              return true;
          }
          return false;
        };
    if (goes_on(0, planning::PartSet(p.words()), -1)) ++count;
  } while (std::next_permutation(order.begin(), order.end()));
  return count;
}

// The standing trees by brute force: every split of every subassembly, each side tried as the
// one that moves (carried as one, so connected through its contacts) into the other, which
// stands on the fixture, in every orientation and along every direction.
std::string StandingTreesByBruteForce(const pipelines::PlanOutcome& outcome) {
  const planning::SequenceProblem& p = outcome.sequences.problem;
  const planning::SeparationOracle oracle(p);
  const planning::StabilityChecker& checker = *p.stability;
  const int orientations = p.workcell ? p.orientations : 1;
  const auto joins = [&](const planning::PartSet& moving, const planning::PartSet& rest, int o) {
    if (!oracle.Connected(moving) || !checker.model().AboveFixture(moving, rest, o)) return false;
    bool enters = false;
    if (p.workcell) {
      enters = oracle.CanLeave(moving, rest, p.FindDirection(planning::UpAxis(o)));
    } else {
      for (int d = 0; d < static_cast<int>(p.directions.size()) && !enters; ++d) {
        enters = oracle.CanLeave(moving, rest, d);
      }
    }
    planning::PartSet both = moving;
    both |= rest;
    return enters && checker.Stands(rest, o) && checker.Stands(both, o);
  };
  std::function<unsigned long long(const planning::PartSet&)> trees =
      [&](const planning::PartSet& set) -> unsigned long long {
    if (set.Count() == 1) return 1;
    const std::vector<int> members = set.Members();
    unsigned long long total = 0;
    // Each split once: the side without the first part is `b`.
    for (unsigned mask = 1; mask < (1u << (members.size() - 1)); ++mask) {
      planning::PartSet b(p.words());
      for (std::size_t i = 1; i < members.size(); ++i) {
        if (mask & (1u << (i - 1))) b.Set(members[i]);
      }
      const planning::PartSet a = set.Minus(b);
      bool counts = false;
      for (int o = 0; o < orientations && !counts; ++o) counts = joins(a, b, o) || joins(b, a, o);
      if (counts) total += trees(a) * trees(b);
    }
    return total;
  };
  const planning::PartSet all = p.AllParts();
  return std::to_string(checker.Stands(all, planning::kUpright) ? trees(all) : 0);
}

TEST(Stability, TheStandingSequencesAndTreesAreCountedExactly) {
  testing::ScratchDir dir;
  struct Case {
    std::string name;
    pipelines::PlanOutcome outcome;
    std::string linear, trees;
  };
  std::vector<Case> cases;
  // Either half first, held while the other goes in; trees have no holds, and neither half
  // stands alone.
  cases.push_back({"leaning arch",
                   Plan(datasets::GenerateLeaningArch(dir / "la").entry, dir / "la-out"), "2",
                   "0"});
  // The bar goes in last, after either support; or second, held while the other support
  // slides in under it: 4 of the 6. One tree: both supports, then the bar (the bar on one
  // support tips).
  cases.push_back({"bar on supports",
                   Plan(datasets::GenerateBarOnSupports(dir / "bs").entry, dir / "bs-out", true,
                        Vec3(0, 0, -1)),
                   "4", "1"});
  // The nut hangs under the bridge upright and the bolt cannot go in from below inverted.
  cases.push_back({"nut under bridge",
                   Plan(datasets::GenerateNutUnderBridge(dir / "nb").entry, dir / "nb-out"), "2",
                   "2"});
  // The plate first (on a flat fixture nothing goes in under the parts present), then the pins
  // in any order: 3! of the 4!. The trees are those chains: pins that do not touch cannot be
  // carried as one, and the plate cannot go in under a pin.
  cases.push_back({"pins on plate",
                   Plan(datasets::GeneratePinsOnPlate(dir / "pp", 3).entry, dir / "pp-out", true,
                        Vec3(0, 0, -1)),
                   "6", "6"});
  cases.push_back({"block on incline",
                   Plan(datasets::GenerateBlockOnIncline(dir / "bi").entry, dir / "bi-out", true,
                        Vec3(0, 0, -1)),
                   "0", "0"});
  for (const Case& c : cases) {
    const planning::SequenceResult& s = c.outcome.sequences;
    ASSERT_TRUE(s.counts.standing) << c.name;
    EXPECT_TRUE(s.counts.standing->exact) << c.name;
    EXPECT_EQ(s.counts.standing->decimal, c.linear) << c.name;
    EXPECT_EQ(s.counts.standing->decimal, std::to_string(StandingOrderingsByBruteForce(c.outcome)))
        << c.name;
    ASSERT_TRUE(s.counts.standing_trees) << c.name;
    EXPECT_TRUE(s.counts.standing_trees->exact) << c.name;
    EXPECT_EQ(s.counts.standing_trees->decimal, c.trees) << c.name;
    EXPECT_EQ(s.counts.standing_trees->decimal, StandingTreesByBruteForce(c.outcome)) << c.name;
  }
  // Not counted without the rule; written beside the other counts with it.
  const auto free = Plan(datasets::GenerateLeaningArch(dir / "la2").entry, dir / "la2-out", false);
  EXPECT_FALSE(free.sequences.counts.standing);
  EXPECT_FALSE(free.sequences.counts.standing_trees);
  const fs::path h5 = dir / "la-out" / "result.h5";
  EXPECT_EQ(testing::ReadStringAttribute(h5, "/sequences/count_linear_standing"), "2");
  EXPECT_EQ(testing::ReadNumberAttribute(h5, "/sequences/count_linear_standing_exact"), 1);
  EXPECT_EQ(testing::ReadStringAttribute(h5, "/sequences/count_trees_standing"), "0");
}

TEST(Stability, ThePatternWheelKeepsTheSeedsPlanOnItsShapedFixture) {
  testing::ScratchDir dir;
  const auto g = datasets::GeneratePatternWheel(dir / "in");
  const auto on = Plan(g.entry, dir / "on");
  const auto off = Plan(g.entry, dir / "off", false);
  ASSERT_TRUE(on.sequences.feasible);
  EXPECT_EQ(on.sequences.plan_text, off.sequences.plan_text);
  EXPECT_EQ(on.assembly.workcell.fixture_parts.size(), 5u);  // alpin x3, unpin, hipin
  // On a flat fixture the longer pin would go in through it (below the others' level).
  const fs::path cell = dir / "in" / "pattern_wheel.workcell";
  std::string text = testing::ReadFile(cell);
  text.replace(text.find("fixture holds"), std::string("fixture holds").size(), "# fixture holds");
  testing::WriteFile(cell, text);
  const auto flat = Plan(g.entry, dir / "flat");
  EXPECT_FALSE(flat.sequences.feasible);
  ASSERT_EQ(flat.sequences.proof.size(), 2u);
  EXPECT_NE(flat.sequences.proof[1].find("hipin_06 would reach below the fixture"),
            std::string::npos)
      << flat.sequences.proof[1];
}

TEST(Stability, BadFixtureLinesAndGravityAreErrorsNamingWhere) {
  testing::ScratchDir dir;
  const auto g = datasets::GenerateBlockOnPlate(dir / "in");
  const fs::path cell = dir / "in" / "block_on_plate.workcell";
  const std::string good = testing::ReadFile(cell);
  testing::WriteFile(cell, good + "fixture holds plate nothing_such\n");
  auto r = testing::RunCli({"plan", g.entry.string(), "--out", (dir / "a").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(
                "block_on_plate.workcell:5: the fixture holds 'nothing_such', which is no part"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "a" / "result.h5"));
  testing::WriteFile(cell, good + "fixture grips plate\n");
  r = testing::RunCli({"plan", g.entry.string(), "--out", (dir / "b").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("block_on_plate.workcell:5: expected 'fixture holds PART ...'"),
            std::string::npos)
      << r.output;
  testing::WriteFile(cell, good);
  r = testing::RunCli(
      {"plan", g.entry.string(), "--gravity", "0", "0", "-1", "--out", (dir / "c").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("give --gravity only without a workcell"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "c" / "result.h5"));
  const auto bar = datasets::GenerateBarOnSupports(dir / "bar");
  r = testing::RunCli(
      {"plan", bar.entry.string(), "--gravity", "0", "0", "0", "--out", (dir / "d").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the gravity direction must be a non-zero vector"), std::string::npos)
      << r.output;
  r = testing::RunCli(
      {"plan", bar.entry.string(), "--friction", "-1", "--out", (dir / "e").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
}

}  // namespace
}  // namespace archimedes
