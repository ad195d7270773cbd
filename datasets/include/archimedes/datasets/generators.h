// Generators of small assemblies with known structure, written as real input files (.asm with
// mesh or STEP part files, .anf, workcell), for the tests and the examples.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "archimedes/datasets/primitives.h"

namespace archimedes::datasets {

struct GeneratedAssembly {
  std::filesystem::path entry;        // what to pass to `archimedes plan`
  int parts = 0;
  std::vector<std::string> part_names;  // the instance names the loader must give
};

// k unit cubes stacked along +z, as an .asm of mesh files.
GeneratedAssembly GenerateBlockStack(const std::filesystem::path& dir, int k,
                                     MeshFormat format = MeshFormat::kStlAscii);

// A plate with k pins standing in holes through it, as an .asm; pins are press-fitted (modelled
// with overlap) and declared in the sibling .anf when `declare_fits` is set.
GeneratedAssembly GeneratePinsInPlate(const std::filesystem::path& dir, int k, bool declare_fits);

// k pins (0.5 x 0.5 x 1 boxes, a pin width apart) standing on a (2k + 1) x 1 x 0.5 plate,
// touching only the plate. Analytic counts (N = k + 1): linear 2 k! connected, (k + 1)! not;
// trees k! connected, (2N - 3)!! not.
GeneratedAssembly GeneratePinsOnPlate(const std::filesystem::path& dir, int k);

// A plate and a cap on it (each (2k + 1) x 1 x 0.5 with k square holes) and k pins filling the
// holes through both, flush (zero clearance). Linear count (k + 2)! without the connectivity
// rule and (k + 2)! - k (k - 1) k! with it.
GeneratedAssembly GeneratePinsThroughPlateAndCap(const std::filesystem::path& dir, int k);

// The seed's 13-part pattern wheel (report figures 2, 3 and 5), in inches: toothed wheels a2
// and a3, pins alpin x3, unpin, hipin press-fitted through them (a subassembly file
// wheels.asm with the .anf of figure 2), three spacers, a lock ring, a gear ring and a shaft,
// each a STEP solid; the top-level .anf maps grippers; a workcell file as in seed 2.4.6.
GeneratedAssembly GeneratePatternWheel(const std::filesystem::path& dir);

// A STEP assembly written with OpenCASCADE XDE in metres: a 200 x 100 x 10 mm plate and two
// instances of a two-pin subassembly (pins of radius 5 mm, 40 mm long, in holes of their
// radius), the second turned 90 degrees about z. Names plate_01, pin_02 ... pin_05.
GeneratedAssembly GenerateStepAssembly(const std::filesystem::path& dir);

// A grid of nx x ny x nz unit blocks, each with a square vertical hole holding a pin flush with
// the block's faces: 2 nx ny nz parts (10 x 10 x 5 gives the 1,000-part benchmark case).
GeneratedAssembly GenerateBlockGrid(const std::filesystem::path& dir, int nx, int ny, int nz);

// A product family (the README's worked example): an enclosure (base, four standoffs, a
// board, two walls, a lid; millimetres, with grippers in its .anf) and options (a fan on the
// board, a battery under it, a board with a tall connector, no lid), with the family file
// enclosure.family.json, which is `entry`.
GeneratedAssembly GenerateEnclosureFamily(const std::filesystem::path& dir);

// Real-CAD cases, each one STEP product in millimetres with a known relation.
//
// Two sleeves nested on a cone of this half-angle, touching on it and on a flange plane:
// inner_sleeve_01 leaves outer_sleeve_02 exactly along directions within the half-angle of
// +z (the cone's opening side), the outer sleeve the same about -z.
constexpr double kConeSleeveHalfAngleDegrees = 10.0;
GeneratedAssembly GenerateConeSleeves(const std::filesystem::path& dir);
// A plate and a product "bars" whose shape is three separate box solids on it (a multi-body
// part file): base plate_01 and bars_02, bars_03, bars_04, each bar free upwards.
GeneratedAssembly GenerateMultiBodyProduct(const std::filesystem::path& dir);
// shaft_01 (radius 10) through a bore of its radius in block_02: each leaves along +z or -z.
GeneratedAssembly GenerateShaftInBore(const std::filesystem::path& dir);
// cap_01, a plate with a spigot (radius 5) in a blind bore of its radius in base_02, sitting
// on it: the cap leaves along +z only, the base along -z only.
GeneratedAssembly GenerateSpigotInBore(const std::filesystem::path& dir);
// pin_01 (radius 10.5) in a hole of radius 10 through block_02, with no fit declared: a
// 0.5 mm radial interference, so neither leaves the other in any direction.
GeneratedAssembly GeneratePressFit(const std::filesystem::path& dir);
// Two 100 mm cubes apart: obstacle_02 lies 22 mm ahead of mover_01 along (-1, 1, 0)/sqrt(2),
// their projections across it overlapping by 1 mm (far below the raster pixel) by
// `overlap_z_mm` (1.2 mm: a speck; 20 mm: a strip across several pixels): the mover is
// blocked along that direction and free along the rest of the neighbourhood set that leads
// away from the obstacle.
GeneratedAssembly GenerateSubPixelCollision(const std::filesystem::path& dir, double overlap_z_mm = 1.2);

// A 3 mm ring nut_02 on a 20 m square plate_01: the nut leaves along every direction with
// d.z >= 0 (it slides on the plate), the plate along d.z <= 0.
GeneratedAssembly GenerateTinyOnHuge(const std::filesystem::path& dir);
// The same on a 200 m plate, with cap_03, a 2 x 2 x 1 mm block 1 mm above the nut over one
// side of it: both far below the model's raster pixel (69 mm), the nut rising meets it.
GeneratedAssembly GenerateTinyPairOnHuge(const std::filesystem::path& dir);

// Fastened joints as real CAD models them (one STEP product each, millimetres, no .anf; names
// with spaces). What a designer would declare:
// - "bolted plates": `threaded "hex nut_05" "hex bolt_03" 0 0 1` (the bolt's head on top),
//   `threaded "rod nut top_07" "threaded rod_06" 0 0 -1`, `threaded "rod nut bottom_08"
//   "threaded rod_06" 0 0 1`, `threaded "cap screw_10" "tapped block_09" 0 0 -1`; the round
//   washer_04 on the bolt and the shanks in the plates' holes are plain (flush) fits.
GeneratedAssembly GenerateBoltedPlates(const std::filesystem::path& dir);
// - "pins in hubs": `pressfit "press pin_03" "press hub_02" 0 0 -1` (0.1 mm interference; the
//   pin stands out of the hub's top only); "loose pin_05" slides in its hub with clearance.
GeneratedAssembly GeneratePinsInHubs(const std::filesystem::path& dir);
// - "bearing pump": `pressfit "Rotor.Assembly 1.2.2_02" "Product 1.1.3.1_01" 0 0 -1` and
//   `pressfit gland_06 cover_05 0 0 -1` (0.49 mm each); the rotor, its outer ring and the 18
//   balls between them (in grooves, 0.1 mm clearance) are a bearing no translation splits: a
//   unit.
GeneratedAssembly GenerateBearingPump(const std::filesystem::path& dir);

// Stability under gravity (DESIGN.md section 12), OBJ meshes in mm, answers known by hand:
// a 10 mm cube on a plate, with an inverter cell (every state stands; sideways margin 0.5 g,
// the friction coefficient: it slides before it tips).
GeneratedAssembly GenerateBlockOnPlate(const std::filesystem::path& dir);
// A bar across two supports (no cell; plan --gravity 0 0 -1): on one support it tips, on both
// it stands, so the bar goes in last.
GeneratedAssembly GenerateBarOnSupports(const std::filesystem::path& dir);
// A cube on a wedge of the given slope (no cell): it slides where the slope exceeds the
// friction coefficient (it may already between mu cos(22.5 degrees) and mu: the friction
// cone is an inscribed pyramid of 8 edges).
GeneratedAssembly GenerateBlockOnIncline(const std::filesystem::path& dir, double slope = 0.7);
// A bridge on legs, a bolt down its slot and a nut on it under the bridge, with an inverter cell.
// The cheapest plan without the rule (upright: the nut on the fixture, the bridge over it, the
// bolt: no inversion) leaves the nut hanging under the bridge once the bridge is on; the
// cheapest that stands builds it inverted (the bolt on its head, the bridge over it, the nut on
// the bridge's underside) and turns it upright: 1 inversion. Bridge and nut alone stand
// inverted and not upright.
GeneratedAssembly GenerateNutUnderBridge(const std::filesystem::path& dir);
// Two halves of an arch (L shapes) that meet at the middle, with an inverter cell. Each half
// alone tips, upright (inwards) and inverted (outwards, on its knob); together they lean on
// each other and stand upright. So no plan stands without a hold: the cheapest places one
// half, holds it while the other goes in, then lets go (cost 1: one hold).
GeneratedAssembly GenerateLeaningArch(const std::filesystem::path& dir);

// A latch (STEP, mm): a slider reaching 3.7 mm under a lip between two walls, with a stop
// behind it and a round knob on top. No part leaves by one translation; it comes apart in two
// moves (slide back, then lift).
GeneratedAssembly GenerateLatch(const std::filesystem::path& dir);

// DIR/mixed scale motor.stp (mm), 34 parts from 520 mm to 1.2 mm across: a housing 240 mm
// square and 400 mm long with a stator in its bore, a shaft through two end caps carrying a
// rotor core, 16 M4 cap screws in tapped (blind) holes, and on the housing's +x face a terminal
// box with 6 pins 1.2 mm across in blind holes of its floor, under a lid held by 4 M2 screws.
// Every contact is flush (threads not modelled). Each pin leaves the box only along +x and
// the lid blocks it there; each screw leaves its hole only outwards along its axis.
GeneratedAssembly GenerateMixedScaleMotor(const std::filesystem::path& dir);

// Names accepted by GenerateByName, with one line of description each.
// DIR/pegged_block.stp: AP242 tessellated geometry only (no B-rep), in inches: block_01 with
// two square pockets, peg_02 and peg_03 (one product, the second placed turned a quarter about
// z, both through a subassembly "peg pair") standing in them, bar_04 across their tops. Each
// peg leaves its pocket only along +z, the bar is free upwards. DIR/brep/pegged_block.stp holds
// the same solids as B-rep in mm.
GeneratedAssembly GenerateTessellatedStep(const std::filesystem::path& dir);

std::vector<std::pair<std::string, std::string>> GeneratorNames();
GeneratedAssembly GenerateByName(const std::string& name, const std::filesystem::path& dir,
                                 int count);

}  // namespace archimedes::datasets
