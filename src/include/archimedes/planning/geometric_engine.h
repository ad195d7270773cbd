// The geometric engine (seed 2.4.2): recursive removal finds one plan; where none exists it
// returns a proof, the stuck subassembly and, per direction, what blocks each of its parts.
#pragma once

#include <functional>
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
  PartSet by;  // the parts of its group that block `part` along `direction`
};

// A group of parts that no single translation separates into two (so it cannot be assembled
// as a tree, whatever the rest does), with what blocks each of its parts within it.
struct StuckGroup {
  PartSet parts;
  std::vector<Blocker> blockers;  // by direction, then part
};

struct InfeasibilityProof {
  // Every maximal stuck group, in the order of their first parts: splitting the product
  // wherever one translation can, and its pieces likewise, ends in exactly these (a split of a
  // set splits each of its subsets too, and two stuck groups that share a part form one).
  // Empty when the obstacle is the connectivity rule alone.
  std::vector<StuckGroup> groups;
  // Set when trees exist but every one needs a subassembly that is not connected.
  bool connectivity_only = false;
};

// Why the geometry forbids an entry of the relation, as the pipeline knows it (the planner
// never sees geometry): for a pair blocked both ways in every direction whatever the motion
// (an undeclared interference), a note on the pair; for one entry, a note on it. Either may
// return "" (nothing to add).
struct BlockingNotes {
  std::function<std::string(int a, int b)> pair;
  std::function<std::string(int d, int a, int b)> entry;
};

struct GeometricResult {
  bool feasible = false;
  bool exhausted = false;  // the budget ended the search before an answer
  std::size_t examined = 0;  // parts and subsets tried as the side that leaves
  AssemblyTree tree;
  InfeasibilityProof proof;
};

GeometricResult FindAssemblyTree(const SeparationOracle& oracle, bool connected,
                                 const SearchBudget& budget);

// Whether every split of the tree takes off one part that can leave the rest (so the tree is
// also a linear sequence).
bool IsLinearSequence(const SeparationOracle& oracle, const AssemblyTree& tree);

// The operations that build the tree, subassemblies first; welds follow the mate that brings
// their two parts together (their visibility is not checked here).
Plan TreeToPlan(const SeparationOracle& oracle, const AssemblyTree& tree);

// The maximal stuck groups of the problem's parts (see InfeasibilityProof::groups).
std::vector<StuckGroup> StuckGroups(const SeparationOracle& oracle);

// Human-readable lines of a proof (for plan.txt and the summary): the groups, then per group
// its pair notes and, direction by direction, what blocks each part (with the entry notes).
std::vector<std::string> DescribeProof(const SequenceProblem& problem,
                                       const InfeasibilityProof& proof,
                                       const BlockingNotes& notes = {});

}  // namespace archimedes::planning
