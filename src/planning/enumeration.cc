#include "archimedes/planning/enumeration.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "archimedes/planning/exact_count.h"
#include "archimedes/planning/stability.h"

namespace archimedes::planning {

namespace {

using Clock = SearchClock;

// How seldom the clock is read, as a power of two of new states or steps: every 1,024 on
// one-word sets, proportionally more often on bigger ones (a 10,000-part state costs a
// hundred times a 64-part one: reading it every 1,024 let the counts run far past their limit).
int ClockShift(int words) {
  return std::max(0,
                  11 - static_cast<int>(std::bit_width(static_cast<unsigned>(std::max(1, words)))));
}

// Memoized counts over interned states, with the budget and the optional graph.
class CountingSearch {
 public:
  CountingSearch(const SeparationOracle& oracle, const EnumerationRequest& request,
                 StateGraph* graph)
      : oracle_(oracle),
        request_(request),
        graph_(graph),
        table_(oracle.problem().words()),
        clock_shift_(ClockShift(oracle.problem().words())),
        start_(Clock::now()),
        end_(request.budget.EndFrom(start_)) {
    if (graph_) *graph_ = StateGraph{};
  }

  bool connected_rule() const { return request_.connected; }

  // Interns a state; -1 once the budget is spent and the state is new. `known_connected`
  // spares the connectivity test when the caller knows the answer.
  int Intern(const PartSet& set, std::optional<bool> known_connected = std::nullopt) {
    if (stopped_) return table_.Find(set);
    const auto [id, inserted] = table_.Insert(set);
    if (inserted) {
      counts_.push_back(Count{});
      flags_.push_back(0);
      if (request_.connected &&
          (known_connected ? *known_connected : oracle_.Connected(set))) {
        flags_.back() |= kConnected;
      }
      CheckBudget();
    }
    return id;
  }
  bool Usable(int id) const {
    return id >= 0 && (!request_.connected || (flags_[id] & kConnected));
  }
  bool Done(int id) const { return flags_[id] & kDone; }
  void Store(int id, const Count& c) {
    counts_[id] = c;
    flags_[id] |= kDone;
  }
  const Count& Get(int id) const { return counts_[id]; }
  CountArena& arena() { return arena_; }
  bool stopped() const { return stopped_; }

  // Work that is not a new state (candidate splits) still meets the time and memory limits.
  // `work` steps of work (see SearchBudget::max_work).
  void Tick(std::size_t extra_bytes = 0, int work = 1) {
    if (stopped_) return;
    const std::size_t before = ticks_;
    ticks_ += work;
    if ((before >> clock_shift_) != (ticks_ >> clock_shift_)) CheckBudget(extra_bytes, true);
  }

  bool Recording() const { return graph_ && recording_; }
  void RecordLinear(int from, int to, int part, int direction) {
    graph_->linear_edges.push_back({from, to, part, direction});
    LimitGraph();
  }
  void RecordSplit(int node, int moving, int rest, int direction) {
    graph_->split_edges.push_back({node, moving, rest, direction});
    LimitGraph();
  }

  ExactCount Finish(const Count& total) {
    ExactCount out;
    out.decimal = arena_.Decimal(total);
    out.log10 = arena_.Log10(total);
    out.exact = !stopped_;
    out.stopped_by = stopped_by_;
    out.states = table_.size();
    out.work = ticks_ + table_.size();
    out.seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    if (graph_) {
      graph_->complete = recording_ && !stopped_;
      if (graph_->complete) {
        graph_->states.reserve(table_.size());
        for (std::size_t id = 0; id < table_.size(); ++id) {
          graph_->states.push_back(table_.Get(static_cast<int>(id)));
        }
      } else {
        graph_->linear_edges.clear();
        graph_->split_edges.clear();
      }
    }
    return out;
  }

 private:
  static constexpr std::uint8_t kDone = 1, kConnected = 2;

  void CheckBudget(std::size_t extra_bytes = 0, bool check_clock = false) {
    const SearchBudget& b = request_.budget;
    const std::size_t bytes = table_.bytes() + counts_.capacity() * sizeof(Count) +
                              flags_.capacity() + arena_.bytes() + extra_bytes;
    if (table_.size() >= b.max_states) {
      Stop("states");
    } else if (ticks_ + table_.size() >= b.max_work) {
      Stop("work");
    } else if (bytes >= b.max_memory_bytes) {
      Stop("memory");
    } else if (check_clock || (table_.size() & ((std::size_t{1} << clock_shift_) - 1)) == 0) {
      if (Clock::now() > end_) {
        Stop("time");
      }
    }
  }
  void Stop(const char* why) {
    stopped_ = true;
    stopped_by_ = why;
  }
  void LimitGraph() {
    if (table_.size() + graph_->linear_edges.size() + graph_->split_edges.size() >
        request_.graph_limit) {
      recording_ = false;
      graph_->linear_edges.clear();
      graph_->split_edges.clear();
    }
  }

  const SeparationOracle& oracle_;
  const EnumerationRequest& request_;
  StateGraph* graph_;
  StateTable table_;
  int clock_shift_;  // ClockShift
  std::vector<Count> counts_;
  std::vector<std::uint8_t> flags_;
  CountArena arena_;
  Clock::time_point start_, end_;
  std::size_t ticks_ = 0;
  bool stopped_ = false;
  bool recording_ = true;
  std::string stopped_by_;
};

class LinearCounter {
 public:
  LinearCounter(const SeparationOracle& oracle, CountingSearch& search)
      : oracle_(oracle), search_(search) {}

  // Orderings of the parts of `set` (id) in which each part enters by one translation.
  Count Visit(int id, const PartSet& set) {
    Count total;
    // The set is connected; taking out an articulation point would disconnect it.
    const PartSet cut = search_.connected_rule() ? oracle_.CutParts(set) : PartSet(set.words());
    set.ForEach([&](int part) {
      // Once stopped, no new state is counted: unwinding a 10,000-deep branch would still try
      // every part at every level (the 10,648-part grid's count ran 38 s on a 10 s limit).
      if (search_.stopped()) return;
      search_.Tick();
      if (cut.Test(part)) return;
      const PartSet rest = set.Without(part);
      if (!oracle_.Removable(part, rest)) return;
      const int child = search_.Intern(rest, true);
      if (!search_.Usable(child)) return;
      if (!search_.Done(child)) {
        const Count c = rest.Count() == 1 ? Count{1, -1} : Visit(child, rest);
        search_.Store(child, c);
      }
      search_.arena().Add(total, search_.Get(child));
      if (search_.Recording()) {
        search_.RecordLinear(id, child, part, oracle_.FirstFreeDirection(part, rest));
      }
    });
    return total;
  }

 private:
  const SeparationOracle& oracle_;
  CountingSearch& search_;
};

class TreeCounter {
 public:
  TreeCounter(const SeparationOracle& oracle, CountingSearch& search)
      : oracle_(oracle), search_(search) {}

  // Unordered binary trees over `set` whose every split is one translation.
  Count Visit(int id, const PartSet& set) {
    // Under the connectivity rule the connected splits (pruned as they grow), else the closed
    // sets of the directional graphs.
    const std::vector<Split> splits =
        search_.connected_rule() ? ConnectedSplits(set) : ClosedSetSplits(set);
    // The connected splits' sides are known to be connected.
    const std::optional<bool> connected =
        search_.connected_rule() ? std::optional<bool>(true) : std::nullopt;
    Count total;
    for (const Split& split : splits) {
      const PartSet rest = set.Minus(split.moving);
      const int moving_id = search_.Intern(split.moving, connected);
      if (!search_.Usable(moving_id)) continue;
      const int rest_id = search_.Intern(rest, connected);
      if (!search_.Usable(rest_id)) continue;
      const Count a = Solve(moving_id, split.moving);
      const Count b = Solve(rest_id, rest);
      search_.arena().AddProduct(total, a, b);
      if (search_.Recording()) search_.RecordSplit(id, moving_id, rest_id, split.direction);
    }
    return total;
  }

  Count Solve(int id, const PartSet& set) {
    if (!search_.Done(id)) {
      const Count c = set.Count() == 1 ? Count{1, -1} : Visit(id, set);
      search_.Store(id, c);
    }
    return search_.Get(id);
  }

 private:
  struct Split {
    PartSet moving;
    int direction;
  };

  // The splits {S, R} where S leaves along some direction: each direction's closed sets, one
  // split per pair.
  std::vector<Split> ClosedSetSplits(const PartSet& set) {
    std::vector<Split> splits;
    std::unordered_set<PartSet, PartSetHash> seen;
    const int first = set.First();
    for (int d : oracle_.DistinctSplitDirections(set)) {
      if (search_.stopped()) break;
      oracle_.ForEachLeavingSubset(set, d, [&](const PartSet& moving) {
        // {S, R} is one split whichever side moves; keep the side holding the first part.
        PartSet canonical = moving.Test(first) ? moving : set.Minus(moving);
        if (seen.insert(std::move(canonical)).second) splits.push_back({moving, d});
        search_.Tick(seen.size() * (sizeof(PartSet) * 2 + 16));
        return !search_.stopped();
      });
    }
    return splits;
  }

  // The splits with both sides connected, each with the side that leaves and its direction.
  std::vector<Split> ConnectedSplits(const PartSet& set) {
    std::vector<Split> splits;
    oracle_.ForEachConnectedSplit(
        set,
        [&](const PartSet&, const PartSet& moving, int d) {
          splits.push_back({moving, d});
          return true;
        },
        [&](int work) {
          search_.Tick(splits.size() * (sizeof(Split) + 16), work);
          return !search_.stopped();
        });
    return splits;
  }

  const SeparationOracle& oracle_;
  CountingSearch& search_;
};

// The stability checker's answers for one count, memoised here as well: the count charges each
// program it asks for to its work budget whether or not the searches beside it asked first, so
// that where a budget cuts it does not depend on them.
class ChargedStands {
 public:
  // A program's work: the steps of the counts' other work that take as long, per contact point
  // among the parts present (its columns). From an instrumented run at 2 threads
  // (docs/benchmarks.md): AS1 0.62 ms a program at 581 points, the pattern wheel 13 us at 31,
  // against 0.13 us a step.
  static constexpr int kWorkPerContact = 8;

  ChargedStands(const StabilityChecker& checker, CountingSearch& search)
      : checker_(checker), search_(search) {}

  bool operator()(const PartSet& set, int o, const PartSet* held = nullptr) {
    StandsQuery key{set, held ? *held : PartSet(set.words()), o};
    if (const auto it = stands_.find(key); it != stands_.end()) return it->second;
    int contacts = 1;
    for (const StabilityModel::PointContact& c : checker_.model().contacts) {
      contacts += set.Test(c.part_a) && set.Test(c.part_b);
    }
    search_.Tick(stands_.size() * (2 * sizeof(PartSet) + 32), kWorkPerContact * contacts);
    const bool stands = held ? checker_.Stands(set, o, *held) : checker_.Stands(set, o);
    stands_.emplace(std::move(key), stands);
    return stands;
  }

 private:
  const StabilityChecker& checker_;
  CountingSearch& search_;
  std::unordered_map<StandsQuery, bool, StandsQueryHash> stands_;
};

// What both standing counts read: the problem and its checker, the cell's orientations and the
// direction up in each, and their charged memo.
class StandingSearch {
 protected:
  StandingSearch(const SeparationOracle& oracle, CountingSearch& search)
      : oracle_(oracle),
        problem_(oracle.problem()),
        checker_(*problem_.stability),
        search_(search),
        orientations_(problem_.workcell ? problem_.orientations : 1) {
    for (int o = 0; o < orientations_; ++o) up_[o] = problem_.FindDirection(UpAxis(o));
  }

  const SeparationOracle& oracle_;
  const SequenceProblem& problem_;
  const StabilityChecker& checker_;
  CountingSearch& search_;
  int orientations_;
  int up_[kOrientationCount] = {-1, -1, -1, -1, -1, -1};
  ChargedStands stands_{checker_, search_};
};

// The standing sequences of each state, grouped by how the state may go on: bit 0, it stands
// on its own (in the orientation its last part went in, so the next part may go in in any
// orientation it also stands in); bit 1 + o, its last part is held, so the next part goes in
// with the product in orientation o and must leave it standing on its own. A sequence is
// counted once, under the set of ways it may go on.
class StandingCounter : StandingSearch {
 public:
  using Ways = std::uint8_t;
  struct Group {
    Ways ways;
    Count count;
  };
  static constexpr Ways kFree = 1;
  static Ways Held(int o) { return static_cast<Ways>(2u << o); }

  StandingCounter(const SeparationOracle& oracle, CountingSearch& search)
      : StandingSearch(oracle, search), full_(problem_.parts) {}

  Count Total(int root, const PartSet& all) {
    Count total;
    if (!stands_(all, kUpright)) return total;
    for (const Group& g : Solve(root, all)) {
      if (g.ways & kFree) search_.arena().Add(total, g.count);
    }
    return total;
  }

 private:
  const std::vector<Group>& Solve(int id, const PartSet& set) {
    if (static_cast<std::size_t>(id) >= groups_.size()) groups_.resize(id + 1);
    if (!search_.Done(id)) {
      groups_[id] = set.Count() == 1 ? Base(set) : Visit(set);
      search_.Store(id, Count{});
    }
    return groups_[id];
  }

  // The way a part alone goes on: it stands on the fixture in some orientation, or is held in
  // one it does not stand in.
  std::vector<Group> Base(const PartSet& part) {
    Ways ways = 0;
    for (int o = 0; o < orientations_; ++o) {
      ways |= stands_(part, o) ? kFree : Held(o);
    }
    return {{ways, Count{1, -1}}};
  }

  bool Enters(int part, const PartSet& rest, int o) const {
    if (!problem_.workcell) return oracle_.Removable(part, rest);
    if (up_[o] < 0) return false;
    PartSet unit(rest.words());
    unit.Set(part);
    return oracle_.CanLeave(unit, rest, up_[o]);
  }

  std::vector<Group> Visit(const PartSet& set) {
    std::vector<Group> out;
    const bool whole = set.Count() == full_;
    set.ForEach([&](int part) {
      if (search_.stopped()) return;
      search_.Tick(groups_.size() * sizeof(std::vector<Group>));
      const PartSet rest = set.Without(part);
      if (!oracle_.Removable(part, rest)) return;
      const int child = search_.Intern(rest, true);
      if (child < 0) return;
      const std::vector<Group> before = Solve(child, rest);  // a copy: Solve may grow groups_
      PartSet held(set.words());
      held.Set(part);
      for (const Group& g : before) {
        Ways ways = 0;
        for (int o = 0; o < orientations_; ++o) {
          // The geometry first: a program per state and orientation costs far more.
          if (!Enters(part, rest, o) || !checker_.model().AboveFixture(held, rest, o)) continue;
          const bool ready = (g.ways & Held(o)) || ((g.ways & kFree) && stands_(rest, o));
          if (!ready) continue;
          if (stands_(set, o)) {
            ways |= kFree;
          } else if ((g.ways & kFree) && stands_(rest, o) && !whole && stands_(set, o, &held)) {
            ways |= Held(o);
          }
        }
        if (!ways) continue;
        const auto same =
            std::find_if(out.begin(), out.end(), [&](const Group& x) { return x.ways == ways; });
        if (same == out.end()) {
          out.push_back({ways, Count{}});
          search_.arena().Add(out.back().count, g.count);
        } else {
          search_.arena().Add(same->count, g.count);
        }
      }
    });
    return out;
  }

  int full_;
  std::vector<std::vector<Group>> groups_;
};

// The assembly trees whose every subassembly stands, each built on a fixture of its own: a
// split {M, R} of S counts when one side, connected through its contacts (it is carried as
// one), goes into the other by one translation (in a cell: straight down in one of its
// orientations, not below the fixture under the other side) and the side it goes into and S
// both stand in that orientation. The product ends upright.
class StandingTreeCounter : StandingSearch {
 public:
  StandingTreeCounter(const SeparationOracle& oracle, CountingSearch& search)
      : StandingSearch(oracle, search) {}

  Count Total(int root, const PartSet& all) {
    if (!stands_(all, kUpright)) return Count{};
    return Solve(root, all);
  }

 private:
  Count Solve(int id, const PartSet& set) {
    if (!search_.Done(id)) search_.Store(id, set.Count() == 1 ? Count{1, -1} : Visit(set));
    return search_.Get(id);
  }

  // Whether `moving` goes into `rest` with the product in orientation o and both stand. What
  // moves is carried as one, so its parts hold together through their contacts; what it goes
  // into stands on the fixture.
  bool Joins(const PartSet& moving, const PartSet& rest, const PartSet& set, int o) {
    return checker_.model().AboveFixture(moving, rest, o) && oracle_.Connected(moving) &&
           stands_(rest, o) && stands_(set, o);
  }

  Count Visit(const PartSet& set) {
    // The splits that count, by their side holding the first part.
    std::vector<PartSet> splits;
    std::unordered_set<PartSet, PartSetHash> seen;
    const int first = set.First();
    const auto consider = [&](const PartSet& moving, int o, bool either_side) {
      search_.Tick(seen.size() * (sizeof(PartSet) + 16));
      const PartSet rest = set.Minus(moving);
      PartSet canonical = moving.Test(first) ? moving : rest;
      if (seen.count(canonical)) return !search_.stopped();
      if (Joins(moving, rest, set, o) || (either_side && Joins(rest, moving, set, o))) {
        seen.insert(canonical);
        splits.push_back(std::move(canonical));
      }
      return !search_.stopped();
    };
    if (problem_.workcell) {
      // Straight down in orientation o: the moving side leaves along the axis pointing up.
      for (int o = 0; o < orientations_ && !search_.stopped(); ++o) {
        if (up_[o] < 0) continue;
        oracle_.ForEachLeavingSubset(set, up_[o],
                                     [&](const PartSet& m) { return consider(m, o, false); });
      }
    } else {
      // Any direction: a side that leaves along d is the other's way in along -d.
      for (int d : oracle_.DistinctSplitDirections(set)) {
        if (search_.stopped()) break;
        oracle_.ForEachLeavingSubset(set, d,
                                     [&](const PartSet& m) { return consider(m, 0, true); });
      }
    }
    Count total;
    for (const PartSet& side : splits) {
      if (search_.stopped()) break;
      const PartSet other = set.Minus(side);
      const int a = search_.Intern(side, true), b = search_.Intern(other, true);
      if (a < 0 || b < 0) break;
      const Count ca = Solve(a, side);
      const Count cb = Solve(b, other);
      search_.arena().AddProduct(total, ca, cb);
    }
    return total;
  }
};

template <typename Counter>
ExactCount Run(const SeparationOracle& oracle, const PartSet& parts,
               const EnumerationRequest& request, StateGraph* graph) {
  CountingSearch search(oracle, request, graph);
  Counter counter(oracle, search);
  const int root = search.Intern(parts);
  Count total;
  if (parts.Count() == 1) {
    total = Count{1, -1};
  } else if (search.Usable(root)) {
    total = counter.Visit(root, parts);
  }
  return search.Finish(total);
}

}  // namespace

ExactCount CountLinear(const SeparationOracle& oracle, const PartSet& parts,
                       const EnumerationRequest& request, StateGraph* graph) {
  return Run<LinearCounter>(oracle, parts, request, graph);
}

ExactCount CountTrees(const SeparationOracle& oracle, const PartSet& parts,
                      const EnumerationRequest& request, StateGraph* graph) {
  return Run<TreeCounter>(oracle, parts, request, graph);
}

template <typename Counter>
ExactCount RunStanding(const SeparationOracle& oracle, const EnumerationRequest& request) {
  const SequenceProblem& problem = oracle.problem();
  EnumerationRequest own = request;
  own.connected = false;  // parts stand on the fixture
  CountingSearch search(oracle, own, nullptr);
  if (!problem.stability) return search.Finish(Count{});
  Counter counter(oracle, search);
  const PartSet all = problem.AllParts();
  const int root = search.Intern(all, true);
  return search.Finish(root < 0 ? Count{} : counter.Total(root, all));
}

ExactCount CountStandingLinear(const SeparationOracle& oracle, const EnumerationRequest& request) {
  return RunStanding<StandingCounter>(oracle, request);
}

ExactCount CountStandingTrees(const SeparationOracle& oracle, const EnumerationRequest& request) {
  return RunStanding<StandingTreeCounter>(oracle, request);
}

EnumerationResult Enumerate(const SeparationOracle& oracle, const EnumerationRequest& request) {
  EnumerationResult result;
  const PartSet all = oracle.problem().AllParts();
  result.linear = CountLinear(oracle, all, request, &result.linear_graph);
  result.trees = CountTrees(oracle, all, request, &result.and_or_graph);
  return result;
}

namespace {

// Raises a cut count to `bound` when that is more.
void Raise(ExactCount& count, const mpz_class& bound, const char* from) {
  if (count.exact || bound <= mpz_class(count.decimal)) return;
  count.decimal = bound.get_str(10);
  count.log10 = Log10(bound);
  count.bound_from = from;
}

}  // namespace

void RaiseStandingBounds(EnumerationResult& counts, bool linear_found, bool tree_found) {
  if (linear_found && counts.standing) Raise(*counts.standing, 1, "the plan found");
  if (tree_found && counts.standing_trees) Raise(*counts.standing_trees, 1, "the plan found");
}

void RaiseLowerBounds(EnumerationResult& counts, bool linear_found, bool tree_found) {
  if (linear_found) Raise(counts.linear, 1, "the plan found");
  if (tree_found || linear_found) Raise(counts.trees, 1, "the plan found");
  const mpz_class linear(counts.linear.decimal);
  Raise(counts.trees, (linear + 1) / 2, "half the linear count");
}

}  // namespace archimedes::planning
