// What the planner needs to know about an assembly, as plain data: the blocking relation over
// the directions, the liaison graph, grippers, tool operations (with the parts that would hide
// each one) and the recommended subassemblies. Built from the model by the pipeline; the
// planner never sees geometry.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "archimedes/blocking/blocking_relation.h"
#include "archimedes/kernels/geometry_types.h"
#include "archimedes/planning/orientation.h"
#include "archimedes/planning/part_set.h"
#include "archimedes/planning/stability.h"

namespace archimedes::planning {

struct ToolOperation {
  std::string tool;
  int part_a = -1, part_b = -1;
  Vec3 point = Vec3::Zero();      // run units, model frame
  Vec3 direction = Vec3::Zero();  // the tool works along this (unit)
  // Parts that the ray from the point back along -direction passes through: the operation is
  // possible only while none of them is present.
  PartSet occluders;
};

struct SubassemblyUnit {
  std::string name;
  PartSet parts;
};

// Grasps the cell can use (workcell mode with `plan --grasps auto`): per orientation
// (planning/orientation.h) and part, each candidate grasp as the set of parts that would be
// in its gripper's way. A part can be inserted only while some candidate's set misses every
// part present.
struct GraspOptions {
  bool enabled = false;
  std::vector<std::vector<std::vector<PartSet>>> candidates;    // [orientation][part][candidate]
  std::vector<std::vector<std::vector<std::string>>> labels;    // what each candidate is
};

struct SequenceProblem {
  int parts = 0;
  std::vector<std::string> names;
  std::vector<Vec3> directions;
  BlockingRelation blocking;          // blocking[d][a][b]
  std::vector<PartSet> neighbours;    // the liaison (contact) graph, one set per part
  std::vector<int> gripper;           // per part: index into grippers, -1 when none declared
  std::vector<std::string> grippers;
  std::vector<ToolOperation> tools;
  std::vector<SubassemblyUnit> subassemblies;
  GraspOptions grasps;
  // Workcell mode (seed 2.4.3): every insertion goes down world -z, the product may be
  // inverted (180 degrees about x) or, with a positioner, turned to any of `orientations`
  // (planning/orientation.h), tools work downward, and parts may stand on the fixture.
  bool workcell = false;
  int orientations = 2;
  std::string fixture = "fixture";
  // The stability rule (DESIGN.md section 12): when set, every state a plan passes through
  // must stand under gravity.
  std::shared_ptr<const StabilityChecker> stability;
  double direction_cosine = std::cos(0.0175);  // directions this close are the same

  int words() const { return WordsFor(parts); }
  PartSet AllParts() const { return PartSet::Full(parts); }
  // Index of the direction in `directions` closest to v within direction_cosine, or -1.
  int FindDirection(const Vec3& v) const;
  // Throws std::invalid_argument when sizes disagree (a programming error, not bad input).
  void CheckConsistent() const;
};

}  // namespace archimedes::planning
