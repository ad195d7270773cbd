// The whole `plan` pipeline on generated families with analytic counts, on the pattern wheel
// (the seed's plan structure, optimality against brute force over the same space), and on the
// shared data (AS1, the interlocking puzzles).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "archimedes/datasets/generators.h"
#include "archimedes/pipelines/plan.h"
#include "archimedes/planning/plan_text.h"
#include "test_support.h"

namespace archimedes {
namespace {

using planning::PartSet;
using planning::Plan;
using planning::PlanStep;
using planning::SequenceProblem;
using planning::StepKind;

pipelines::PlanOutcome RunOn(const std::filesystem::path& input, const std::filesystem::path& out,
                            bool connected = true, int threads = 0) {
  pipelines::PlanRequest request;
  request.load.input = input;
  request.out_dir = out;
  request.threads = threads;
  request.sequences.connected = connected;
  return pipelines::RunPlan(request);
}

std::string Factorial(int n) {
  unsigned long long f = 1;
  for (int i = 2; i <= n; ++i) f *= i;
  return std::to_string(f);
}
std::string DoubleFactorial(int n) {  // n!! for odd n
  unsigned long long f = 1;
  for (int i = n; i > 1; i -= 2) f *= i;
  return std::to_string(f);
}
std::string Catalan(int n) {
  unsigned long long c = 1;
  for (int i = 0; i < n; ++i) c = c * 2 * (2 * i + 1) / (i + 2);
  return std::to_string(c);
}

// Every mate of a plan is one translation that the blocking relation allows, into exactly the
// parts placed before it (checked from the relation, not from the planner's bookkeeping).
void ExpectPlanIsValid(const SequenceProblem& p, const Plan& plan) {
  PartSet placed(p.words());
  for (const PlanStep& step : plan.steps) {
    if (step.kind != StepKind::kMate) continue;
    EXPECT_FALSE(placed.Intersects(step.moving)) << "a part is placed twice";
    if (!step.fixed.Empty()) {
      ASSERT_GE(step.direction, 0);
      step.moving.ForEach([&](int a) {
        step.fixed.ForEach([&](int b) {
          EXPECT_FALSE(p.blocking.Get(step.direction, a, b))
              << p.names[a] << " is blocked by " << p.names[b] << " along direction "
              << step.direction;
        });
      });
    }
    placed |= step.moving;
  }
  EXPECT_EQ(placed, p.AllParts());
}

TEST(SequenceFamilies, PinsStandingOnAPlate) {
  for (int k = 1; k <= 4; ++k) {
    testing::ScratchDir dir;
    const auto g = datasets::GeneratePinsOnPlate(dir / "in", k);
    const auto connected = RunOn(g.entry, dir / "c").sequences;
    EXPECT_EQ(connected.counts.linear.decimal, std::to_string(2 * std::stoull(Factorial(k)))) << k;
    EXPECT_EQ(connected.counts.trees.decimal, Factorial(k)) << k;
    const auto free = RunOn(g.entry, dir / "f", false).sequences;
    EXPECT_EQ(free.counts.linear.decimal, Factorial(k + 1)) << k;
    EXPECT_EQ(free.counts.trees.decimal, DoubleFactorial(2 * (k + 1) - 3)) << k;
    ASSERT_TRUE(connected.feasible);
    ExpectPlanIsValid(connected.problem, connected.ranked.front());
  }
}

TEST(SequenceFamilies, TowerOfBlocks) {
  for (int k = 2; k <= 5; ++k) {
    testing::ScratchDir dir;
    const auto g = datasets::GenerateBlockStack(dir / "in", k);
    const auto connected = RunOn(g.entry, dir / "c").sequences;
    EXPECT_EQ(connected.counts.linear.decimal, std::to_string(1ull << (k - 1))) << k;
    EXPECT_EQ(connected.counts.trees.decimal, Catalan(k - 1)) << k;
    // Without the rule a block may also slide out of the middle sideways.
    const auto free = RunOn(g.entry, dir / "f", false).sequences;
    EXPECT_EQ(free.counts.linear.decimal, Factorial(k)) << k;
    EXPECT_EQ(free.counts.trees.decimal, DoubleFactorial(2 * k - 3)) << k;
    ExpectPlanIsValid(connected.problem, connected.ranked.front());
  }
}

TEST(SequenceFamilies, PinsThroughAPlateAndACap) {
  for (int k = 1; k <= 4; ++k) {
    testing::ScratchDir dir;
    const auto g = datasets::GeneratePinsThroughPlateAndCap(dir / "in", k);
    const auto connected = RunOn(g.entry, dir / "c").sequences;
    const unsigned long long all = std::stoull(Factorial(k + 2));
    const unsigned long long pin_pairs_first = k * (k - 1) * std::stoull(Factorial(k));
    EXPECT_EQ(connected.counts.linear.decimal, std::to_string(all - pin_pairs_first)) << k;
    const auto free = RunOn(g.entry, dir / "f", false).sequences;
    EXPECT_EQ(free.counts.linear.decimal, Factorial(k + 2)) << k;
    // Any split has a side that leaves along z (pins through holes, plate down, cap up).
    EXPECT_EQ(free.counts.trees.decimal, DoubleFactorial(2 * (k + 2) - 3)) << k;
    ExpectPlanIsValid(connected.problem, connected.ranked.front());
  }
}

// --- the pattern wheel ---------------------------------------------------------------------

// Brute force over the hybrid space the seed's planner searches: every ordering and
// orientation of the wheels subassembly's parts, and every ordering and orientation of the
// other parts put onto it (the cell's one fixture holds the subassembly first), costed as tool
// changes plus inversions over the operations in the order a cell carries them out.
struct Level {
  std::vector<PartSet> units;
};

struct Outcome {
  int first_gripper = -1, last_gripper = -1;
  bool end_inverted = false;
  int cost = 0;  // tool changes and inversions inside
};

class PatternWheelBruteForce {
 public:
  explicit PatternWheelBruteForce(const SequenceProblem& p) : p_(p) {
    up_ = p.FindDirection(Vec3(0, 0, 1));
    down_ = p.FindDirection(Vec3(0, 0, -1));
  }

  // Calls visit(order, orientations, grippers) for each feasible sequence of the units.
  template <typename Visit>
  void Enumerate(const std::vector<PartSet>& units, const Visit& visit) const {
    std::vector<int> order(units.size());
    std::iota(order.begin(), order.end(), 0);
    const int m = static_cast<int>(units.size());
    do {
      for (int mask = 0; mask < (1 << (m - 1)); ++mask) {
        // Orientation of insertion i (1..m-1); the base takes the first insertion's.
        std::vector<bool> inverted(m);
        for (int i = 1; i < m; ++i) inverted[i] = (mask >> (i - 1)) & 1;
        inverted[0] = m > 1 ? inverted[1] : false;
        bool ok = true;
        PartSet present = units[order[0]];
        for (int i = 1; i < m && ok; ++i) {
          const PartSet& u = units[order[i]];
          const int d = inverted[i] ? down_ : up_;
          u.ForEach([&](int a) {
            present.ForEach([&](int b) {
              if (p_.blocking.Get(d, a, b)) ok = false;
            });
          });
          PartSet after = present;
          after |= u;
          for (const auto& op : p_.tools) {
            const bool a_in = u.Test(op.part_a), b_in = u.Test(op.part_b);
            if (a_in == b_in || !after.Test(op.part_a) || !after.Test(op.part_b)) continue;
            const Vec3 world = inverted[i] ? Vec3(op.direction.x(), -op.direction.y(), -op.direction.z())
                                           : op.direction;
            if (after.Intersects(op.occluders) || world.z() > -0.999) ok = false;
          }
          present = after;
        }
        if (ok) visit(order, inverted);
      }
    } while (std::next_permutation(order.begin(), order.end()));
  }

  const SequenceProblem& p_;
  int up_ = -1, down_ = -1;
};

int CountChanges(const std::vector<int>& grippers) {
  int changes = 0, last = -1;
  for (int g : grippers) {
    if (g < 0) continue;
    if (last >= 0 && g != last) ++changes;
    last = g;
  }
  return changes;
}

// The least tool changes plus inversions, and the sequence that has them.
std::pair<int, std::string> BruteForcePatternWheelCost(const SequenceProblem& p) {
  PatternWheelBruteForce brute(p);
  const PartSet wheels = p.subassemblies.at(0).parts;
  std::vector<PartSet> inner;
  wheels.ForEach([&](int a) {
    PartSet s(p.words());
    s.Set(a);
    inner.push_back(s);
  });
  // Best inner cost per (first gripper, last gripper, end orientation).
  std::map<std::tuple<int, int, bool>, Outcome> best_inner;
  brute.Enumerate(inner, [&](const std::vector<int>& order, const std::vector<bool>& inv) {
    std::vector<int> grippers;
    for (int u : order) grippers.push_back(p.gripper[inner[u].First()]);
    int inversions = 0;
    for (std::size_t i = 1; i + 1 < inv.size(); ++i) inversions += inv[i] != inv[i + 1];
    Outcome o;
    o.first_gripper = grippers.front();
    o.last_gripper = grippers.back();
    o.end_inverted = inv.back();
    o.cost = CountChanges(grippers) + inversions;
    const auto key = std::make_tuple(o.first_gripper, o.last_gripper, o.end_inverted);
    auto [it, inserted] = best_inner.try_emplace(key, o);
    if (!inserted && o.cost < it->second.cost) it->second = o;
  });
  std::vector<PartSet> top = {wheels};
  p.AllParts().Minus(wheels).ForEach([&](int a) {
    PartSet s(p.words());
    s.Set(a);
    top.push_back(s);
  });
  int best = 1 << 30;
  std::string best_text;
  for (const auto& [key, inner_best] : best_inner) {
    brute.Enumerate(top, [&](const std::vector<int>& order, const std::vector<bool>& inv) {
      // One assembly fixture: the subassembly is built on it first.
      if (order[0] != 0) return;
      std::vector<int> grippers;
      int inversions = inner_best.cost;
      for (std::size_t i = 0; i < order.size(); ++i) {
        if (order[i] == 0) {
          // The subassembly is built (its grippers), then moved with the last one.
          grippers.push_back(inner_best.first_gripper);
          grippers.push_back(inner_best.last_gripper);
          if (inner_best.end_inverted != inv[i]) ++inversions;
        } else {
          grippers.push_back(p.gripper[top[order[i]].First()]);
        }
        if (i >= 1 && i + 1 < order.size() && inv[i] != inv[i + 1]) ++inversions;
      }
      if (inv.back()) ++inversions;  // the finished product is turned upright
      // Changes inside the subassembly's build are in inner_best.cost already; counting the
      // sequence (first, last) again would add the one between them.
      int changes = CountChanges(grippers);
      if (inner_best.first_gripper >= 0 && inner_best.last_gripper >= 0 &&
          inner_best.first_gripper != inner_best.last_gripper) {
        --changes;
      }
      if (changes + inversions < best) {
        std::string text;
        for (std::size_t i = 0; i < order.size(); ++i) {
          text += (order[i] == 0 ? std::string("WHEELS") : p.names[top[order[i]].First()]) +
                  (inv[i] ? "^ " : " ");
        }
        text += "| inner " + std::to_string(inner_best.cost) + " first " +
                std::to_string(inner_best.first_gripper) + " last " +
                std::to_string(inner_best.last_gripper) + " inv " +
                std::to_string(inner_best.end_inverted);
        best_text = text;
      }
      best = std::min(best, changes + inversions);
    });
  }
  return {best, best_text};
}

TEST(PatternWheel, PlanHasTheSeedsStructureAndMinimalToolChangesPlusInversions) {
  testing::ScratchDir dir;
  const auto g = datasets::GeneratePatternWheel(dir / "in");
  const auto outcome = RunOn(g.entry, dir / "out");
  const planning::SequenceResult& s = outcome.sequences;
  ASSERT_TRUE(s.problem.workcell);
  ASSERT_TRUE(s.feasible);
  ASSERT_FALSE(s.ranked.empty());
  const Plan& plan = s.ranked.front();
  EXPECT_TRUE(plan.optimal);
  ExpectPlanIsValid(s.problem, plan);

  // Seed figure 3: the five pins onto the fixture, the wheel a2 over them by (0, 0, -1) with
  // the vacuum gripper, its welds, the invert, then a3.
  std::vector<std::string> lines;
  for (const PlanStep& step : plan.steps) lines.push_back(planning::FormatPlanStep(s.problem, step));
  ASSERT_GE(lines.size(), 23u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(lines[i].starts_with("(mate ") && lines[i].find("pin_") != std::string::npos &&
                lines[i].ends_with(" with fixture by (0, 0, -1) using parallel_jaw)"))
        << lines[i];
  }
  EXPECT_EQ(lines[5],
            "(mate a2_01 with hipin_06 unpin_05 alpin_04 alpin_03 alpin_02 by (0, 0, -1) using "
            "vacuum)");
  for (int i = 6; i < 21; ++i) EXPECT_TRUE(lines[i].starts_with("(weld a2_01 to ")) << lines[i];
  EXPECT_EQ(lines[6], "(weld a2_01 to alpin_02 at 0.3365, -0, -0)");
  EXPECT_EQ(lines[21], "(invert SubAssemblySet: a2_01 alpin_02 alpin_03 alpin_04 unpin_05 hipin_06)");
  EXPECT_TRUE(lines[22].starts_with("(mate a3_07 with ")) << lines[22];
  EXPECT_EQ(std::count(lines.begin(), lines.end(),
                       std::string("(weld 1elgearing_12 to shaft_13 at 0.0625, 0, 0.309)")),
            1);
  // Every insertion is downward in the cell's frame.
  for (const std::string& line : lines) {
    if (line.starts_with("(mate ")) {
      EXPECT_NE(line.find("by (0, 0, -1)"), std::string::npos) << line;
    }
  }

  const auto [brute, brute_sequence] = BruteForcePatternWheelCost(s.problem);
  EXPECT_EQ(plan.terms.tool_changes + plan.terms.inversions, brute)
      << "brute force: " << brute_sequence << "\nplanner:\n" << s.plan_text;
  EXPECT_EQ(plan.terms.inversions, 1);

  // plan.txt holds the same text; result.h5 the counts.
  EXPECT_EQ(testing::ReadFile(dir / "out" / "plan.txt"), s.plan_text);
  const auto path = dir / "out" / "result.h5";
  EXPECT_EQ(testing::ReadStringAttribute(path, "/sequences/count_linear"), s.counts.linear.decimal);
  EXPECT_EQ(testing::ReadStringAttribute(path, "/sequences/count_trees"), s.counts.trees.decimal);
  EXPECT_EQ(testing::ReadScalarString(path, "/plan/text"), s.plan_text);
  EXPECT_EQ(testing::ReadNumberAttribute(path, "/sequences/feasible"), 1.0);
  EXPECT_EQ(testing::ReadNumberAttribute(path, "/sequences/best_cost"), plan.cost);
}

}  // namespace
}  // namespace archimedes
