// `archimedes plan` as a user runs it, for the sequence stage: plan.txt, the summary, the
// /sequences and /plan groups, the options, and a proof when no plan exists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "archimedes/datasets/generators.h"
#include "test_support.h"

namespace archimedes {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunCli;
using testing::ScratchDir;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The number of linear sequences (connected rule) of a result file's /blocking and liaisons,
// by dynamic programming over subsets: an independent reference for the planner's count.
unsigned long long ReferenceLinearCount(const fs::path& result) {
  std::vector<unsigned long long> shape, liaison_shape;
  const std::vector<double> blocking = testing::ReadDoubles(result, "/blocking", &shape);
  const std::vector<double> liaisons = testing::ReadDoubles(result, "/contacts/liaisons", &liaison_shape);
  const int directions = static_cast<int>(shape[0]), n = static_cast<int>(shape[1]);
  std::vector<std::vector<std::uint32_t>> row(n, std::vector<std::uint32_t>(directions, 0));
  for (int d = 0; d < directions; ++d) {
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        if (blocking[(static_cast<std::size_t>(d) * n + a) * n + b] != 0) row[a][d] |= 1u << b;
      }
    }
  }
  std::vector<std::uint32_t> touching(n, 0);
  for (std::size_t k = 0; k + 1 < liaisons.size(); k += 2) {
    const int a = static_cast<int>(liaisons[k]), b = static_cast<int>(liaisons[k + 1]);
    touching[a] |= 1u << b;
    touching[b] |= 1u << a;
  }
  const auto connected = [&](std::uint32_t set) {
    std::uint32_t reached = set & (~set + 1), frontier = reached;
    while (frontier) {
      std::uint32_t next = 0;
      for (int p = 0; p < n; ++p) {
        if (frontier >> p & 1) next |= touching[p];
      }
      frontier = next & set & ~reached;
      reached |= frontier;
    }
    return reached == set;
  };
  // count[S]: orderings of S whose every prefix is connected and each part goes into the
  // parts before it by one translation.
  std::vector<unsigned long long> count(std::size_t{1} << n, 0);
  for (std::uint32_t set = 1; set < count.size(); ++set) {
    if (!connected(set)) continue;
    if ((set & (set - 1)) == 0) {
      count[set] = 1;
      continue;
    }
    for (int last = 0; last < n; ++last) {
      if (!(set >> last & 1)) continue;
      const std::uint32_t rest = set & ~(1u << last);
      const bool free = std::any_of(row[last].begin(), row[last].end(),
                                    [&](std::uint32_t blockers) { return (blockers & rest) == 0; });
      if (free) count[set] += count[rest];
    }
  }
  return count.back();
}

// AS1 with its eight threads inferred (each nut after its bolt or rod): the counts agree with
// the reference over the relation written; without inference, the nuts slide on and off as
// if unthreaded, and there are many more sequences.
TEST(CliSequences, As1PrintsAPlanAndExactCounts) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  ScratchDir dir;
  const CommandResult r =
      RunCli({"plan", (shared / "step" / "as1-oc-214.stp").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sequences  feasible; linear 17975333376, trees 4251025843200"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("(mate "), std::string::npos);
  const fs::path result = dir / "out" / "result.h5";
  EXPECT_EQ(testing::ReadStringAttribute(result, "/sequences/count_linear"), "17975333376");
  EXPECT_EQ(ReferenceLinearCount(result), 17975333376ull);
  EXPECT_EQ(testing::ReadNumberAttribute(result, "/sequences/count_linear_exact"), 1.0);
  EXPECT_NEAR(testing::ReadNumberAttribute(result, "/sequences/log10_count_linear"),
              std::log10(17975333376.0), 1e-9);
  const CommandResult unthreaded = RunCli({"plan", (shared / "step" / "as1-oc-214.stp").string(),
                                           "--no-infer", "--out", (dir / "no-infer").string()});
  ASSERT_EQ(unthreaded.exit_code, 0) << unthreaded.output;
  EXPECT_NE(unthreaded.output.find("sequences  feasible; linear 9417793536000, trees 9102486965760"),
            std::string::npos)
      << unthreaded.output;
  EXPECT_EQ(ReferenceLinearCount(dir / "no-infer" / "result.h5"), 9417793536000ull);
  EXPECT_FALSE(fs::exists(dir / "no-infer" / "inferred.anf"));
  EXPECT_EQ(testing::ReadNumberAttribute(result, "/sequences/feasible"), 1.0);
  const std::string plan = testing::ReadFile(dir / "out" / "plan.txt");
  const std::vector<std::string> lines = Lines(plan);
  ASSERT_EQ(lines.size(), 18u) << plan;  // one mate per part, no welds, no inversions
  for (const std::string& line : lines) EXPECT_TRUE(line.starts_with("(mate ")) << line;
  EXPECT_TRUE(lines[0].ends_with(" with fixture by (0, 0, -1))")) << lines[0];
  EXPECT_EQ(testing::ReadScalarString(result, "/plan/text"), plan);
  std::vector<unsigned long long> shape;
  testing::ReadDoubles(result, "/sequences/ranked/order", &shape);
  EXPECT_EQ(shape, (std::vector<unsigned long long>{1, 18}));
}

// AS1's threads inferred from the geometry: exactly its eight threaded joints, each along its
// axis from the open side, and in every ranked plan each nut after its bolt or rod. The lines
// of inferred.anf are accepted as written: declared instead of inferred, the same counts.
TEST(CliSequences, As1InfersItsEightThreadedJoints) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  ScratchDir dir;
  const fs::path input = shared / "step" / "as1-oc-214.stp";
  const CommandResult r = RunCli({"plan", input.string(), "--top", "10", "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("  inferred   8 fits from the geometry (8 threaded): "), std::string::npos) << r.output;
  const fs::path result = dir / "out" / "result.h5";
  const std::vector<std::string> names = testing::ReadStrings(result, "/parts/name");
  const std::vector<std::string> kinds = testing::ReadStrings(result, "/declarations/inferred/kind");
  std::vector<unsigned long long> shape;
  const std::vector<double> pairs = testing::ReadDoubles(result, "/declarations/inferred/parts", &shape);
  const std::vector<double> directions = testing::ReadDoubles(result, "/declarations/inferred/direction", &shape);
  ASSERT_EQ(kinds.size(), 8u);
  // The nut, its bolt or rod, and the way the nut comes on.
  const std::map<std::pair<std::string, std::string>, Vec3> expected = {
      {{"nut_01", "rod_03"}, Vec3(-1, 0, 0)},  {{"nut_02", "rod_03"}, Vec3(1, 0, 0)},
      {{"nut_05", "bolt_04"}, Vec3(0, 0, 1)},  {{"nut_07", "bolt_06"}, Vec3(0, 0, 1)},
      {{"nut_09", "bolt_08"}, Vec3(0, 0, 1)},  {{"nut_13", "bolt_12"}, Vec3(0, 0, 1)},
      {{"nut_15", "bolt_14"}, Vec3(0, 0, 1)},  {{"nut_17", "bolt_16"}, Vec3(0, 0, 1)}};
  std::set<std::pair<std::string, std::string>> found;
  std::vector<std::pair<int, int>> joints;
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    EXPECT_EQ(kinds[k], "threaded");
    const int nut = static_cast<int>(pairs[2 * k]), bolt = static_cast<int>(pairs[2 * k + 1]);
    const std::pair<std::string, std::string> pair{names[nut], names[bolt]};
    found.insert(pair);
    joints.emplace_back(nut, bolt);
    const auto it = expected.find(pair);
    ASSERT_NE(it, expected.end()) << pair.first << " on " << pair.second;
    const Vec3 direction(directions[3 * k], directions[3 * k + 1], directions[3 * k + 2]);
    EXPECT_GT(direction.dot(it->second), 1 - 1e-6) << pair.first << ": " << direction.transpose();
  }
  EXPECT_EQ(found.size(), 8u);
  const std::vector<double> orders = testing::ReadDoubles(result, "/sequences/ranked/order", &shape);
  ASSERT_EQ(shape.size(), 2u);
  EXPECT_EQ(shape[0], 10u);
  for (std::size_t k = 0; k < shape[0]; ++k) {
    std::vector<int> position(names.size());
    for (std::size_t step = 0; step < shape[1]; ++step) {
      position[static_cast<int>(orders[k * shape[1] + step])] = static_cast<int>(step);
    }
    for (const auto& [nut, bolt] : joints) {
      EXPECT_GT(position[nut], position[bolt]) << "ranked plan " << k << ": " << names[nut] << " before " << names[bolt];
    }
  }
  // Each line as the .anf reader takes it, declared instead of inferred.
  const std::string inferred = testing::ReadFile(dir / "out" / "inferred.anf");
  EXPECT_NE(inferred.find("\nthreaded nut_05 bolt_04 0 0 1  # nut: a 4-sided prism 15 mm across flats"),
            std::string::npos)
      << inferred;
  const CommandResult declared = RunCli({"plan", input.string(), "--anf", (dir / "out" / "inferred.anf").string(),
                                         "--no-infer", "--out", (dir / "declared").string()});
  ASSERT_EQ(declared.exit_code, 0) << declared.output;
  EXPECT_NE(declared.output.find("declarations 8 fits"), std::string::npos) << declared.output;
  EXPECT_NE(declared.output.find("sequences  feasible; linear 17975333376, trees 4251025843200"),
            std::string::npos)
      << declared.output;
  // The report lists them.
  const std::string report = testing::ReadFile(dir / "out" / "report.html");
  EXPECT_NE(report.find("threaded nut_17 bolt_16 0 0 1"), std::string::npos);
}

// Two stacks of cubes a gap apart (wider than the contact tolerance): no connected plan; the
// proof says so and names the two groups that touch, on the console and in plan.txt.
TEST(CliSequences, DisconnectedPartsAreNamedInTheProof) {
  ScratchDir dir;
  datasets::WriteMesh(datasets::BoxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1)), dir / "in" / "a.obj", datasets::MeshFormat::kObj);
  datasets::WriteMesh(datasets::BoxMesh(Vec3(0, 0, 1), Vec3(1, 1, 2)), dir / "in" / "b.obj", datasets::MeshFormat::kObj);
  datasets::WriteMesh(datasets::BoxMesh(Vec3(3, 0, 0), Vec3(4, 1, 1)), dir / "in" / "far off.obj", datasets::MeshFormat::kObj);
  const CommandResult r = RunCli({"plan", (dir / "in").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string groups = "the parts touch in 2 separate groups, which no connected plan can join "
                             "(a part modelled apart from the rest, beyond the contact tolerance?): {a b} {\"far off\"}";
  EXPECT_NE(r.output.find("             " + groups + "\n"), std::string::npos) << r.output;
  const std::vector<std::string> lines = Lines(testing::ReadFile(dir / "out" / "plan.txt"));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1], "# " + groups);
  const CommandResult free = RunCli({"plan", (dir / "in").string(), "--no-connected", "--out", (dir / "free").string()});
  EXPECT_NE(free.output.find("sequences  feasible"), std::string::npos) << free.output;
}

// Searches cut by their budget before a plan or a proof say so: the answer is unknown, not
// "no plan exists" (a 100-part grid that plans in a second, given a nanosecond).
TEST(CliSequences, BudgetSpentBeforeAnAnswerIsUnknownNotInfeasible) {
  ScratchDir dir;
  const auto g = datasets::GenerateBlockGrid(dir / "in", 5, 5, 2);
  const CommandResult r =
      RunCli({"plan", g.entry.string(), "--time-limit", "1e-9", "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sequences  unknown (the search budget ran out); linear >= "),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("NOT feasible"), std::string::npos) << r.output;
  EXPECT_NE(
      r.output.find("proof      the search budget ran out before a plan or a proof was found"),
      std::string::npos)
      << r.output;
  const CommandResult whole = RunCli({"plan", g.entry.string(), "--out", (dir / "whole").string()});
  EXPECT_NE(whole.output.find("sequences  feasible"), std::string::npos) << whole.output;
}

TEST(CliSequences, PuzzleIsAResultWithAProofNotAnError) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  ScratchDir dir;
  const fs::path puzzle = shared / "puzzles" / "fig_13_results_smooth" / "Owl_5x5x5_K3_L7";
  const CommandResult r = RunCli({"plan", puzzle.string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("NOT feasible; linear 0, trees 0"), std::string::npos) << r.output;
  const std::vector<std::string> lines = Lines(testing::ReadFile(dir / "out" / "plan.txt"));
  ASSERT_EQ(lines.size(), 27u);  // the statement, then one line per direction
  EXPECT_EQ(lines[0],
            "# no assembly plan exists: the subassembly {piece1 piece2 piece3} cannot be "
            "separated into two groups by one translation along any of the 26 directions");
  EXPECT_TRUE(lines[1].starts_with("# along (1, 0, 0): piece1 by ")) << lines[1];
  const fs::path result = dir / "out" / "result.h5";
  EXPECT_EQ(testing::ReadNumberAttribute(result, "/sequences/feasible"), 0.0);
  EXPECT_EQ(testing::ReadStringAttribute(result, "/sequences/count_trees"), "0");
  EXPECT_EQ(testing::ReadScalarString(result, "/plan/text"), "");
  EXPECT_NE(testing::ReadStringAttribute(result, "/sequences/infeasibility").find("piece1 piece2 piece3"),
            std::string::npos);
}

TEST(CliSequences, TopKConnectedAndBudgetOptions) {
  ScratchDir dir;
  const auto g = datasets::GeneratePinsOnPlate(dir / "in", 3);
  {
    std::ofstream anf(dir / "in" / "pins_on_plate.anf");
    anf << "gripper vacuum plate\ngripper parallel_jaw pin\n";
  }
  CommandResult r = RunCli({"plan", g.entry.string(), "--out", (dir / "top").string(), "--top", "4"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<double> costs = testing::ReadDoubles(dir / "top" / "result.h5", "/sequences/ranked/cost");
  // The plate first or second, then the pins: one tool change (plate, pins) for the 6 orders
  // with the plate first; two for those with a pin before it.
  EXPECT_EQ(costs, (std::vector<double>{1, 1, 1, 1}));
  EXPECT_NE(r.output.find("top 4      costs 1 1 1 1"), std::string::npos) << r.output;

  r = RunCli({"plan", g.entry.string(), "--out", (dir / "free").string(), "--no-connected"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(testing::ReadStringAttribute(dir / "free" / "result.h5", "/sequences/count_linear"), "24");
  EXPECT_EQ(testing::ReadStringAttribute(dir / "free" / "result.h5", "/sequences/count_trees"), "15");

  r = RunCli({"plan", g.entry.string(), "--out", (dir / "budget").string(), "--max-states", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The search found nothing in 3 states; the plan found (a linear sequence) is the bound.
  EXPECT_NE(r.output.find("linear >= 1 (lower bound: the states budget ran out; the plan found), "
                          "trees >= 1 (lower bound: the states budget ran out; the plan found)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(testing::ReadStringAttribute(dir / "budget" / "result.h5",
                                         "/sequences/count_trees_bound_from"),
            "the plan found");

  // A work budget stops the counts at the same bound every run; the trees are then at least
  // half the linear sequences.
  for (const char* name : {"work1", "work2"}) {
    r = RunCli({"plan", g.entry.string(), "--out", (dir / name).string(), "--count-work", "20"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("(lower bound: the work budget ran out"), std::string::npos)
        << r.output;
  }
  EXPECT_EQ(testing::ReadStringAttribute(dir / "work1" / "result.h5", "/sequences/count_linear"),
            testing::ReadStringAttribute(dir / "work2" / "result.h5", "/sequences/count_linear"));
  EXPECT_EQ(testing::ReadStringAttribute(dir / "work1" / "result.h5",
                                         "/sequences/count_linear_stopped_by"),
            "work");
  EXPECT_EQ(testing::ReadNumberAttribute(dir / "budget" / "result.h5", "/sequences/count_linear_exact"), 0.0);
  EXPECT_EQ(testing::ReadStringAttribute(dir / "budget" / "result.h5", "/sequences/count_linear_stopped_by"),
            "states");
}

TEST(CliSequences, CostFileWeightsAndErrors) {
  ScratchDir dir;
  const auto g = datasets::GenerateBlockStack(dir / "in", 3);
  testing::WriteFile(dir / "cost.toml", "tool_change = 0\ninversion = 0\ntree_depth = 2\n");
  CommandResult r = RunCli({"plan", g.entry.string(), "--out", (dir / "out").string(), "--cost",
                            (dir / "cost.toml").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Three blocks: two insertions make a tree of depth 2, weighted 2.
  EXPECT_EQ(testing::ReadNumberAttribute(dir / "out" / "result.h5", "/sequences/best_cost"), 4.0);
  EXPECT_NE(testing::ReadStringAttribute(dir / "out" / "result.h5", "parameters").find("\"tree_depth\":2.0"),
            std::string::npos);

  testing::WriteFile(dir / "bad.json", "{\n  \"tool_change\": 1,\n  \"invert\": 2\n}\n");
  r = RunCli({"plan", g.entry.string(), "--out", (dir / "bad").string(), "--cost", (dir / "bad.json").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find((dir / "bad.json").string() + ":3: unknown cost weight 'invert'"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "bad" / "result.h5"));
  EXPECT_FALSE(fs::exists(dir / "bad" / "plan.txt"));
  EXPECT_FALSE(fs::exists(dir / "bad" / "report.html"));

  r = RunCli({"plan", g.entry.string(), "--out", (dir / "none").string(), "--cost", (dir / "missing.json").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
}

TEST(CliSequences, SequencesDoNotDependOnTheThreadCount) {
  ScratchDir dir;
  const auto g = datasets::GeneratePatternWheel(dir / "in");
  for (const char* threads : {"1", "2"}) {
    const CommandResult r = RunCli({"plan", g.entry.string(), "--out", (dir / threads).string(),
                                    "--threads", threads, "--top", "3"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const fs::path one = dir / "1" / "result.h5", two = dir / "2" / "result.h5";
  EXPECT_EQ(testing::ReadFile(dir / "1" / "plan.txt"), testing::ReadFile(dir / "2" / "plan.txt"));
  for (const char* name : {"/sequences/count_linear", "/sequences/count_trees"}) {
    EXPECT_EQ(testing::ReadStringAttribute(one, name), testing::ReadStringAttribute(two, name));
  }
  EXPECT_EQ(testing::ReadStrings(one, "/sequences/ranked/steps"),
            testing::ReadStrings(two, "/sequences/ranked/steps"));
  EXPECT_EQ(testing::ReadDoubles(one, "/sequences/and_or/edges"),
            testing::ReadDoubles(two, "/sequences/and_or/edges"));
}

}  // namespace
}  // namespace archimedes

namespace archimedes {
namespace {

// `plan --motions`: the generated STEP latch has no monotone plan and comes apart in two
// moves (back 3.7 mm to clear the lip, then up), written to the console, plan.txt and
// /motions; the default (monotone) runs no such search.
TEST(CliMotions, TheLatchComesApartInTwoMoves) {
  testing::ScratchDir dir;
  const auto g = datasets::GenerateLatch(dir / "in");
  for (const char* mode : {"auto", "multi"}) {
    const std::filesystem::path out = dir / mode;
    const testing::CommandResult r =
        testing::RunCli({"plan", g.entry.string(), "--motions", mode, "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find(
                  "  motions    level 2 (the fewest moves to the first removal): 2 moves in all"),
              std::string::npos)
        << r.output;
    const std::string plan = testing::ReadFile(out / "plan.txt");
    EXPECT_TRUE(plan.ends_with(
        "# multi-move disassembly: 2 moves, the first removal at move 2 (the fewest)\n"
        "(move slider_02 by (-1, 0, 0) distance 3.7)\n"
        "(remove slider_02 by (0, 0, 1))\n"))
        << plan;
    const std::filesystem::path result = out / "result.h5";
    EXPECT_EQ(testing::ReadNumberAttribute(result, "/motions/found"), 1.0);
    EXPECT_EQ(testing::ReadNumberAttribute(result, "/motions/first_removal_moves"), 2.0);
    EXPECT_EQ(testing::ReadNumberAttribute(result, "/motions/moves"), 2.0);
    EXPECT_EQ(testing::ReadNumberAttribute(result, "/motions/optimal"), 1.0);
    std::vector<unsigned long long> shape;
    EXPECT_EQ(testing::ReadDoubles(result, "/motions/parts", &shape),
              (std::vector<double>{0, 1, 0, 1}));
    EXPECT_EQ(shape, (std::vector<unsigned long long>{2, 2}));
    EXPECT_EQ(testing::ReadDoubles(result, "/motions/direction"),
              (std::vector<double>{-1, 0, 0, 0, 0, 1}));
    const std::vector<double> distance = testing::ReadDoubles(result, "/motions/distance");
    ASSERT_EQ(distance.size(), 2u);
    EXPECT_NEAR(distance[0], 3.7, 1e-9);
    EXPECT_GT(distance[1],
              10.0);  // up until its bounds (the knob's top at 26) clear the base's (30)
    EXPECT_EQ(testing::ReadDoubles(result, "/motions/removal"), (std::vector<double>{0, 1}));
  }
  const testing::CommandResult monotone =
      testing::RunCli({"plan", g.entry.string(), "--out", (dir / "monotone").string()});
  ASSERT_EQ(monotone.exit_code, 0) << monotone.output;
  EXPECT_EQ(monotone.output.find("  motions"), std::string::npos);
  const std::vector<std::string> paths = testing::DatasetPaths(dir / "monotone" / "result.h5");
  EXPECT_EQ(std::count_if(paths.begin(), paths.end(),
                          [](const std::string& p) { return p.starts_with("/motions"); }),
            0);
  const testing::CommandResult bad = testing::RunCli(
      {"plan", g.entry.string(), "--motions", "sideways", "--out", (dir / "bad").string()});
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  // Past its budget the search says so, and finds nothing.
  const testing::CommandResult cut =
      testing::RunCli({"plan", g.entry.string(), "--motions", "multi", "--max-states", "1", "--out",
                       (dir / "cut").string()});
  ASSERT_EQ(cut.exit_code, 0) << cut.output;
  EXPECT_NE(cut.output.find("  motions    unknown (the search budget ran out: states)"),
            std::string::npos)
      << cut.output;
  EXPECT_NE(testing::ReadFile(dir / "cut" / "plan.txt")
                .find("# multi-move disassembly: the search budget ran out (states)"),
            std::string::npos);
  EXPECT_EQ(testing::ReadNumberAttribute(dir / "cut" / "result.h5", "/motions/found"), 0.0);
  EXPECT_EQ(testing::ReadNumberAttribute(dir / "cut" / "result.h5", "/motions/moves"), 0.0);
}

// A shared puzzle through the CLI: the Owl comes apart along the axes at level 7.
TEST(CliMotions, TheOwlAtItsLevel) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  testing::ScratchDir dir;
  const std::filesystem::path owl =
      shared / "puzzles" / "fig_13_results_smooth" / "Owl_5x5x5_K3_L7";
  const testing::CommandResult r =
      testing::RunCli({"plan", owl.string(), "--directions", "axes", "--motions", "multi", "--out",
                       (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("  motions    level 7 (the fewest moves to the first removal)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(testing::ReadNumberAttribute(dir / "out" / "result.h5", "/motions/first_removal_moves"),
            7.0);
  const std::string plan = testing::ReadFile(dir / "out" / "plan.txt");
  EXPECT_NE(plan.find("# no assembly plan exists"), std::string::npos);  // the monotone proof stays
  std::size_t removals = 0;
  for (std::size_t at = plan.find("(remove "); at != std::string::npos;
       at = plan.find("(remove ", at + 1))
    ++removals;
  EXPECT_EQ(removals, 2u);  // three pieces apart
}

}  // namespace
}  // namespace archimedes
