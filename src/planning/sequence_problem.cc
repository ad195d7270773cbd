#include "archimedes/planning/sequence_problem.h"

#include <stdexcept>

namespace archimedes::planning {

int SequenceProblem::FindDirection(const Vec3& v) const {
  int best = -1;
  double best_cos = direction_cosine;
  for (int d = 0; d < static_cast<int>(directions.size()); ++d) {
    const double c = directions[d].dot(v.normalized());
    if (c >= best_cos) {
      best_cos = c;
      best = d;
    }
  }
  return best;
}

void SequenceProblem::CheckConsistent() const {
  const auto n = static_cast<std::size_t>(parts);
  if (names.size() != n || neighbours.size() != n || gripper.size() != n ||
      blocking.parts() != parts ||
      blocking.directions() != static_cast<int>(directions.size())) {
    throw std::invalid_argument("SequenceProblem: sizes of its parts disagree");
  }
  for (const SubassemblyUnit& s : subassemblies) {
    if (s.parts.words() != words()) throw std::invalid_argument("SequenceProblem: subassembly width");
  }
  for (const ToolOperation& t : tools) {
    if (t.occluders.words() != words()) throw std::invalid_argument("SequenceProblem: occluder width");
  }
  if (orientations != 2 && orientations != kOrientationCount) {
    throw std::invalid_argument("SequenceProblem: a cell has 2 or 6 orientations");
  }
  if (grasps.enabled && (grasps.candidates.size() != static_cast<std::size_t>(orientations) ||
                         grasps.labels.size() != static_cast<std::size_t>(orientations))) {
    throw std::invalid_argument("SequenceProblem: grasp options for every orientation");
  }
}

}  // namespace archimedes::planning
