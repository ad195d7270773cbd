// The command line as a user runs it: exit codes, messages, and what is (not) written.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "archimedes/datasets/generators.h"
#include "archimedes/datasets/primitives.h"
#include "test_support.h"

namespace archimedes {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunCli;
using testing::ScratchDir;
using testing::WriteFile;

constexpr const char* kIdentity = "1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1";

// Runs `plan INPUT --out DIR/out` and checks the contract for bad input: exit 1, the message,
// and no result.h5 nor temporary file left behind.
void ExpectBadInput(const fs::path& input, const ScratchDir& dir, const std::string& message) {
  const CommandResult r = RunCli({"plan", input.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("archimedes: error: " + message), std::string::npos)
      << "expected: " << message << "\nactual:   " << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "result.h5"));
  if (fs::exists(dir / "out")) {
    EXPECT_TRUE(fs::is_empty(dir / "out"));
  }
}

fs::path WriteCube(const ScratchDir& dir, const std::string& name = "cube.stl") {
  datasets::WriteMesh(datasets::BoxMesh(Vec3::Zero(), Vec3::Ones()), dir / name,
                      datasets::MeshFormat::kStlAscii);
  return dir / name;
}

// Three unit cubes stacked at 1e20 (a mesh in the wrong unit): single precision cannot place
// them (contacts vanished at 1e19, Embree aborted at 1.8e18), so it is an error naming the part,
// and the .anf units line it suggests plans the stack.
TEST(CliBadInput, CoordinatesBeyondSinglePrecisionAreAnErrorWithTheRemedy) {
  ScratchDir dir;
  fs::create_directories(dir / "stack");
  for (int k = 0; k < 3; ++k) {
    datasets::WriteMesh(datasets::BoxMesh(Vec3(0, 0, k) * 1e20, Vec3(1, 1, k + 1) * 1e20),
                        dir / "stack" / fmt::format("cube{}.obj", k), datasets::MeshFormat::kObj);
  }
  ExpectBadInput(dir / "stack", dir,
                 (dir / "stack" / "cube0.obj").string() + ": part 'cube0': vertex ");
  const CommandResult r = RunCli({"plan", (dir / "stack").string(), "--out", (dir / "out").string()});
  EXPECT_NE(r.output.find("has a coordinate of 1e+20 mm, beyond the +-1e+15 the geometry kernels"), std::string::npos) << r.output;
  WriteFile(dir / "stack" / "stack.anf", "units km 1e-6\n");
  const CommandResult fixed = RunCli({"plan", (dir / "stack").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(fixed.exit_code, 0) << fixed.output;
  EXPECT_NE(fixed.output.find("  contacts   2 patches between 2 liaison pairs"), std::string::npos) << fixed.output;
  EXPECT_NE(fixed.output.find("  sequences  feasible; linear 4, trees 2"), std::string::npos) << fixed.output;
}

TEST(CliBadInput, MissingFile) {
  ScratchDir dir;
  ExpectBadInput(dir / "nothing.stp", dir, (dir / "nothing.stp").string() + ": no such file or directory");
}

TEST(CliBadInput, UnreadablePartFile) {
  ScratchDir dir;
  fs::create_directories(dir / "cube.stl");  // a directory where a mesh file is expected
  WriteFile(dir / "a.asm", std::string("cube.stl ") + kIdentity + "\n");
  ExpectBadInput(dir / "a.asm", dir, (dir / "cube.stl").string() + ": is a directory, expected a file");
}

TEST(CliBadInput, UnsupportedFormat) {
  ScratchDir dir;
  WriteFile(dir / "model.xyz", "1 2 3\n");
  ExpectBadInput(dir / "model.xyz", dir,
                 (dir / "model.xyz").string() + ": unsupported input format '.xyz'");
  WriteFile(dir / "b.asm", std::string("part.xyz ") + kIdentity + "\n");
  WriteFile(dir / "part.xyz", "1 2 3\n");
  ExpectBadInput(dir / "b.asm", dir,
                 (dir / "part.xyz").string() + ": unsupported part file format '.xyz'");
}

TEST(CliBadInput, EmptyMesh) {
  ScratchDir dir;
  WriteFile(dir / "empty.obj", "# no faces\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  WriteFile(dir / "a.asm", std::string("empty.obj ") + kIdentity + "\n");
  ExpectBadInput(dir / "a.asm", dir, (dir / "empty.obj").string() + ": ");
  const CommandResult r = RunCli({"plan", (dir / "a.asm").string(), "--out", (dir / "out").string()});
  EXPECT_NE(r.output.find("no triangles"), std::string::npos) << r.output;
}

TEST(CliBadInput, NanCoordinateNamesTheLine) {
  ScratchDir dir;
  WriteFile(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 NaN 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n");
  WriteFile(dir / "a.asm", std::string("bad.obj ") + kIdentity + "\n");
  ExpectBadInput(dir / "a.asm", dir,
                 (dir / "bad.obj").string() + ":3: coordinate 'NaN' is not a finite number");
}

TEST(CliBadInput, InfiniteOrNonRigidPoseNamesTheLine) {
  ScratchDir dir;
  WriteCube(dir);
  WriteFile(dir / "a.asm", std::string("# scaled\ncube.stl ") + kIdentity + "\ncube.stl 1 0 0 0  0 1.5 0 0  0 0 1 0  0 0 0 1\n");
  ExpectBadInput(dir / "a.asm", dir, (dir / "a.asm").string() + ":3: the pose of 'cube.stl' is not rigid");
  WriteFile(dir / "b.asm", "cube.stl 1 0 0 0  0 1 0 0  0 0 1 -inf  0 0 0 1\n");
  ExpectBadInput(dir / "b.asm", dir, (dir / "b.asm").string() + ":1: pose entry m23 is -inf: not finite");
  WriteFile(dir / "c.asm", "cube.stl -1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1\n");
  ExpectBadInput(dir / "c.asm", dir, (dir / "c.asm").string() + ":1: the pose of 'cube.stl' is not rigid: its rotation part is a mirror");
}

TEST(CliBadInput, DuplicateInstanceNames) {
  ScratchDir dir;
  fs::create_directories(dir / "parts");
  datasets::WriteMesh(datasets::BoxMesh(Vec3::Zero(), Vec3::Ones()), dir / "parts" / "gear.stl",
                      datasets::MeshFormat::kStlAscii);
  datasets::WriteMesh(datasets::BoxMesh(Vec3(2, 0, 0), Vec3(3, 1, 1)), dir / "parts" / "gear.ply",
                      datasets::MeshFormat::kPly);
  ExpectBadInput(dir / "parts", dir, (dir / "parts").string() + ": duplicate instance name 'gear'");
}

TEST(CliBadInput, AnfUnknownPartWrongArityZeroDirection) {
  ScratchDir dir;
  WriteCube(dir);
  WriteFile(dir / "a.asm", std::string("cube.stl ") + kIdentity + "\ncube.stl " +
                               "1 0 0 0  0 1 0 0  0 0 1 1  0 0 0 1\n");
  const std::string anf = (dir / "a.anf").string();
  WriteFile(dir / "a.anf", "units mm 1\npressfit cube_01 bolt 0 0 1\n");
  ExpectBadInput(dir / "a.asm", dir, anf + ":2: unknown part 'bolt' (parts: cube_01, cube_02)");
  WriteFile(dir / "a.anf", "# fits\npressfit cube_01 cube_02 0 0\n");
  ExpectBadInput(dir / "a.asm", dir, anf + ":2: 'pressfit' takes 5 fields, found 4");
  WriteFile(dir / "a.anf", "\n\nthreaded cube_01 cube_02 0 0 0\n");
  ExpectBadInput(dir / "a.asm", dir, anf + ":3: zero direction (0 0 0)");
  // An explicit --anf is used instead of the sibling.
  WriteFile(dir / "good.anf", "pressfit cube_02 cube_01 0 0 -1\n");
  const CommandResult r = RunCli({"plan", (dir / "a.asm").string(), "--anf",
                                  (dir / "good.anf").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("declarations 1 fits"), std::string::npos) << r.output;
}

TEST(CliBadInput, GarbageStepLeavesNoResult) {
  ScratchDir dir;
  WriteFile(dir / "garbage.stp", "ISO-10303-21;\nthis is not a STEP file\n\x01\x02\x03 garbage\n");
  ExpectBadInput(dir / "garbage.stp", dir, (dir / "garbage.stp").string() + ": not a readable STEP file");
  // An earlier result in the output directory is not touched by a failed run.
  WriteFile(dir / "out" / "result.h5", "earlier result");
  const CommandResult r = RunCli({"plan", (dir / "garbage.stp").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(fs::file_size(dir / "out" / "result.h5"), 14u);
}

// An --out that cannot be written is exit 1 before any work: a file where the directory
// should be (as root, permissions would not stop a write).
TEST(CliBadInput, UnwritableOutputFailsBeforePlanning) {
  ScratchDir dir;
  const auto g = datasets::GenerateBlockStack(dir / "in", 2);
  WriteFile(dir / "taken", "a file, not a directory\n");
  for (const fs::path& out : {dir / "taken", dir / "taken" / "out"}) {
    const CommandResult r = RunCli({"plan", g.entry.string(), "--out", out.string()});
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("archimedes: error: " + out.string() + ": cannot create the output directory"),
              std::string::npos)
        << r.output;
    EXPECT_EQ(r.output.find("archimedes plan:"), std::string::npos) << r.output;  // no summary: nothing ran
  }
  const CommandResult batch = RunCli({"batch", g.entry.string(), "--out", (dir / "taken").string()});
  EXPECT_EQ(batch.exit_code, 1) << batch.output;
  if (getuid() != 0) {
    fs::create_directories(dir / "read-only");
    fs::permissions(dir / "read-only", fs::perms::owner_read | fs::perms::owner_exec);
    const CommandResult r = RunCli({"plan", g.entry.string(), "--out", (dir / "read-only").string()});
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot write into the output directory"), std::string::npos) << r.output;
    fs::permissions(dir / "read-only", fs::perms::owner_all);
  }
}

// A .anf saved with a UTF-8 byte-order mark reads as without; a part listed twice in one
// place is a warning that says so, and the proof names the pair; result.h5 keeps the input
// both as given and absolute.
TEST(CliWarnings, ByteOrderMarkDuplicatePartAndAbsoluteInput) {
  ScratchDir dir;
  const auto g = datasets::GenerateBlockStack(dir / "in", 2);
  WriteFile(dir / "in" / "stack.anf", "\xEF\xBB\xBFgripper vacuum block\n");
  CommandResult r = RunCli({"plan", g.entry.string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warnings   0"), std::string::npos) << r.output;
  WriteFile(dir / "in" / "stack.asm", testing::ReadFile(g.entry) + "block.stl  1 0 0 0  0 1 0 0  0 0 1 1  0 0 0 1\n");
  r = RunCli({"plan", g.entry.string(), "--out", (dir / "dup").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: parts 'block_02' (" + (dir / "in" / "block.stl").string() +
                          ") and 'block_03' (" + (dir / "in" / "block.stl").string() +
                          ") are the same mesh in the same place: one of them is a duplicate"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("sequences  NOT feasible"), std::string::npos) << r.output;
  EXPECT_NE(testing::ReadFile(dir / "dup" / "plan.txt").find("# block_02 and block_03: block_03 lies wholly inside block_02"),
            std::string::npos);
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.path());
  r = RunCli({"plan", "in/stack.asm", "--out", "relative"});
  fs::current_path(cwd);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(testing::ReadStringAttribute(dir / "relative" / "result.h5", "input"), (dir / "in" / "stack.asm").string());
  EXPECT_EQ(testing::ReadStringAttribute(dir / "relative" / "result.h5", "input_as_given"), "in/stack.asm");
}

// A STEP file with lines deleted anywhere (references left dangling, entities cut in two),
// or cut short and closed again, is exit 1 naming the file, never a signal and never a
// smaller product planned as if whole.
TEST(CliBadInput, DamagedStepIsAnInputError) {
  ScratchDir dir;
  const auto g = datasets::GenerateBoltedPlates(dir / "in");
  const std::string text = testing::ReadFile(g.entry);
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = text.find('\n', at);
    lines.push_back(text.substr(at, end - at));
    at = end == std::string::npos ? text.size() : end + 1;
  }
  const std::size_t n = lines.size();
  int cases = 0;
  for (const int fraction : {2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 15, 20}) {
    std::string damaged;
    for (std::size_t i = 0; i < n; ++i) {
      if (i + 1 < n / fraction || i + 1 > n / fraction + 5) damaged += lines[i] + "\n";
    }
    const fs::path file = dir / fmt::format("deleted-{}.stp", fraction);
    WriteFile(file, damaged);
    ExpectBadInput(file, dir, file.string() + ": ");
    ++cases;
  }
  for (const int percent : {30, 60, 90}) {
    std::string cut;
    for (std::size_t i = 0; i < n * percent / 100; ++i) cut += lines[i] + "\n";
    const fs::path file = dir / fmt::format("cut-{}.stp", percent);
    WriteFile(file, cut + "ENDSEC;\nEND-ISO-10303-21;\n");
    ExpectBadInput(file, dir, file.string() + ": the STEP file is damaged or cut short: ");
    ++cases;
  }
  EXPECT_EQ(cases, 15);
}

// AS1 with six lines deleted at a fifth of the file crashed inside OpenCASCADE's reader
// (SIGSEGV in StepGeom_CartesianPoint::NbCoordinates): now exit 1 with a message.
TEST(CliBadInput, As1WithLinesDeletedIsAnInputErrorNotACrash) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  ScratchDir dir;
  const std::string text = testing::ReadFile(shared / "step" / "as1-oc-214.stp");
  const auto n = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  std::string damaged;
  std::size_t line = 0;
  for (std::size_t at = 0; at < text.size(); ++line) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    if (line + 1 < n / 5 || line + 1 > n / 5 + 5) damaged += text.substr(at, end - at) + "\n";
    at = end + 1;
  }
  WriteFile(dir / "as1-damaged.stp", damaged);
  ExpectBadInput(dir / "as1-damaged.stp", dir,
                 (dir / "as1-damaged.stp").string() + ": the STEP file is damaged or cut short: ");
}

// A mesh whose header promises more than the file holds is an error at once (Assimp would
// reserve for 353535235358 vertices: assimp-testmodels' invalid/OutOfMemory.off), and a run
// past its memory bound (4 x --max-memory, the whole process) is exit 1 with a message.
TEST(CliBadInput, RunawayMeshesAndTheMemoryBound) {
  ScratchDir dir;
  WriteFile(dir / "runaway.off", "OFF\n353535235358 6 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  ExpectBadInput(dir / "runaway.off", dir,
                 (dir / "runaway.off").string() +
                     ":2: the header declares 353535235358 vertices and 6 faces, but only 4 lines follow it");
  const auto g = datasets::GenerateBlockStack(dir / "in", 3);
  const CommandResult r = RunCli({"plan", g.entry.string(), "--max-memory", "1", "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("archimedes: error: " + g.entry.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("out of memory"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bounded to 4 MiB (4 x --max-memory)"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "result.h5"));
}

// A run unit that cannot take STEP's millimetres is an error at the .anf line that named it.
TEST(CliBadInput, UnknownUnitIsReportedAtItsAnfLine) {
  ScratchDir dir;
  const auto g = datasets::GenerateShaftInBore(dir / "in");
  WriteFile(dir / "units.anf", "# the unit\nunits furlong 1.0\n");
  const CommandResult r = RunCli({"plan", g.entry.string(), "--anf", (dir / "units.anf").string(), "--out",
                                  (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("archimedes: error: " + (dir / "units.anf").string() +
                          ":2: 'furlong' is not a length unit Archimedes knows"),
            std::string::npos)
      << r.output;
}

TEST(CliBadInput, UsageErrorsExitOne) {
  EXPECT_EQ(RunCli({"plan"}).exit_code, 1);
  EXPECT_EQ(RunCli({"plan", "x.asm", "--no-such-option"}).exit_code, 1);
  EXPECT_EQ(RunCli({"frobnicate"}).exit_code, 1);
  const CommandResult help = RunCli({"plan", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("--tessellation-tolerance"), std::string::npos);
}

TEST(CliWarnings, DegenerateOpenAndInterpenetratingRunOnWithCounts) {
  ScratchDir dir;
  TriangleMesh box = datasets::BoxMesh(Vec3::Zero(), Vec3::Ones());
  box.triangles.push_back({0, 1, 1});
  box.triangles.push_back({2, 2, 2});
  datasets::WriteMesh(box, dir / "in" / "degenerate.obj", datasets::MeshFormat::kObj);
  TriangleMesh open = datasets::BoxMesh(Vec3(3, 0, 0), Vec3(4, 1, 1));
  open.triangles.pop_back();
  datasets::WriteMesh(open, dir / "in" / "open.obj", datasets::MeshFormat::kObj);
  datasets::WriteMesh(datasets::BoxMesh(Vec3(0.75, 0.25, 0.25), Vec3(2, 0.75, 0.75)),
                      dir / "in" / "stuck.obj", datasets::MeshFormat::kObj);
  const CommandResult r = RunCli({"plan", (dir / "in").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: part 'degenerate' (" + (dir / "in" / "degenerate.obj").string() +
                          "): dropped 2 degenerate triangles of 14"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("warning: part 'open' (" + (dir / "in" / "open.obj").string() +
                          "): the mesh is open (3 boundary edges)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("warning: parts 'degenerate' and 'stuck' interpenetrate by up to 0.25 mm"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("interpenetrating pairs without a declared fit: 1"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out" / "result.h5"));
  const auto codes = testing::ReadStrings(dir / "out" / "result.h5", "/validation/warning_code");
  EXPECT_EQ(codes, (std::vector<std::string>{"degenerate-triangles", "open-mesh", "interpenetration"}));
}

TEST(CliPlan, PatternWheelWritesPartsAndHeader) {
  ScratchDir dir;
  const auto generated = datasets::GeneratePatternWheel(dir / "pw");
  const CommandResult r = RunCli({"plan", generated.entry.string(), "--out", (dir / "out").string(),
                                  "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path h5 = dir / "out" / "result.h5";
  EXPECT_EQ(testing::ReadStrings(h5, "/parts/name"), generated.part_names);
  EXPECT_EQ(testing::ReadStringAttribute(h5, "format"), "archimedes-result");
  EXPECT_EQ(testing::ReadStringAttribute(h5, "units"), "inch");
  EXPECT_EQ(testing::ReadStringAttribute(h5, "input"), generated.entry.string());
  EXPECT_NE(testing::ReadStringAttribute(h5, "parameters").find("\"contact_tolerance\""),
            std::string::npos);
  std::vector<unsigned long long> shape;
  const auto transforms = testing::ReadDoubles(h5, "/parts/transform", &shape);
  EXPECT_EQ(shape, (std::vector<unsigned long long>{13, 4, 4}));
  EXPECT_NEAR(transforms[16 * 1 + 3], 0.305, 1e-12);  // alpin_02 at x = 0.305 in
  EXPECT_EQ(testing::ReadDoubles(h5, "/parts/bounds", &shape).size(), 13u * 6u);
  EXPECT_EQ(testing::ReadStrings(h5, "/timings/name"),
            (std::vector<std::string>{"load", "validate", "removability", "sequences", "write", "total"}));
  EXPECT_EQ(testing::ReadNumberAttribute(h5, "format_version"), 6);
  // Nothing else (no temporary file) is left in the output directory.
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir / "out")) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"plan.txt", "report.html", "result.h5"}));
}

// result.h5 describes itself: every dataset says what it holds (axes in order), and every
// dataset of a physical quantity its units (the run's unit, its square, s, or 1 for unit
// vectors); the layout and docs/result-h5.md name the same paths.
TEST(CliPlan, EveryDatasetHasADescriptionAndEveryQuantityItsUnits) {
  ScratchDir dir;
  const auto wheel = datasets::GeneratePatternWheel(dir / "pw");
  const auto pins = datasets::GeneratePinsInPlate(dir / "pins", 2, false);  // interpenetrations
  const auto bolted = datasets::GenerateBoltedPlates(dir / "bolted");       // inferred fits
  const std::string docs = testing::ReadFile(testing::SourceDir() / "docs" / "result-h5.md");
  std::set<std::string> seen;
  for (const fs::path& input : {wheel.entry, pins.entry, bolted.entry}) {
    const fs::path out = dir / ("out-" + input.stem().string());
    const CommandResult r = RunCli({"plan", input.string(), "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const fs::path h5 = out / "result.h5";
    const std::string unit = testing::ReadStringAttribute(h5, "units");
    for (const std::string& path : testing::DatasetPaths(h5)) {
      seen.insert(path);
      EXPECT_FALSE(testing::ReadStringAttribute(h5, path + "/description").empty()) << path;
      EXPECT_NE(docs.find("| `" + path + "` |"), std::string::npos) << path << " is not in docs/result-h5.md";
      const std::string leaf = path.substr(path.rfind('/') + 1);
      static const std::set<std::string> lengths = {"bounds", "deflection", "part_tolerance", "interpenetration_depth",
                                                   "radius", "centroid", "point", "axis_point", "interference"};
      std::string expected_units;  // what the dataset's name says it must carry
      if (lengths.contains(leaf)) expected_units = unit;
      if (leaf.ends_with("area")) expected_units = unit + "^2";
      if (leaf == "seconds") expected_units = "s";
      if (leaf == "normal" || leaf == "normals" || leaf == "direction" || path == "/directions") expected_units = "1";
      if (!expected_units.empty()) {
        EXPECT_EQ(testing::ReadStringAttribute(h5, path + "/units"), expected_units) << path;
      }
      if (leaf == "name" || leaf == "pairs" || path == "/blocking") {
        EXPECT_FALSE(testing::HasAttribute(h5, path, "units")) << path;
      }
    }
  }
  // The three runs between them write the datasets that carry units.
  for (const char* path : {"/validation/interpenetration_area", "/declarations/inferred/interference",
                           "/declarations/tool_operations/point", "/contacts/normal_area", "/timings/seconds"}) {
    EXPECT_TRUE(seen.contains(path)) << path;
  }
}

TEST(CliPlan, As1StepWritesEighteenNamedParts) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  ScratchDir dir;
  const CommandResult r = RunCli({"plan", (shared / "step" / "as1-oc-214.stp").string(), "--out",
                                  (dir / "as1").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto names = testing::ReadStrings(dir / "as1" / "result.h5", "/parts/name");
  ASSERT_EQ(names.size(), 18u);
  EXPECT_EQ(names.front(), "nut_01");
  EXPECT_NE(std::find(names.begin(), names.end(), "plate_11"), names.end());
  const auto sources = testing::ReadStrings(dir / "as1" / "result.h5", "/parts/source");
  for (const auto& s : sources) EXPECT_NE(s.find("as1-oc-214.stp"), std::string::npos);
  EXPECT_EQ(testing::ReadStringAttribute(dir / "as1" / "result.h5", "units"), "mm");
  // The removability stage: contacts, the default directions, and the blocking relation.
  std::vector<unsigned long long> shape;
  const fs::path h5 = dir / "as1" / "result.h5";
  const auto pairs = testing::ReadDoubles(h5, "/contacts/pairs", &shape);
  ASSERT_EQ(shape.size(), 2u);
  EXPECT_GT(shape[0], 18u);  // every part touches something, most several
  for (std::size_t i = 0; i < pairs.size(); i += 2) EXPECT_LT(pairs[i], pairs[i + 1]);
  const auto types = testing::ReadStrings(h5, "/contacts/type");
  EXPECT_EQ(types.size(), shape[0]);
  EXPECT_NE(std::find(types.begin(), types.end(), "cylinder-cylinder"), types.end());  // bolts
  EXPECT_NE(std::find(types.begin(), types.end(), "plane-plane"), types.end());
  const auto directions = testing::ReadDoubles(h5, "/directions", &shape);
  ASSERT_EQ(shape.size(), 2u);
  EXPECT_GE(shape[0], 26u);
  const auto blocking = testing::ReadDoubles(h5, "/blocking", &shape);
  EXPECT_EQ(shape, (std::vector<unsigned long long>{shape[0], 18, 18}));
  for (std::size_t d = 0; d < shape[0]; ++d) {
    for (std::size_t a = 0; a < 18; ++a) EXPECT_EQ(blocking[(d * 18 + a) * 18 + a], 0.0);
  }
}

TEST(CliPlan, DirectionsOptionChoosesTheSet) {
  ScratchDir dir;
  const auto generated = datasets::GenerateBlockStack(dir / "stack", 3);
  for (const auto& [option, count] : std::vector<std::pair<std::string, unsigned long long>>{
           {"axes", 6}, {"default", 26}, {"30", 56}}) {
    const CommandResult r = RunCli({"plan", generated.entry.string(), "--out",
                                    (dir / option).string(), "--directions", option});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::vector<unsigned long long> shape;
    testing::ReadDoubles(dir / option / "result.h5", "/directions", &shape);
    EXPECT_EQ(shape[0], count) << option;
    // Three stacked cubes: along each axis direction exactly the vertical neighbours block.
    const auto blocking = testing::ReadDoubles(dir / option / "result.h5", "/blocking", &shape);
    EXPECT_EQ(blocking[(4 * 3 + 0) * 3 + 1], 1.0);  // +z: bottom blocked by middle
    EXPECT_EQ(blocking[(4 * 3 + 0) * 3 + 2], 1.0);  // and by the top, further along
    EXPECT_EQ(blocking[(4 * 3 + 2) * 3 + 0], 0.0);  // the top leaves upward
    EXPECT_EQ(blocking[(0 * 3 + 1) * 3 + 0], 0.0);  // +x: sliding sideways is free
  }
  const CommandResult bad = RunCli({"plan", generated.entry.string(), "--directions", "many"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("--directions: 'many' is not axes, default, or a number"), std::string::npos)
      << bad.output;
}

TEST(CliPlan, EveryStepFileInSharedLoads) {
  ARCHIMEDES_REQUIRE_SHARED(shared);
  const std::map<std::string, std::size_t> expected = {
      {"as1-oc-214.stp", 18}, {"as1-tu-203.stp", 18}, {"trj6_as1-hc-214.stp", 18},
      {"dm1-oc-214.stp", 7}, {"trj3_s1-ct-214.stp", 11}};
  for (const auto& [file, parts] : expected) {
    ScratchDir dir;
    const CommandResult r = RunCli({"plan", (shared / "step" / file).string(), "--out", dir.path().string()});
    ASSERT_EQ(r.exit_code, 0) << file << "\n" << r.output;
    EXPECT_EQ(testing::ReadStrings(dir / "result.h5", "/parts/name").size(), parts) << file;
  }
}

// Two square chain links passing through each other's holes, standing on a plate: no
// translation separates the links, so there is no plan; declared a purchased unit, the chain
// is one part and goes onto the plate.
TEST(Cli, PurchasedUnitIsPlannedAsOnePart) {
  ScratchDir dir;
  const fs::path in = dir / "chain";
  const auto link_a = [](int x, int y, int z) { return y == 1 && z <= 2 && !(x == 1 && z == 1); };
  const auto link_b = [](int x, int y, int z) { return x == 1 && z >= 1 && !(y == 1 && z == 2); };
  datasets::WriteMesh(datasets::VoxelSurfaceMesh({3, 3, 4}, 1.0, Vec3::Zero(), link_a), in / "link a.obj",
                      datasets::MeshFormat::kObj);
  datasets::WriteMesh(datasets::VoxelSurfaceMesh({3, 3, 4}, 1.0, Vec3::Zero(), link_b), in / "link b.obj",
                      datasets::MeshFormat::kObj);
  datasets::WriteMesh(datasets::BoxMesh(Vec3(-1, -1, -1), Vec3(4, 4, 0)), in / "plate.obj", datasets::MeshFormat::kObj);
  CommandResult r = RunCli({"plan", in.string(), "--out", (dir / "apart").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no assembly plan exists: the subassembly {\"link a\" \"link b\"} cannot be separated"),
            std::string::npos)
      << r.output;
  // The run suggests the unit; accepted as written, the next run plans.
  EXPECT_NE(r.output.find("suggested  1 declaration that would remove the proof's obstacles"), std::string::npos)
      << r.output;
  const std::string suggested = testing::ReadFile(dir / "apart" / "suggested.anf");
  EXPECT_NE(suggested.find("\nunit \"stuck group 1\" \"link a\" \"link b\"  # no translation along the "),
            std::string::npos)
      << suggested;
  WriteFile(in / "chain.anf", suggested);
  r = RunCli({"plan", in.string(), "--out", (dir / "accepted").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sequences  feasible"), std::string::npos) << r.output;
  WriteFile(in / "chain.anf", "unit chain \"link a\" \"link b\"\n");
  r = RunCli({"plan", in.string(), "--out", (dir / "unit").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("parts      2 ("), std::string::npos) << r.output;
  EXPECT_EQ(testing::ReadFile(dir / "unit" / "plan.txt"),
            "(mate plate with fixture by (0, 0, -1))\n(mate chain with plate by (0, 0, -1))\n");
  EXPECT_EQ(testing::ReadStrings(dir / "unit" / "result.h5", "/parts/name"),
            (std::vector<std::string>{"chain", "plate"}));
  // A unit of one part, a part in two units, a unit named as a part: errors naming the line.
  const auto error_of = [&](const std::string& anf) {
    WriteFile(in / "chain.anf", anf);
    const CommandResult e = RunCli({"plan", in.string(), "--out", (dir / "bad").string()});
    EXPECT_EQ(e.exit_code, 1) << anf;
    EXPECT_FALSE(fs::exists(dir / "bad" / "result.h5"));
    return e.output;
  };
  EXPECT_NE(error_of("unit chain \"link a\" \"link a\"\n").find("chain.anf:1: unit 'chain' lists part 'link a' twice"),
            std::string::npos);
  EXPECT_NE(error_of("unit chain \"link a\" \"link b\"\nunit more \"link b\" plate\n")
                .find("chain.anf:2: part 'link b' is already in unit 'chain' (" + (in / "chain.anf").string() + ":1)"),
            std::string::npos);
  EXPECT_NE(error_of("unit plate \"link a\" \"link b\"\n").find("chain.anf:1: unit 'plate' is named as part 'plate'"),
            std::string::npos);
  EXPECT_NE(error_of("unit chain \"link a\"\n").find("chain.anf:1: 'unit' takes at least 3 fields"), std::string::npos);
}

}  // namespace
}  // namespace archimedes
