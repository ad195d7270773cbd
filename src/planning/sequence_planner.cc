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

namespace {

std::string Names(const SequenceProblem& problem, const std::vector<int>& parts) {
  std::vector<std::string> names;
  for (int part : parts) names.push_back(problem.names[part]);
  return fmt::format("{}", fmt::join(names, " "));
}

// The first state of `plan` that does not stand, described with its step; empty when all do.
std::string FirstFall(const SequenceProblem& problem, const Plan& plan,
                      const std::vector<StateStability>& states) {
  for (std::size_t s = 0; s < states.size(); ++s) {
    if (states[s].stands) continue;
    return fmt::format("after step {} {}, {}", s + 1, FormatPlanStep(problem, plan.steps[s]),
                       DescribeInstability(problem, states[s], plan.steps[s].orientation));
  }
  return {};
}

// Keeps the ranked plans that stand in every state (the optimizer's do: the rule is in its
// search; the geometric engine's need not), with their states; when none is left, the proof
// names the first state that cannot stand in the cheapest plan without the rule.
void ApplyStabilityRule(const OptimizeResult& relaxed, SequenceResult& result) {
  const SequenceProblem& p = result.problem;
  const StabilityChecker& checker = *p.stability;
  std::vector<Plan> kept;
  std::string first_fall;
  for (Plan& plan : result.ranked) {
    std::vector<StateStability> states = CheckPlanStability(checker, plan.steps, true);
    if (std::all_of(states.begin(), states.end(),
                    [](const StateStability& s) { return s.stands; })) {
      kept.push_back(std::move(plan));
      result.stability.push_back(std::move(states));
    } else if (first_fall.empty()) {
      first_fall = FirstFall(p, plan, states);
    }
  }
  const bool dropped = kept.size() < result.ranked.size();
  result.ranked = std::move(kept);
  if (!result.ranked.empty() && result.ranked.front().origin != "optimizer" &&
      !relaxed.ranked.empty() && p.workcell) {
    // The engine's plan stands, but sequences that meet the cell's rules exist: none stands.
    const Plan& cheapest = relaxed.ranked.front();
    result.notes.assign(
        1,
        fmt::format(
            "no sequence meets the workcell's rules and stands in every state: the cheapest that "
            "meets them falls {}; the plan below is the geometric engine's",
            FirstFall(p, cheapest, CheckPlanStability(checker, cheapest.steps, false))));
  }
  if (!result.ranked.empty() || !dropped) return;
  // Only the geometric engine's plan was left, and it does not stand. Is stability the reason
  // there is no plan? The optimizer without the rule says.
  result.feasible = false;
  if (relaxed.ranked.empty()) {
    result.proof.push_back(fmt::format(
        "{}, and the geometric engine's plan does not stand: it falls {}",
        result.notes.empty() ? "no plan meets the rules" : result.notes.front(), first_fall));
    result.notes.clear();
    return;
  }
  result.notes.clear();
  result.proof.push_back(fmt::format(
      "no plan stands in every state under gravity (friction {}){}: the stability rule (DESIGN.md "
      "section 12; plan --no-stability turns it off)",
      checker.model().friction, result.optimized.exhausted ? " within the search budget" : ""));
  const Plan& plan = relaxed.ranked.front();
  const std::vector<StateStability> states = CheckPlanStability(checker, plan.steps, false);
  const std::string falls = FirstFall(p, plan, states);
  result.proof.push_back("the cheapest plan without the rule falls " + falls);
  PartSet present(p.words());
  for (std::size_t s = 0; s < states.size(); ++s) {
    if (plan.steps[s].kind == StepKind::kMate) present |= plan.steps[s].moving;
    if (states[s].stands) continue;
    result.fall = SequenceResult::Fall{present.Members(), states[s].body, plan.steps[s].orientation,
                                       "the cheapest plan without the rule falls " + falls};
    break;
  }
}

}  // namespace

std::string DescribeInstability(const SequenceProblem& problem, const StateStability& state,
                                int orientation) {
  if (!state.solved) return "the stability program could not be solved (taken as not standing)";
  if (state.stands) return "it stands";
  const StabilityModel& model = problem.stability->model();
  if (state.below_fixture) {
    return fmt::format(
        "{} would reach below the fixture with the product's {} up: the parts present rest on "
        "a flat fixture at their lowest level, and it goes in lower",
        problem.names[state.part], FormatDirection(model.Up(orientation)));
  }
  std::string who = problem.names[state.part];
  if (state.body.size() > 1) {
    std::vector<int> others;
    for (int q : state.body) {
      if (q != state.part) others.push_back(q);
    }
    who += fmt::format(" (joined to {})", Names(problem, others));
  }
  std::string rests;
  if (state.supports.empty() && !state.on_fixture) {
    rests = "it touches nothing that could hold it";
  } else {
    std::vector<std::string> on;
    if (state.on_fixture) on.push_back(problem.fixture);
    for (int q : state.supports) on.push_back(problem.names[q]);
    rests = fmt::format("it rests on {}", fmt::join(on, ", "));
  }
  if (state.support_points > 0) {
    const std::string where =
        state.outside_support > 0
            ? fmt::format("{:.3g} {} outside", state.outside_support, model.units)
            : std::string("over");
    rests += fmt::format(", its centre of mass {} its support polygon ({} point{})", where,
                         state.support_points, state.support_points == 1 ? "" : "s");
  }
  const double force = state.net_force.norm();
  std::string load;
  if (force > 1e-6) {
    load = fmt::format("a net force of {:.3g} of its weight along {} is left on it", force,
                       FormatDirection(state.net_force.normalized()));
  } else {
    load = fmt::format("it tips: a net moment of {:.3g} of its weight times {:.4g} {} about {}",
                       state.net_moment.norm(), model.length_scale, model.units,
                       FormatDirection(state.net_moment.normalized()));
  }
  return fmt::format("{} cannot stand with the product's {} up: {}; {}", who,
                     FormatDirection(model.Up(orientation)), rests, load);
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

  // Under gravity parts stand on the fixture: the contact-connectivity rule is the workcell's,
  // that of the optimizer there; --gravity without a cell lifts it for every search.
  const bool connected = options.connected && !(p.stability && !p.workcell);
  EnumerationRequest counting;
  counting.connected = connected;
  counting.budget = budget;
  counting.budget.max_work = std::min(budget.max_work, options.count_work);
  // The searches run side by side and share the memory budget: a quarter for each count (they
  // stop by their work first, as a rule), half for the plan search. Under the stability rule
  // the two standing counts share one count's work and memory, half each.
  counting.budget.max_memory_bytes = budget.max_memory_bytes / 4;
  counting.graph_limit = options.graph_limit;
  EnumerationRequest standing = counting;
  standing.budget.max_work = counting.budget.max_work / 2;
  standing.budget.max_memory_bytes = counting.budget.max_memory_bytes / 2;
  OptimizeRequest optimize;
  optimize.weights = options.weights;
  optimize.top_k = options.top_k;
  optimize.connected = connected;
  optimize.budget = budget;
  optimize.budget.max_memory_bytes = budget.max_memory_bytes / 2;
  // The counts (under the stability rule, three) and the plan search (the geometric engine,
  // then the optimizer) side by side.
  const PartSet all = p.AllParts();
  OptimizeResult relaxed;  // under the stability rule: the optimizer's plans without it
  const std::function<void()> searches[] = {
      [&] {
        result.counts.linear = CountLinear(oracle, all, counting, &result.counts.linear_graph);
      },
      [&] { result.counts.trees = CountTrees(oracle, all, counting, &result.counts.and_or_graph); },
      [&] {
        if (p.stability) result.counts.standing = CountStandingLinear(oracle, standing);
      },
      [&] {
        if (p.stability) result.counts.standing_trees = CountStandingTrees(oracle, standing);
      },
      [&] {
        result.geometric = FindAssemblyTree(oracle, connected, optimize.budget);
        if (!result.geometric.feasible) return;
        if (!p.stability) {
          result.optimized = OptimizePlans(oracle, optimize);
          return;
        }
        // Every plan that stands meets the other rules: when the cheapest plans under those
        // stand, they are the cheapest that stand, found without a program per state searched.
        OptimizeRequest unchecked = optimize;
        unchecked.stability = false;
        relaxed = OptimizePlans(oracle, unchecked);
        const bool all_stand =
            !relaxed.ranked.empty() &&
            std::all_of(relaxed.ranked.begin(), relaxed.ranked.end(),
                        [&](const Plan& plan) { return PlanStands(*p.stability, plan.steps); });
        result.optimized = all_stand ? relaxed : OptimizePlans(oracle, optimize);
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
  if (p.stability) {
    ApplyStabilityRule(relaxed, result);
    const bool one_part_a_step =
        !result.ranked.empty() &&
        std::all_of(
            result.ranked.front().steps.begin(), result.ranked.front().steps.end(),
            [](const PlanStep& s) { return s.kind != StepKind::kMate || s.moving.Count() == 1; });
    RaiseStandingBounds(result.counts, one_part_a_step,
                        one_part_a_step && result.ranked.front().terms.holds == 0);
  }
  result.score = ScoreAssemblability(result);
  if (!result.ranked.empty()) {
    result.plan_text = FormatPlan(p, result.ranked.front());
  } else if (result.proof.empty()) {
    result.proof = DescribeProof(p, result.geometric.proof, notes);
    if (result.geometric.exhausted) {
      result.proof.insert(result.proof.begin(),
                          "the search budget ran out before a plan or a proof was found");
    }
  }
  return result;
}

}  // namespace archimedes::planning
