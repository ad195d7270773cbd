// `archimedes plan` as a user runs it, for the sequence stage: plan.txt, the summary, the
// /sequences and /plan groups, the options, and a proof when no plan exists.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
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

TEST(CliSequences, As1PrintsAPlanAndExactCounts) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  ScratchDir dir;
  const CommandResult r =
      RunCli({"plan", (shared / "step" / "as1-oc-214.stp").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sequences  feasible; linear 9417793536000, trees 9102486965760"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("(mate "), std::string::npos);
  const fs::path result = dir / "out" / "result.h5";
  EXPECT_EQ(testing::ReadStringAttribute(result, "/sequences/count_linear"), "9417793536000");
  EXPECT_EQ(testing::ReadNumberAttribute(result, "/sequences/count_linear_exact"), 1.0);
  EXPECT_NEAR(testing::ReadNumberAttribute(result, "/sequences/log10_count_linear"),
              std::log10(9417793536000.0), 1e-9);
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
  EXPECT_NE(r.output.find("(lower bound: the states budget ran out)"), std::string::npos) << r.output;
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
