// The geometric engine (seed 2.4.2): recursive removal finds one plan; where none exists it
// returns a proof, the stuck subassembly and, per direction, what blocks each of its parts.
#pragma once

#include <string>
#include <vector>

#include "archimedes/planning/enumeration.h"
#include "archimedes/planning/plan.h"
#include "archimedes/planning/separation.h"

namespace archimedes::planning {

// A node of a two-handed assembly tree: `moving` leaves `rest` along direction (removal).
struct TreeNode {
  PartSet parts;
  int moving = -1, rest = -1;  // child node indices; -1 for a leaf (one part)
  int direction = -1;
};

struct AssemblyTree {
  std::vector<TreeNode> nodes;
  int root = -1;
  bool Linear() const;  // every split takes off a single part
};

struct Blocker {
  int direction = -1;
  int part = -1;
  PartSet by;  // the parts of the stuck set that block `part` along `direction`
};

struct InfeasibilityProof {
  // A subassembly that no single translation separates into two groups (so no part of the
  // product can be assembled as a tree, whatever the rest does); empty when the obstacle is
  // the connectivity rule alone.
  PartSet stuck;
  std::vector<Blocker> blockers;
  // Set when trees exist but every one needs a subassembly that is not connected.
  bool connectivity_only = false;
};

struct GeometricResult {
  bool feasible = false;
  bool exhausted = false;  // the budget ended the search before an answer
  AssemblyTree tree;
  InfeasibilityProof proof;
};

GeometricResult FindAssemblyTree(const SeparationOracle& oracle, bool connected,
                                 const SearchBudget& budget);

// The operations that build the tree, subassemblies first; welds follow the mate that brings
// their two parts together (their visibility is not checked here).
Plan TreeToPlan(const SeparationOracle& oracle, const AssemblyTree& tree);

// Human-readable lines of a proof (for plan.txt and the summary).
std::vector<std::string> DescribeProof(const SequenceProblem& problem,
                                       const InfeasibilityProof& proof);

}  // namespace archimedes::planning
