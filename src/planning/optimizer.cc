#include "archimedes/planning/optimizer.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <limits>
#include <optional>
#include <queue>
#include <unordered_map>

namespace archimedes::planning {

namespace {

using Clock = SearchClock;

// One way to build a recommended subassembly on its own.
struct Build {
  std::vector<PlanStep> steps;
  int first_gripper = -1, last_gripper = -1;
  int orientation = kUpright;  // the orientation it ends in
  double cost = 0.0;      // its own tool changes, inversions, direction changes, ...
  int depth = 0;
};

// What moves at one level of the plan: a part, or a recommended subassembly (with the ways
// to build it that differ in what the rest of the plan sees: grippers and orientation).
struct Unit {
  PartSet parts;
  std::string name;  // the subassembly's name; empty for a part
  int gripper = -1;  // a part's gripper
  std::vector<Build> builds;
  bool IsPart() const { return builds.empty(); }
  int Variants() const { return IsPart() ? 1 : static_cast<int>(builds.size()); }
  // The gripper that carries it in, and the one the step before it in the cell meets.
  int CarryGripper(int v) const { return IsPart() ? gripper : builds[v].last_gripper; }
  int FirstGripper(int v) const {
    if (IsPart()) return gripper;
    return builds[v].first_gripper >= 0 ? builds[v].first_gripper : builds[v].last_gripper;
  }
};

struct Move {
  int unit = -1;
  int build = 0;
  int direction = -1;  // removal direction index
  int orientation = kUpright;
  int grasp = -1;      // the grasp candidate used, when grasps are checked
  // The unit does not stand when placed: the cell holds it through the next step.
  bool hold = false;
};

struct LevelPlan {
  std::vector<Move> removals;  // disassembly order
  int base = -1, base_build = 0;
  int base_orientation = kUpright;
  int base_grasp = -1;
  bool base_hold = false;
  double cost = 0.0;
};

struct LevelOptions {
  int k = 1;
  int root_orientation = kUpright;  // the orientation the level must end in
  std::optional<int> last_gripper;  // the gripper of the level's last insertion, if fixed
  bool best_per_base_gripper = false;  // every goal class, not the first k goals
};

struct Label {
  int state = -1;  // -1: a finished plan
  int orientation = kUpright;
  int gripper = -1;
  int last_direction = -1;
  int depth = 0;
  int removed = 0;
  bool hold = false;  // move.hold: the step after it must leave the state standing on its own
  PartSet used;  // directions used (only when weighted)
  double g = 0.0;
  int sideways = 0;  // insertions not straight down: breaks ties between equal costs
  int parent = -1;
  Move move;
  int base = -1, base_build = 0;
};

struct Key {
  int state;
  int orientation, gripper, last_direction, depth;
  bool hold;
  PartSet used;
  bool operator==(const Key&) const = default;
};
struct KeyHash {
  std::size_t operator()(const Key& k) const {
    std::uint64_t h = k.used.words() ? k.used.Hash() : 0x12345;
    for (std::uint64_t v :
         {std::uint64_t(k.state), std::uint64_t(k.orientation), std::uint64_t(k.gripper + 1),
          std::uint64_t(k.last_direction + 1), std::uint64_t(k.depth), std::uint64_t(k.hold)}) {
      h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    }
    return h;
  }
};

class LevelSearch {
 public:
  LevelSearch(const SeparationOracle& oracle, const OptimizeRequest& request,
              const std::vector<Unit>& units, const PartSet& parts, Clock::time_point start)
      : oracle_(oracle),
        problem_(oracle.problem()),
        request_(request),
        units_(units),
        parts_(parts),
        table_(problem_.words()),
        end_(request.budget.EndFrom(start)) {
    // In the cell a part leaves upward: along the product axis that points up.
    for (int o = 0; o < kOrientationCount; ++o) removal_up_[o] = problem_.FindDirection(UpAxis(o));
    const int up = removal_up_[kUpright];
    if (up >= 0) preferred_.push_back(up);
    for (int d = 0; d < static_cast<int>(problem_.directions.size()); ++d) {
      if (d != up) preferred_.push_back(d);
    }
    const CostWeights& w = request_.weights;
    track_direction_ = w.direction_change > 0;
    track_used_ = w.distinct_direction > 0;
    track_depth_ = w.tree_depth > 0;
    use_heuristic_ = problem_.grippers.size() <= 64;
    // The heuristic asks this of every part of every state pushed: once here, not per push.
    gripper_bit_of_part_.assign(problem_.parts, 0);
    if (use_heuristic_) {
      for (const Unit& unit : units_) {
        if (unit.parts.Count() == 1 && unit.gripper >= 0) {
          gripper_bit_of_part_[unit.parts.First()] = std::uint64_t{1} << unit.gripper;
        }
      }
    }
  }

  std::vector<LevelPlan> Run(const LevelOptions& options, bool& exhausted, std::size_t& expanded) {
    options_ = options;
    if (request_.connected && !problem_.workcell && !problem_.stability &&
        !oracle_.Connected(parts_))
      return {};
    // With one plan wanted: first a plain A* on a small allowance (its ties keep the parts'
    // input order); if that is not enough, a greedy plan bounds the search, and once every
    // open label costs at least as much, that plan is proven cheapest (plateaus of equal cost
    // are not walked).
    if (options.k == 1 && !options.best_per_base_gripper) {
      bool cut = false;
      std::vector<LevelPlan> found = Search(options, /*use_bound=*/false, kPlainAllowance, cut, expanded);
      if (!found.empty() || !cut) return found;
      Reset();
    }
    bool cut = false;
    std::vector<LevelPlan> found =
        Search(options, options.k == 1 && !options.best_per_base_gripper, request_.budget.max_states, cut, expanded);
    exhausted = exhausted || cut;
    return found;
  }

 private:
  static constexpr std::size_t kPlainAllowance = 20'000;

  void Reset() {
    labels_.clear();
    open_ = {};
    settled_.clear();
  }

  std::vector<LevelPlan> Search(const LevelOptions& options, bool use_bound, std::size_t allowance,
                                bool& cut, std::size_t& expanded) {
    std::vector<LevelPlan> found;
    std::vector<int> classes_seen;
    Label start;
    start.state = table_.Insert(parts_).first;
    start.orientation = problem_.workcell ? options.root_orientation : kUpright;
    start.used = PartSet(track_used_ ? WordsFor(static_cast<int>(problem_.directions.size())) : 0);
    Push(std::move(start));
    const int k = options.k;
    const int greedy = use_bound ? GreedyGoal(0) : -1;
    const double bound = greedy >= 0 ? labels_[greedy].g : std::numeric_limits<double>::infinity();
    while (!open_.empty() && (options.best_per_base_gripper || static_cast<int>(found.size()) < k)) {
      const Entry top = open_.top();
      if (greedy >= 0 && top.f >= bound - 1e-9) {
        found.push_back(Reconstruct(greedy));
        return found;
      }
      open_.pop();
      const Label label = labels_[top.label];
      if (label.state < 0) {
        if (options.best_per_base_gripper) {
          const int cls = units_[label.base].FirstGripper(label.base_build);
          if (std::find(classes_seen.begin(), classes_seen.end(), cls) != classes_seen.end()) continue;
          classes_seen.push_back(cls);
        }
        found.push_back(Reconstruct(top.label));
        continue;
      }
      int& settled = settled_[KeyOf(label)];
      if (settled >= k) continue;
      ++settled;
      ++expanded;
      if (labels_.size() > allowance || OutOfBudget()) {
        cut = true;
        break;
      }
      Expand(top.label);
    }
    if (found.empty() && greedy >= 0) found.push_back(Reconstruct(greedy));
    return found;
  }

  struct Entry {
    double f;
    int sideways;
    int remaining;
    int label;
    bool operator<(const Entry& o) const {  // std::priority_queue pops the largest
      if (f != o.f) return f > o.f;
      if (sideways != o.sideways) return sideways > o.sideways;
      if (remaining != o.remaining) return remaining > o.remaining;
      return label > o.label;
    }
  };

  Key KeyOf(const Label& l) const {
    return Key{l.state,
               l.orientation,
               l.gripper,
               track_direction_ ? l.last_direction : -1,
               track_depth_ ? l.depth : 0,
               l.hold,
               track_used_ ? l.used : PartSet()};
  }

  bool OutOfBudget() const {
    if (labels_.size() > request_.budget.max_states) return true;
    // Asked once an expansion (which pushes up to a label per part, each with its state): the
    // clock and the sums are cheap beside that, and a sparser check let a 10,000-part search
    // run past both limits. What the search holds: its states, labels, settled keys and open
    // entries (a key's and a label's direction sets are small).
    const std::size_t bytes = table_.bytes() + labels_.capacity() * sizeof(Label) +
                              settled_.size() * (sizeof(Key) + sizeof(int) + 32) +
                              open_.size() * sizeof(Entry);
    return bytes > request_.budget.max_memory_bytes || Clock::now() > end_;
  }

  // Lower bound on tool changes still to come: every gripper of a single part left must be
  // picked up at least once.
  double Heuristic(const PartSet& set, int gripper) const {
    if (!use_heuristic_ || request_.weights.tool_change <= 0) return 0.0;
    std::uint64_t mask = 0;
    set.ForEach([&](int p) { mask |= gripper_bit_of_part_[p]; });
    int needed = std::popcount(mask);
    if (gripper >= 0) {
      if (mask & (std::uint64_t{1} << gripper)) --needed;
    } else if (needed > 0) {
      --needed;
    }
    return request_.weights.tool_change * needed;
  }

  void Push(Label label) {
    const int remaining = label.state >= 0 ? table_.Get(label.state).Count() : 0;
    const double h = label.state >= 0 ? Heuristic(table_.Get(label.state), label.gripper) : 0.0;
    labels_.push_back(std::move(label));
    const int id = static_cast<int>(labels_.size()) - 1;
    open_.push(Entry{labels_[id].g + h, labels_[id].sideways, remaining, id});
  }

  // The first grasp of the unit free with `present` in place: -1 when grasps are not
  // checked, -2 when none is free.
  int FreeGrasp(const Unit& unit, const PartSet& present, int orientation) const {
    if (!problem_.grasps.enabled || !unit.IsPart()) return -1;
    const auto& options = problem_.grasps.candidates[orientation][unit.parts.First()];
    for (std::size_t c = 0; c < options.size(); ++c) {
      if (!present.Intersects(options[c])) return static_cast<int>(c);
    }
    return -2;
  }

  // Can the tool operations between `unit` and `rest` be done right after the unit goes in,
  // with the product in this orientation?
  bool ToolsReachable(const PartSet& unit, const PartSet& present, int orientation) const {
    for (const ToolOperation& op : problem_.tools) {
      const bool a_in = unit.Test(op.part_a), b_in = unit.Test(op.part_b);
      if (a_in == b_in || !present.Test(op.part_a) || !present.Test(op.part_b)) continue;
      if (present.Intersects(op.occluders)) return false;
      if (problem_.workcell &&
          InOrientation(op.direction, orientation).dot(Vec3(0, 0, -1)) < problem_.direction_cosine) {
        return false;
      }
    }
    return true;
  }

  void Expand(int label_id) {
    std::vector<Label> children;
    Successors(label_id, children);
    for (Label& child : children) Push(std::move(child));
  }

  // The labels one step on from labels_[label_id] (finished plans have state -1).
  void Successors(int label_id, std::vector<Label>& out) {
    const Label label = labels_[label_id];
    const PartSet set = table_.Get(label.state);
    const CostWeights& w = request_.weights;
    // Under the stability rule the state must stand as the label holds it (the product after
    // the step that made it, or after the turn to the next step's orientation). Or the part
    // that made it is held through the label's step, in the same orientation, when that step
    // inserts a part and leaves the state standing on its own (a hold lasts one step).
    const StabilityChecker* stability = request_.stability ? problem_.stability.get() : nullptr;
    const bool stands = !stability || stability->Stands(set, label.orientation);
    const bool may_hold = stability && !stands && !label.hold && label.parent >= 0 &&
                          units_[label.move.unit].IsPart();
    if (!stands && !may_hold) return;
    const auto stands_held = [&](const Unit& unit) {
      return unit.IsPart() && stability->Stands(set, label.orientation, unit.parts);
    };
    std::vector<int> present_units;
    for (int u = 0; u < static_cast<int>(units_.size()); ++u) {
      if (set.Test(units_[u].parts.First())) present_units.push_back(u);
    }
    if (present_units.size() == 1) {
      const Unit& base = units_[present_units[0]];
      const int base_grasp = FreeGrasp(base, PartSet(problem_.words()), label.orientation);
      if (base_grasp == -2) return;
      if (!stands && !stands_held(base)) return;
      for (int v = 0; v < base.Variants(); ++v) {
        Label goal = label;
        goal.state = -1;
        goal.parent = label_id;
        goal.base = present_units[0];
        goal.base_build = v;
        goal.move.grasp = base_grasp;
        goal.move.hold = !stands;
        if (!stands) goal.g += w.hold;
        const int carry = base.CarryGripper(v);
        if (label.gripper >= 0 && carry >= 0 && carry != label.gripper) goal.g += w.tool_change;
        int depth = label.removed;
        if (!base.IsPart()) {
          const Build& build = base.builds[v];
          goal.g += build.cost;
          if (build.orientation != label.orientation) goal.g += w.inversion;
          depth += build.depth;
        }
        if (depth > label.depth) goal.g += w.tree_depth * (depth - label.depth);
        out.push_back(std::move(goal));
      }
      return;
    }
    const bool free_directions = !track_direction_ && !track_used_;
    // Parts may stand on the fixture in the cell, and wherever the stability rule holds them.
    const bool connected_rule = request_.connected && !problem_.workcell && !problem_.stability;
    // States reached under the rule are connected: a part keeps the rest connected iff it is
    // not an articulation point.
    const PartSet cut = connected_rule ? oracle_.CutParts(set) : PartSet();
    // Later units first: among equally cheap plans the first found then keeps the parts'
    // input order in assembly order (the designer's order, and stable when a variant of the
    // product adds parts at the end).
    for (auto it = present_units.rbegin(); it != present_units.rend(); ++it) {
      const int u = *it;
      const Unit& unit = units_[u];
      // The cell has one assembly fixture (seed 2.4.6): a subassembly is built on it first and
      // the rest goes onto it, so in workcell mode it can only be the base of its level.
      if (problem_.workcell && !unit.IsPart()) continue;
      const PartSet rest = set.Minus(unit.parts);
      if (connected_rule) {
        const bool keeps = unit.parts.Count() == 1 ? !cut.Test(unit.parts.First())
                                                   : oracle_.Connected(rest);
        if (!keeps) continue;
      }
      const int rest_id = table_.Insert(rest).first;
      // The label's orientation first (no turn), then the others in order.
      const int orientations = problem_.workcell ? problem_.orientations : 1;
      for (int o = 0; o < orientations; ++o) {
        const int orientation = o == 0 ? label.orientation : o <= label.orientation ? o - 1 : o;
        // A held part is let go of only once the next part is in: no turn in between.
        if (!stands && orientation != label.orientation) break;
        if (!ToolsReachable(unit.parts, set, orientation)) continue;
        const int grasp = FreeGrasp(unit, rest, orientation);
        if (grasp == -2) continue;
        std::vector<int> candidates;
        if (problem_.workcell) {
          // Insertions go down world -z: the unit leaves along the product axis pointing up.
          const int d = removal_up_[orientation];
          if (d >= 0) candidates.push_back(d);
        } else {
          candidates = preferred_;
        }
        for (int d : candidates) {
          if (!oracle_.CanLeave(unit.parts, rest, d)) continue;
          // The unit goes in with the product in this orientation, then it turns to the
          // label's: both must stand (asked only of moves the geometry allows: a program each).
          if (stability && orientation != label.orientation && !stability->Stands(set, orientation))
            continue;
          if (!stands && !stands_held(unit)) break;
          if (stability && !stability->model().AboveFixture(unit.parts, rest, orientation)) break;
          for (int v = 0; v < unit.Variants(); ++v) {
          const int carry = unit.CarryGripper(v);
          if (label.parent < 0 && options_.last_gripper && *options_.last_gripper != carry) continue;
          Label child;
          child.state = rest_id;
          child.orientation = orientation;
          child.parent = label_id;
          child.move = Move{u, v, d, orientation, grasp};
          child.removed = label.removed + 1;
          child.g = label.g;
          child.gripper = label.gripper;
          child.hold = !stands;
          child.move.hold = !stands;
          if (!stands) child.g += w.hold;
          // In the cell a subassembly is built (first gripper ... last), then carried in with
          // the last; the step before it meets the first.
          if (carry >= 0) {
            if (label.gripper >= 0 && carry != label.gripper) child.g += w.tool_change;
            child.gripper = unit.FirstGripper(v);
          }
          int unit_depth = 0;
          if (!unit.IsPart()) {
            const Build& build = unit.builds[v];
            child.g += build.cost;
            if (problem_.workcell && build.orientation != orientation) child.g += w.inversion;
            unit_depth = build.depth;
          }
          if (problem_.workcell && orientation != label.orientation) child.g += w.inversion;
          child.last_direction = d;
          child.sideways = label.sideways + (d != removal_up_[kUpright]);
          if (label.last_direction >= 0 && d != label.last_direction) {
            child.g += w.direction_change;
          }
          if (unit.parts.Count() > 1) child.g += w.subassembly_operation;
          child.used = label.used;
          if (track_used_ && !child.used.Test(d)) {
            child.used.Set(d);
            child.g += w.distinct_direction;
          }
          child.depth = label.depth;
          const int depth = child.removed + unit_depth;
          if (depth > label.depth) {
            child.g += w.tree_depth * (depth - label.depth);
            child.depth = depth;
          }
          out.push_back(std::move(child));
          }
          if (free_directions) break;  // which free direction is taken costs nothing
        }
      }
    }
  }

  // How many steps a run with this carry gripper goes on from a label at no extra cost.
  int RunLength(int label_id, int gripper) {
    const std::size_t mark = labels_.size();
    int length = 0, current = label_id;
    std::vector<Label> children;
    while (true) {
      children.clear();
      Successors(current, children);
      const double g = labels_[current].g;
      const auto next = std::find_if(children.begin(), children.end(), [&](const Label& c) {
        return c.state >= 0 && c.g <= g + 1e-12 &&
               units_[c.move.unit].CarryGripper(c.move.build) == gripper;
      });
      if (next == children.end() || OutOfBudget()) break;
      labels_.push_back(*next);
      current = static_cast<int>(labels_.size()) - 1;
      ++length;
    }
    labels_.resize(mark);
    return length;
  }

  // An upper bound: follow the cheapest step; where grippers tie, take the one whose run of
  // free steps is longest, so each gripper's parts go in one run. Returns the finished
  // label's id, or -1.
  int GreedyGoal(int root) {
    int current = root;
    std::vector<Label> children;
    while (true) {
      children.clear();
      Successors(current, children);
      if (children.empty()) return -1;
      double cheapest = std::numeric_limits<double>::infinity();
      for (const Label& c : children) cheapest = std::min(cheapest, c.g);
      int best = -1;
      int best_run = -1;
      std::vector<int> tried;
      std::vector<int> grippers;
      for (const Label& c : children) {
        if (c.g > cheapest + 1e-12 || c.state < 0) continue;
        const int g = units_[c.move.unit].CarryGripper(c.move.build);
        if (std::find(grippers.begin(), grippers.end(), g) == grippers.end()) grippers.push_back(g);
      }
      const bool simulate = grippers.size() > 1;
      for (int i = 0; i < static_cast<int>(children.size()); ++i) {
        const Label& c = children[i];
        if (c.g > cheapest + 1e-12) continue;
        if (best >= 0 && children[best].state >= 0 && c.state >= 0 && c.sideways > children[best].sideways) continue;
        if (c.state < 0) {
          best = i;
          break;
        }
        const int gripper = units_[c.move.unit].CarryGripper(c.move.build);
        if (std::find(tried.begin(), tried.end(), gripper) != tried.end()) continue;
        tried.push_back(gripper);
        if (!simulate) {
          best = i;
          break;
        }
        labels_.push_back(c);
        const int run = RunLength(static_cast<int>(labels_.size()) - 1, gripper);
        labels_.pop_back();
        if (run > best_run) {
          best_run = run;
          best = i;
        }
      }
      labels_.push_back(children[best]);
      current = static_cast<int>(labels_.size()) - 1;
      if (labels_[current].state < 0) return current;
      // Every step interns its successors' states: a 10,000-part descent holds ten million
      // of them, so memory is checked here as well as time (it ran out of a 4 GiB bound).
      if (OutOfBudget()) return -1;
    }
  }

  LevelPlan Reconstruct(int goal_id) {
    LevelPlan plan;
    const Label& goal = labels_[goal_id];
    plan.cost = goal.g;
    plan.base = goal.base;
    plan.base_build = goal.base_build;
    plan.base_grasp = goal.move.grasp;
    plan.base_hold = goal.move.hold;
    plan.base_orientation = labels_[goal.parent].orientation;
    for (int id = goal.parent; labels_[id].parent >= 0; id = labels_[id].parent) {
      plan.removals.push_back(labels_[id].move);
    }
    std::reverse(plan.removals.begin(), plan.removals.end());
    return plan;
  }

  const SeparationOracle& oracle_;
  const SequenceProblem& problem_;
  const OptimizeRequest& request_;
  std::vector<Unit> units_;
  PartSet parts_;
  StateTable table_;
  Clock::time_point end_;
  LevelOptions options_;
  std::vector<int> preferred_;
  std::vector<std::uint64_t> gripper_bit_of_part_;  // a single-part unit's gripper, as a bit
  int removal_up_[kOrientationCount] = {-1, -1, -1, -1, -1, -1};
  bool track_direction_ = false, track_used_ = false, track_depth_ = false;
  bool use_heuristic_ = true;
  std::vector<Label> labels_;
  std::priority_queue<Entry> open_;
  std::unordered_map<Key, int, KeyHash> settled_;
};

PartSet Touching(const SequenceProblem& problem, const PartSet& moving, const PartSet& fixed) {
  PartSet with(problem.words());
  moving.ForEach([&](int p) { with |= problem.neighbours[p]; });
  with &= fixed;
  return with;
}

std::string GraspLabel(const SequenceProblem& problem, int part, int orientation, int grasp) {
  if (grasp < 0 || !problem.grasps.enabled) return "";
  const auto& labels = problem.grasps.labels[orientation];
  return part < static_cast<int>(labels.size()) && grasp < static_cast<int>(labels[part].size()) ? labels[part][grasp] : "";
}

void AppendHold(std::vector<PlanStep>& steps, const PartSet& part, int orientation) {
  PlanStep hold;
  hold.kind = StepKind::kHold;
  hold.moving = part;
  hold.orientation = orientation;
  steps.push_back(std::move(hold));
}

void AppendInvert(std::vector<PlanStep>& steps, const PartSet& parts, int from, int to) {
  PlanStep invert;
  invert.kind = StepKind::kInvert;
  invert.moving = parts;
  invert.turned_from = from;
  invert.orientation = to;
  steps.push_back(std::move(invert));
}

// The steps of one level, in assembly order, with the subassemblies' own plans where they
// are built; in workcell mode the product is turned to `end_orientation` at the end.
std::vector<PlanStep> EmitLevel(const SequenceProblem& problem, const std::vector<Unit>& units,
                                const LevelPlan& plan, int end_orientation) {
  std::vector<PlanStep> steps;
  const Unit& base = units[plan.base];
  PartSet present = base.parts;
  int orientation = plan.base_orientation;
  if (!base.IsPart()) {
    const Build& build = base.builds[plan.base_build];
    steps = build.steps;
    if (build.orientation != orientation) AppendInvert(steps, present, build.orientation, orientation);
  } else {
    PlanStep place;
    place.moving = base.parts;
    place.fixed = PartSet(problem.words());
    place.with = place.fixed;
    place.orientation = orientation;
    place.gripper = base.gripper;
    place.grasp = GraspLabel(problem, base.parts.First(), orientation, plan.base_grasp);
    steps.push_back(std::move(place));
    if (plan.base_hold) AppendHold(steps, base.parts, orientation);
  }
  for (auto it = plan.removals.rbegin(); it != plan.removals.rend(); ++it) {
    const Unit& unit = units[it->unit];
    if (it->orientation != orientation) {
      AppendInvert(steps, present, orientation, it->orientation);
      orientation = it->orientation;
    }
    if (!unit.IsPart()) {
      const Build& build = unit.builds[it->build];
      steps.insert(steps.end(), build.steps.begin(), build.steps.end());
      if (problem.workcell && build.orientation != orientation) {
        AppendInvert(steps, unit.parts, build.orientation, orientation);
      }
    }
    PlanStep mate;
    mate.moving = unit.parts;
    mate.unit_name = unit.name;
    mate.fixed = present;
    mate.with = Touching(problem, unit.parts, present);
    mate.direction = it->direction;
    mate.insertion = -problem.directions[it->direction];
    mate.orientation = orientation;
    mate.gripper = unit.CarryGripper(it->build);
    if (unit.IsPart()) mate.grasp = GraspLabel(problem, unit.parts.First(), orientation, it->grasp);
    steps.push_back(mate);
    if (it->hold) AppendHold(steps, unit.parts, orientation);
    PartSet after = present;
    after |= unit.parts;
    for (int t = 0; t < static_cast<int>(problem.tools.size()); ++t) {
      const ToolOperation& op = problem.tools[t];
      const bool a_in = unit.parts.Test(op.part_a), b_in = unit.parts.Test(op.part_b);
      if (a_in == b_in || !after.Test(op.part_a) || !after.Test(op.part_b)) continue;
      PlanStep weld;
      weld.kind = StepKind::kWeld;
      weld.tool = t;
      weld.orientation = orientation;
      weld.weld_part = a_in ? op.part_a : op.part_b;
      weld.weld_other = a_in ? op.part_b : op.part_a;
      steps.push_back(weld);
    }
    present = std::move(after);
  }
  if (problem.workcell && orientation != end_orientation) {
    AppendInvert(steps, present, orientation, end_orientation);
  }
  return steps;
}

std::vector<Unit> PartUnits(const SequenceProblem& problem, const PartSet& parts) {
  std::vector<Unit> units;
  parts.ForEach([&](int p) {
    Unit u;
    u.parts = PartSet(problem.words());
    u.parts.Set(p);
    u.gripper = problem.gripper[p];
    units.push_back(std::move(u));
  });
  return units;
}

int FirstGripper(const std::vector<PlanStep>& steps) {
  for (const PlanStep& step : steps) {
    if (step.kind == StepKind::kMate && step.gripper >= 0) return step.gripper;
  }
  return -1;
}

int LastGripper(const std::vector<PlanStep>& steps) {
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
    if (it->kind == StepKind::kMate && it->gripper >= 0) return it->gripper;
  }
  return -1;
}

// The cheapest ways to build a subassembly on its own, one per (first gripper, last gripper,
// end orientation): the rest of the plan sees only those, so choosing among them later keeps
// the hybrid search exact.
std::vector<Build> PlanSubassembly(const SeparationOracle& oracle, const OptimizeRequest& request,
                                   const SubassemblyUnit& sub, Clock::time_point start,
                                   OptimizeResult& result) {
  const SequenceProblem& problem = oracle.problem();
  const std::vector<Unit> inner = PartUnits(problem, sub.parts);
  std::vector<std::optional<int>> last_grippers;
  for (const Unit& u : inner) {
    if (std::find(last_grippers.begin(), last_grippers.end(), u.gripper) == last_grippers.end()) {
      last_grippers.push_back(u.gripper);
    }
  }
  const CostWeights& w = request.weights;
  std::vector<Build> builds;
  const int end_orientations = problem.workcell ? problem.orientations : 1;
  for (int end_orientation = 0; end_orientation < end_orientations; ++end_orientation) {
    for (const std::optional<int>& last : last_grippers) {
      LevelSearch search(oracle, request, inner, sub.parts, start);
      LevelOptions options;
      options.root_orientation = end_orientation;
      options.last_gripper = last;
      options.best_per_base_gripper = true;
      for (const LevelPlan& plan : search.Run(options, result.exhausted, result.expanded)) {
        Build build;
        build.steps = EmitLevel(problem, inner, plan, end_orientation);
        build.first_gripper = FirstGripper(build.steps);
        build.last_gripper = LastGripper(build.steps);
        build.orientation = end_orientation;
        const CostTerms terms = MeasurePlan(problem, build.steps);
        build.depth = terms.tree_depth;
        build.cost = w.tool_change * terms.tool_changes + w.inversion * terms.inversions +
                     w.direction_change * terms.direction_changes +
                     w.subassembly_operation * terms.subassembly_operations + w.hold * terms.holds;
        const auto same = std::find_if(builds.begin(), builds.end(), [&](const Build& b) {
          return b.first_gripper == build.first_gripper && b.last_gripper == build.last_gripper &&
                 b.orientation == build.orientation;
        });
        if (same == builds.end()) {
          builds.push_back(std::move(build));
        } else if (build.cost < same->cost) {
          *same = std::move(build);
        }
      }
    }
  }
  std::stable_sort(builds.begin(), builds.end(),
                   [](const Build& a, const Build& b) { return a.cost < b.cost; });
  return builds;
}

}  // namespace

OptimizeResult OptimizePlans(const SeparationOracle& oracle, const OptimizeRequest& request) {
  const SequenceProblem& problem = oracle.problem();
  const auto start = Clock::now();
  OptimizeResult result;

  // Recommended subassemblies first, each on its own (seed 2.4.3).
  std::vector<Unit> units;
  PartSet covered(problem.words());
  for (const SubassemblyUnit& sub : problem.subassemblies) {
    std::vector<Build> builds = PlanSubassembly(oracle, request, sub, start, result);
    if (builds.empty()) {
      result.notes.push_back(fmt::format(
          "the recommended subassembly '{}' has no plan of its own; the product is planned "
          "without it",
          sub.name));
      continue;
    }
    Unit unit;
    unit.parts = sub.parts;
    unit.name = sub.name;
    unit.builds = std::move(builds);
    covered |= sub.parts;
    units.push_back(std::move(unit));
  }
  const bool with_subassemblies = !units.empty();
  for (Unit& u : PartUnits(problem, problem.AllParts().Minus(covered))) units.push_back(std::move(u));

  const PartSet all = problem.AllParts();
  LevelOptions top;
  top.k = std::max(1, request.top_k);
  std::vector<LevelPlan> plans;
  {
    LevelSearch search(oracle, request, units, all, start);
    plans = search.Run(top, result.exhausted, result.expanded);
  }
  if (plans.empty() && with_subassemblies) {
    result.notes.push_back(
        "no plan moves the recommended subassemblies as units; planned part by part instead");
    units = PartUnits(problem, all);
    LevelSearch search(oracle, request, units, all, start);
    plans = search.Run(top, result.exhausted, result.expanded);
  }
  for (const LevelPlan& level : plans) {
    Plan plan;
    plan.steps = EmitLevel(problem, units, level, kUpright);
    plan.terms = MeasurePlan(problem, plan.steps);
    plan.cost = plan.terms.Cost(request.weights);
    plan.linear = true;
    plan.optimal = !result.exhausted;
    plan.origin = "optimizer";
    result.ranked.push_back(std::move(plan));
  }
  std::stable_sort(result.ranked.begin(), result.ranked.end(),
                   [](const Plan& a, const Plan& b) { return a.cost < b.cost; });
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace archimedes::planning
