// Assemblies whose stability under gravity is known by hand (DESIGN.md section 12), as .asm
// files of OBJ meshes placed where they are (identity poses), in mm.
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "archimedes/datasets/generators.h"

namespace archimedes::datasets {

namespace {

namespace fs = std::filesystem;

struct NamedMesh {
  std::string name;
  TriangleMesh mesh;
};

// Writes each mesh as NAME.obj and an .asm placing them as they are; `extra` files beside it.
GeneratedAssembly WriteCase(const fs::path& dir, const std::string& stem,
                            const std::string& comment, const std::vector<NamedMesh>& parts,
                            const std::vector<std::pair<std::string, std::string>>& extra = {}) {
  fs::create_directories(dir);
  GeneratedAssembly out{dir / (stem + ".asm"), static_cast<int>(parts.size()), {}};
  std::string text = "# " + comment + "\n";
  for (const NamedMesh& part : parts) {
    WriteMesh(part.mesh, dir / (part.name + ".obj"), MeshFormat::kObj);
    text += part.name + ".obj  1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1\n";
    out.part_names.push_back(part.name + "_" + fmt::format("{:02d}", out.part_names.size() + 1));
  }
  WriteText(out.entry, text);
  for (const auto& [extension, content] : extra) WriteText(dir / (stem + extension), content);
  return out;
}

TriangleMesh Merged(std::initializer_list<TriangleMesh> pieces) {
  TriangleMesh mesh;
  for (const TriangleMesh& piece : pieces) mesh.Append(piece);
  return mesh;
}

constexpr const char* kInverterCell =
    "# one gripper and the seed's inverter (upright or inverted)\n"
    "parallel_jaw grip_minimum = 1 mm\n"
    "parallel_jaw grip_maximum = 100 mm\n"
    "inverter orientations = 2\n";

}  // namespace

GeneratedAssembly GenerateBlockOnPlate(const fs::path& dir) {
  return WriteCase(dir, "block_on_plate", "a 10 mm cube on a 40 x 40 x 4 mm plate",
                   {{"plate", BoxMesh(Vec3(0, 0, 0), Vec3(40, 40, 4))},
                    {"block", BoxMesh(Vec3(15, 15, 4), Vec3(25, 25, 14))}},
                   {{".workcell", kInverterCell}});
}

GeneratedAssembly GenerateBarOnSupports(const fs::path& dir) {
  return WriteCase(dir, "bar_on_supports",
                   "a 54 mm bar lying across two 10 mm supports 30 mm apart (centre x = 25)",
                   {{"support_a", BoxMesh(Vec3(0, 0, 0), Vec3(10, 10, 10))},
                    {"support_b", BoxMesh(Vec3(40, 0, 0), Vec3(50, 10, 10))},
                    {"bar", BoxMesh(Vec3(-2, 2, 10), Vec3(52, 8, 14))}});
}

GeneratedAssembly GenerateBlockOnIncline(const fs::path& dir, double slope) {
  if (!(slope > 0 && slope < 2))
    throw std::invalid_argument("the incline's slope must be in (0, 2)");
  // A wedge 40 mm long, its top falling from 40 * slope at x = 0 to 0 at x = 40, 20 mm wide.
  const double h = 40 * slope;
  TriangleMesh wedge;
  wedge.vertices = {Vec3(0, 0, 0),  Vec3(40, 0, 0),  Vec3(0, 0, h),
                    Vec3(0, 20, 0), Vec3(40, 20, 0), Vec3(0, 20, h)};
  // Counter-clockwise seen from outside.
  wedge.triangles = {{0, 1, 2}, {3, 5, 4},   // the two ends (y = 0 and y = 20)
                     {0, 4, 1}, {0, 3, 4},   // bottom
                     {0, 5, 3}, {0, 2, 5},   // back (x = 0)
                     {1, 5, 2}, {1, 4, 5}};  // the slope
  // An 8 mm cube with its bottom on the slope, mid-way down, turned to the slope's angle.
  const double angle = std::atan(slope);
  TriangleMesh block = BoxMesh(Vec3(-4, -4, 0), Vec3(4, 4, 8));
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle, Vec3::UnitY()).toRotationMatrix();
  const Vec3 foot(20, 10, h - slope * 20);
  for (Vec3& v : block.vertices) v = turn * v + foot;
  return WriteCase(dir, "block_on_incline",
                   fmt::format("an 8 mm cube on a wedge of slope {} ({:.1f} degrees)", slope,
                               angle * 180 / 3.14159265358979323846),
                   {{"wedge", wedge}, {"block", block}});
}

GeneratedAssembly GenerateNutUnderBridge(const fs::path& dir) {
  // A bridge: two 27 mm slabs with an 8 mm slot between them, on two legs reaching 20 mm down.
  const TriangleMesh bridge = Merged(
      {BoxMesh(Vec3(-30, -10, 20), Vec3(-4, 10, 26)), BoxMesh(Vec3(4, -10, 20), Vec3(30, 10, 26)),
       BoxMesh(Vec3(-30, -10, 0), Vec3(-24, 10, 20)), BoxMesh(Vec3(24, -10, 0), Vec3(30, 10, 20))});
  // A bolt down the slot: its 12 mm head on the slabs, its 6 mm shank clear of them.
  const TriangleMesh bolt = Merged(
      {BoxMesh(Vec3(-6, -6, 26), Vec3(6, 6, 30)), BoxMesh(Vec3(-3, -3, 10), Vec3(3, 3, 26))});
  // A square nut on the shank, against the slabs' underside (no thread declared: either may
  // go on first).
  const TriangleMesh nut = Merged(
      {BoxMesh(Vec3(-6, -6, 14), Vec3(-3, 6, 20)), BoxMesh(Vec3(3, -6, 14), Vec3(6, 6, 20)),
       BoxMesh(Vec3(-3, -6, 14), Vec3(3, -3, 20)), BoxMesh(Vec3(-3, 3, 14), Vec3(3, 6, 20))});
  return WriteCase(dir, "nut_under_bridge",
                   "a bolt down the slot of a bridge on legs, its nut under the bridge",
                   {{"bridge", bridge}, {"bolt", bolt}, {"nut", nut}},
                   {{".anf", "units mm 1.0\n\ngripper parallel_jaw bridge bolt nut\n"},
                    {".workcell", kInverterCell}});
}

}  // namespace archimedes::datasets
