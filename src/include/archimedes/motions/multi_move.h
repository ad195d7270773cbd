// Multi-move disassembly (DESIGN.md section 11): parts come apart by several partial
// translations of groups before the first removal, as interlocking puzzles and latches do.
// Breadth first over configurations (the parts' offsets relative to the group's first part),
// so the level found (the moves up to and including the first removal) is the fewest; the
// candidate distances of a move are where faces normal to its direction come into alignment
// and the distance to contact, each free along the way by construction.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "archimedes/model/assembly.h"

namespace archimedes {

struct MultiMoveRequest {
  std::vector<Vec3> directions;        // the run's direction set
  double tolerance = 1e-6;             // contact tolerance, in the model's unit
  std::size_t max_states = 2'000'000;  // configurations over all the searches
  double max_seconds = 10.0;
  // Groups of a current group of at most this many parts are all its subsets; larger ones move
  // one part or all but one.
  int all_subsets_up_to = 12;
};

struct Motion {
  std::vector<int> parts;  // the parts that move (indices into the assembly)
  int direction = -1;      // into MultiMoveRequest::directions
  double distance = 0;     // for a removal: until its bounds clear the rest's
  bool removal = false;
};

struct MultiMoveResult {
  bool found = false;           // every part came apart
  bool optimal = false;         // the first removal's level is proven the fewest
  int first_removal_moves = 0;  // the level: moves up to and including the first removal
  std::size_t states = 0;       // configurations visited
  std::string stopped_by;       // "states" or "time" when a budget ended it
  std::vector<Motion> motions;  // the whole disassembly, in order
};

// One thread (the shared puzzles need at most 70 configurations).
MultiMoveResult PlanMultiMove(const Assembly& assembly, const MultiMoveRequest& request);

// plan.txt's line for a move: `(move P Q by (0, 0, 1) distance 0.2)` or `(remove P Q by (1, 0,
// 0))` (disassembly order; assembly is the reverse).
std::string FormatMotion(const Motion& motion, const std::vector<std::string>& names,
                         const std::vector<Vec3>& directions);

}  // namespace archimedes
