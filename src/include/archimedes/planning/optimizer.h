// The optimizing planner (seed 2.4.3): A* over (parts left, the orientation the cell holds it in,
// last gripper, and whatever else the weighted cost terms need), in disassembly order, with
// recommended subassemblies planned on their own and then moved as units. Each search state
// may be settled up to K times, so the first K goals popped are the K cheapest sequences.
// A subassembly keeps its cheapest build for each (first gripper, last gripper, end
// orientation), so choosing among them at the level above keeps the hybrid search exact. In
// workcell mode the cell has one assembly fixture: a subassembly is built on it first, as the
// base of the level above.
#pragma once

#include <string>
#include <vector>

#include "archimedes/planning/enumeration.h"
#include "archimedes/planning/plan.h"
#include "archimedes/planning/separation.h"

namespace archimedes::planning {

struct OptimizeRequest {
  CostWeights weights;
  int top_k = 1;
  // Every intermediate subassembly connected through contacts. In workcell mode parts may
  // stand on the fixture, so the rule is not applied there.
  bool connected = true;
  SearchBudget budget;
  // Apply the problem's stability rule, when it has one (the planner first searches without
  // it: when the cheapest plans stand they are the cheapest that stand).
  bool stability = true;
};

struct OptimizeResult {
  std::vector<Plan> ranked;  // cheapest first
  bool exhausted = false;    // the budget stopped the search (plans found may not be optimal)
  std::size_t expanded = 0;  // search states settled
  double seconds = 0.0;
  std::vector<std::string> notes;
};

OptimizeResult OptimizePlans(const SeparationOracle& oracle, const OptimizeRequest& request);

}  // namespace archimedes::planning
