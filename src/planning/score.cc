#include "archimedes/planning/score.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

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
  // Disassembly order: undo the plan's mates from the last, counting before each the parts
  // that could leave alone (along some direction no present part blocks them). Each part's
  // present blockers are counted per direction, and a part that leaves lowers the counts of
  // those it blocks: the relation's size in all, not a removability check of every present
  // part at every step (N^2 of them: minutes at 10,000 parts).
  const BlockingRelation& relation = p.blocking;
  const int n = p.parts, directions = relation.directions();
  std::vector<std::uint32_t> first(n + 1, 0);  // per blocker q: where its (part, direction)s start
  std::vector<int> blockers(static_cast<std::size_t>(n) * directions, 0);
  for (int part = 0; part < n; ++part) {
    for (int d = 0; d < directions; ++d) {
      relation.ForEachBlocker(d, part, [&](int q) {
        ++first[q + 1];
        ++blockers[static_cast<std::size_t>(part) * directions + d];
      });
    }
  }
  for (int q = 0; q < n; ++q) first[q + 1] += first[q];
  std::vector<std::uint32_t> blocked(first[n]);  // part * directions + d, grouped by blocker
  {
    std::vector<std::uint32_t> next(first.begin(), first.end() - 1);
    for (int part = 0; part < n; ++part) {
      for (int d = 0; d < directions; ++d) {
        relation.ForEachBlocker(d, part, [&](int q) {
          blocked[next[q]++] = static_cast<std::uint32_t>(part * directions + d);
        });
      }
    }
  }
  std::vector<int> open(n, 0);  // per part: directions with no blocker present
  for (std::size_t i = 0; i < blockers.size(); ++i) open[i / directions] += blockers[i] == 0;
  PartSet present = p.AllParts();
  int present_count = n, free_count = 0;
  for (int part = 0; part < n; ++part) free_count += open[part] > 0;
  double sum = 0.0;
  int steps = 0;
  for (auto it = best.steps.rbegin(); it != best.steps.rend(); ++it) {
    if (it->kind != StepKind::kMate || present_count < 2) continue;
    sum += static_cast<double>(free_count) / present_count;
    ++steps;
    it->moving.ForEach([&](int q) {
      if (!present.Test(q)) return;
      present.Reset(q);
      --present_count;
      free_count -= open[q] > 0;
      for (std::uint32_t k = first[q]; k < first[q + 1]; ++k) {
        const int part = static_cast<int>(blocked[k] / directions);
        if (--blockers[blocked[k]] == 0 && ++open[part] == 1 && present.Test(part)) ++free_count;
      }
    });
  }
  s.free_parts = steps ? sum / steps : 1.0;
  s.score = 100.0 * (s.cost + s.directions + s.freedom + s.free_parts) / 4.0;
  return s;
}

}  // namespace archimedes::planning
