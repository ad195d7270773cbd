#include "archimedes/planning/geometric_engine.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <unordered_set>

#include "archimedes/core/names.h"

namespace archimedes::planning {

namespace {

class Decomposer {
 public:
  Decomposer(const SeparationOracle& oracle, bool connected, const SearchBudget& budget)
      : oracle_(oracle),
        connected_(connected),
        budget_(budget),
        end_(budget.EndFrom(SearchClock::now())) {}

  // Builds a tree for `set` into tree_, returning its node index, or -1.
  int Decompose(const PartSet& set) {
    if (set.Count() == 1) return Leaf(set);
    if (failed_.count(set) || OutOfBudget()) return -1;
    // Single parts first, so the plan stays linear where it can.
    int found = -1;
    // Once the budget is spent every branch fails at once: stop looking (unwinding a
    // 10,000-deep branch part by part, each trying every other part, took hours).
    set.ForEach([&](int part) {
      if (found >= 0 || stop_branch_ || exhausted_) return;
      ++examined_;
      const PartSet rest = set.Without(part);
      const int d = oracle_.FirstFreeDirection(part, rest);
      if (d < 0) return;
      if (connected_ && !oracle_.Connected(rest)) return;
      const int rest_node = Decompose(rest);
      if (rest_node < 0) {
        // Without the connectivity rule, a subset of a plannable set is plannable: one
        // failure settles the whole set.
        if (!connected_) stop_branch_ = true;
        return;
      }
      PartSet single(set.words());
      single.Set(part);
      found = Node(set, Leaf(single), rest_node, d);
    });
    if (stop_branch_) {
      stop_branch_ = false;
      return Fail(set);
    }
    if (found >= 0) return found;
    if (exhausted_) return -1;  // not a failure: unknown
    for (int d : oracle_.DistinctSplitDirections(set)) {
      if (found >= 0 || stop_branch_ || exhausted_) break;
      oracle_.ForEachLeavingSubset(set, d, [&](const PartSet& moving) {
        if (moving.Count() == 1) return true;  // tried above
        ++examined_;
        const PartSet rest = set.Minus(moving);
        if (connected_ && (!oracle_.Connected(moving) || !oracle_.Connected(rest))) return true;
        const int a = Decompose(moving);
        const int b = a >= 0 ? Decompose(rest) : -1;
        if (a >= 0 && b >= 0) {
          found = Node(set, a, b, d);
          return false;
        }
        if (!connected_) {
          stop_branch_ = true;
          return false;
        }
        return !OutOfBudget();
      });
    }
    if (stop_branch_) {
      stop_branch_ = false;
      return Fail(set);
    }
    if (found >= 0) return found;
    return Fail(set);
  }

  AssemblyTree TakeTree(int root) {
    tree_.root = root;
    return std::move(tree_);
  }
  bool exhausted() const { return exhausted_; }
  std::size_t examined() const { return examined_; }

 private:
  int Leaf(const PartSet& set) {
    tree_.nodes.push_back(TreeNode{set, -1, -1, -1});
    return static_cast<int>(tree_.nodes.size()) - 1;
  }
  int Node(const PartSet& set, int moving, int rest, int d) {
    tree_.nodes.push_back(TreeNode{set, moving, rest, d});
    return static_cast<int>(tree_.nodes.size()) - 1;
  }
  int Fail(const PartSet& set) {
    failed_.insert(set);
    return -1;
  }
  bool OutOfBudget() {
    if (exhausted_) return true;
    // Each failed set and tree node holds one part set.
    const std::size_t sets = failed_.size() + tree_.nodes.size();
    const std::size_t set_bytes = oracle_.problem().words() * sizeof(std::uint64_t) + 64;
    if (sets > budget_.max_states || sets * set_bytes > budget_.max_memory_bytes ||
        SearchClock::now() > end_) {
      exhausted_ = true;
    }
    return exhausted_;
  }

  const SeparationOracle& oracle_;
  bool connected_;
  const SearchBudget& budget_;
  SearchClock::time_point end_;
  AssemblyTree tree_;
  std::unordered_set<PartSet, PartSetHash> failed_;
  bool stop_branch_ = false;
  bool exhausted_ = false;
  std::size_t examined_ = 0;
};

std::vector<Blocker> BlockersWithin(const SequenceProblem& p, const PartSet& group) {
  std::vector<Blocker> blockers;
  for (int d = 0; d < p.blocking.directions(); ++d) {
    group.ForEach([&](int a) {
      PartSet by = PartSet::FromWords(p.blocking.Row(d, a));
      by &= group;
      if (!by.Empty()) blockers.push_back(Blocker{d, a, std::move(by)});
    });
  }
  return blockers;
}

}  // namespace

std::vector<StuckGroup> StuckGroups(const SeparationOracle& oracle) {
  const SequenceProblem& p = oracle.problem();
  std::vector<PartSet> pending = {p.AllParts()}, stuck;
  while (!pending.empty()) {
    const PartSet set = std::move(pending.back());
    pending.pop_back();
    if (set.Count() < 2) continue;
    std::optional<PartSet> side;
    for (int d : oracle.DistinctSplitDirections(set)) {
      oracle.ForEachLeavingSubset(set, d, [&](const PartSet& moving) {
        side = moving;
        return false;
      });
      if (side) break;
    }
    if (!side) {
      stuck.push_back(set);
      continue;
    }
    pending.push_back(set.Minus(*side));
    pending.push_back(std::move(*side));
  }
  std::sort(stuck.begin(), stuck.end(),
            [](const PartSet& x, const PartSet& y) { return x.First() < y.First(); });
  std::vector<StuckGroup> groups;
  for (PartSet& g : stuck) {
    std::vector<Blocker> blockers = BlockersWithin(p, g);
    groups.push_back(StuckGroup{std::move(g), std::move(blockers)});
  }
  return groups;
}

bool AssemblyTree::Linear() const {
  for (const TreeNode& n : nodes) {
    if (n.moving >= 0 && nodes[n.moving].parts.Count() > 1 && nodes[n.rest].parts.Count() > 1) {
      return false;
    }
  }
  return true;
}

// Whether every split of the tree takes off one part that can leave the rest (so the tree is
// also a linear sequence).
bool IsLinearSequence(const SeparationOracle& oracle, const AssemblyTree& tree) {
  for (const TreeNode& node : tree.nodes) {
    if (node.moving < 0) continue;
    bool single = false;
    for (int child : {node.moving, node.rest}) {
      const PartSet& side = tree.nodes[child].parts;
      if (side.Count() == 1 && oracle.Removable(side.First(), node.parts.Minus(side))) {
        single = true;
      }
    }
    if (!single) return false;
  }
  return true;
}

GeometricResult FindAssemblyTree(const SeparationOracle& oracle, bool connected,
                                 const SearchBudget& budget) {
  GeometricResult result;
  const PartSet all = oracle.problem().AllParts();
  Decomposer search(oracle, connected, budget);
  const int root = (!connected || oracle.Connected(all)) ? search.Decompose(all) : -1;
  result.exhausted = search.exhausted();
  result.examined = search.examined();
  if (root >= 0) {
    result.feasible = true;
    result.tree = search.TakeTree(root);
    return result;
  }
  if (result.exhausted) return result;
  // Without the connectivity rule the search is exact and finds the inseparable core.
  Decomposer free_search(oracle, false, budget);
  const int free_root = free_search.Decompose(all);
  if (free_root >= 0) {
    result.proof.connectivity_only = true;
    return result;
  }
  result.proof.groups = StuckGroups(oracle);
  return result;
}

namespace {

class TreeEmitter {
 public:
  TreeEmitter(const SeparationOracle& oracle, const AssemblyTree& tree)
      : oracle_(oracle), problem_(oracle.problem()), tree_(tree) {}

  // Appends the steps that build node n; returns the depth of its subtree.
  int Emit(int n) {
    const TreeNode& node = tree_.nodes[n];
    if (node.moving < 0) {
      PlanStep place;
      place.moving = node.parts;
      place.fixed = PartSet(problem_.words());
      place.with = place.fixed;
      place.gripper = problem_.gripper[node.parts.First()];
      steps_.push_back(std::move(place));
      return 0;
    }
    // The side that stays is built first; a moving subassembly is built on its own, then
    // inserted as one.
    const TreeNode& rest = tree_.nodes[node.rest];
    const TreeNode& moving = tree_.nodes[node.moving];
    const int rest_depth = Emit(node.rest);
    int moving_depth = 0;
    int moving_gripper = problem_.gripper[moving.parts.First()];
    if (moving.moving >= 0) {
      const std::size_t first = steps_.size();
      moving_depth = Emit(node.moving);
      moving_gripper = steps_[first].gripper;
    }
    PlanStep mate;
    mate.moving = moving.parts;
    mate.fixed = rest.parts;
    mate.with = Touching(moving.parts, rest.parts);
    mate.direction = node.direction;
    mate.insertion = -problem_.directions[node.direction];
    mate.gripper = moving_gripper;
    steps_.push_back(mate);
    for (int t = 0; t < static_cast<int>(problem_.tools.size()); ++t) {
      const ToolOperation& op = problem_.tools[t];
      const bool a_moving = moving.parts.Test(op.part_a), b_moving = moving.parts.Test(op.part_b);
      const bool a_rest = rest.parts.Test(op.part_a), b_rest = rest.parts.Test(op.part_b);
      if ((a_moving && b_rest) || (b_moving && a_rest)) {
        PlanStep weld;
        weld.kind = StepKind::kWeld;
        weld.tool = t;
        weld.weld_part = a_moving ? op.part_a : op.part_b;
        weld.weld_other = a_moving ? op.part_b : op.part_a;
        steps_.push_back(weld);
      }
    }
    return 1 + std::max(rest_depth, moving_depth);
  }

  std::vector<PlanStep> Take() { return std::move(steps_); }

 private:
  PartSet Touching(const PartSet& moving, const PartSet& fixed) const {
    PartSet with(problem_.words());
    moving.ForEach([&](int p) { with |= problem_.neighbours[p]; });
    with &= fixed;
    return with;
  }
  const SeparationOracle& oracle_;
  const SequenceProblem& problem_;
  const AssemblyTree& tree_;
  std::vector<PlanStep> steps_;
};

}  // namespace

Plan TreeToPlan(const SeparationOracle& oracle, const AssemblyTree& tree) {
  Plan plan;
  TreeEmitter emitter(oracle, tree);
  if (tree.root >= 0) emitter.Emit(tree.root);
  plan.steps = emitter.Take();
  plan.terms = MeasurePlan(oracle.problem(), plan.steps);
  plan.linear = tree.Linear();
  plan.origin = "geometric engine";
  return plan;
}

std::vector<std::string> DescribeProof(const SequenceProblem& problem,
                                       const InfeasibilityProof& proof,
                                       const BlockingNotes& notes) {
  std::vector<std::string> lines;
  const auto names_of = [&](const PartSet& set, const char* separator) {
    std::string names;
    set.ForEach([&](int p) { names += (names.empty() ? "" : separator) + QuoteName(problem.names[p]); });
    return names;
  };
  if (proof.connectivity_only) {
    lines.push_back(
        "no plan keeps every intermediate subassembly connected through contacts; plans exist "
        "without that rule (--no-connected)");
    // The contact graph's components, when the whole product does not hang together: a part
    // modelled apart from the rest (a gap wider than the contact tolerance) is the usual cause.
    std::vector<PartSet> components;
    PartSet left = problem.AllParts();
    while (!left.Empty()) {
      PartSet reached(problem.words()), frontier(problem.words());
      reached.Set(left.First());
      frontier.Set(left.First());
      while (!frontier.Empty()) {
        PartSet next(problem.words());
        frontier.ForEach([&](int p) { next |= problem.neighbours[p]; });
        frontier = next.Minus(reached);
        reached |= frontier;
      }
      left = left.Minus(reached);
      components.push_back(std::move(reached));
    }
    if (components.size() > 1) {
      std::string groups;
      for (const PartSet& c : components) groups += " {" + names_of(c, " ") + "}";
      lines.push_back(fmt::format("the parts touch in {} separate groups, which no connected plan can join "
                                  "(a part modelled apart from the rest, beyond the contact tolerance?):{}",
                                  components.size(), groups));
    }
    return lines;
  }
  if (proof.groups.empty()) return lines;
  const std::size_t count = proof.groups.size();
  lines.push_back(fmt::format(
      "no assembly plan exists: {} cannot be separated into two groups by one translation "
      "along any of the {} directions",
      count == 1 ? fmt::format("the subassembly {{{}}}", names_of(proof.groups[0].parts, " "))
                 : fmt::format("{} subassemblies", count),
      problem.directions.size()));
  for (std::size_t g = 0; g < count; ++g) {
    const StuckGroup& group = proof.groups[g];
    if (count > 1) lines.push_back(fmt::format("group {}: {{{}}}", g + 1, names_of(group.parts, " ")));
    // Pairs blocked in every direction whatever the motion: said once, left out below.
    std::vector<std::pair<int, int>> whole_pairs;
    if (notes.pair) {
      group.parts.ForEach([&](int a) {
        group.parts.ForEach([&](int b) {
          if (a >= b) return;
          const std::string note = notes.pair(a, b);
          if (note.empty()) return;
          whole_pairs.emplace_back(a, b);
          lines.push_back(fmt::format("{} and {}: {}", QuoteName(problem.names[a]), QuoteName(problem.names[b]), note));
        });
      });
    }
    const auto whole = [&](int a, int b) {
      return std::find(whole_pairs.begin(), whole_pairs.end(),
                       std::pair{std::min(a, b), std::max(a, b)}) != whole_pairs.end();
    };
    int current = -1;
    std::string line;
    auto flush = [&] {
      if (!line.empty()) lines.push_back(line);
      line.clear();
    };
    for (const Blocker& b : group.blockers) {
      std::string by;
      std::string note;
      b.by.ForEach([&](int p) {
        if (whole(b.part, p)) return;
        by += (by.empty() ? "" : ",") + QuoteName(problem.names[p]);
        // One witness per part and direction: its first blocker's.
        if (note.empty() && notes.entry) note = notes.entry(b.direction, b.part, p);
      });
      if (by.empty()) continue;
      if (b.direction != current) {
        flush();
        const Vec3& d = problem.directions[b.direction];
        line = fmt::format("along ({:.4g}, {:.4g}, {:.4g}):", d.x() + 0.0, d.y() + 0.0, d.z() + 0.0);
        current = b.direction;
      }
      line += fmt::format(" {} by {}{};", QuoteName(problem.names[b.part]), by, note.empty() ? "" : " (" + note + ")");
    }
    flush();
  }
  return lines;
}

}  // namespace archimedes::planning
