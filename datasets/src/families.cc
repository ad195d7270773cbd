#include <fmt/format.h>

#include <fstream>
#include <stdexcept>

#include "archimedes/datasets/generators.h"

namespace archimedes::datasets {

namespace fs = std::filesystem;

namespace {

std::string Translation(const Vec3& t) {
  return fmt::format("1 0 0 {:.17g}  0 1 0 {:.17g}  0 0 1 {:.17g}  0 0 0 1", t.x(), t.y(), t.z());
}

}  // namespace

GeneratedAssembly GenerateBlockStack(const fs::path& dir, int k, MeshFormat format) {
  if (k < 1) throw std::invalid_argument("a stack needs at least one block");
  fs::create_directories(dir);
  const std::string file = std::string("block") + MeshFormatExtension(format);
  WriteMesh(BoxMesh(Vec3::Zero(), Vec3::Ones()), dir / file, format);
  std::string asm_text = fmt::format("# {} unit cubes stacked along +z\n", k);
  GeneratedAssembly out{dir / "stack.asm", k, {}};
  for (int i = 0; i < k; ++i) {
    asm_text += fmt::format("{}  {}\n", file, Translation(Vec3(0, 0, i)));
    out.part_names.push_back(fmt::format("block_{:02d}", i + 1));
  }
  WriteText(out.entry, asm_text);
  return out;
}

GeneratedAssembly GeneratePinsInPlate(const fs::path& dir, int k, bool declare_fits) {
  if (k < 1) throw std::invalid_argument("a plate needs at least one pin");
  fs::create_directories(dir);
  // The plate: (2k+1) x 3 cells of 0.5 x 0.5 x 0.5 with a square hole at cell (2i-1, 1) for pin
  // i. Pins are 0.04 wider than their holes: a press fit modelled as 0.02 of interference.
  const double cell = 0.5, overlap = 0.02;
  const TriangleMesh plate = VoxelSurfaceMesh({2 * k + 1, 3, 1}, cell, Vec3::Zero(),
                                              [](int i, int j, int) { return !(j == 1 && i % 2 == 1); });
  WriteMesh(plate, dir / "plate.obj", MeshFormat::kObj);
  const double half = cell / 2 + overlap;
  WriteMesh(BoxMesh(Vec3(-half, -half, -0.25), Vec3(half, half, 1.0)), dir / "pin.obj",
            MeshFormat::kObj);
  GeneratedAssembly out{dir / "pins.asm", k + 1, {"plate_01"}};
  std::string asm_text = fmt::format("# a plate with {} press-fitted pins\nplate.obj  {}\n", k,
                                     Translation(Vec3::Zero()));
  for (int i = 1; i <= k; ++i) {
    asm_text += fmt::format("pin.obj  {}\n", Translation(Vec3((2 * i - 0.5) * cell, 1.5 * cell, 0)));
    out.part_names.push_back(fmt::format("pin_{:02d}", i + 1));
  }
  WriteText(out.entry, asm_text);
  if (declare_fits) WriteText(dir / "pins.anf", "units mm 1.0\npressfit pin plate 0 0 -1\n");
  return out;
}

GeneratedAssembly GeneratePinsOnPlate(const fs::path& dir, int k) {
  if (k < 1) throw std::invalid_argument("a plate needs at least one pin");
  fs::create_directories(dir);
  WriteMesh(BoxMesh(Vec3::Zero(), Vec3(2 * k + 1, 1, 0.5)), dir / "plate.obj", MeshFormat::kObj);
  WriteMesh(BoxMesh(Vec3(0, 0.25, 0), Vec3(1, 0.75, 1)), dir / "pin.obj", MeshFormat::kObj);
  GeneratedAssembly out{dir / "pins_on_plate.asm", k + 1, {"plate_01"}};
  std::string asm_text = fmt::format("# {} pins standing on a plate\nplate.obj  {}\n", k,
                                     Translation(Vec3::Zero()));
  for (int i = 1; i <= k; ++i) {
    asm_text += fmt::format("pin.obj  {}\n", Translation(Vec3(2 * i - 1, 0, 0.5)));
    out.part_names.push_back(fmt::format("pin_{:02d}", i + 1));
  }
  WriteText(out.entry, asm_text);
  return out;
}

GeneratedAssembly GeneratePinsThroughPlateAndCap(const fs::path& dir, int k) {
  if (k < 1) throw std::invalid_argument("a plate needs at least one pin");
  fs::create_directories(dir);
  // Cells of 0.5: the holes are at odd cells along x of the middle row of a 3-row plate.
  const double cell = 0.5;
  const auto holed = [](int i, int j, int) { return !(j == 1 && i % 2 == 1); };
  const TriangleMesh layer = VoxelSurfaceMesh({2 * k + 1, 3, 1}, cell, Vec3::Zero(), holed);
  WriteMesh(layer, dir / "plate.obj", MeshFormat::kObj);
  WriteMesh(layer, dir / "cap.obj", MeshFormat::kObj);
  WriteMesh(BoxMesh(Vec3::Zero(), Vec3(cell, cell, 2 * cell)), dir / "pin.obj", MeshFormat::kObj);
  GeneratedAssembly out{dir / "pins_plate_cap.asm", k + 2, {"plate_01", "cap_02"}};
  std::string asm_text = fmt::format(
      "# {} pins through a plate and a cap\nplate.obj  {}\ncap.obj  {}\n", k,
      Translation(Vec3::Zero()), Translation(Vec3(0, 0, cell)));
  for (int i = 1; i <= k; ++i) {
    asm_text += fmt::format("pin.obj  {}\n", Translation(Vec3((2 * i - 1) * cell, cell, 0)));
    out.part_names.push_back(fmt::format("pin_{:02d}", i + 2));
  }
  WriteText(out.entry, asm_text);
  return out;
}

GeneratedAssembly GenerateBlockGrid(const fs::path& dir, int nx, int ny, int nz) {
  if (nx < 1 || ny < 1 || nz < 1) throw std::invalid_argument("a grid needs at least one block");
  fs::create_directories(dir);
  const double third = 1.0 / 3.0;
  WriteMesh(VoxelSurfaceMesh({3, 3, 1}, third, Vec3::Zero(), [](int i, int j, int) { return !(i == 1 && j == 1); })
                .Scaled(Vec3(1, 1, 3)),
            dir / "block.obj", MeshFormat::kObj);
  WriteMesh(BoxMesh(Vec3(third, third, 0), Vec3(2 * third, 2 * third, 1)), dir / "pin.obj", MeshFormat::kObj);
  GeneratedAssembly out{dir / "grid.asm", 2 * nx * ny * nz, {}};
  std::string asm_text = fmt::format("# {} x {} x {} blocks with pins\n", nx, ny, nz);
  int number = 0;
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        for (const char* file : {"block", "pin"}) {
          asm_text += fmt::format("{}.obj  {}\n", file, Translation(Vec3(i, j, k)));
          out.part_names.push_back(fmt::format("{}_{:02d}", file, ++number));
        }
      }
    }
  }
  WriteText(out.entry, asm_text);
  return out;
}

std::vector<std::pair<std::string, std::string>> GeneratorNames() {
  return {
      {"stack", "COUNT unit cubes stacked along +z (.asm of STL files)"},
      {"pins", "a plate with COUNT press-fitted pins, fits declared in the .anf"},
      {"pins-undeclared", "the same plate and pins without the .anf (interpenetration)"},
      {"pins-on-plate", "COUNT pins standing on a plate (analytic sequence counts)"},
      {"pins-plate-cap", "COUNT pins through a plate and a cap, flush (analytic counts)"},
      {"enclosure-family",
       "an enclosure and its options, with the family file (archimedes family)"},
      {"pattern-wheel", "the seed's 13-part pattern wheel (STEP parts, .anf, workcell)"},
      {"grid", "COUNT x COUNT x COUNT/2 blocks each with a pin (COUNT=10: 1,000 parts)"},
      {"step-assembly", "a plate and two two-pin subassemblies as one STEP assembly (m)"},
      {"cone-sleeves", "two sleeves nested on a 10-degree cone with a flange (STEP, mm)"},
      {"shaft-bore", "a shaft through a bore of its radius (STEP, mm)"},
      {"spigot-bore", "a cap with a spigot in a blind bore of its radius (STEP, mm)"},
      {"press-fit", "a pin 0.5 mm over its hole's radius, no fit declared (STEP, mm)"},
      {"sub-pixel", "a collision 22 mm ahead over 1.2 mm^2, below the raster pixel (STEP, mm)"},
      {"sub-pixel-strip",
       "a collision 22 mm ahead over a strip 1 mm wide and 20 mm long (STEP, mm)"},
      {"tiny-on-huge", "a 3 mm nut on a 20 m plate (STEP, mm)"},
      {"tiny-pair-on-huge", "a 3 mm nut and a 2 mm cap above it on a 200 m plate (STEP, mm)"},
      {"bolted-plates",
       "plates held by a hex bolt and nut (with a washer), a threaded rod with two nuts, a screw "
       "in a tapped hole (STEP, mm, no .anf)"},
      {"pins-in-hubs",
       "a pin pressed 0.1 mm into a hub, another sliding in one with 0.2 mm clearance (STEP, mm)"},
      {"tessellated-step",
       "a block, two pegs in pockets and a bar, as AP242 tessellated geometry only (inches, nested "
       "placements); brep/ holds the same as B-rep"},
      {"bearing-pump",
       "a rotor shaft pressed into a flange, on a ball bearing (18 balls, 0.1 mm clearance), a "
       "gland pressed into a cover (STEP, mm)"},
      {"latch",
       "a slider reaching under a lip, with a stop behind it: two moves apart, slide then lift "
       "(STEP, mm)"},
      {"block-on-plate", "a cube on a plate, with an inverter cell (stands; margin 0.5 g)"},
      {"bar-on-supports", "a bar across two supports (plan --gravity 0 0 -1: the bar goes last)"},
      {"block-on-incline",
       "a cube on a wedge of slope 0.7 (plan --gravity 0 0 -1: it slides at friction 0.5, stands "
       "at 1)"},
      {"nut-under-bridge",
       "a bolt through a bridge on legs and its nut underneath, with an inverter cell (the nut "
       "first falls when the product turns)"},
      {"leaning-arch",
       "two halves of an arch leaning on each other, with an inverter cell (one is held while "
       "the other goes in)"},
      {"mixed-scale-motor",
       "34 parts from 520 mm to 1.2 mm: housing, stator, rotor, shaft, caps, 20 screws, a terminal "
       "box with 6 pins (STEP, mm)"}};
}

GeneratedAssembly GenerateByName(const std::string& name, const fs::path& dir, int count) {
  if (name == "stack") return GenerateBlockStack(dir, count);
  if (name == "pins") return GeneratePinsInPlate(dir, count, true);
  if (name == "pins-undeclared") return GeneratePinsInPlate(dir, count, false);
  if (name == "pins-on-plate") return GeneratePinsOnPlate(dir, count);
  if (name == "pins-plate-cap") return GeneratePinsThroughPlateAndCap(dir, count);
  if (name == "pattern-wheel") return GeneratePatternWheel(dir);
  if (name == "enclosure-family") return GenerateEnclosureFamily(dir);
  if (name == "step-assembly") return GenerateStepAssembly(dir);
  if (name == "cone-sleeves") return GenerateConeSleeves(dir);
  if (name == "shaft-bore") return GenerateShaftInBore(dir);
  if (name == "spigot-bore") return GenerateSpigotInBore(dir);
  if (name == "press-fit") return GeneratePressFit(dir);
  if (name == "sub-pixel") return GenerateSubPixelCollision(dir);
  if (name == "sub-pixel-strip") return GenerateSubPixelCollision(dir, 20.0);
  if (name == "tiny-on-huge") return GenerateTinyOnHuge(dir);
  if (name == "tiny-pair-on-huge") return GenerateTinyPairOnHuge(dir);
  if (name == "bolted-plates") return GenerateBoltedPlates(dir);
  if (name == "pins-in-hubs") return GeneratePinsInHubs(dir);
  if (name == "tessellated-step") return GenerateTessellatedStep(dir);
  if (name == "bearing-pump") return GenerateBearingPump(dir);
  if (name == "mixed-scale-motor") return GenerateMixedScaleMotor(dir);
  if (name == "latch") return GenerateLatch(dir);
  if (name == "block-on-plate") return GenerateBlockOnPlate(dir);
  if (name == "bar-on-supports") return GenerateBarOnSupports(dir);
  if (name == "block-on-incline") return GenerateBlockOnIncline(dir);
  if (name == "nut-under-bridge") return GenerateNutUnderBridge(dir);
  if (name == "leaning-arch") return GenerateLeaningArch(dir);
  if (name == "grid") return GenerateBlockGrid(dir, count, count, std::max(1, count / 2));
  throw std::invalid_argument(fmt::format("unknown dataset '{}'", name));
}

}  // namespace archimedes::datasets
