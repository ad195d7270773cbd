// Exact enumeration of the whole state space (DESIGN.md section 4): the state graph of all
// linear sequences and the AND/OR graph of all two-handed monotone assembly trees, with their
// counts in arbitrary precision. States are part sets, interned and memoized; a budget of
// states, memory and time turns the counts into marked lower bounds instead of running away.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "archimedes/planning/part_set.h"
#include "archimedes/planning/separation.h"

namespace archimedes::planning {

struct SearchBudget {
  std::size_t max_states = 4'000'000;
  std::size_t max_memory_bytes = std::size_t{1} << 30;
  double max_seconds = 10.0;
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
  double seconds = 0.0;
  std::string stopped_by;     // "states", "memory" or "time" when !exact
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
  StateGraph linear_graph, and_or_graph;
};

EnumerationResult Enumerate(const SeparationOracle& oracle, const EnumerationRequest& request);

// The counts alone, on a subset of the parts (used by tests and the benchmark).
ExactCount CountLinear(const SeparationOracle& oracle, const PartSet& parts,
                       const EnumerationRequest& request, StateGraph* graph = nullptr);
ExactCount CountTrees(const SeparationOracle& oracle, const PartSet& parts,
                      const EnumerationRequest& request, StateGraph* graph = nullptr);

}  // namespace archimedes::planning
