// From plan to robot program (seed 2.4.4-2.4.5): the plan text is read back, run through the
// seed's place / weld / flip state machine (figure 4), and each operation becomes a call of
// the task library with parameters computed from the part poses, the fixture and tray
// locations and the grasps, checked against the workcell's grippers.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "archimedes/core/error.h"
#include "archimedes/kernels/geometry_types.h"
#include "archimedes/model/workcell.h"

namespace archimedes::robot {

// Named places in the cell: "NAME x y z [theta]" per line ('#' comments), run units and
// degrees. The program needs `fixture`, `tray` (the first tray slot; parts are laid out along
// +x in order of use unless `tray.PART` names a slot) and, when the plan inverts, `inverter`.
struct Location {
  std::string name;
  Vec3 at = Vec3::Zero();
  double theta = 0.0;
  SourceLocation where;
};
struct LocationTable {
  std::string file;
  std::vector<Location> entries;
  const Location* Find(const std::string& name) const;
};
LocationTable ReadLocations(const std::filesystem::path& path);

// How each part is held: "PART parallel_jaw WIDTH" or "PART vacuum [DX DY]" per line; PART is an
// instance name or a bare name (every instance).
struct Grasp {
  std::string part;
  std::string gripper;
  double width = 0.0;              // jaw opening, parallel jaw
  Vec3 offset = Vec3::Zero();      // suction cup from the part's centre, vacuum
  SourceLocation where;
};
struct GraspTable {
  std::string file;
  std::vector<Grasp> entries;
  const Grasp* Find(const std::string& instance) const;  // the instance, else its bare name
};
GraspTable ReadGrasps(const std::filesystem::path& path);
// The grasps in the grasps-file format ReadGrasps reads (one line each, no header).
std::string GraspFileText(const GraspTable& grasps);

// The seed's cell states and their transitions on the plan's verbs, and `hold`: the cell's
// holder keeps a part that does not stand yet in place through the next step.
enum class CellState { kPlace, kWeld, kFlip, kHold };
enum class PlanVerb { kMate, kWeld, kInvert, kHold };
const char* CellStateName(CellState state);
CellState NextState(CellState state, PlanVerb verb);

struct PlanOperation {
  PlanVerb verb = PlanVerb::kMate;
  std::vector<std::string> moving;  // mate: the part(s) inserted; invert: the parts turned;
                                    // hold: the part held
  Vec3 direction = Vec3(0, 0, -1);  // mate: in the cell's frame
  std::string gripper;              // mate
  std::string weld_part, weld_other;
  Vec3 point = Vec3::Zero();        // weld: in the cell's frame
  int turn_from = -1, turn_to = -1;  // a turn (positioner): the orientations before and after
  std::string text;
  int line = 0;
};
// Reads plan.txt (seed figure 3); InputError with file and line for anything else.
std::vector<PlanOperation> ParsePlanText(const std::string& text, const std::string& file);

// The orientation (planning/orientation.h) the cell holds the product in at each operation
// (for an invert or a turn: after it). Plans end upright; a turn names the axes up before and
// after it, so the start is known from the first turn, else from the number of inversions.
// InputError naming the line for an inversion while turned or a turn from another pose.
std::vector<int> PlanOrientations(const std::vector<PlanOperation>& plan, const std::string& file);

struct PartPose {
  std::string name;
  Bounds bounds;  // assembled pose, product frame
};

// A declared tool operation (`2-part-tool`), to name the tool of a weld step.
struct ToolPose {
  std::string tool;
  std::string part_a, part_b;
  Vec3 point = Vec3::Zero();  // product frame
};

struct ProgramInput {
  std::string name = "assemble";
  std::string units;
  std::string plan_file;
  std::vector<PartPose> parts;
  std::vector<ToolPose> tools;
  const Workcell* workcell = nullptr;
  const LocationTable* locations = nullptr;
  const GraspTable* grasps = nullptr;
};

struct TaskCall {
  std::string routine;
  std::vector<std::pair<std::string, std::string>> arguments;  // parameter, value (V+ text)
  CellState state = CellState::kPlace;
  std::string comment;  // the plan line it comes from
};

// Throws InputError for a part with no grasp, a grasp its gripper cannot hold, a missing
// location, a plan naming an unknown part.
std::vector<TaskCall> TranslatePlan(const std::vector<PlanOperation>& plan, const ProgramInput& input);

std::string EmitVPlus(const std::vector<TaskCall>& calls, const ProgramInput& input, const std::string& tool_version);
std::string EmitJson(const std::vector<TaskCall>& calls, const ProgramInput& input, const std::string& tool_version);

}  // namespace archimedes::robot
