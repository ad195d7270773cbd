#include "archimedes/planning/separation.h"

#include <algorithm>

namespace archimedes::planning {

namespace {

// d's relation is o's transposed: as many entries, and each of d's is one of o's. Only the
// entries are visited (a 10,648-part relation has 10^8 pairs a direction and 10^5 entries:
// testing every pair took seconds).
bool Mirrored(const BlockingRelation& blocking, int d, int o) {
  if (blocking.Count(d) != blocking.Count(o)) return false;
  bool mirrored = true;
  for (int a = 0; a < blocking.parts() && mirrored; ++a) {
    blocking.ForEachBlocker(d, a, [&](int b) { mirrored = mirrored && blocking.Get(o, b, a); });
  }
  return mirrored;
}

}  // namespace

SeparationOracle::SeparationOracle(const SequenceProblem& problem) : problem_(problem) {
  problem_.CheckConsistent();
  neighbour_lists_.reserve(problem.parts);
  for (int p = 0; p < problem.parts; ++p)
    neighbour_lists_.push_back(problem.neighbours[p].Members());
  distinct_rows_.resize(problem.parts);
  for (int a = 0; a < problem.parts; ++a) {
    std::vector<int>& kept = distinct_rows_[a];
    for (int d = 0; d < problem.blocking.directions(); ++d) {
      const auto row = problem.blocking.Row(d, a);
      // A row that contains another one is never the one that frees the part.
      bool dominated = false;
      for (int k : kept) {
        if (HoldsAll(row, problem.blocking.Row(k, a))) {
          dominated = true;
          break;
        }
      }
      if (dominated) continue;
      std::erase_if(kept, [&](int k) { return HoldsAll(problem.blocking.Row(k, a), row); });
      kept.push_back(d);
    }
  }
  const int directions = static_cast<int>(problem.directions.size());
  std::vector<int> transpose(directions, -1);
  for (int d = 0; d < directions; ++d) {
    bool covered = false;
    for (int o = 0; o < d && !covered; ++o) {
      covered = problem.directions[o].dot(problem.directions[d]) <= -problem.direction_cosine &&
                Mirrored(problem.blocking, d, o);
      if (covered) {
        transpose[d] = o;
        if (transpose[o] < 0) transpose[o] = d;
      }
    }
    // A direction mirroring an earlier one gives the same splits.
    if (!covered) split_directions_.push_back(d);
  }
  for (int d : split_directions_) split_transposes_.push_back(transpose[d]);
}

std::vector<int> SeparationOracle::DistinctSplitDirections(const PartSet& set) const {
  std::vector<int> out;
  std::vector<std::vector<PartSet>> graphs;
  const std::vector<int> members = set.Members();
  for (int d : split_directions_) {
    std::vector<PartSet> graph;
    graph.reserve(members.size());
    for (int a : members) {
      PartSet row = PartSet::FromWords(problem_.blocking.Row(d, a));
      row &= set;
      graph.push_back(std::move(row));
    }
    if (std::find(graphs.begin(), graphs.end(), graph) != graphs.end()) continue;
    graphs.push_back(std::move(graph));
    out.push_back(d);
  }
  return out;
}

bool SeparationOracle::CanLeave(const PartSet& moving, const PartSet& rest, int d) const {
  bool free = true;
  moving.ForEach([&](int a) {
    if (free && rest.Intersects(problem_.blocking.Row(d, a))) free = false;
  });
  return free;
}

bool SeparationOracle::Removable(int part, const PartSet& rest) const {
  for (int d : distinct_rows_[part]) {
    if (!rest.Intersects(problem_.blocking.Row(d, part))) return true;
  }
  return false;
}

int SeparationOracle::FirstFreeDirection(const PartSet& moving, const PartSet& rest) const {
  for (int d = 0; d < problem_.blocking.directions(); ++d) {
    if (CanLeave(moving, rest, d)) return d;
  }
  return -1;
}

int SeparationOracle::FirstFreeDirection(int part, const PartSet& rest) const {
  for (int d = 0; d < problem_.blocking.directions(); ++d) {
    if (CanLeave(part, rest, d)) return d;
  }
  return -1;
}

PartSet SeparationOracle::Reach(const PartSet& within, int from) const {
  PartSet reached(within.words());
  if (from < 0) return reached;
  std::vector<int> stack{from};
  reached.Set(from);
  while (!stack.empty()) {
    const int p = stack.back();
    stack.pop_back();
    for (const int q : neighbour_lists_[p]) {
      if (within.Test(q) && !reached.Test(q)) {
        reached.Set(q);
        stack.push_back(q);
      }
    }
  }
  return reached;
}

bool SeparationOracle::Connected(const PartSet& set) const {
  const int first = set.First();
  return first < 0 || Reach(set, first) == set;
}

PartSet SeparationOracle::CutParts(const PartSet& set) const {
  PartSet cut(set.words());
  const int root = set.First();
  if (root < 0) return cut;
  // Iterative depth-first search with discovery times and low points (Hopcroft-Tarjan).
  std::vector<int> discovered(problem_.parts, -1), low(problem_.parts, 0), parent(problem_.parts, -1);
  struct Frame {
    int vertex;
    std::size_t next;  // the first of its neighbours not yet looked at
  };
  std::vector<Frame> stack;
  int time = 0, root_children = 0;
  auto open = [&](int v, int from) {
    discovered[v] = low[v] = time++;
    parent[v] = from;
    stack.push_back(Frame{v, 0});
  };
  open(root, -1);
  while (!stack.empty()) {
    Frame& frame = stack.back();
    const std::vector<int>& neighbours = neighbour_lists_[frame.vertex];
    while (frame.next < neighbours.size() && !set.Test(neighbours[frame.next])) ++frame.next;
    if (frame.next < neighbours.size()) {
      const int w = neighbours[frame.next++];
      const int v = frame.vertex;
      if (discovered[w] < 0) {
        if (v == root) ++root_children;
        open(w, v);  // invalidates `frame`
      } else if (w != parent[v]) {
        low[v] = std::min(low[v], discovered[w]);
      }
      continue;
    }
    const int v = frame.vertex;
    stack.pop_back();
    const int p = parent[v];
    if (p >= 0) {
      low[p] = std::min(low[p], low[v]);
      if (p != root && low[v] >= discovered[p]) cut.Set(p);
    }
  }
  if (root_children > 1) cut.Set(root);
  return cut;
}

bool SeparationOracle::ForEachConnectedSplit(const PartSet& set, const SplitVisitor& visit,
                                             const std::function<bool(int)>& step) const {
  const int first = set.First();
  if (first < 0) return true;
  const int words = set.words();
  const int directions = static_cast<int>(split_directions_.size());
  // Flags 2k and 2k+1: the side, or the rest, may still leave along split direction k.
  auto side_flag = [](int k) { return 2 * k; };
  auto rest_flag = [](int k) { return 2 * k + 1; };
  // Whether `part` blocks some member of `parts` along split direction k (one row of the
  // transpose where there is one).
  auto blocks_any = [&](int k, int part, const PartSet& parts) {
    if (split_transposes_[k] >= 0) {
      return parts.Intersects(problem_.blocking.Row(split_transposes_[k], part));
    }
    bool blocks = false;
    parts.ForEach(
        [&](int a) { blocks = blocks || problem_.blocking.Get(split_directions_[k], a, part); });
    return blocks;
  };
  // `part` goes to one group, `others` being the other: the group may no longer leave along a
  // direction where a member of `others` blocks `part`, nor `others` where `part` blocks one of
  // them (`own` and `their` pick the flags of the group and of the others).
  auto drop_blocked = [&](PartSet& live, int part, const PartSet& others, auto own, auto their) {
    for (int k = 0; k < directions; ++k) {
      if (live.Test(own(k)) &&
          others.Intersects(problem_.blocking.Row(split_directions_[k], part))) {
        live.Reset(own(k));
      }
      if (live.Test(their(k)) && blocks_any(k, part, others)) live.Reset(their(k));
    }
  };
  // Each connected side holding `first` once: grow by one candidate at a time; candidates
  // passed over are banned from the side in that branch and the ones after it, so they end in
  // the rest. Pruned, with all below: a branch whose banned parts are already apart in what
  // the side leaves (the rest cannot be connected; on a star this turns 2^k sides into k^2),
  // and one where a part of the side is blocked by a banned part along every direction either
  // way (neither side can leave).
  // The search keeps its own stack (a branch is as deep as the side is large: thousands of
  // parts would overflow a thread's).
  struct Branch {
    std::vector<int> candidates;  // the parts the side may take next, in order
    std::size_t next = 0;         // the one being tried
    PartSet banned;               // in the rest for this branch and the ones after it
    PartSet live;                 // the direction flags still possible
  };
  bool keep_going = true;
  const int work = 1 + set.Count() / 8;  // about the cost of one step below, in bitset passes
  PartSet current(words);
  current.Set(first);
  // Entering a branch: false when it is pruned (or the search stopped).
  auto enter = [&](const Branch& b) {
    if (b.live.Empty()) return false;
    if (step && !step(work)) {
      keep_going = false;
      return false;
    }
    const PartSet outside = set.Minus(current);
    const PartSet reached = Reach(outside, b.banned.Empty() ? outside.First() : b.banned.First());
    if (!reached.Contains(b.banned)) return false;
    if (!outside.Empty() && reached == outside) {
      for (int k = 0; k < directions; ++k) {
        const int d = split_directions_[k];
        if (b.live.Test(side_flag(k)) && CanLeave(current, outside, d)) {
          keep_going = visit(current, current, d);
          break;
        }
        if (b.live.Test(rest_flag(k)) && CanLeave(outside, current, d)) {
          keep_going = visit(current, outside, d);
          break;
        }
      }
    }
    return keep_going;
  };
  // Passing over the candidate being tried: it is banned for the branches after it, which
  // rules out what it would block or be blocked by.
  auto pass_over = [&](Branch& b) {
    const int v = b.candidates[b.next++];
    b.banned.Set(v);
    drop_blocked(b.live, v, current, rest_flag, side_flag);
  };
  std::vector<Branch> stack;
  {
    Branch root;
    PartSet start = problem_.neighbours[first];
    start &= set;
    start.Reset(first);
    start.ForEach([&](int u) { root.candidates.push_back(u); });
    root.banned = PartSet(words);
    root.live = PartSet(WordsFor(2 * directions));
    for (int f = 0; f < 2 * directions; ++f) root.live.Set(f);
    if (enter(root)) stack.push_back(std::move(root));
  }
  while (!stack.empty() && keep_going) {
    Branch& b = stack.back();
    if (b.next >= b.candidates.size() || b.live.Empty()) {
      stack.pop_back();
      if (!stack.empty()) {
        current.Reset(stack.back().candidates[stack.back().next]);
        pass_over(stack.back());
      }
      continue;
    }
    // The candidate joins the side: it must not be blocked by a banned part, nor block one.
    const int v = b.candidates[b.next];
    Branch child;
    child.live = b.live;
    drop_blocked(child.live, v, b.banned, side_flag, rest_flag);
    current.Set(v);
    child.candidates.assign(b.candidates.begin() + b.next + 1, b.candidates.end());
    PartSet seen = current;
    seen |= b.banned;
    for (int c : child.candidates) seen.Set(c);
    PartSet fresh = problem_.neighbours[v];
    fresh &= set;
    fresh = fresh.Minus(seen);
    fresh.ForEach([&](int u) { child.candidates.push_back(u); });
    child.banned = b.banned;
    if (enter(child)) {
      stack.push_back(std::move(child));  // `b` is not used past here
    } else {
      current.Reset(v);
      pass_over(b);
    }
  }
  return keep_going;
}

bool SeparationOracle::ForEachLeavingSubset(
    const PartSet& set, int d, const std::function<bool(const PartSet&)>& visit) const {
  // Tarjan's strongly connected components of the graph a -> b (a blocked by b) on `set`;
  // components come out sinks first, so each one's successors are decided before it.
  const std::vector<int> members = set.Members();
  const int n = static_cast<int>(members.size());
  if (n < 2) return true;
  std::vector<int> local(problem_.parts, -1);
  for (int i = 0; i < n; ++i) local[members[i]] = i;
  std::vector<std::vector<int>> out(n);
  for (int i = 0; i < n; ++i) {
    PartSet row = PartSet::FromWords(problem_.blocking.Row(d, members[i]));
    row &= set;
    row.ForEach([&](int b) {
      if (b != members[i]) out[i].push_back(local[b]);
    });
  }
  std::vector<int> index(n, -1), low(n, 0), component(n, -1), stack;
  std::vector<char> on_stack(n, 0);
  int counter = 0, components = 0;
  // Iterative Tarjan: (vertex, next edge) frames.
  std::vector<std::pair<int, std::size_t>> frames;
  for (int root = 0; root < n; ++root) {
    if (index[root] >= 0) continue;
    frames.push_back({root, 0});
    index[root] = low[root] = counter++;
    stack.push_back(root);
    on_stack[root] = 1;
    while (!frames.empty()) {
      auto& [v, edge] = frames.back();
      if (edge < out[v].size()) {
        const int w = out[v][edge++];
        if (index[w] < 0) {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          on_stack[w] = 1;
          frames.push_back({w, 0});
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      if (low[v] == index[v]) {
        while (true) {
          const int w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          component[w] = components;
          if (w == v) break;
        }
        ++components;
      }
      const int finished = v;
      frames.pop_back();
      if (!frames.empty()) {
        const int parent = frames.back().first;
        low[parent] = std::min(low[parent], low[finished]);
      }
    }
  }
  if (components < 2) return true;  // strongly connected: nothing can leave along d

  const int cwords = WordsFor(components);
  std::vector<PartSet> successors(components, PartSet(cwords));
  std::vector<PartSet> parts_of(components, PartSet(set.words()));
  for (int i = 0; i < n; ++i) {
    parts_of[component[i]].Set(members[i]);
    for (int j : out[i]) {
      if (component[j] != component[i]) successors[component[i]].Set(component[j]);
    }
  }
  // Down-sets of the condensation, deciding components sinks first: a component may join
  // only when all its successors have, so every branch ends in a valid subset.
  PartSet included(cwords);
  PartSet subset(set.words());
  bool keep_going = true;
  std::function<void(int, int)> decide = [&](int c, int chosen) {
    if (!keep_going) return;
    if (c == components) {
      if (chosen > 0 && chosen < components) keep_going = visit(subset);
      return;
    }
    decide(c + 1, chosen);
    if (included.Contains(successors[c])) {
      included.Set(c);
      const PartSet before = subset;
      subset |= parts_of[c];
      decide(c + 1, chosen + 1);
      subset = before;
      included.Reset(c);
    }
  };
  decide(0, 0);
  return keep_going;
}

}  // namespace archimedes::planning
