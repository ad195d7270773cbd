#include "archimedes/planning/sequence_planner.h"

#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <map>

#include "archimedes/planning/plan_text.h"
#include "archimedes/planning/score.h"

namespace archimedes::planning {

SequenceProblem BuildSequenceProblem(const Assembly& assembly,
                                     const RemovabilityResult& removability,
                                     const std::vector<ToolAccess>& access) {
  SequenceProblem p;
  p.parts = static_cast<int>(assembly.parts.size());
  const int words = p.words();
  for (const Part& part : assembly.parts) p.names.push_back(part.name);
  p.directions = removability.directions;
  p.blocking = removability.blocking;
  p.neighbours.assign(p.parts, PartSet(words));
  for (const auto& [a, b] : removability.liaisons) {
    p.neighbours[a].Set(b);
    p.neighbours[b].Set(a);
  }
  // Grippers: those of the workcell file first (its order), then the declared ones.
  std::map<std::string, int> index;
  auto gripper_id = [&](const std::string& name) {
    const auto [it, inserted] = index.try_emplace(name, static_cast<int>(p.grippers.size()));
    if (inserted) p.grippers.push_back(name);
    return it->second;
  };
  for (const std::string& g : assembly.workcell.Grippers()) gripper_id(g);
  p.gripper.assign(p.parts, -1);
  for (int i = 0; i < p.parts; ++i) {
    const std::string& g = assembly.declarations.gripper_of_part[i];
    if (!g.empty()) p.gripper[i] = gripper_id(g);
  }
  for (std::size_t t = 0; t < assembly.declarations.tools.size(); ++t) {
    const ResolvedTool& r = assembly.declarations.tools[t];
    ToolOperation op;
    op.tool = r.tool;
    op.part_a = r.part_a;
    op.part_b = r.part_b;
    op.point = r.point;
    op.direction = r.direction.normalized();
    op.occluders = PartSet(words);
    if (t < access.size()) {
      for (int o : access[t].occluders) op.occluders.Set(o);
    }
    p.tools.push_back(std::move(op));
  }
  for (const ResolvedSubassembly& s : assembly.declarations.subassemblies) {
    SubassemblyUnit unit;
    unit.name = s.name;
    unit.parts = PartSet(words);
    for (int i : s.parts) unit.parts.Set(i);
    p.subassemblies.push_back(std::move(unit));
  }
  p.workcell = !assembly.workcell.file.empty();
  p.orientations = assembly.workcell.Orientations();
  return p;
}

SequenceResult PlanSequences(SequenceProblem problem, const SequenceOptions& options,
                             const BlockingNotes& notes) {
  // The stage's searches share its time: the counts beside the plan search, and the optimizer
  // after the geometric engine, all stop by one deadline (the oracle's build counts too).
  SearchBudget budget = options.budget;
  budget.deadline = budget.EndFrom(SearchClock::now());
  SequenceResult result;
  result.problem = std::move(problem);
  const SequenceProblem& p = result.problem;
  const SeparationOracle oracle(p);

  EnumerationRequest counting;
  counting.connected = options.connected;
  counting.budget = budget;
  counting.budget.max_work = std::min(budget.max_work, options.count_work);
  // The three searches run side by side and share the memory budget: a quarter for each count
  // (they stop by their work first, as a rule), half for the plan search.
  counting.budget.max_memory_bytes = budget.max_memory_bytes / 4;
  counting.graph_limit = options.graph_limit;
  OptimizeRequest optimize;
  optimize.weights = options.weights;
  optimize.top_k = options.top_k;
  optimize.connected = options.connected;
  optimize.budget = budget;
  optimize.budget.max_memory_bytes = budget.max_memory_bytes / 2;
  // The two counts and the plan search (the geometric engine, then the optimizer) side by side.
  const PartSet all = p.AllParts();
  const std::function<void()> searches[] = {
      [&] {
        result.counts.linear = CountLinear(oracle, all, counting, &result.counts.linear_graph);
      },
      [&] { result.counts.trees = CountTrees(oracle, all, counting, &result.counts.and_or_graph); },
      [&] {
        result.geometric = FindAssemblyTree(oracle, options.connected, optimize.budget);
        if (result.geometric.feasible) result.optimized = OptimizePlans(oracle, optimize);
      }};
  constexpr std::size_t kSearches = std::size(searches);
  const auto run = [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) searches[i]();
  };
  if (options.parallel) {
    options.parallel->ParallelFor(kSearches, 1, run);
  } else {
    run(0, kSearches);
  }
  result.feasible = result.geometric.feasible;
  RaiseLowerBounds(result.counts,
                   result.feasible && IsLinearSequence(oracle, result.geometric.tree),
                   result.feasible);
  // A linear plan needs a linear sequence: where the counts prove there is none, the
  // optimizer's answer (it found none) is not the plan.
  const bool no_linear = result.counts.linear.exact && result.counts.linear.decimal == "0" &&
                         !p.workcell;
  if (no_linear) result.optimized = OptimizeResult{};
  result.notes = result.optimized.notes;

  result.ranked = result.optimized.ranked;
  if (result.ranked.empty() && result.feasible) {
    Plan plan = TreeToPlan(oracle, result.geometric.tree);
    plan.cost = plan.terms.Cost(options.weights);
    if (p.workcell) {
      result.notes.push_back(
          "no sequence meets the workcell's rules (downward insertions, the orientations its "
          "inverter gives, "
          "tools working downward); the plan below is the geometric engine's");
    } else if (!plan.linear) {
      result.notes.push_back(
          "no linear sequence exists; the plan is two-handed (subassemblies built apart, then "
          "joined)");
    }
    result.ranked.push_back(std::move(plan));
  }
  result.score = ScoreAssemblability(result);
  if (!result.ranked.empty()) {
    result.plan_text = FormatPlan(p, result.ranked.front());
  } else {
    result.proof = DescribeProof(p, result.geometric.proof, notes);
    if (result.geometric.exhausted) {
      result.proof.insert(result.proof.begin(),
                          "the search budget ran out before a plan or a proof was found");
    }
  }
  return result;
}

}  // namespace archimedes::planning
