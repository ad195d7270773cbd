// The textual plan in the seed's figure-3 format:
//   (mate alpin_02 with wheel_fixture by (0, 0, -1) using parallel_jaw)
//   (weld a2_01 to hipin_06 at 0.2281, -0.225, -0)
//   (invert SubAssemblySet: a2_01 alpin_02 alpin_03)
// and, in a cell with a positioner, turns that name the product axis up before and after:
//   (turn SubAssemblySet: l-bracket_18 plate_11 from (0, 0, 1) up to (1, 0, 0) up)
// In workcell mode directions and points are given in the cell's frame (the product may be
// inverted or turned); otherwise in the product's frame.
#pragma once

#include <string>
#include <vector>

#include "archimedes/planning/plan.h"

namespace archimedes::planning {

// "(x, y, z)" as plan text writes directions, 4 significant digits, no negative zeros.
std::string FormatDirection(const Vec3& v);
std::string FormatPlanStep(const SequenceProblem& problem, const PlanStep& step);
std::string FormatPlan(const SequenceProblem& problem, const Plan& plan);

}  // namespace archimedes::planning
