// The assemblability score of one assembly (0 to 100, higher is easier to assemble), from its
// sequence result. Defined in the README; each component is in [0, 1]:
//   cost        1 / (1 + best cost)
//   directions  1 / (distinct insertion directions of the best plan), 1 for a single part
//   freedom     log10(count_linear) / log10(N!), the share of all orderings that work, on a
//               log scale (0 when the count is 0 or N = 1 gives 1)
//   free parts  the mean, over the best plan's steps in disassembly order, of the fraction of
//               the parts left that could leave by one translation at that step
// score = 100 * (cost + directions + freedom + free parts) / 4, and 0 when no plan exists.
#pragma once

#include "archimedes/planning/sequence_planner.h"

namespace archimedes::planning {

AssemblabilityScore ScoreAssemblability(const SequenceResult& result);

}  // namespace archimedes::planning
