// `archimedes batch` as a user runs it: rows for good and bad inputs, a crashing input
// recorded while the batch goes on, and --resume after the batch is killed.
#include <H5Cpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <thread>

#include "archimedes/datasets/generators.h"
#include "test_support.h"

namespace archimedes {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunCli;
using testing::ScratchDir;

struct TableRow {
  std::string id, count_linear, count_trees, error;
  int parts = 0, feasible = 0, inferred_fits = 0;
  double best_cost = 0, score = 0;
  int first_removal_moves = -1;
  bool operator==(const TableRow& o) const {
    return id == o.id && count_linear == o.count_linear && count_trees == o.count_trees &&
           error == o.error && parts == o.parts && feasible == o.feasible &&
           inferred_fits == o.inferred_fits && first_removal_moves == o.first_removal_moves &&
           (best_cost == o.best_cost || (std::isnan(best_cost) && std::isnan(o.best_cost))) &&
           score == o.score;
  }
};

// Every column of /assemblies but the seconds.
std::vector<TableRow> ReadTable(const fs::path& file) {
  H5::H5File h5(file.string(), H5F_ACC_RDONLY);
  H5::DataSet set = h5.openDataSet("/assemblies");
  hsize_t n = 0;
  set.getSpace().getSimpleExtentDims(&n);
  struct Raw {
    char *id, *count_linear, *count_trees, *error;
    int parts, feasible, inferred_fits;
    double best_cost, score;
    int first_removal_moves;
  };
  H5::StrType text(H5::PredType::C_S1, H5T_VARIABLE);
  text.setCset(H5T_CSET_UTF8);
  H5::CompType type(sizeof(Raw));
  type.insertMember("id", HOFFSET(Raw, id), text);
  type.insertMember("count_linear", HOFFSET(Raw, count_linear), text);
  type.insertMember("count_trees", HOFFSET(Raw, count_trees), text);
  type.insertMember("error", HOFFSET(Raw, error), text);
  type.insertMember("parts", HOFFSET(Raw, parts), H5::PredType::NATIVE_INT);
  type.insertMember("feasible", HOFFSET(Raw, feasible), H5::PredType::NATIVE_INT);
  type.insertMember("inferred_fits", HOFFSET(Raw, inferred_fits), H5::PredType::NATIVE_INT);
  type.insertMember("best_cost", HOFFSET(Raw, best_cost), H5::PredType::NATIVE_DOUBLE);
  type.insertMember("score", HOFFSET(Raw, score), H5::PredType::NATIVE_DOUBLE);
  type.insertMember("first_removal_moves", HOFFSET(Raw, first_removal_moves),
                    H5::PredType::NATIVE_INT);
  std::vector<Raw> raw(n);
  if (n) set.read(raw.data(), type);
  std::vector<TableRow> rows;
  for (Raw& r : raw) {
    rows.push_back({r.id, r.count_linear, r.count_trees, r.error, r.parts, r.feasible,
                    r.inferred_fits, r.best_cost, r.score, r.first_removal_moves});
    for (char* p : {r.id, r.count_linear, r.count_trees, r.error}) free(p);
  }
  return rows;
}

std::vector<std::string> Groups(const fs::path& file) {
  H5::H5File h5(file.string(), H5F_ACC_RDONLY);
  std::vector<std::string> names;
  H5::Group root = h5.openGroup("/");
  for (hsize_t i = 0; i < root.getNumObjs(); ++i) names.push_back(root.getObjnameByIdx(i));
  return names;
}

// Stacks of 1..k blocks and pins on plates: small assemblies with known counts.
fs::path WriteManifest(const ScratchDir& dir, int stacks, std::vector<std::string> extra = {}) {
  std::ofstream manifest(dir / "list.txt");
  manifest << "# a test batch\n";
  for (int k = 1; k <= stacks; ++k) {
    datasets::GenerateBlockStack(dir / ("stack" + std::to_string(k)), k);
    manifest << "stack" << k << "/stack.asm\n";
  }
  for (const std::string& line : extra) manifest << line << "\n";
  return dir / "list.txt";
}

TEST(Batch, GoodCorruptAndMissingInputsGiveTheirRows) {
  ScratchDir dir;
  testing::WriteFile(dir / "corrupt.stp", "ISO-10303-21;\nthis is not STEP\n");
  datasets::GeneratePinsOnPlate(dir / "pins", 2);
  const fs::path manifest = WriteManifest(dir, 3, {"pins/pins_on_plate.asm", "corrupt.stp", "missing.stp"});
  const CommandResult r = RunCli({"batch", "--manifest", manifest.string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("6 assemblies (0 already complete), 4 planned, 2 failed, 4 feasible"), std::string::npos)
      << r.output;
  const std::vector<TableRow> rows = ReadTable(dir / "out" / "batch.h5");
  ASSERT_EQ(rows.size(), 6u);
  const std::vector<std::string> linear = {"1", "2", "4", "4"};  // towers 2^(k-1); 2 pins: 2*2!
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(rows[i].error, "") << rows[i].id;
    EXPECT_EQ(rows[i].count_linear, linear[i]) << rows[i].id;
    EXPECT_EQ(rows[i].feasible, 1);
  }
  EXPECT_EQ(rows[0].id, "stack");
  EXPECT_EQ(rows[1].id, "stack_2");
  EXPECT_EQ(rows[3].parts, 3);
  EXPECT_EQ(rows[4].id, "corrupt");
  EXPECT_NE(rows[4].error.find("corrupt.stp: not a readable STEP file"), std::string::npos) << rows[4].error;
  EXPECT_EQ(rows[5].id, "missing");
  EXPECT_NE(rows[5].error.find("missing.stp: no such file or directory"), std::string::npos) << rows[5].error;
  // One group per planned assembly, with the result.h5 layout.
  std::vector<std::string> groups = Groups(dir / "out" / "batch.h5");
  std::sort(groups.begin(), groups.end());
  EXPECT_EQ(groups, (std::vector<std::string>{"assemblies", "pins_on_plate", "stack", "stack_2", "stack_3"}));
  EXPECT_EQ(testing::ReadStringAttribute(dir / "out" / "batch.h5", "/stack_3/sequences/count_linear"), "4");
  EXPECT_TRUE(fs::exists(dir / "out" / "assemblies" / "stack_3" / "report.html"));
  EXPECT_TRUE(fs::exists(dir / "out" / "batch.html"));
}

// Each assembly's inferred fits are counted in the table and kept in its group (a file name
// with a space gives the id with '_'; its parts keep their spaces). --no-infer: none.
TEST(Batch, InferredFitsAreCountedPerAssembly) {
  ScratchDir dir;
  datasets::GenerateBoltedPlates(dir / "bolted");
  const fs::path manifest = WriteManifest(dir, 2, {"bolted/bolted plates.stp"});
  CommandResult r = RunCli({"batch", "--manifest", manifest.string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<TableRow> rows = ReadTable(dir / "out" / "batch.h5");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2].id, "bolted_plates");
  EXPECT_EQ(rows[2].error, "");
  EXPECT_EQ(rows[2].inferred_fits, 4);
  EXPECT_EQ(rows[2].feasible, 1);
  EXPECT_EQ(rows[0].inferred_fits, 0);
  EXPECT_EQ(testing::ReadStrings(dir / "out" / "batch.h5", "/bolted_plates/declarations/inferred/kind"),
            std::vector<std::string>(4, "threaded"));
  EXPECT_TRUE(fs::exists(dir / "out" / "assemblies" / "bolted_plates" / "inferred.anf"));
  EXPECT_NE(testing::ReadFile(dir / "out" / "batch.html").find("\"inferred_fits\":4"), std::string::npos);
  r = RunCli({"batch", "--manifest", manifest.string(), "--no-infer", "--out", (dir / "off").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  rows = ReadTable(dir / "off" / "batch.h5");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2].inferred_fits, 0);
}

// AS1 in a batch: its eight inferred threads are counted, and its best sequence (in the
// batch file's copy of its result) places every nut after its bolt or rod.
TEST(Batch, As1InfersItsThreadsInABatch) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  ScratchDir dir;
  const CommandResult r = RunCli({"batch", (shared / "step" / "as1-oc-214.stp").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path h5 = dir / "out" / "batch.h5";
  const std::vector<TableRow> rows = ReadTable(h5);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].inferred_fits, 8);
  EXPECT_EQ(rows[0].count_linear, "17975333376");
  const std::vector<std::string> names = testing::ReadStrings(h5, "/as1-oc-214/parts/name");
  std::vector<unsigned long long> shape;
  const std::vector<double> joints = testing::ReadDoubles(h5, "/as1-oc-214/declarations/inferred/parts", &shape);
  const std::vector<double> order = testing::ReadDoubles(h5, "/as1-oc-214/sequences/ranked/order", &shape);
  std::vector<std::size_t> position(names.size());
  for (std::size_t step = 0; step < shape[1]; ++step) position[static_cast<std::size_t>(order[step])] = step;
  ASSERT_EQ(joints.size(), 16u);
  for (std::size_t k = 0; k < joints.size(); k += 2) {
    const auto nut = static_cast<std::size_t>(joints[k]), bolt = static_cast<std::size_t>(joints[k + 1]);
    EXPECT_GT(position[nut], position[bolt]) << names[nut] << " before " << names[bolt];
  }
}

// SIGTERM or SIGINT while result.h5 is being written (held open by a test aid): exit 143 or
// 130 with a message, the temporary removed, and of the earlier run in the folder nothing
// left to mix with this one's.
TEST(Interruption, TemporariesGoAndTheExitSaysWhich) {
  ScratchDir dir;
  const auto g = datasets::GeneratePinsOnPlate(dir / "in", 2);
  const fs::path out = dir / "out";
  ASSERT_EQ(RunCli({"plan", g.entry.string(), "--out", out.string()}).exit_code, 0);
  ASSERT_TRUE(fs::exists(out / "result.h5"));
  for (const int signal : {SIGTERM, SIGINT}) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      setenv("ARCHIMEDES_TEST_PAUSE_IN_WRITE", "30", 1);
      const std::string log = (dir / "interrupted.log").string();
      freopen(log.c_str(), "w", stderr);
      freopen("/dev/null", "w", stdout);
      execl(ARCHIMEDES_CLI_PATH, ARCHIMEDES_CLI_PATH, "plan", g.entry.c_str(), "--out", out.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    // Wait for the temporary result file to appear.
    fs::path temporary;
    for (int tries = 0; tries < 600 && temporary.empty(); ++tries) {
      for (const auto& entry : fs::directory_iterator(out)) {
        if (entry.path().filename().string().starts_with(".result.h5.")) temporary = entry.path();
      }
      if (temporary.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ASSERT_FALSE(temporary.empty()) << "the run never reached its write stage";
    kill(child, signal);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 128 + signal);
    EXPECT_NE(testing::ReadFile(dir / "interrupted.log").find(signal == SIGTERM ? "terminated (SIGTERM)" : "interrupted (SIGINT)"),
              std::string::npos);
    std::vector<std::string> left;
    for (const auto& entry : fs::directory_iterator(out)) left.push_back(entry.path().filename().string());
    EXPECT_TRUE(left.empty()) << left.size() << " files left, the first " << left.front();
  }
}

// batch --motions auto: the latch's row gets its level (2), a stack (planned monotone) -1.
TEST(Batch, MotionsGiveTheLatchsLevelInItsRow) {
  ScratchDir dir;
  const auto latch = datasets::GenerateLatch(dir / "latch");
  const auto stack = datasets::GenerateBlockStack(dir / "stack", 2);
  const CommandResult r = RunCli({"batch", latch.entry.string(), stack.entry.string(), "--motions",
                                  "auto", "--threads", "2", "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<TableRow> rows = ReadTable(dir / "out" / "batch.h5");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].id, "latch");
  EXPECT_EQ(rows[0].feasible, 0);
  EXPECT_EQ(rows[0].first_removal_moves, 2);
  EXPECT_EQ(rows[1].first_removal_moves, -1);
  EXPECT_EQ(rows[1].feasible, 1);
  EXPECT_NE(testing::ReadFile(dir / "out" / "batch.html").find("moves to first removal"),
            std::string::npos);
}

// batch takes the stability rule's options as plan does: under --gravity the block on a steep
// incline has no plan that stands, the bar on its supports has one; without it both plan.
TEST(Batch, GravityAppliesTheStabilityRuleToEveryAssembly) {
  ScratchDir dir;
  const auto incline = datasets::GenerateBlockOnIncline(dir / "incline");
  const auto bar = datasets::GenerateBarOnSupports(dir / "bar");
  for (const bool gravity : {true, false}) {
    const fs::path out = dir / (gravity ? "on" : "off");
    std::vector<std::string> args = {
        "batch", incline.entry.string(), bar.entry.string(), "--no-reports", "--out", out.string()};
    if (gravity) args.insert(args.end(), {"--gravity", "0", "0", "-1"});
    const CommandResult r = RunCli(args);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::vector<TableRow> rows = ReadTable(out / "batch.h5");
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].id, "block_on_incline");
    EXPECT_EQ(rows[0].feasible, gravity ? 0 : 1);
    EXPECT_EQ(rows[1].feasible, 1);
  }
}

TEST(Batch, ACrashingInputIsRecordedAndTheBatchGoesOn) {
  ScratchDir dir;
  datasets::GeneratePinsOnPlate(dir / "pins", 2);
  const fs::path manifest = WriteManifest(dir, 4, {"pins/pins_on_plate.asm"});
  const std::string command = "ARCHIMEDES_TEST_CRASH_ON=pins_on_plate.asm " ARCHIMEDES_CLI_PATH " batch --manifest " +
                              manifest.string() + " --out " + (dir / "out").string() + " --threads 2 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_EQ(WEXITSTATUS(status), 0);
  const std::vector<TableRow> rows = ReadTable(dir / "out" / "batch.h5");
  ASSERT_EQ(rows.size(), 5u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(rows[i].error, "") << rows[i].id << ": " << rows[i].error;
  EXPECT_EQ(rows[4].id, "pins_on_plate");
  EXPECT_NE(rows[4].error.find("the planner crashed on this input"), std::string::npos) << rows[4].error;
}

// Each worker process is bounded (4 x --max-memory; in one process, 4 x --max-memory x threads):
// an assembly that reaches the bound in a stage is its row's failure, naming the stage; a bound
// the batch cannot start in is exit 1.
TEST(Batch, TheMemoryBoundFailsTheAssemblyThatReachesIt) {
  ScratchDir dir;
  const auto g = datasets::GenerateBlockStack(dir / "in", 3);
  for (const char* threads : {"1", "2"}) {
    const CommandResult r = RunCli({"batch", g.entry.string(), g.entry.string(), "--max-memory",
                                    "16", "--threads", threads, "--out", (dir / "out").string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::vector<TableRow> rows = ReadTable(dir / "out" / "batch.h5");
    ASSERT_EQ(rows.size(), 2u);
    for (const TableRow& row : rows) {
      EXPECT_NE(row.error.find(g.entry.string() + ": ran out of memory in the "), std::string::npos)
          << row.error;
      EXPECT_NE(row.error.find(" stage: the process is bounded to 64 MiB (4 x --max-memory, in "
                               "each worker process)"),
                std::string::npos)
          << row.error;
    }
  }
  const CommandResult in_process =
      RunCli({"batch", g.entry.string(), "--max-memory", "16", "--threads", "1", "--in-process",
              "--out", (dir / "out").string()});
  ASSERT_EQ(in_process.exit_code, 0) << in_process.output;
  EXPECT_NE(ReadTable(dir / "out" / "batch.h5")[0].error.find(
                " stage: the process is bounded to 64 MiB (4 x --max-memory x 1 threads)"),
            std::string::npos);
  const CommandResult tiny = RunCli({"batch", g.entry.string(), "--max-memory", "1", "--threads",
                                     "1", "--in-process", "--out", (dir / "out").string()});
  EXPECT_EQ(tiny.exit_code, 1) << tiny.output;
  EXPECT_NE(tiny.output.find("archimedes: error: batch: ran out of memory outside the assemblies' stages: the "
                             "process is bounded to 4 MiB"),
            std::string::npos)
      << tiny.output;
  const CommandResult enough = RunCli({"batch", g.entry.string(), "--threads", "1", "--out", (dir / "out").string()});
  ASSERT_EQ(enough.exit_code, 0) << enough.output;
  EXPECT_EQ(ReadTable(dir / "out" / "batch.h5")[0].error, "");
}

TEST(Batch, ResumeAfterAKillLosesAndDuplicatesNothing) {
  ScratchDir dir;
  const int count = 30;
  const fs::path manifest = WriteManifest(dir, count);
  const fs::path out = dir / "out";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    setpgid(0, 0);
    execl(ARCHIMEDES_CLI_PATH, ARCHIMEDES_CLI_PATH, "batch", "--manifest", manifest.c_str(), "--out",
          out.c_str(), "--threads", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill the batch (supervisor and worker) once a few assemblies are complete.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  auto complete = [&] {
    int n = 0;
    if (!fs::exists(out / "assemblies")) return 0;
    for (const auto& e : fs::directory_iterator(out / "assemblies")) n += fs::exists(e.path() / "row.json");
    return n;
  };
  while (complete() < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(-child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  const int before = complete();
  ASSERT_GE(before, 2);
  ASSERT_LT(before, count) << "the batch finished before it could be killed";
  EXPECT_FALSE(fs::exists(out / "batch.h5"));
  // A killed run's batch file under construction, left whatever the moment of the kill.
  pid_t dead = 4000000;
  while (kill(dead, 0) == 0 || errno != ESRCH) ++dead;
  testing::WriteFile(out / (".batch.h5." + std::to_string(dead) + ".tmp"), "partial");
  // And an assembly's marker under construction: the kill came before it was in place (the
  // last assembly was not reached).
  fs::create_directories(out / "assemblies" / ("stack_" + std::to_string(count)));
  testing::WriteFile(out / "assemblies" / ("stack_" + std::to_string(count)) /
                         ("..running." + std::to_string(dead) + ".tmp"),
                     "runn");

  const CommandResult r = RunCli({"batch", "--manifest", manifest.string(), "--out", out.string(), "--resume"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(std::to_string(count) + " assemblies (" + std::to_string(before) + " already complete), " +
                          std::to_string(count) + " planned, 0 failed"),
            std::string::npos)
      << r.output;
  const std::vector<TableRow> rows = ReadTable(out / "batch.h5");
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(count));
  std::map<std::string, int> seen;
  for (int k = 0; k < count; ++k) {
    EXPECT_EQ(rows[k].error, "");
    EXPECT_EQ(rows[k].count_linear, std::to_string(1ull << k)) << rows[k].id;  // a tower of k + 1
    ++seen[rows[k].id];
  }
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(count));
  EXPECT_EQ(Groups(out / "batch.h5").size(), static_cast<std::size_t>(count + 1));
  for (const auto& e : fs::directory_iterator(out / "assemblies")) {
    EXPECT_FALSE(fs::exists(e.path() / ".running")) << e.path();
  }
  // The killed runs' temporaries (batch files under construction, results being written) are
  // gone.
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    EXPECT_FALSE(e.path().extension() == ".tmp") << e.path();
  }
}

TEST(Batch, BadArgumentsExitOne) {
  ScratchDir dir;
  CommandResult r = RunCli({"batch", "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no input: give INPUT... or --manifest FILE"), std::string::npos) << r.output;
  testing::WriteFile(dir / "empty.txt", "# nothing\n\n");
  r = RunCli({"batch", "--manifest", (dir / "empty.txt").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("empty.txt: the manifest lists no input"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace archimedes

namespace archimedes {
namespace {

TEST(Family, EnclosurePlatformLineAndDivergences) {
  ScratchDir dir;
  const auto g = datasets::GenerateEnclosureFamily(dir / "family");
  const CommandResult r = RunCli({"family", g.entry.string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Every variant keeps the base's first seven steps: the base, its standoffs, its walls.
  EXPECT_NE(r.output.find("platform   7 shared steps: base_01 standoff_02 standoff_03 standoff_04 "
                          "standoff_05 wall_07 wall_08"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("fan                assemblable, cost 2 (+0); leaves the base at step 9: fan_10 instead of lid_09"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("battery            assemblable, cost 2 (+0); leaves the base at step 8: battery_10 instead of board_06"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("open               assemblable, cost 2 (+0); leaves the base at step 9: (ends) instead of lid_09"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("connector          assemblable, cost 2 (+0); leaves the base at step 8: "
                          "board_with_connector_06 instead of board_06"),
            std::string::npos)
      << r.output;
  const fs::path h5 = dir / "out" / "family.h5";
  EXPECT_EQ(testing::ReadStrings(h5, "/family/platform"),
            (std::vector<std::string>{"base_01", "standoff_02", "standoff_03", "standoff_04", "standoff_05",
                                      "wall_07", "wall_08"}));
  EXPECT_EQ(testing::ReadStrings(h5, "/family/variant"),
            (std::vector<std::string>{"base", "fan", "battery", "open", "connector", "fan-and-battery"}));
  EXPECT_EQ(testing::ReadDoubles(h5, "/family/divergence"), (std::vector<double>{-1, 8, 7, 8, 7, 7}));
  // The family file describes its datasets as result.h5 does.
  for (const char* path : {"/assemblies", "/family/platform", "/family/variant", "/family/sequence",
                           "/family/divergence", "/family/cost_change"}) {
    EXPECT_FALSE(testing::ReadStringAttribute(h5, std::string(path) + "/description").empty()) << path;
  }
  EXPECT_EQ(testing::ReadStrings(h5, "/family/sequence")[0],
            "base_01 standoff_02 standoff_03 standoff_04 standoff_05 wall_07 wall_08 board_06 lid_09");
  EXPECT_EQ(ReadTable(h5).size(), 6u);
  EXPECT_EQ(testing::ReadStringAttribute(h5, "/open/sequences/count_linear"),
            testing::ReadStringAttribute(dir / "out" / "assemblies" / "open" / "result.h5", "/sequences/count_linear"));
  EXPECT_TRUE(fs::exists(dir / "out" / "family.html"));
}

// Files and parts whose names hold spaces: a variant adds "cooling fan.obj" with its gripper
// and replaces the board by "main board.obj" (the same board); the variant's .asm and .anf quote them, it
// plans, and its sequence names them.
TEST(Family, NamesWithSpacesInVariants) {
  ScratchDir dir;
  const auto g = datasets::GenerateEnclosureFamily(dir / "family");
  fs::copy_file(dir / "family" / "options" / "fan.obj", dir / "family" / "options" / "cooling fan.obj");
  fs::copy_file(dir / "family" / "base" / "board.obj", dir / "family" / "options" / "main board.obj");
  testing::WriteFile(dir / "family" / "spaces.json", R"({
  "base": "base/enclosure.asm",
  "variants": [
    {"name": "cooled", "add": [{"file": "options/cooling fan.obj", "gripper": "vacuum",
                                "pose": [1, 0, 0, 40, 0, 1, 0, 20, 0, 0, 1, 17, 0, 0, 0, 1]}],
     "replace": {"board_06": "options/main board.obj"}}
  ]
}
)");
  const CommandResult r = RunCli({"family", (dir / "family" / "spaces.json").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<TableRow> rows = ReadTable(dir / "out" / "family.h5");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].error, "");
  EXPECT_EQ(rows[1].feasible, 1);
  EXPECT_EQ(rows[1].parts, 10);
  const std::string sequence = testing::ReadStrings(dir / "out" / "family.h5", "/family/sequence")[1];
  EXPECT_NE(sequence.find("\"cooling fan_10\""), std::string::npos) << sequence;
  EXPECT_NE(sequence.find("\"main board_06\""), std::string::npos) << sequence;
  const std::vector<std::string> names = testing::ReadStrings(dir / "out" / "family.h5", "/cooled/parts/name");
  EXPECT_NE(std::find(names.begin(), names.end(), "cooling fan_10"), names.end());
}

TEST(Family, BadFamilyFilesNameTheLine) {
  ScratchDir dir;
  const auto g = datasets::GenerateEnclosureFamily(dir / "family");
  testing::WriteFile(dir / "family" / "bad.json",
                     "{\n  \"base\": \"base/enclosure.asm\",\n  \"variants\": [\n    {\"name\": \"x\", \"remove\": [\"lid_99\"]}\n  ]\n}\n");
  CommandResult r = RunCli({"family", (dir / "family" / "bad.json").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("bad.json:4: variant 'x': the base has no part 'lid_99'"), std::string::npos) << r.output;
  testing::WriteFile(dir / "family" / "typo.json",
                     "{\n  \"base\": \"base/enclosure.asm\",\n  \"variants\": [\n    {\"name\": \"y\", \"ad\": []}\n  ]\n}\n");
  r = RunCli({"family", (dir / "family" / "typo.json").string(), "--out", (dir / "out2").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("typo.json:4: variant 'y': unknown key 'ad'"), std::string::npos) << r.output;
  testing::WriteFile(dir / "family" / "baseless.json", "{\n  \"variants\": [{\"name\": \"z\", \"input\": \"x.stp\"}]\n}\n");
  r = RunCli({"family", (dir / "family" / "baseless.json").string(), "--out", (dir / "out4").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("baseless.json:1: the family file names no \"base\""), std::string::npos) << r.output;
  testing::WriteFile(dir / "family" / "broken.json", "{\n  \"variants\": [\n");
  r = RunCli({"family", (dir / "family" / "broken.json").string(), "--out", (dir / "out3").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("broken.json:3: not valid JSON"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace archimedes

namespace archimedes {
namespace {

TEST(BatchMpi, TwoRanksOnLocalhostEqualOneProcess) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun is not installed (Debian openmpi-bin)";
  ScratchDir dir;
  testing::WriteFile(dir / "corrupt.stp", "not STEP\n");
  datasets::GeneratePinsOnPlate(dir / "pins", 3);
  datasets::GeneratePinsThroughPlateAndCap(dir / "cap", 2);
  const fs::path manifest =
      WriteManifest(dir, 6, {"pins/pins_on_plate.asm", "cap/pins_plate_cap.asm", "corrupt.stp", "missing.stp"});
  const CommandResult single = RunCli({"batch", "--manifest", manifest.string(), "--out", (dir / "one").string()});
  ASSERT_EQ(single.exit_code, 0) << single.output;
  const std::string command = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 " ARCHIMEDES_CLI_PATH
                              " batch --mpi --threads 1 --manifest " + manifest.string() + " --out " +
                              (dir / "two").string() + " > " + (dir / "mpi.log").string() + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream log(dir / "mpi.log");
  const std::string output((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  if (output.find("built without MPI") != std::string::npos) GTEST_SKIP() << "built without MPI";
  ASSERT_EQ(WEXITSTATUS(status), 0) << output;
  EXPECT_NE(output.find("10 assemblies (0 already complete), 8 planned, 2 failed"), std::string::npos) << output;
  const std::vector<TableRow> one = ReadTable(dir / "one" / "batch.h5");
  const std::vector<TableRow> two = ReadTable(dir / "two" / "batch.h5");
  ASSERT_EQ(one.size(), 10u);
  EXPECT_EQ(one, two);
  EXPECT_EQ(Groups(dir / "one" / "batch.h5"), Groups(dir / "two" / "batch.h5"));
  // Both ranks took work, and between them every input once.
  std::map<std::string, int> taken;
  for (int rank : {0, 1}) {
    std::ifstream ids(dir / "two" / "ranks" / ("rank-" + std::to_string(rank) + ".txt"));
    for (std::string id; std::getline(ids, id);) ++taken[id];
  }
  EXPECT_EQ(taken.size(), 10u);
  for (const auto& [id, n] : taken) EXPECT_EQ(n, 1) << id;
}

}  // namespace
}  // namespace archimedes
