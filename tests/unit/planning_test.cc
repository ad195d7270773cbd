// The sequence engine on blocking relations built by hand or at random, against brute-force
// references that follow DESIGN.md section 4 literally (all orderings, all bipartitions).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <random>

#include "archimedes/core/error.h"
#include "archimedes/planning/enumeration.h"
#include "archimedes/planning/geometric_engine.h"
#include "archimedes/planning/optimizer.h"
#include "archimedes/planning/plan_text.h"
#include "archimedes/planning/score.h"
#include "archimedes/planning/stability.h"
#include "test_support.h"

namespace archimedes::planning {
namespace {

SequenceProblem EmptyProblem(int parts, std::vector<Vec3> directions) {
  SequenceProblem p;
  p.parts = parts;
  for (int i = 0; i < parts; ++i) p.names.push_back("p" + std::to_string(i));
  p.directions = std::move(directions);
  p.blocking = BlockingRelation(static_cast<int>(p.directions.size()), parts);
  p.neighbours.assign(parts, PartSet(p.words()));
  p.gripper.assign(parts, -1);
  return p;
}

void Touch(SequenceProblem& p, int a, int b) {
  p.neighbours[a].Set(b);
  p.neighbours[b].Set(a);
}

// Random relation over directions +-x, +-y (mirrored, as the removability stage makes it).
SequenceProblem RandomProblem(std::mt19937& rng, int parts, double density) {
  SequenceProblem p = EmptyProblem(parts, {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0),
                                           Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)});
  std::bernoulli_distribution blocked(density), touching(0.5);
  for (int d = 0; d < 6; d += 2) {
    for (int a = 0; a < parts; ++a) {
      for (int b = 0; b < parts; ++b) {
        if (a != b && blocked(rng)) {
          p.blocking.Set(d, a, b);
          p.blocking.Set(d + 1, b, a);
        }
      }
    }
  }
  for (int a = 0; a < parts; ++a) {
    for (int b = a + 1; b < parts; ++b) {
      if (touching(rng)) Touch(p, a, b);
    }
  }
  return p;
}

// --- brute-force references -------------------------------------------------------------

bool BruteLeaves(const SequenceProblem& p, const std::vector<int>& moving,
                 const std::vector<int>& rest, int d) {
  for (int a : moving) {
    for (int b : rest) {
      if (p.blocking.Get(d, a, b)) return false;
    }
  }
  return true;
}

bool BruteSeparable(const SequenceProblem& p, const std::vector<int>& s, const std::vector<int>& r) {
  for (int d = 0; d < p.blocking.directions(); ++d) {
    if (BruteLeaves(p, s, r, d) || BruteLeaves(p, r, s, d)) return true;
  }
  return false;
}

bool BruteConnected(const SequenceProblem& p, const std::vector<int>& set) {
  if (set.size() <= 1) return true;
  std::vector<int> reached = {set[0]};
  for (std::size_t i = 0; i < reached.size(); ++i) {
    for (int q : set) {
      if (p.neighbours[reached[i]].Test(q) &&
          std::find(reached.begin(), reached.end(), q) == reached.end()) {
        reached.push_back(q);
      }
    }
  }
  return reached.size() == set.size();
}

long long BruteLinear(const SequenceProblem& p, bool connected) {
  std::vector<int> order(p.parts);
  std::iota(order.begin(), order.end(), 0);
  long long count = 0;
  do {
    bool ok = true;
    for (int k = 1; k < p.parts && ok; ++k) {
      const std::vector<int> prefix(order.begin(), order.begin() + k);
      std::vector<int> with = prefix;
      with.push_back(order[k]);
      bool free = false;
      for (int d = 0; d < p.blocking.directions(); ++d) free |= BruteLeaves(p, {order[k]}, prefix, d);
      ok = free && (!connected || BruteConnected(p, with));
    }
    count += ok;
  } while (std::next_permutation(order.begin(), order.end()));
  return count;
}

long long BruteTrees(const SequenceProblem& p, const std::vector<int>& set, bool connected) {
  if (set.size() == 1) return 1;
  long long total = 0;
  const int n = static_cast<int>(set.size());
  // Every bipartition once: the first part always on the left.
  for (int mask = 0; mask < (1 << (n - 1)); ++mask) {
    std::vector<int> s = {set[0]}, r;
    for (int i = 1; i < n; ++i) ((mask >> (i - 1)) & 1 ? s : r).push_back(set[i]);
    if (r.empty() || !BruteSeparable(p, s, r)) continue;
    if (connected && (!BruteConnected(p, s) || !BruteConnected(p, r))) continue;
    total += BruteTrees(p, s, connected) * BruteTrees(p, r, connected);
  }
  return total;
}

long long BruteTrees(const SequenceProblem& p, bool connected) {
  std::vector<int> all(p.parts);
  std::iota(all.begin(), all.end(), 0);
  if (connected && !BruteConnected(p, all)) return 0;
  return BruteTrees(p, all, connected);
}

EnumerationRequest Request(bool connected) {
  EnumerationRequest r;
  r.connected = connected;
  return r;
}

// --- tests -------------------------------------------------------------------------------

TEST(Separation, LeavingSubsetsAreExactlyTheClosedSets) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 2 + trial % 6;
    const SequenceProblem p = RandomProblem(rng, n, 0.3);
    const SeparationOracle oracle(p);
    const PartSet all = p.AllParts();
    for (int d = 0; d < p.blocking.directions(); ++d) {
      std::vector<PartSet> found;
      oracle.ForEachLeavingSubset(all, d, [&](const PartSet& s) {
        found.push_back(s);
        return true;
      });
      std::vector<PartSet> expected;
      for (int mask = 1; mask < (1 << n) - 1; ++mask) {
        std::vector<int> s, r;
        PartSet set(p.words());
        for (int i = 0; i < n; ++i) {
          if ((mask >> i) & 1) {
            s.push_back(i);
            set.Set(i);
          } else {
            r.push_back(i);
          }
        }
        if (BruteLeaves(p, s, r, d)) expected.push_back(set);
      }
      std::sort(found.begin(), found.end());
      std::sort(expected.begin(), expected.end());
      ASSERT_EQ(found, expected) << "trial " << trial << " direction " << d;
    }
  }
}

// Forward declaration: the threaded pairs below make the relation one-sided (no transpose).
int AddThreadedPairs(SequenceProblem& p, std::mt19937& rng, int pairs);

TEST(Separation, ConnectedSplitsAreExactlyTheSeparableConnectedBipartitions) {
  std::mt19937 rng(13);
  int splits_seen = 0;
  for (int trial = 0; trial < 240; ++trial) {
    const int n = 2 + trial % 9;
    SequenceProblem p = RandomProblem(rng, n, 0.05 * (trial % 6));
    if (trial % 3 == 1) AddThreadedPairs(p, rng, 1 + trial % 3);
    if (trial % 3 == 2) {  // a star: many mutually free parts on one (the pruned case)
      for (int a = 1; a < n; ++a) Touch(p, 0, a);
    }
    const SeparationOracle oracle(p);
    // The whole set and a subset without its first part.
    for (int drop : {-1, 0}) {
      PartSet set = p.AllParts();
      std::vector<int> members;
      for (int i = 0; i < n; ++i) {
        if (i == drop) {
          set.Reset(i);
        } else {
          members.push_back(i);
        }
      }
      std::vector<PartSet> found;
      bool directions_hold = true;  // the side said to move leaves the other along d
      oracle.ForEachConnectedSplit(set, [&](const PartSet& side, const PartSet& moving, int d) {
        found.push_back(side);
        const PartSet still = set.Minus(moving);
        std::vector<int> m, r;
        moving.ForEach([&](int x) { m.push_back(x); });
        still.ForEach([&](int x) { r.push_back(x); });
        directions_hold = directions_hold && (moving == side || moving == set.Minus(side)) &&
                          BruteLeaves(p, m, r, d);
        return true;
      });
      EXPECT_TRUE(directions_hold) << "trial " << trial << " drop " << drop;
      std::vector<PartSet> expected;
      const int m = static_cast<int>(members.size());
      for (int mask = 0; m > 1 && mask < (1 << (m - 1)); ++mask) {
        std::vector<int> side = {members[0]}, rest;
        PartSet side_set(p.words());
        side_set.Set(members[0]);
        for (int i = 1; i < m; ++i) {
          if ((mask >> (i - 1)) & 1) {
            side.push_back(members[i]);
            side_set.Set(members[i]);
          } else {
            rest.push_back(members[i]);
          }
        }
        if (rest.empty() || !BruteConnected(p, side) || !BruteConnected(p, rest)) continue;
        if (BruteSeparable(p, side, rest)) expected.push_back(side_set);
      }
      std::sort(found.begin(), found.end());
      std::sort(expected.begin(), expected.end());
      ASSERT_EQ(found, expected) << "trial " << trial << " drop " << drop;
      splits_seen += static_cast<int>(found.size());
    }
  }
  EXPECT_GT(splits_seen, 1000);
}

TEST(Separation, CutPartsAreThoseWhoseRemovalDisconnects) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 9;
    const SequenceProblem p = RandomProblem(rng, n, 0.0);
    const SeparationOracle oracle(p);
    const PartSet all = p.AllParts();
    if (!oracle.Connected(all)) continue;
    const PartSet cut = oracle.CutParts(all);
    for (int a = 0; a < n; ++a) {
      std::vector<int> rest;
      for (int b = 0; b < n; ++b) {
        if (b != a) rest.push_back(b);
      }
      EXPECT_EQ(cut.Test(a), !BruteConnected(p, rest)) << "trial " << trial << " part " << a;
    }
  }
}

// Both counts, with and without the connectivity rule, against brute force.
void ExpectCountsEqualBruteForce(const SequenceProblem& p, int trial) {
  const SeparationOracle oracle(p);
  for (bool connected : {true, false}) {
    const ExactCount linear = CountLinear(oracle, p.AllParts(), Request(connected));
    const ExactCount trees = CountTrees(oracle, p.AllParts(), Request(connected));
    ASSERT_TRUE(linear.exact && trees.exact);
    EXPECT_EQ(linear.decimal, std::to_string(BruteLinear(p, connected)))
        << "trial " << trial << " connected " << connected;
    EXPECT_EQ(trees.decimal, std::to_string(BruteTrees(p, connected)))
        << "trial " << trial << " connected " << connected;
  }
}

TEST(Enumeration, CountsEqualBruteForceOnRandomRelations) {
  std::mt19937 rng(2026);
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 1 + trial % 7;
    const double density = 0.1 + 0.1 * (trial % 5);
    const SequenceProblem p = RandomProblem(rng, n, density);
    ExpectCountsEqualBruteForce(p, trial);
  }
}

// Threads make the relation one-sided: a nut leaves its bolt along one direction, and the bolt
// never leaves the nut (it is in place first). Returns how many pairs were threaded.
int AddThreadedPairs(SequenceProblem& p, std::mt19937& rng, int pairs) {
  std::uniform_int_distribution<int> part(0, p.parts - 1), direction(0, p.blocking.directions() - 1);
  int added = 0;
  for (int k = 0; k < pairs; ++k) {
    const int nut = part(rng), bolt = part(rng), off = direction(rng);
    if (nut == bolt) continue;
    for (int d = 0; d < p.blocking.directions(); ++d) {
      p.blocking.Set(d, bolt, nut);
      p.blocking.Set(d, nut, bolt, d != off);
    }
    Touch(p, nut, bolt);
    ++added;
  }
  return added;
}

TEST(Enumeration, CountsEqualBruteForceWithThreadedPairs) {
  std::mt19937 rng(2027);
  int one_sided = 0;
  for (int trial = 0; trial < 120; ++trial) {
    SequenceProblem p = RandomProblem(rng, 2 + trial % 6, 0.1 * (trial % 4));
    one_sided += AddThreadedPairs(p, rng, 1 + trial % 2);
    ExpectCountsEqualBruteForce(p, trial);
  }
  EXPECT_GT(one_sided, 100);
}

// A tower of k blocks along z, each blocked by every block above it when moving up and by
// every block below when moving down, touching its neighbours.
SequenceProblem Tower(int k) {
  SequenceProblem p = EmptyProblem(k, {Vec3(0, 0, 1), Vec3(0, 0, -1)});
  for (int a = 0; a < k; ++a) {
    for (int b = 0; b < k; ++b) {
      if (b > a) p.blocking.Set(0, a, b);
      if (b < a) p.blocking.Set(1, a, b);
    }
    if (a + 1 < k) Touch(p, a, a + 1);
  }
  return p;
}

// A spent budget ends the plan search at once: 300 free pins on a plate beside two parts
// locked together, so that every branch (a pin at a time) fails at its bottom and the search
// backtracks, with room for 10 states. It used to unwind its 300-deep branch trying every
// other pin at each level (46,382 candidates here; hours at 10,000 parts).
TEST(GeometricEngine, StopsAsSoonAsItsBudgetIsSpent) {
  constexpr int kPins = 300;
  const int x = kPins + 1, y = kPins + 2;
  SequenceProblem p = EmptyProblem(kPins + 3, {Vec3(0, 0, 1), Vec3(0, 0, -1)});
  for (int pin = 1; pin <= kPins; ++pin) Touch(p, 0, pin);
  Touch(p, 0, x);
  Touch(p, 0, y);
  Touch(p, x, y);
  for (int d = 0; d < 2; ++d) {
    p.blocking.Set(d, x, y);
    p.blocking.Set(d, y, x);
  }
  const SeparationOracle oracle(p);
  SearchBudget budget;
  budget.max_states = 10;
  const GeometricResult r = FindAssemblyTree(oracle, true, budget);
  EXPECT_TRUE(r.exhausted);
  EXPECT_FALSE(r.feasible);
  EXPECT_GE(r.examined, static_cast<std::size_t>(kPins));  // the first branch, to its bottom
  EXPECT_LE(r.examined,
            static_cast<std::size_t>(2 * kPins) + 50);  // the plate, then a pin, a level
}

TEST(Enumeration, MutuallyFreePartsCountedThroughConnectedSides) {
  // No part blocks another: every split is separable, and the connectivity rule alone decides;
  // with this many free parts the tree count walks connected sides instead of closed sets.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 8; ++trial) {
    const int n = 8 + trial % 2;
    SequenceProblem p = RandomProblem(rng, n, 0.0);
    for (int a = 0; a + 1 < n; ++a) Touch(p, a, a + 1);  // connected
    const SeparationOracle oracle(p);
    const ExactCount trees = CountTrees(oracle, p.AllParts(), Request(true));
    EXPECT_EQ(trees.decimal, std::to_string(BruteTrees(p, true))) << "trial " << trial;
  }
}

TEST(Enumeration, TowerCountsBeyond64And128Bits) {
  // Connected: 2^(k-1) orderings (each block joins an end) and Catalan(k-1) trees.
  struct Case {
    int k;
    const char* linear;
    const char* trees;
  };
  for (const Case& c :
       {Case{70, "590295810358705651712", "337485502510215975556783793455058624700"},
        Case{130, "680564733841876926926749214863536422912",
             "176809220945312585436978572208778500912252165463043129681618151197016257478"}}) {
    const SequenceProblem p = Tower(c.k);
    const SeparationOracle oracle(p);
    const ExactCount linear = CountLinear(oracle, p.AllParts(), Request(true));
    const ExactCount trees = CountTrees(oracle, p.AllParts(), Request(true));
    EXPECT_EQ(linear.decimal, c.linear) << c.k;
    EXPECT_EQ(trees.decimal, c.trees) << c.k;
    EXPECT_NEAR(linear.log10, (c.k - 1) * std::log10(2.0), 1e-9);
    EXPECT_EQ(linear.states, static_cast<std::size_t>(c.k * (c.k + 1) / 2));  // the intervals
  }
  // Parts that block nothing: n! orderings and (2n - 3)!! trees.
  SequenceProblem free_parts = EmptyProblem(12, {Vec3(0, 0, 1), Vec3(0, 0, -1)});
  const SeparationOracle oracle(free_parts);
  const ExactCount trees = CountTrees(oracle, free_parts.AllParts(), Request(false));
  EXPECT_EQ(trees.decimal, "13749310575");  // (2*12 - 3)!! = 21!!
  EXPECT_EQ(CountLinear(oracle, free_parts.AllParts(), Request(false)).decimal, "479001600");
}

TEST(Enumeration, BudgetGivesMarkedLowerBounds) {
  const SequenceProblem p = EmptyProblem(16, {Vec3(0, 0, 1), Vec3(0, 0, -1)});
  const SeparationOracle oracle(p);
  EnumerationRequest r = Request(false);
  r.budget.max_states = 1000;
  const ExactCount linear = CountLinear(oracle, p.AllParts(), r);
  EXPECT_FALSE(linear.exact);
  EXPECT_EQ(linear.stopped_by, "states");
  // A lower bound: positive, and below 16!.
  EXPECT_GT(linear.log10, 0.0);
  EXPECT_LT(linear.log10, std::log10(20922789888000.0));
  const ExactCount exact = CountLinear(oracle, p.AllParts(), Request(false));
  EXPECT_TRUE(exact.exact);
  EXPECT_EQ(exact.decimal, "20922789888000");
  EXPECT_EQ(exact.states, (1u << 16) - 1);  // every non-empty subset
}

TEST(Enumeration, WorkBudgetStopsAtTheSameBoundEveryRun) {
  const SequenceProblem p = EmptyProblem(14, {Vec3(0, 0, 1), Vec3(0, 0, -1)});
  const SeparationOracle oracle(p);
  EnumerationRequest r = Request(false);
  r.budget.max_work = 5000;
  const ExactCount first = CountLinear(oracle, p.AllParts(), r);
  EXPECT_FALSE(first.exact);
  EXPECT_EQ(first.stopped_by, "work");
  EXPECT_GE(first.work, 5000u);
  EXPECT_LT(first.work, 5000u + 1024u);  // checked once per 1024 steps at most
  for (int run = 0; run < 3; ++run) {
    const ExactCount again = CountLinear(oracle, p.AllParts(), r);
    EXPECT_EQ(again.decimal, first.decimal);
    EXPECT_EQ(again.states, first.states);
  }
}

// A search stops by the stage's deadline whatever its own seconds: the searches of a stage
// share one end (the optimizer after the geometric engine gets what the engine left).
TEST(SearchBudget, TheStagesDeadlineEndsEverySearch) {
  SearchBudget budget;
  budget.max_seconds = 5;
  const SearchClock::time_point now = SearchClock::now();
  EXPECT_EQ(budget.EndFrom(now), now + std::chrono::seconds(5));  // no deadline
  budget.deadline = now + std::chrono::seconds(2);
  EXPECT_EQ(budget.EndFrom(now), budget.deadline);
  EXPECT_EQ(budget.EndFrom(now - std::chrono::seconds(4)), now + std::chrono::seconds(1));
  budget.max_seconds = std::numeric_limits<double>::infinity();
  EXPECT_EQ(budget.EndFrom(now), budget.deadline);

  // A deadline already past: each search stops at its first look at the clock (16 free parts:
  // 65,535 states to count, a plan of 16 steps to find).
  const SequenceProblem p = EmptyProblem(16, {Vec3(0, 0, 1), Vec3(0, 0, -1)});
  const SeparationOracle oracle(p);
  EnumerationRequest r = Request(false);
  r.budget.max_seconds = 1e6;
  r.budget.deadline = SearchClock::now() - std::chrono::seconds(1);
  for (const ExactCount& count :
       {CountLinear(oracle, p.AllParts(), r), CountTrees(oracle, p.AllParts(), r)}) {
    EXPECT_FALSE(count.exact);
    EXPECT_EQ(count.stopped_by, "time");
    EXPECT_LT(count.states, 65535u);
  }
  const GeometricResult tree = FindAssemblyTree(oracle, false, r.budget);
  EXPECT_TRUE(tree.exhausted);
  EXPECT_FALSE(tree.feasible);
  r.budget.deadline = SearchClock::time_point::max();
  EXPECT_TRUE(CountLinear(oracle, p.AllParts(), r).exact);
  EXPECT_TRUE(FindAssemblyTree(oracle, false, r.budget).feasible);
}

// Half the linear count is a lower bound of the tree count (a linear sequence is a tree that
// splits off one part at a time; only the order of the last two parts is lost): checked on the
// exact counts, and the raised bounds of cut counts never pass the exact ones (brute force).
TEST(Enumeration, RaisedLowerBoundsStayBelowTheExactCounts) {
  std::mt19937 rng(2029);
  int raised_from_linear = 0, raised_from_plan = 0;
  for (int trial = 0; trial < 90; ++trial) {
    SequenceProblem p = RandomProblem(rng, 2 + trial % 6, 0.1 * (trial % 4));
    if (trial % 2) AddThreadedPairs(p, rng, 1);
    const SeparationOracle oracle(p);
    for (bool connected : {true, false}) {
      const long long linear = BruteLinear(p, connected), trees = BruteTrees(p, connected);
      EXPECT_GE(2 * trees, linear) << "trial " << trial;
      const GeometricResult tree = FindAssemblyTree(oracle, connected, SearchBudget{});
      EXPECT_EQ(tree.feasible, trees > 0) << "trial " << trial;
      for (std::size_t work : {1, 8, 40, 200}) {
        EnumerationRequest r = Request(connected);
        r.budget.max_work = work;
        EnumerationResult counts;
        counts.linear = CountLinear(oracle, p.AllParts(), r);
        counts.trees = CountTrees(oracle, p.AllParts(), r);
        RaiseLowerBounds(counts, tree.feasible && IsLinearSequence(oracle, tree.tree),
                         tree.feasible);
        const long long linear_bound = std::stoll(counts.linear.decimal);
        const long long trees_bound = std::stoll(counts.trees.decimal);
        EXPECT_LE(linear_bound, linear) << "trial " << trial << " work " << work;
        EXPECT_LE(trees_bound, trees) << "trial " << trial << " work " << work;
        if (counts.linear.exact) {
          EXPECT_EQ(linear_bound, linear);
        }
        if (counts.trees.exact) {
          EXPECT_EQ(trees_bound, trees);
        }
        if (!counts.trees.exact && trees > 0) {
          EXPECT_GE(trees_bound, 1);
        }
        raised_from_linear += counts.trees.bound_from == "half the linear count";
        raised_from_plan += counts.trees.bound_from == "the plan found";
      }
    }
  }
  EXPECT_GT(raised_from_linear, 10);
  EXPECT_GT(raised_from_plan, 10);
}

TEST(Enumeration, GraphsListEveryStateAndEdge) {
  // A tower of three: states {0,1,2}, {0,1}, {1,2}, and the singletons.
  SequenceProblem p = EmptyProblem(3, {Vec3(0, 0, 1), Vec3(0, 0, -1)});
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      if (b > a) p.blocking.Set(0, a, b);  // moving up, a is blocked by everything above it
      if (b < a) p.blocking.Set(1, a, b);
    }
  }
  Touch(p, 0, 1);
  Touch(p, 1, 2);
  const SeparationOracle oracle(p);
  const EnumerationResult r = Enumerate(oracle, Request(true));
  EXPECT_EQ(r.linear.decimal, "4");
  EXPECT_EQ(r.trees.decimal, "2");
  ASSERT_TRUE(r.linear_graph.complete);
  // The top can leave up, the bottom down: 2 edges from the root, 2 from each pair.
  EXPECT_EQ(r.linear_graph.linear_edges.size(), 6u);
  ASSERT_TRUE(r.and_or_graph.complete);
  EXPECT_EQ(r.and_or_graph.split_edges.size(), 4u);  // {0|12}, {01|2}, {0|1}, {1|2}
}

// Two interlocked pairs: no part can leave the four, the pairs can leave each other (DESIGN
// section 4's two-handed case with no linear sequence).
SequenceProblem InterlockedPairs() {
  SequenceProblem p = EmptyProblem(4, {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)});
  enum { A, B, C, D };
  const int plus_x = 0, plus_y = 2;
  auto edge = [&](int d, int a, int b) {  // a blocked by b along d, and b by a along -d
    p.blocking.Set(d, a, b);
    p.blocking.Set(d + 1, b, a);
  };
  edge(plus_x, A, B);
  edge(plus_x, B, D);
  edge(plus_x, C, A);
  edge(plus_x, D, C);
  edge(plus_y, A, B);
  edge(plus_y, B, A);
  edge(plus_y, C, A);
  edge(plus_y, C, D);
  edge(plus_y, D, C);
  Touch(p, A, B);
  Touch(p, A, C);
  Touch(p, B, D);
  Touch(p, C, D);
  return p;
}

TEST(Enumeration, InterlockedPairsHaveATreeButNoLinearSequence) {
  const SequenceProblem p = InterlockedPairs();
  const SeparationOracle oracle(p);
  const EnumerationResult r = Enumerate(oracle, Request(true));
  EXPECT_EQ(r.linear.decimal, "0");
  EXPECT_EQ(r.trees.decimal, "1");
  EXPECT_EQ(BruteTrees(p, true), 1);
  EXPECT_EQ(BruteLinear(p, false), 0);

  const GeometricResult g = FindAssemblyTree(oracle, true, SearchBudget{});
  ASSERT_TRUE(g.feasible);
  EXPECT_FALSE(g.tree.Linear());
  const Plan plan = TreeToPlan(oracle, g.tree);
  EXPECT_FALSE(plan.linear);
  const std::string text = FormatPlan(p, plan);
  // The two pairs are built apart, then joined: {p0,p1} moves as one along -y.
  EXPECT_NE(text.find("(mate SubAssemblySet: p0 p1 with p3 p2 by (0, -1, 0))"), std::string::npos)
      << text;
  EXPECT_EQ(plan.terms.subassembly_operations, 1);
  EXPECT_EQ(plan.terms.tree_depth, 2);
}

TEST(GeometricEngine, ProofNamesTheStuckSetAndItsBlockers) {
  SequenceProblem p = EmptyProblem(3, {Vec3(0, 0, 1), Vec3(0, 0, -1)});
  // p0 and p1 lock each other in both directions; p2 is free.
  p.blocking.Set(0, 0, 1);
  p.blocking.Set(1, 1, 0);
  p.blocking.Set(0, 1, 0);
  p.blocking.Set(1, 0, 1);
  Touch(p, 0, 1);
  Touch(p, 1, 2);
  const SeparationOracle oracle(p);
  const GeometricResult g = FindAssemblyTree(oracle, true, SearchBudget{});
  ASSERT_FALSE(g.feasible);
  ASSERT_EQ(g.proof.groups.size(), 1u);
  EXPECT_EQ(g.proof.groups[0].parts.Members(), (std::vector<int>{0, 1}));
  ASSERT_EQ(g.proof.groups[0].blockers.size(), 4u);
  const std::vector<std::string> lines = DescribeProof(p, g.proof);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "no assembly plan exists: the subassembly {p0 p1} cannot be separated into two "
            "groups by one translation along any of the 2 directions");
  EXPECT_EQ(lines[1], "along (0, 0, 1): p0 by p1; p1 by p0;");
}

// Two stuck groups in one product: the proof names both, each with its blockers and the
// notes the pipeline gives (a pair note replaces that pair's entries).
TEST(GeometricEngine, ProofNamesEveryStuckGroupWithItsWitnesses) {
  SequenceProblem p = EmptyProblem(5, {Vec3(0, 0, 1), Vec3(0, 0, -1)});
  const auto lock = [&](int a, int b) {  // a and b lock each other both ways
    for (int d = 0; d < 2; ++d) {
      p.blocking.Set(d, a, b);
      p.blocking.Set(d, b, a);
    }
  };
  lock(0, 1);
  lock(3, 4);
  p.blocking.Set(0, 2, 3);  // p2 leaves p3 along -z only
  p.blocking.Set(1, 3, 2);
  const SeparationOracle oracle(p);
  const GeometricResult g = FindAssemblyTree(oracle, false, SearchBudget{});
  ASSERT_FALSE(g.feasible);
  ASSERT_EQ(g.proof.groups.size(), 2u);
  EXPECT_EQ(g.proof.groups[0].parts.Members(), (std::vector<int>{0, 1}));
  EXPECT_EQ(g.proof.groups[1].parts.Members(), (std::vector<int>{3, 4}));
  BlockingNotes notes;
  notes.pair = [](int a, int b) { return a == 3 && b == 4 ? std::string("interpenetrate") : std::string(); };
  notes.entry = [](int d, int a, int b) { return fmt::format("d{} a{} b{}", d, a, b); };
  const std::vector<std::string> lines = DescribeProof(p, g.proof, notes);
  EXPECT_EQ(lines, (std::vector<std::string>{
                       "no assembly plan exists: 2 subassemblies cannot be separated into two "
                       "groups by one translation along any of the 2 directions",
                       "group 1: {p0 p1}",
                       "along (0, 0, 1): p0 by p1 (d0 a0 b1); p1 by p0 (d0 a1 b0);",
                       "along (0, 0, -1): p0 by p1 (d1 a0 b1); p1 by p0 (d1 a1 b0);",
                       "group 2: {p3 p4}",
                       "p3 and p4: interpenetrate"}));
}

// The stuck groups against brute force: every subset that no split of it separates, kept when
// no larger such subset holds it.
TEST(GeometricEngine, StuckGroupsAreTheMaximalUnsplittableSetsOfBruteForce) {
  std::mt19937 rng(31);
  int with_one = 0, with_several = 0;  // the trials cover one group and several
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 2 + trial % 7;
    // Parts in clusters, dense within and sparse across, so several groups can stick.
    SequenceProblem p = RandomProblem(rng, n, 0.0);
    std::uniform_int_distribution<int> cluster_of(0, 2);
    std::vector<int> cluster(n);
    for (int& c : cluster) c = cluster_of(rng);
    for (int d = 0; d < 6; d += 2) {
      for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) {
          std::bernoulli_distribution blocked(cluster[a] == cluster[b] ? 0.75 : 0.08);
          if (a != b && blocked(rng)) {
            p.blocking.Set(d, a, b);
            p.blocking.Set(d + 1, b, a);
          }
        }
      }
    }
    const SeparationOracle oracle(p);
    const auto unsplittable = [&](unsigned set) {
      for (unsigned moving = (set - 1) & set; moving; moving = (moving - 1) & set) {
        std::vector<int> m, r;
        for (int i = 0; i < n; ++i) {
          if (moving >> i & 1) m.push_back(i);
          else if (set >> i & 1) r.push_back(i);
        }
        for (int d = 0; d < 6; ++d) {
          if (BruteLeaves(p, m, r, d)) return false;
        }
      }
      return true;
    };
    std::vector<unsigned> all;
    for (unsigned set = 1; set < (1u << n); ++set) {
      if (std::popcount(set) >= 2 && unsplittable(set)) all.push_back(set);
    }
    std::vector<std::vector<int>> maximal;
    for (unsigned s : all) {
      if (std::any_of(all.begin(), all.end(), [&](unsigned t) { return t != s && (t & s) == s; })) continue;
      std::vector<int> members;
      for (int i = 0; i < n; ++i) {
        if (s >> i & 1) members.push_back(i);
      }
      maximal.push_back(members);
    }
    std::sort(maximal.begin(), maximal.end());
    std::vector<std::vector<int>> found;
    for (const StuckGroup& g : StuckGroups(oracle)) found.push_back(g.parts.Members());
    EXPECT_EQ(found, maximal) << "trial " << trial;
    with_one += found.size() == 1;
    with_several += found.size() > 1;
  }
  EXPECT_GT(with_one, 10);
  EXPECT_GT(with_several, 10);
}

TEST(GeometricEngine, ConnectivityAloneCanForbidEveryPlan) {
  // Two free parts that do not touch: fine without the rule, impossible with it.
  SequenceProblem p = EmptyProblem(2, {Vec3(0, 0, 1), Vec3(0, 0, -1)});
  const SeparationOracle oracle(p);
  const GeometricResult with_rule = FindAssemblyTree(oracle, true, SearchBudget{});
  EXPECT_FALSE(with_rule.feasible);
  EXPECT_TRUE(with_rule.proof.connectivity_only);
  EXPECT_TRUE(FindAssemblyTree(oracle, false, SearchBudget{}).feasible);
}

// --- optimizer against brute force -------------------------------------------------------

struct BruteSequence {
  double cost;
  std::vector<int> order;
};

// Every linear sequence with every choice of free direction per insertion (or only the first
// choice, when directions cost nothing and orders are what differ), costed directly.
std::vector<double> BruteCosts(const SequenceProblem& p, const CostWeights& w, bool connected,
                               bool every_direction) {
  std::vector<double> costs;
  std::vector<int> order(p.parts);
  std::iota(order.begin(), order.end(), 0);
  do {
    std::vector<std::vector<int>> choices(p.parts);
    bool ok = true;
    for (int k = 1; k < p.parts && ok; ++k) {
      const std::vector<int> prefix(order.begin(), order.begin() + k);
      std::vector<int> with = prefix;
      with.push_back(order[k]);
      if (connected && !BruteConnected(p, with)) ok = false;
      for (int d = 0; d < p.blocking.directions(); ++d) {
        if (BruteLeaves(p, {order[k]}, prefix, d)) choices[k].push_back(d);
      }
      if (choices[k].empty()) ok = false;
    }
    if (!ok) continue;
    std::vector<int> pick(p.parts, 0);
    while (true) {
      int tool = 0, changes = 0;
      std::vector<int> used;
      int last_gripper = -1, last_d = -1;
      for (int k = 0; k < p.parts; ++k) {
        const int g = p.gripper[order[k]];
        if (g >= 0) {
          if (last_gripper >= 0 && g != last_gripper) ++tool;
          last_gripper = g;
        }
        if (k == 0) continue;
        const int d = choices[k][pick[k]];
        if (last_d >= 0 && d != last_d) ++changes;
        last_d = d;
        if (std::find(used.begin(), used.end(), d) == used.end()) used.push_back(d);
      }
      costs.push_back(w.tool_change * tool + w.direction_change * changes +
                      w.distinct_direction * static_cast<double>(used.size()) +
                      w.tree_depth * (p.parts - 1));
      if (!every_direction) break;
      int k = p.parts - 1;
      while (k >= 1 && ++pick[k] == static_cast<int>(choices[k].size())) pick[k--] = 0;
      if (k < 1) break;
    }
  } while (std::next_permutation(order.begin(), order.end()));
  std::sort(costs.begin(), costs.end());
  return costs;
}

TEST(Optimizer, CheapestAndTopKEqualBruteForce) {
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> gripper(-1, 2);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 5;
    SequenceProblem p = RandomProblem(rng, n, 0.25);
    if (trial % 3 == 1) AddThreadedPairs(p, rng, 1);
    p.grippers = {"parallel_jaw", "vacuum", "magnet"};
    for (int i = 0; i < n; ++i) p.gripper[i] = gripper(rng);
    CostWeights w;
    w.tool_change = 1.0;
    w.inversion = 0.0;
    w.direction_change = trial % 2 ? 0.5 : 0.0;
    w.distinct_direction = trial % 3 == 0 ? 0.25 : 0.0;
    const bool connected = trial % 4 != 0;
    // With direction weights every (order, directions) is a sequence of its own; without,
    // directions cost nothing and the sequences are the orders.
    const bool per_direction = w.direction_change > 0 || w.distinct_direction > 0;
    const std::vector<double> brute = BruteCosts(p, w, connected, per_direction);
    const SeparationOracle oracle(p);
    OptimizeRequest request;
    request.weights = w;
    request.connected = connected;
    request.top_k = 5;
    const OptimizeResult r = OptimizePlans(oracle, request);
    if (brute.empty()) {
      EXPECT_TRUE(r.ranked.empty()) << "trial " << trial;
      continue;
    }
    ASSERT_FALSE(r.ranked.empty()) << "trial " << trial;
    EXPECT_TRUE(r.ranked.front().optimal);
    const std::size_t k = std::min<std::size_t>(5, brute.size());
    ASSERT_EQ(r.ranked.size(), k) << "trial " << trial;
    for (std::size_t i = 0; i < k; ++i) EXPECT_DOUBLE_EQ(r.ranked[i].cost, brute[i]) << trial;
    for (const Plan& plan : r.ranked) {
      EXPECT_EQ(static_cast<int>(AssemblyOrder(plan).size()), n) << trial;
    }
  }
}

// The score's free-parts term against its definition, checked part by part: before each mate
// is undone (from the plan's last), the share of the parts present that could leave alone
// along some direction none of the others present blocks.
TEST(Score, FreePartsEqualTheirDefinition) {
  std::mt19937 rng(7);
  int scored = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 2 + trial % 9;
    SequenceResult result;
    result.problem = RandomProblem(rng, n, 0.2);
    const SequenceProblem& p = result.problem;
    const SeparationOracle oracle(p);
    OptimizeRequest request;
    request.connected = trial % 2 == 0;
    const OptimizeResult r = OptimizePlans(oracle, request);
    if (r.ranked.empty()) continue;
    result.feasible = true;
    result.ranked = r.ranked;
    std::vector<char> present(n, 1);
    int count = n, steps = 0;
    double sum = 0;
    const Plan& plan = r.ranked.front();
    for (auto it = plan.steps.rbegin(); it != plan.steps.rend(); ++it) {
      if (it->kind != StepKind::kMate || count < 2) continue;
      int free = 0;
      for (int a = 0; a < n; ++a) {
        if (!present[a]) continue;
        bool leaves = false;
        for (int d = 0; d < p.blocking.directions() && !leaves; ++d) {
          bool blocked = false;
          for (int b = 0; b < n; ++b) blocked |= b != a && present[b] && p.blocking.Get(d, a, b);
          leaves = !blocked;
        }
        free += leaves;
      }
      sum += static_cast<double>(free) / count;
      ++steps;
      it->moving.ForEach([&](int q) {
        count -= present[q];
        present[q] = 0;
      });
    }
    EXPECT_DOUBLE_EQ(ScoreAssemblability(result).free_parts, steps ? sum / steps : 1.0)
        << "trial " << trial;
    ++scored;
  }
  EXPECT_GT(scored, 30);
}

// Workcell mode, brute force: every ordering, and every orientation of the cell for each
// insertion (the base is placed as the first insertion finds it); a part goes in straight down,
// so it must leave along the product axis pointing up. Cost: tool changes plus reorientations
// (inversions and turns), the finished product ending upright.
double BruteCellCost(const SequenceProblem& p, const CostWeights& w) {
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> order(p.parts);
  std::iota(order.begin(), order.end(), 0);
  const int insertions = p.parts - 1;
  int assignments = 1;
  for (int k = 0; k < insertions; ++k) assignments *= p.orientations;
  do {
    for (int code = 0; code < assignments; ++code) {
      std::vector<int> orientation(p.parts, kUpright);
      for (int k = 1, c = code; k < p.parts; ++k, c /= p.orientations) orientation[k] = c % p.orientations;
      bool ok = true;
      for (int k = 1; k < p.parts && ok; ++k) {
        const int d = p.FindDirection(UpAxis(orientation[k]));
        ok = d >= 0 && BruteLeaves(p, {order[k]}, std::vector<int>(order.begin(), order.begin() + k), d);
      }
      if (!ok) continue;
      int tools = 0, turns = 0, last = -1;
      for (int k = 0; k < p.parts; ++k) {
        const int g = p.gripper[order[k]];
        if (g >= 0) {
          if (last >= 0 && g != last) ++tools;
          last = g;
        }
        if (k >= 2 && orientation[k] != orientation[k - 1]) ++turns;
      }
      if (p.parts > 1 && orientation[p.parts - 1] != kUpright) ++turns;
      best = std::min(best, w.tool_change * tools + w.inversion * turns);
    }
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

TEST(Optimizer, CellPlansWithInverterOrPositionerEqualBruteForce) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> gripper(-1, 1);
  int turned = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 4;
    SequenceProblem p = RandomProblem(rng, n, 0.3);
    p.workcell = true;
    p.orientations = trial % 2 ? 6 : 2;
    p.grippers = {"parallel_jaw", "vacuum"};
    for (int i = 0; i < n; ++i) p.gripper[i] = gripper(rng);
    CostWeights w;
    w.tool_change = 1.0;
    w.inversion = trial % 3 == 0 ? 2.0 : 1.0;
    const double brute = BruteCellCost(p, w);
    const SeparationOracle oracle(p);
    OptimizeRequest request;
    request.weights = w;
    const OptimizeResult r = OptimizePlans(oracle, request);
    if (!std::isfinite(brute)) {
      EXPECT_TRUE(r.ranked.empty()) << "trial " << trial;
      continue;
    }
    ASSERT_FALSE(r.ranked.empty()) << "trial " << trial;
    const Plan& plan = r.ranked.front();
    EXPECT_TRUE(plan.optimal) << "trial " << trial;
    EXPECT_DOUBLE_EQ(plan.cost, brute) << "trial " << trial << " orientations " << p.orientations;
    // The plan's steps are what the cell does: every insertion straight down as held, every
    // change of orientation one invert (upright <-> inverted) or turn step, ending upright.
    int orientation = plan.steps.front().orientation;
    for (const PlanStep& step : plan.steps) {
      if (step.kind == StepKind::kInvert) {
        EXPECT_EQ(step.turned_from, orientation) << trial;
        EXPECT_NE(step.orientation, orientation) << trial;
        EXPECT_LT(step.orientation, p.orientations) << trial;
        turned += !IsInversion(step.turned_from, step.orientation);
        const std::string text = FormatPlanStep(p, step);
        EXPECT_EQ(text.rfind(IsInversion(step.turned_from, step.orientation) ? "(invert " : "(turn ", 0), 0u) << text;
      } else if (step.kind == StepKind::kMate) {
        EXPECT_EQ(step.orientation, orientation) << trial;
        if (!step.fixed.Empty()) {
          EXPECT_GT(InOrientation(step.insertion, step.orientation).dot(Vec3(0, 0, -1)), 0.999) << trial;
        }
      }
      orientation = step.orientation;
    }
    EXPECT_EQ(orientation, kUpright) << trial;
  }
  EXPECT_GT(turned, 0) << "no random case needed the positioner";
}

TEST(Orientation, EveryOrientationIsTheRotationItsTurnsDescribe) {
  for (int o = 0; o < kOrientationCount; ++o) {
    const OrientationTurn t = TurnOf(o);
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(t.about_y * M_PI / 180, Vec3::UnitY()) *
                               Eigen::AngleAxisd(t.about_x * M_PI / 180, Vec3::UnitX()))
                                  .toRotationMatrix();
    for (const Vec3& v : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0.3, -0.5, 0.8)}) {
      EXPECT_LT((InOrientation(v, o) - r * v).norm(), 1e-12) << "orientation " << o;
    }
    EXPECT_LT((InOrientation(UpAxis(o), o) - Vec3(0, 0, 1)).norm(), 1e-12) << o;
    EXPECT_EQ(OrientationWithUp(UpAxis(o)), o);
  }
  EXPECT_TRUE(IsInversion(kUpright, kInverted));
  EXPECT_FALSE(IsInversion(2, 3));
  EXPECT_EQ(OrientationWithUp(Vec3(1, 1, 0).normalized()), -1);
}

TEST(CostWeights, JsonAndTomlFilesAndTheirErrors) {
  testing::ScratchDir dir;
  testing::WriteFile(dir / "c.json", "{\"tool_change\": 2, \"tree_depth\": 0.5}\n");
  const CostWeights json = CostWeights::Load(dir / "c.json");
  EXPECT_EQ(json.tool_change, 2.0);
  EXPECT_EQ(json.tree_depth, 0.5);
  EXPECT_EQ(json.inversion, 1.0);  // unchanged default
  testing::WriteFile(dir / "c.toml", "# weights\ninversion = 3\ndirection_change = 0.25\n");
  const CostWeights toml = CostWeights::Load(dir / "c.toml");
  EXPECT_EQ(toml.inversion, 3.0);
  EXPECT_EQ(toml.direction_change, 0.25);

  // The message for a cost file `name` holding `text`.
  const auto error_of = [&](const std::string& name, const std::string& text) {
    testing::WriteFile(dir / name, text);
    return testing::InputErrorOf([&] { CostWeights::Load(dir / name); });
  };
  struct Case {
    std::string file, text, message;  // the message must contain `message`
  };
  const Case cases[] = {
      {"bad.toml", "inversion = 1\ntool_changes = 2\n", "bad.toml:2: unknown cost weight 'tool_changes'"},
      {"neg.json", "{\n \"inversion\": -1\n}\n", "neg.json:2: cost weight 'inversion' must be finite and >= 0"},
      {"text.json", "{\"inversion\": \"high\"}", "must be a number"},
      {"broken.json", "{\n\"inversion\": 1,\n", "broken.json:3: not valid JSON"},
      // A number too large for a double (found by fuzzing: nlohmann reports it apart from
      // syntax errors, and it escaped as an internal error).
      {"huge.json", "{\n\"inversion\": 1e999\n}\n",
       "huge.json:2: not valid JSON: [json.exception.out_of_range.406] number overflow parsing '1e999'"},
      // Bytes that are not UTF-8 (found by fuzzing: they made toml11 read past its buffer).
      {"latin1.toml", "inversion = 1\n'\x90\x90' = 4\n", "latin1.toml:2: not valid TOML: byte 16 is not UTF-8"},
      {"broken.toml", "inversion = = 1\n", "broken.toml:1: not valid TOML"},
      {"c.yaml", "inversion: 1\n", ".json or .toml"},
  };
  for (const Case& c : cases) {
    const std::string message = error_of(c.file, c.text);
    EXPECT_NE(message.find(c.message), std::string::npos) << message;
  }
}

// The states a plan passes through: in a two-handed plan each subassembly stands on a fixture
// of its own, so a state is the subassembly a mate makes, not every part placed so far; a hold
// lasts from its part's mate through the next mate.
TEST(PlanStates, EachSubassemblyOfATwoHandedPlanIsItsOwnState) {
  const auto parts = [](std::initializer_list<int> members) {
    PartSet set(WordsFor(4));
    for (int p : members) set.Set(p);
    return set;
  };
  const auto mate = [&](std::initializer_list<int> moving, std::initializer_list<int> fixed) {
    PlanStep step;
    step.moving = parts(moving);
    step.fixed = parts(fixed);
    return step;
  };
  PlanStep hold;
  hold.kind = StepKind::kHold;
  hold.moving = parts({1});
  // 0, then 1 on 0 (held through the next mate), then 2 on its own and 3 on 2, then {2, 3}
  // onto {0, 1}.
  const std::vector<PlanStep> steps = {mate({0}, {}), mate({1}, {0}), hold,
                                       mate({2}, {}), mate({3}, {2}), mate({2, 3}, {0, 1})};
  const std::vector<PlanState> states = PlanStates(4, steps);
  ASSERT_EQ(states.size(), steps.size());
  const std::vector<PartSet> present = {parts({0}), parts({0, 1}), parts({0, 1}),
                                        parts({2}), parts({2, 3}), parts({0, 1, 2, 3})};
  const std::vector<PartSet> held = {parts({}), parts({1}), parts({1}),
                                     parts({}), parts({}),  parts({})};
  for (std::size_t s = 0; s < steps.size(); ++s) {
    EXPECT_EQ(states[s].present, present[s]) << "step " << s + 1;
    EXPECT_EQ(states[s].held, held[s]) << "step " << s + 1;
  }
}

}  // namespace
}  // namespace archimedes::planning
