// The sequence stage of `plan`: from the blocking relation to one plan or a proof, exact
// counts, and the K cheapest sequences (DESIGN.md sections 4 to 6).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "archimedes/blocking/removability.h"
#include "archimedes/blocking/tool_access.h"
#include "archimedes/core/parallel.h"
#include "archimedes/model/assembly.h"
#include "archimedes/planning/enumeration.h"
#include "archimedes/planning/geometric_engine.h"
#include "archimedes/planning/optimizer.h"
#include "archimedes/planning/plan.h"

namespace archimedes::planning {

struct SequenceOptions {
  bool connected = true;
  CostWeights weights;
  int top_k = 1;
  SearchBudget budget;
  // The two exact counts stop sooner than the plan searches: past this much work (see
  // SearchBudget::max_work) they are lower bounds, so that large products get their plan
  // without waiting, and the same bounds on every machine.
  std::size_t count_work = 3'000'000;
  std::size_t graph_limit = 200'000;
  // When set, the counts run beside the geometric engine and the optimizer on its threads
  // (each search is deterministic on its own, so the result does not depend on them).
  ParallelContext* parallel = nullptr;
};

struct SequenceResult {
  SequenceProblem problem;
  EnumerationResult counts;
  GeometricResult geometric;
  OptimizeResult optimized;
  bool feasible = false;      // some plan exists (linear or two-handed) under the rules
  std::vector<Plan> ranked;   // the K cheapest; the geometric engine's plan when no linear one
  std::string plan_text;      // of ranked[0]; empty when there is no plan
  std::vector<std::string> proof;  // why there is no plan
  std::vector<std::string> notes;
  AssemblabilityScore score;
  // Under the stability rule (problem.stability): per ranked plan, how each state after each of
  // its steps stands, with its sideways margin. Every plan kept stands in every state.
  std::vector<std::vector<StateStability>> stability;
  // When no plan stands: the first state of the cheapest plan without the rule that falls
  // (the parts present, the body that falls, the proof's sentence), for the report to show.
  struct Fall {
    std::vector<int> present, body;
    int orientation = 0;
    std::string text;
  };
  std::optional<Fall> fall;
};

// A state that cannot stand, for a proof or a failure report: the part, what it rests on, and
// the load left on it.
std::string DescribeInstability(const SequenceProblem& problem, const StateStability& state,
                                int orientation);

SequenceProblem BuildSequenceProblem(const Assembly& assembly, const RemovabilityResult& removability,
                                     const std::vector<ToolAccess>& access);

// `notes` explain the entries a proof of infeasibility names (BlockingNotes).
SequenceResult PlanSequences(SequenceProblem problem, const SequenceOptions& options,
                             const BlockingNotes& notes = {});

}  // namespace archimedes::planning
