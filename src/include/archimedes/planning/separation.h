// The questions the planners ask of the blocking relation: can this part or subassembly leave
// the rest along d, which subsets can leave along d (the closed sets of the directional
// blocking graph, through its strongly connected components), and is a subassembly connected.
#pragma once

#include <functional>
#include <vector>

#include "archimedes/planning/part_set.h"
#include "archimedes/planning/sequence_problem.h"

namespace archimedes::planning {

class SeparationOracle {
 public:
  explicit SeparationOracle(const SequenceProblem& problem);

  const SequenceProblem& problem() const { return problem_; }

  // True iff no part of `moving` is blocked along d by a part of `rest`.
  bool CanLeave(const PartSet& moving, const PartSet& rest, int d) const;
  bool CanLeave(int part, const PartSet& rest, int d) const {
    return !rest.Intersects(problem_.blocking.Row(d, part));
  }
  // True iff the part can leave `rest` along some direction (the distinct blocking rows of a
  // part are checked once each, however many directions share them).
  bool Removable(int part, const PartSet& rest) const;
  // The first direction (in direction order) along which `moving` leaves `rest`, or -1.
  int FirstFreeDirection(const PartSet& moving, const PartSet& rest) const;
  int FirstFreeDirection(int part, const PartSet& rest) const;

  // Connected through contacts (single parts and the empty set are connected).
  bool Connected(const PartSet& set) const;
  // The parts of `within` reached from `from` through contacts inside `within`.
  PartSet Reach(const PartSet& within, int from) const;
  // The parts of a connected set whose removal disconnects it (articulation points).
  PartSet CutParts(const PartSet& set) const;

  // The directions whose leaving subsets give every split {S, R} of a set: one of each pair
  // d, -d whose relations mirror each other (S leaves along d iff R leaves along -d).
  const std::vector<int>& split_directions() const { return split_directions_; }

  // Of split_directions(), those whose blocking graph on `set` differs from every earlier one
  // (equal graphs have equal leaving subsets).
  std::vector<int> DistinctSplitDirections(const PartSet& set) const;

  // Calls visit(S, moving, d) once for every split {S, R} of `set` with S and R both connected
  // (and non-empty) and one of them able to leave the other along a split direction: S the side
  // holding the set's first part, `moving` the one of S and R that leaves, along direction d;
  // stops early when visit returns false. `step`, when given, is called at every step of the
  // search (a side grown by one part) with a measure of its work (1 + the set's parts / 8), and
  // stops it by returning false.
  using SplitVisitor = std::function<bool(const PartSet& side, const PartSet& moving, int d)>;
  bool ForEachConnectedSplit(const PartSet& set, const SplitVisitor& visit,
                             const std::function<bool(int)>& step = {}) const;

  // Calls visit(S) for every non-empty proper subset S of `set` that can leave set \ S along
  // d; stops early when visit returns false. Returns false if stopped.
  bool ForEachLeavingSubset(const PartSet& set, int d,
                            const std::function<bool(const PartSet&)>& visit) const;

 private:
  const SequenceProblem& problem_;
  // Per part: the directions of its blocking rows that hold no other of its rows (the only
  // ones that can free it), as indices (copies would be parts x directions part sets).
  std::vector<std::vector<int>> distinct_rows_;
  // Per part: its liaison neighbours, ascending (a walk over a sparse graph of thousands of
  // parts visits its edges, not every part set's words at each vertex).
  std::vector<std::vector<int>> neighbour_lists_;
  std::vector<int> split_directions_;
  // Per split direction: the direction whose blocking rows are its columns (a blocked by b
  // along one is b blocked by a along the other), or -1.
  std::vector<int> split_transposes_;
};

}  // namespace archimedes::planning
