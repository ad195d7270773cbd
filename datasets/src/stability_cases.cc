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

namespace {

// A prism along y from y0 to y1 over a polygon in the x-z plane (counter-clockwise, x right
// and z up), split into convex quads whose corners are all polygon vertices: closed and
// manifold, with no vertex on another's edge.
TriangleMesh ProfilePrism(const std::vector<Eigen::Vector2d>& outline,
                          const std::vector<std::array<int, 4>>& quads, double y0, double y1) {
  TriangleMesh mesh;
  const int n = static_cast<int>(outline.size());
  for (double y : {y0, y1}) {
    for (const Eigen::Vector2d& p : outline) mesh.vertices.emplace_back(p.x(), y, p.y());
  }
  const auto triangle = [](int a, int b, int c) {
    return Triangle{static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b),
                    static_cast<std::uint32_t>(c)};
  };
  for (const auto& q : quads) {
    // Counter-clockwise in x-z faces -y: as listed on the y0 side, reversed on the y1 side.
    mesh.triangles.push_back(triangle(q[0], q[1], q[2]));
    mesh.triangles.push_back(triangle(q[0], q[2], q[3]));
    mesh.triangles.push_back(triangle(n + q[0], n + q[2], n + q[1]));
    mesh.triangles.push_back(triangle(n + q[0], n + q[3], n + q[2]));
  }
  for (int a = 0; a < n; ++a) {
    const int b = (a + 1) % n;
    mesh.triangles.push_back(triangle(a, n + a, n + b));
    mesh.triangles.push_back(triangle(a, n + b, b));
  }
  return mesh;
}

}  // namespace

GeneratedAssembly GenerateLeaningArch(const fs::path& dir) {
  // Half a: a 6 mm leg 40 mm tall, a lintel 6 mm thick reaching in to the middle (x = 25), and
  // a knob on the lintel's top at the middle, 10 mm deep. Its centre of mass lies 1.4 mm inside
  // its foot's inner edge (x = 7.4 against 6): alone it tips inwards upright, and outwards
  // inverted (on its knob). Half b is its mirror image about x = 25.
  const std::vector<Eigen::Vector2d> outline = {{0, 0},   {6, 0},   {6, 40},  {20, 40},
                                                {25, 40}, {25, 46}, {25, 50}, {20, 50},
                                                {20, 46}, {6, 46},  {0, 46},  {0, 40}};
  const TriangleMesh half_a = ProfilePrism(
      outline, {{0, 1, 2, 11}, {11, 2, 9, 10}, {2, 3, 8, 9}, {3, 4, 5, 8}, {8, 5, 6, 7}}, 0, 10);
  TriangleMesh half_b = half_a;
  for (Vec3& v : half_b.vertices) v.x() = 50 - v.x();
  for (auto& t : half_b.triangles) std::swap(t[1], t[2]);  // a mirror turns the faces inside out
  return WriteCase(dir, "leaning_arch",
                   "two halves of an arch that lean on each other at the middle",
                   {{"half_a", half_a}, {"half_b", half_b}},
                   {{".anf", "units mm 1.0\n\ngripper parallel_jaw half_a half_b\n"},
                    {".workcell", kInverterCell},
                    {".locations",
                     "# NAME x y z [theta] (mm, degrees)\nfixture 300 0 100\n"
                     "tray 0 300 20\ninverter 600 200 150 90\n"},
                    {".grasps", "half_a parallel_jaw 10\nhalf_b parallel_jaw 10\n"}});
}

}  // namespace archimedes::datasets
