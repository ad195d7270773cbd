#include <fmt/format.h>
#include <gtest/gtest.h>

#include "archimedes/core/error.h"
#include "archimedes/core/names.h"
#include "archimedes/io/declaration_files.h"
#include "archimedes/model/assembly.h"
#include "test_support.h"

namespace archimedes {
namespace {

using testing::InputErrorOf;

constexpr const char* kFigure2 = R"(# .anf file for pattern-wheels and alignment pins of pattern wheel assembly
units inch 1.0
pressfit alpin a3 0 0 1
pressfit unpin a3 0 0 1
pressfit hipin a3 0 0 1
pressfit alpin a2 0 0 -1
pressfit unpin a2 0 0 -1
pressfit hipin a2 0 0 -1
# 2-part-tool toolname part1_NN part2_NN x y z dx dy dz
2-part-tool laserspot1 alpin_02 a2_01 .3365 0 0 0 0 1
2-part-tool laserspot1 alpin_02 a2_01 .2893 .0273 0 0 0 1
)";

std::vector<Part> PatternWheelParts() {
  std::vector<Part> parts;
  const char* names[][2] = {{"a2_01", "a2"},       {"alpin_02", "alpin"}, {"alpin_03", "alpin"},
                            {"alpin_04", "alpin"}, {"unpin_05", "unpin"}, {"hipin_06", "hipin"},
                            {"a3_07", "a3"},       {"shaft_08", "shaft"}};
  for (const auto& n : names) {
    Part p;
    p.name = n[0];
    p.base_name = n[1];
    parts.push_back(p);
  }
  return parts;
}

TEST(Anf, ParsesFigure2) {
  const Declarations d = io::ParseAnf(kFigure2, "wheels.anf");
  ASSERT_TRUE(d.units);
  EXPECT_EQ(d.units->name, "inch");
  EXPECT_EQ(d.units->scale, 1.0);
  ASSERT_EQ(d.fits.size(), 6u);
  EXPECT_EQ(d.fits[0].kind, FitKind::kPressfit);
  EXPECT_EQ(d.fits[0].part_a, "alpin");
  EXPECT_EQ(d.fits[3].direction, Vec3(0, 0, -1));
  EXPECT_EQ(d.fits[3].where.line, 6);
  ASSERT_EQ(d.tools.size(), 2u);
  EXPECT_EQ(d.tools[1].tool, "laserspot1");
  EXPECT_TRUE(d.tools[1].point.isApprox(Vec3(.2893, .0273, 0)));
  EXPECT_EQ(d.tools[1].where.line, 11);
}

TEST(Anf, DirectionsAreNormalised) {
  const Declarations d = io::ParseAnf("threaded bolt nut 0 0 -2\nsnapfit a b 1 1 0\n", "x.anf");
  EXPECT_EQ(d.fits[0].kind, FitKind::kThreaded);
  EXPECT_TRUE(d.fits[0].direction.isApprox(Vec3(0, 0, -1)));
  EXPECT_EQ(d.fits[1].kind, FitKind::kSnapfit);
  EXPECT_NEAR(d.fits[1].direction.norm(), 1.0, 1e-15);
}

TEST(Anf, SubassembliesAndGrippers) {
  const Declarations d = io::ParseAnf(
      "subassembly wheels a2_01 alpin_02 a3_07\ngripper vacuum a2 a3\n", "x.anf");
  ASSERT_EQ(d.subassemblies.size(), 1u);
  EXPECT_EQ(d.subassemblies[0].parts.size(), 3u);
  ASSERT_EQ(d.grippers.size(), 1u);
  EXPECT_EQ(d.grippers[0].gripper, "vacuum");
}

TEST(Anf, ErrorsNameFileAndLine) {
  EXPECT_EQ(InputErrorOf([] { io::ParseAnf("units inch 1\n\npressfit a b 0 0\n", "x.anf"); }),
            "x.anf:3: 'pressfit' takes 5 fields, found 4: expected 'pressfit|threaded|snapfit P Q "
            "dx dy dz'");
  EXPECT_EQ(InputErrorOf([] { io::ParseAnf("pressfit a b 0 0 0\n", "x.anf"); }),
            "x.anf:1: zero direction (0 0 0): give the approach direction, e.g. 0 0 -1");
  EXPECT_EQ(InputErrorOf([] { io::ParseAnf("# c\nweld a b\n", "x.anf"); }).substr(0, 36),
            "x.anf:2: unknown declaration 'weld' ");
  EXPECT_EQ(InputErrorOf([] { io::ParseAnf("pressfit a b 0 x 1\n", "x.anf"); }),
            "x.anf:1: direction component 'x' is not a number");
  EXPECT_EQ(InputErrorOf([] { io::ParseAnf("2-part-tool t a_01 b_02 nan 0 0 0 0 1\n", "x.anf"); }),
            "x.anf:1: coordinate 'nan' is not finite");
  EXPECT_EQ(InputErrorOf([] { io::ParseAnf("units inch\n", "x.anf"); }).substr(0, 35),
            "x.anf:1: 'units' takes 2 fields, fo");
  EXPECT_EQ(InputErrorOf([] { io::ParseAnf("units inch 1\nunits mm 1\n", "x.anf"); }),
            "x.anf:2: units are declared twice (first at line 1)");
  EXPECT_EQ(InputErrorOf([] { io::ParseAnf("2-part-tool t a b 0 0 0 0 0 1 9\n", "x.anf"); }).substr(0, 42),
            "x.anf:1: '2-part-tool' takes 9 fields, fou");
  EXPECT_EQ(InputErrorOf([] { io::ParseAnf("gripper vacuum\n", "x.anf"); }).substr(0, 45),
            "x.anf:1: 'gripper' takes at least 2 fields, f");
}

// Names that need quotes round-trip through the writers' quoting and the readers' splitting;
// the rest stay bare.
TEST(Names, QuotedNamesRoundTrip) {
  const std::vector<std::string> names = {"plain_01", "Product 1.1.3.1", "bracket \"A\"", "back\\slash",
                                          "(paren)", "hash#tag", "comma,x", "Gr\xc3\xb6\xc3\x9f" "e 7",
                                          "with", "", "tab\there"};
  std::string line;
  for (const std::string& name : names) line += QuoteName(name) + " ";
  line += "# a comment \"not a name\"";
  const LineWords words = SplitWords(line);
  ASSERT_FALSE(words.error) << *words.error;
  EXPECT_EQ(words.words, names);
  EXPECT_EQ(QuoteName("plain_01"), "plain_01");
  EXPECT_EQ(QuoteName("Gr\xc3\xb6\xc3\x9f" "e"), "Gr\xc3\xb6\xc3\x9f" "e");  // non-ASCII needs no quotes
  EXPECT_EQ(QuoteName("Product 1.1.3.1"), "\"Product 1.1.3.1\"");
  EXPECT_EQ(QuoteName("bracket \"A\""), R"("bracket \"A\"")");
  EXPECT_EQ(QuoteName("with"), "\"with\"");  // a word of plan.txt's steps
  // Punctuation splits bare words but not quoted ones.
  const LineWords step = SplitWords(R"x((mate "a (b)" with fixture by (0, 0, -1)))x", "(),");
  ASSERT_FALSE(step.error);
  EXPECT_EQ(step.words, (std::vector<std::string>{"(", "mate", "a (b)", "with", "fixture", "by", "(", "0",
                                                  ",", "0", ",", "-1", ")", ")"}));
  EXPECT_EQ(step.quoted[2], true);
  EXPECT_EQ(step.quoted[3], false);
}

TEST(Names, MalformedQuotesAreErrorsWithTheColumn) {
  const auto error = [](std::string_view line) {
    const LineWords w = SplitWords(line);
    return w.error ? fmt::format("{}: {}", w.error_column, *w.error) : std::string("none");
  };
  EXPECT_EQ(error(R"(pressfit "a b c 0 0 1)"), "10: a quoted name is not closed with '\"'");
  EXPECT_EQ(error(R"(x "a\n")"), "5: unknown escape '\\n' in a quoted name (only \\\" and \\\\ are escapes)");
  EXPECT_EQ(error(R"(x ab"c")").substr(0, 21), "5: a '\"' inside a wor");
  EXPECT_EQ(error(R"(x "ab"c)"), "7: text right after a closing quote: put a space after the name");
  EXPECT_EQ(InputErrorOf([] { io::ParseAnf("units mm 1\npressfit \"a b 0 0 1\n", "x.anf"); }),
            "x.anf:2: column 10: a quoted name is not closed with '\"'");
}

TEST(Anf, QuotedNamesAndCommentsInsideThem) {
  const Declarations d = io::ParseAnf(
      "pressfit \"Product 1.1.3.1\" \"Product 1.1.7.1\" 0 0 -1  # from the warning\n"
      "subassembly \"rotor #2\" \"s1 1.1.1\" plain\n"
      "gripper vacuum \"cap \\\"A\\\" (2)\"\n",
      "x.anf");
  ASSERT_EQ(d.fits.size(), 1u);
  EXPECT_EQ(d.fits[0].part_a, "Product 1.1.3.1");
  EXPECT_EQ(d.fits[0].part_b, "Product 1.1.7.1");
  ASSERT_EQ(d.subassemblies.size(), 1u);
  EXPECT_EQ(d.subassemblies[0].name, "rotor #2");
  EXPECT_EQ(d.subassemblies[0].parts, (std::vector<std::string>{"s1 1.1.1", "plain"}));
  ASSERT_EQ(d.grippers.size(), 1u);
  EXPECT_EQ(d.grippers[0].parts, (std::vector<std::string>{"cap \"A\" (2)"}));
}

ResolvedDeclarations Resolve(const std::string& text, const std::vector<Part>& parts,
                             std::vector<int> scope = {}) {
  if (scope.empty()) {
    for (std::size_t i = 0; i < parts.size(); ++i) scope.push_back(static_cast<int>(i));
  }
  return ResolveDeclarations({ScopedDeclarations{io::ParseAnf(text, "x.anf"), scope, 1.0}}, parts);
}

TEST(Resolve, BareNamesMeanEveryInstance) {
  const auto parts = PatternWheelParts();
  const ResolvedDeclarations r = Resolve(kFigure2, parts);
  // alpin x a3 (3), unpin x a3 (1), hipin x a3 (1), and the same with a2: 10 pairs.
  ASSERT_EQ(r.fits.size(), 10u);
  EXPECT_EQ(r.fits[0].part_a, 1);
  EXPECT_EQ(r.fits[0].part_b, 6);
  EXPECT_TRUE(r.fits[0].from_bare_name);
  EXPECT_TRUE(r.HasFit(6, 3));
  EXPECT_TRUE(r.HasFit(0, 5));
  EXPECT_FALSE(r.HasFit(0, 6));
  EXPECT_FALSE(r.HasFit(7, 0));
  ASSERT_EQ(r.tools.size(), 2u);
  EXPECT_EQ(r.tools[0].part_a, 1);
  EXPECT_EQ(r.tools[0].part_b, 0);
}

TEST(Resolve, UnknownAndOutOfScopeNames) {
  const auto parts = PatternWheelParts();
  EXPECT_EQ(InputErrorOf([&] { Resolve("\npressfit bolt a3 0 0 1\n", parts); }).substr(0, 31),
            "x.anf:2: unknown part 'bolt' (p");
  EXPECT_EQ(InputErrorOf([&] { Resolve("pressfit shaft a3 0 0 1\n", parts, {0, 6}); }).substr(0, 55),
            "x.anf:1: part 'shaft' is not in the assembly this file ");
  EXPECT_EQ(InputErrorOf([&] { Resolve("2-part-tool t alpin a2_01 0 0 0 0 0 1\n", parts); }).substr(0, 52),
            "x.anf:1: 'alpin' names 3 instances; this declaration");
  EXPECT_EQ(InputErrorOf([&] { Resolve("pressfit a2_01 a2 0 0 1\n", parts); }),
            "x.anf:1: pressfit of part 'a2_01' with itself");
}

TEST(Resolve, GrippersAndSubassemblies) {
  const auto parts = PatternWheelParts();
  const auto r = Resolve("gripper vacuum a2 a3\ngripper parallel_jaw alpin\n"
                         "subassembly wheels a2_01 alpin a3_07\nsubassembly pins alpin\n",
                         parts);
  EXPECT_EQ(r.gripper_of_part[0], "vacuum");
  EXPECT_EQ(r.gripper_of_part[2], "parallel_jaw");
  EXPECT_EQ(r.gripper_of_part[7], "");
  ASSERT_EQ(r.subassemblies.size(), 2u);
  EXPECT_EQ(r.subassemblies[0].parts, (std::vector<int>{0, 1, 2, 3, 6}));
  EXPECT_EQ(r.subassemblies[1].parts, (std::vector<int>{1, 2, 3}));  // nested: allowed
  EXPECT_EQ(InputErrorOf([&] { Resolve("gripper vacuum a2\ngripper parallel_jaw a2_01\n", parts); }),
            "x.anf:2: part 'a2_01' is given gripper 'parallel_jaw' but already has 'vacuum' "
            "(x.anf:1)");
  EXPECT_EQ(InputErrorOf([&] { Resolve("subassembly s1 a2 alpin_02\nsubassembly s2 alpin_02 a3\n", parts); })
                .substr(0, 60),
            "x.anf:2: subassembly 's2' shares part 'alpin_02' with subass");
  EXPECT_EQ(InputErrorOf([&] { Resolve("subassembly s a2 a2_01\n", parts); }),
            "x.anf:1: subassembly 's' lists part 'a2_01' twice");
}

TEST(Resolve, NestedFilePointsAreScaledToTheRunUnit) {
  const auto parts = PatternWheelParts();
  const auto r = ResolveDeclarations(
      {ScopedDeclarations{io::ParseAnf("2-part-tool t alpin_02 a2_01 1 2 3 0 0 1\n", "x.anf"),
                          {0, 1}, 25.4}},
      parts);
  EXPECT_TRUE(r.tools[0].point.isApprox(Vec3(25.4, 50.8, 76.2)));
}

TEST(Workcell, ParsesTheSeedExample) {
  Units run;
  run.name = "inch";
  const Workcell cell = io::ParseWorkcell(
      "remark robot = adept\n\nparallel_jaw file = ~/cim/projects/public/tools/cgripper.ee\n"
      "parallel_jaw grip_minimum = .15 cm\nparallel_jaw grip_maximum = 7.1 cm\n"
      "vacuum grip_minimum = 0 cm (this is irrelevant for vacuum grippers)\n",
      "cell.workcell", run);
  ASSERT_EQ(cell.entries.size(), 5u);
  EXPECT_EQ(cell.Find("remark", "robot")->text, "adept");
  EXPECT_EQ(cell.Find("parallel_jaw", "file")->text, "~/cim/projects/public/tools/cgripper.ee");
  const WorkcellEntry* max = cell.Find("parallel_jaw", "grip_maximum");
  ASSERT_TRUE(max && max->number && max->length);
  EXPECT_DOUBLE_EQ(*max->number, 7.1);
  EXPECT_EQ(max->unit, "cm");
  EXPECT_NEAR(*max->length, 71.0 / 25.4, 1e-12);
  EXPECT_EQ(cell.Find("vacuum", "grip_minimum")->remark, "this is irrelevant for vacuum grippers");
  EXPECT_EQ(cell.Grippers(), (std::vector<std::string>{"parallel_jaw", "vacuum"}));
  EXPECT_EQ(cell.Find("vacuum", "file"), nullptr);
}

TEST(Workcell, MalformedLinesNameFileAndLine) {
  const Units run;
  EXPECT_EQ(InputErrorOf([&] { io::ParseWorkcell("\nvacuum grip_minimum 3 cm\n", "c.workcell", run); }),
            "c.workcell:2: expected 'SUBJECT key = value [unit]', e.g. 'parallel_jaw "
            "grip_maximum = 7.1 cm'");
  EXPECT_EQ(InputErrorOf([&] { io::ParseWorkcell("vacuum grip = 3 cm extra\n", "c.workcell", run); }),
            "c.workcell:1: unexpected 'extra' after the value and its unit");
  EXPECT_EQ(InputErrorOf([&] { io::ParseWorkcell("vacuum grip = (x)\n", "c.workcell", run); }),
            "c.workcell:1: 'vacuum grip' has no value");
}

TEST(Workcell, TheInverterGivesTwoOrSixOrientations) {
  const Units run;
  EXPECT_EQ(io::ParseWorkcell("vacuum grip_maximum = 3 cm\n", "c.workcell", run).Orientations(), 2);
  const Workcell cell = io::ParseWorkcell("vacuum grip_maximum = 3 cm\ninverter orientations = 6\n", "c.workcell", run);
  EXPECT_EQ(cell.Orientations(), 6);
  EXPECT_EQ(cell.Grippers(), std::vector<std::string>{"vacuum"});  // the inverter is not a gripper
  EXPECT_EQ(InputErrorOf([&] { io::ParseWorkcell("\ninverter orientations = 4\n", "c.workcell", run); }),
            "c.workcell:2: inverter orientations must be 2 (upright and inverted) or 6 (any product axis "
            "up), not '4'");
  EXPECT_EQ(InputErrorOf([&] { io::ParseWorkcell("inverter orientations = 6 cm\n", "c.workcell", run); }),
            "c.workcell:1: inverter orientations must be 2 (upright and inverted) or 6 (any product axis "
            "up), not '6'");
  EXPECT_EQ(InputErrorOf([&] { io::ParseWorkcell("inverter speed = 6\n", "c.workcell", run); }),
            "c.workcell:1: unknown inverter setting 'speed' (expected 'inverter orientations = 2' or '= 6')");
}

}  // namespace
}  // namespace archimedes
