// A product family: an electronics enclosure with options, as a base .asm of OBJ boxes with
// its .anf, option part files, and the family file that lists the variants.
#include <fmt/format.h>

#include <fstream>
#include <stdexcept>

#include "archimedes/datasets/generators.h"

namespace archimedes::datasets {

namespace fs = std::filesystem;

namespace {

struct Box {
  const char* file;
  Vec3 min, max;
};

}  // namespace

GeneratedAssembly GenerateEnclosureFamily(const fs::path& dir) {
  fs::create_directories(dir / "base");
  fs::create_directories(dir / "options");
  // Millimetres. A base plate, four standoffs, a board on them, two side walls on the base and a
  // lid on the walls; the lid is the last line so that removing it renames nothing.
  const Box parts[] = {
      {"base", {0, 0, 0}, {100, 60, 5}},
      {"standoff", {10, 10, 5}, {16, 16, 15}},
      {"standoff", {84, 10, 5}, {90, 16, 15}},
      {"standoff", {10, 44, 5}, {16, 50, 15}},
      {"standoff", {84, 44, 5}, {90, 50, 15}},
      {"board", {5, 5, 15}, {95, 55, 17}},
      {"wall", {0, 0, 5}, {3, 60, 40}},
      {"wall", {97, 0, 5}, {100, 60, 40}},
      {"lid", {0, 0, 40}, {100, 60, 43}},
  };
  std::string asm_text = "# an enclosure: base, standoffs, board, walls, lid (mm)\n";
  for (const Box& b : parts) {
    // Each part file in its own frame at the origin, placed by the .asm pose.
    const std::string file = fmt::format("{}.obj", b.file);
    if (!fs::exists(dir / "base" / file)) WriteMesh(BoxMesh(Vec3::Zero(), b.max - b.min), dir / "base" / file, MeshFormat::kObj);
    asm_text += fmt::format("{}  1 0 0 {:g}  0 1 0 {:g}  0 0 1 {:g}  0 0 0 1\n", file, b.min.x(),
                            b.min.y(), b.min.z());
  }
  WriteText(dir / "base" / "enclosure.asm", asm_text);
  WriteText(dir / "base" / "enclosure.anf",
            "# grippers of the enclosure\nunits mm 1.0\n"
            "gripper vacuum base board lid\ngripper parallel_jaw standoff wall\n");
  // Options: a fan on the board, a battery under the board (between the standoffs), a board
  // with a tall connector that reaches the lid's underside.
  WriteMesh(BoxMesh(Vec3::Zero(), Vec3(20, 20, 10)), dir / "options" / "fan.obj", MeshFormat::kObj);
  WriteMesh(BoxMesh(Vec3::Zero(), Vec3(40, 20, 10)), dir / "options" / "battery.obj", MeshFormat::kObj);
  TriangleMesh tall = BoxMesh(Vec3::Zero(), Vec3(90, 50, 2));
  tall.Append(BoxMesh(Vec3(40, 20, 2), Vec3(50, 30, 25)));  // up to the lid's underside
  WriteMesh(tall, dir / "options" / "board_with_connector.obj", MeshFormat::kObj);
  WriteText(dir / "enclosure.family.json", R"({
  "name": "enclosure",
  "base": "base/enclosure.asm",
  "variants": [
    {"name": "fan", "add": [{"file": "options/fan.obj", "gripper": "vacuum",
                             "pose": [1, 0, 0, 40, 0, 1, 0, 20, 0, 0, 1, 17, 0, 0, 0, 1]}]},
    {"name": "battery", "add": [{"file": "options/battery.obj", "gripper": "vacuum",
                                 "pose": [1, 0, 0, 30, 0, 1, 0, 20, 0, 0, 1, 5, 0, 0, 0, 1]}]},
    {"name": "open", "remove": ["lid_09"]},
    {"name": "connector", "replace": {"board_06": "options/board_with_connector.obj"}},
    {"name": "fan-and-battery",
     "add": [{"file": "options/fan.obj", "gripper": "vacuum",
              "pose": [1, 0, 0, 40, 0, 1, 0, 20, 0, 0, 1, 17, 0, 0, 0, 1]},
             {"file": "options/battery.obj", "gripper": "vacuum",
              "pose": [1, 0, 0, 30, 0, 1, 0, 20, 0, 0, 1, 5, 0, 0, 0, 1]}]}
  ]
}
)");
  return GeneratedAssembly{dir / "enclosure.family.json", 9,
                           {"base_01", "standoff_02", "standoff_03", "standoff_04", "standoff_05",
                            "board_06", "wall_07", "wall_08", "lid_09"}};
}

}  // namespace archimedes::datasets
