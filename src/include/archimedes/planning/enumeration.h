// Exact enumeration of the whole state space (DESIGN.md section 4): the state graph of all
// linear sequences and the AND/OR graph of all two-handed monotone assembly trees, with their
// counts in arbitrary precision. States are part sets, interned and memoized; a budget of
// states, memory and time turns the counts into marked lower bounds instead of running away.
#pragma once

#include <chrono>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "archimedes/planning/part_set.h"
#include "archimedes/planning/separation.h"

namespace archimedes::planning {

using SearchClock = std::chrono::steady_clock;

struct SearchBudget {
  std::size_t max_states = 4'000'000;
  std::size_t max_memory_bytes = std::size_t{1} << 30;
  double max_seconds = 10.0;
  // The end of the stage the search is part of: searches side by side, or one after the other,
  // share it, so the stage ends by then.
  SearchClock::time_point deadline = SearchClock::time_point::max();
  // Steps of work (states, candidate moves and splits examined): a bound that, unlike time,
  // gives the same answer on every machine and under any load.
  std::size_t max_work = std::numeric_limits<std::size_t>::max();

  // When a search that starts at `start` stops: max_seconds later, or at the deadline if that
  // comes first.
  SearchClock::time_point EndFrom(SearchClock::time_point start) const {
    const std::chrono::duration<double> own(max_seconds);
    if (!(own < deadline - start)) return deadline;
    return start + std::chrono::duration_cast<SearchClock::duration>(own);
  }
};

struct EnumerationRequest {
  bool connected = true;  // every intermediate subassembly connected through contacts
  SearchBudget budget;
  // The graphs are kept for the result file only while states + edges stay below this.
  std::size_t graph_limit = 200'000;
};

struct ExactCount {
  std::string decimal = "0";  // the count, or a lower bound when !exact
  double log10 = 0.0;         // -inf for zero
  bool exact = true;
  std::size_t states = 0;     // memoized states
  std::size_t work = 0;       // steps of work (see SearchBudget::max_work)
  double seconds = 0.0;
  std::string stopped_by;  // "states", "work", "memory" or "time" when !exact
  // When !exact, where the bound comes from if not from the search itself: "half the linear
  // count" (trees) or "the plan found".
  std::string bound_from;
};

// Edges of the linear state graph: removing `part` from state `from` along `direction` gives
// state `to`. Edges of the AND/OR graph: state `node` splits into `moving` (which leaves along
// `direction`) and `rest`. States are listed by id.
struct StateGraph {
  bool complete = false;  // false when the limit or the budget cut it
  std::vector<PartSet> states;
  struct LinearEdge {
    int from, to, part, direction;
  };
  struct SplitEdge {
    int node, moving, rest, direction;
  };
  std::vector<LinearEdge> linear_edges;
  std::vector<SplitEdge> split_edges;
};

struct EnumerationResult {
  ExactCount linear, trees;
  // Under the stability rule: CountStandingLinear and CountStandingTrees.
  std::optional<ExactCount> standing, standing_trees;
  StateGraph linear_graph, and_or_graph;
};

EnumerationResult Enumerate(const SeparationOracle& oracle, const EnumerationRequest& request);

// Raises counts a budget cut to what else is known: one linear sequence or one tree found (by
// the plan searches, under the same rules), and for the trees half the linear count (a linear
// sequence is a tree that splits off one part at a time, and two sequences give the same tree
// only when they differ in the order of their last two parts).
void RaiseLowerBounds(EnumerationResult& counts, bool linear_found, bool tree_found);
// The same for the standing counts: a plan found that stands, one part a step, is a standing
// linear sequence, and a standing tree too when it holds no part (trees have no holds).
void RaiseStandingBounds(EnumerationResult& counts, bool linear_found, bool tree_found);

// The counts alone, on a subset of the parts (used by tests and the benchmark).
ExactCount CountLinear(const SeparationOracle& oracle, const PartSet& parts,
                       const EnumerationRequest& request, StateGraph* graph = nullptr);
ExactCount CountTrees(const SeparationOracle& oracle, const PartSet& parts,
                      const EnumerationRequest& request, StateGraph* graph = nullptr);

// Under the stability rule (the problem's StabilityChecker, docs/stability.md): the linear
// sequences of all parts that the rule admits. Each part goes in by one translation (in a cell:
// straight down, with the product in one of the cell's orientations) into a state that stands
// in that orientation, and then either the state stands, or it stands with that part held, and
// the next part goes in in the same orientation and leaves every part standing on its own (a
// hold lasts one step). The product ends standing upright. A sequence counts once however many
// orientations and holds admit it. The cell's tools and grasps are not checked, nor the
// connectivity rule (parts stand on the fixture).
ExactCount CountStandingLinear(const SeparationOracle& oracle, const EnumerationRequest& request);
// The assembly trees whose every subassembly stands, each built on a fixture of its own: a
// split {M, R} of a subassembly S counts when one side, connected through its contacts (it is
// carried as one), goes into the other by one translation
// (in a cell: straight down in one of its orientations) without reaching below the fixture
// under the other, and the other side and S stand in that orientation. The product ends
// upright. Counted once per tree however many orientations admit it; no holds.
ExactCount CountStandingTrees(const SeparationOracle& oracle, const EnumerationRequest& request);

}  // namespace archimedes::planning
