// A plan as the operations a cell carries out (seed section 2.1: insert, invert, weld), its
// cost terms, and the user's weights for them (--cost FILE).
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "archimedes/planning/sequence_problem.h"

namespace archimedes::planning {

// kHold: the part just placed does not stand on its own; the cell holds it in place (a
// holder or a second hand takes it from the gripper) through the next step, which makes it
// stand, and then lets go.
enum class StepKind { kMate, kWeld, kInvert, kHold };

struct PlanStep {
  StepKind kind = StepKind::kMate;
  // Mate: the unit inserted; invert: the parts turned over (or turned on the positioner);
  // hold: the part held.
  PartSet moving;
  std::string unit_name;  // a recommended subassembly moved as one
  PartSet fixed;          // mate: the subassembly it joins (empty: it is placed on the fixture)
  PartSet with;           // mate: the parts of `fixed` it touches
  int direction = -1;     // mate: index into the problem's directions of the *removal* motion
  Vec3 insertion = Vec3(0, 0, -1);  // mate: the motion, in the product's frame
  int orientation = kUpright;  // the product's orientation during (invert: after) the step
  int turned_from = kUpright;  // invert: the orientation before
  int gripper = -1;
  int tool = -1;          // weld: index into the problem's tools
  int weld_part = -1, weld_other = -1;
  std::string grasp;      // mate: the grasp chosen, when the planner checked grasps
};

struct CostWeights {
  double tool_change = 1.0;
  double inversion = 1.0;
  double direction_change = 0.0;
  double subassembly_operation = 0.0;
  double distinct_direction = 0.0;
  double tree_depth = 0.0;
  double hold = 1.0;  // per part held through a step (it does not stand when placed)

  // JSON ({"tool_change": 1, ...}) or TOML (tool_change = 1) by the file's extension; unknown
  // keys, non-numbers and negative weights raise InputError naming the file (and line).
  static CostWeights Load(const std::filesystem::path& file);
  bool operator==(const CostWeights&) const = default;
};

struct CostTerms {
  int tool_changes = 0;
  int inversions = 0;
  int direction_changes = 0;
  int subassembly_operations = 0;
  int distinct_directions = 0;
  int tree_depth = 0;
  int holds = 0;

  static constexpr std::array<const char*, 7> kNames = {"tool_changes",
                                                        "inversions",
                                                        "direction_changes",
                                                        "subassembly_operations",
                                                        "distinct_directions",
                                                        "tree_depth",
                                                        "holds"};
  std::array<int, 7> Values() const {
    return {
        tool_changes, inversions, direction_changes, subassembly_operations, distinct_directions,
        tree_depth,   holds};
  }
  double Cost(const CostWeights& w) const;
  bool operator==(const CostTerms&) const = default;
};

struct Plan {
  std::vector<PlanStep> steps;
  CostTerms terms;
  double cost = 0.0;
  bool linear = true;   // every mate moves one part or one recommended subassembly
  bool optimal = false;  // proven cheapest in its search space
  std::string origin;   // "optimizer" or "geometric engine"
};

// The assemblability score and its components (planning/score.h defines them).
struct AssemblabilityScore {
  double score = 0.0;
  double cost = 0.0, directions = 0.0, freedom = 0.0, free_parts = 0.0;
};

// The terms of a plan, from its steps; tree_depth is the depth of the assembly tree the steps
// build (a chain of k insertions has depth k).
CostTerms MeasurePlan(const SequenceProblem& problem, const std::vector<PlanStep>& steps);

// The parts in assembly order (the moving parts of the mates, in order).
std::vector<int> AssemblyOrder(const Plan& plan);

}  // namespace archimedes::planning
