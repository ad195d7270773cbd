#include "archimedes/planning/score.h"

#include <cmath>
#include <algorithm>

namespace archimedes::planning {

AssemblabilityScore ScoreAssemblability(const SequenceResult& result) {
  AssemblabilityScore s;
  const SequenceProblem& p = result.problem;
  if (!result.feasible || result.ranked.empty()) return s;
  const Plan& best = result.ranked.front();
  s.cost = 1.0 / (1.0 + best.cost);
  s.directions = best.terms.distinct_directions > 0 ? 1.0 / best.terms.distinct_directions : 1.0;
  if (p.parts <= 1) {
    s.freedom = 1.0;
  } else if (std::isfinite(result.counts.linear.log10)) {
    const double log_factorial = std::lgamma(p.parts + 1.0) / std::log(10.0);
    s.freedom = std::clamp(result.counts.linear.log10 / log_factorial, 0.0, 1.0);
  }
  // Disassembly order: undo the plan's mates from the last.
  const SeparationOracle oracle(p);
  PartSet present = p.AllParts();
  double sum = 0.0;
  int steps = 0;
  for (auto it = best.steps.rbegin(); it != best.steps.rend(); ++it) {
    if (it->kind != StepKind::kMate || present.Count() < 2) continue;
    int free = 0;
    present.ForEach([&](int part) { free += oracle.Removable(part, present.Without(part)); });
    sum += static_cast<double>(free) / present.Count();
    ++steps;
    present = present.Minus(it->moving);
  }
  s.free_parts = steps ? sum / steps : 1.0;
  s.score = 100.0 * (s.cost + s.directions + s.freedom + s.free_parts) / 4.0;
  return s;
}

}  // namespace archimedes::planning
