#include "archimedes/planning/stability.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include "archimedes/kernels/directions.h"
#include "archimedes/kernels/polygon.h"
#include "archimedes/kernels/static_equilibrium.h"
#include "archimedes/planning/plan.h"

namespace archimedes::planning {

namespace {

// The rigid bodies of a state: present parts joined by their fits and joints, and those the
// fixture holds (fixed).
struct Bodies {
  std::vector<int> body_of;  // per part: its body, -1 when absent
  std::vector<kernels::EquilibriumBody> bodies;
  std::vector<std::vector<int>> members;

  Bodies(const StabilityModel& model, const PartSet& present, const PartSet& held) {
    std::vector<int> parent(model.parts);
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&](int p) {
      while (parent[p] != p) p = parent[p] = parent[parent[p]];
      return p;
    };
    for (const auto& [a, b] : model.joints) {
      if (!present.Test(a) || !present.Test(b)) continue;
      const int ra = find(a), rb = find(b);
      parent[std::max(ra, rb)] = std::min(ra, rb);
    }
    body_of.assign(model.parts, -1);
    std::vector<int> body_of_root(model.parts, -1);
    present.ForEach([&](int p) {
      const int root = find(p);
      if (body_of_root[root] < 0) {
        body_of_root[root] = static_cast<int>(bodies.size());
        bodies.push_back({});
        members.emplace_back();
      }
      const int b = body_of_root[root];
      body_of[p] = b;
      members[b].push_back(p);
      kernels::EquilibriumBody& body = bodies[b];
      body.center = (body.center * body.mass + model.center[p] * model.mass[p]) /
                    std::max(body.mass + model.mass[p], 1e-300);
      body.mass += model.mass[p];
    });
    for (int p : model.fixture_parts) {
      if (p < model.parts && body_of[p] >= 0) bodies[body_of[p]].fixed = true;
    }
    held.ForEach([&](int p) {
      if (body_of[p] >= 0) bodies[body_of[p]].fixed = true;
    });
  }
};

// The contacts of a state: between parts of different bodies, and of the parts at the lowest
// level with the flat fixture there.
struct StateEquations {
  Bodies bodies;
  std::vector<kernels::EquilibriumContact> contacts;
  std::vector<std::pair<int, int>> contact_parts;  // (part_a, or -1 for the fixture; part_b)
  std::vector<bool> on_fixture;                    // per part

  StateEquations(const StabilityModel& m, const PartSet& present, const PartSet& held, int o)
      : bodies(m, present, held), on_fixture(m.parts, false) {
    for (const StabilityModel::PointContact& c : m.contacts) {
      if (!present.Test(c.part_a) || !present.Test(c.part_b)) continue;
      const int a = bodies.body_of[c.part_a], b = bodies.body_of[c.part_b];
      if (a == b) continue;
      contacts.push_back({a, b, c.point, c.normal});
      contact_parts.emplace_back(c.part_a, c.part_b);
    }
    const double level = m.FixtureLevel(present, o);
    const Vec3 up = m.Up(o);
    present.ForEach([&](int p) {
      if (m.lowest[o][p] > level + m.tolerance) return;
      on_fixture[p] = true;
      for (const Vec3& point : m.bottom[o][p]) {
        contacts.push_back({-1, bodies.body_of[p], point, up});
        contact_parts.emplace_back(-1, p);
      }
    });
  }

  kernels::EquilibriumRequest Request(const StabilityModel& m, int o) const {
    kernels::EquilibriumRequest request;
    request.bodies = bodies.bodies;
    request.contacts = contacts;
    request.gravity = m.Gravity(o);
    request.friction = m.friction;
    request.length_scale = m.length_scale;
    return request;
  }
};

}  // namespace

double StabilityModel::FixtureLevel(const PartSet& present, int orientation) const {
  const int o = std::clamp(orientation, 0, Orientations() - 1);
  double level = std::numeric_limits<double>::infinity();
  present.ForEach([&](int p) { level = std::min(level, lowest[o][p]); });
  return level;
}

bool StabilityModel::AboveFixture(const PartSet& unit, const PartSet& present,
                                  int orientation) const {
  if (!fixture_parts.empty() || present.Empty()) return true;
  const int o = std::clamp(orientation, 0, Orientations() - 1);
  const double level = FixtureLevel(present, o);
  bool above = true;
  unit.ForEach([&](int p) { above = above && lowest[o][p] >= level - tolerance; });
  return above;
}

StabilityChecker::StabilityChecker(StabilityModel model) : model_(std::move(model)) {}

bool StabilityChecker::Stands(const PartSet& present, int orientation) const {
  return Stands(present, orientation, PartSet(present.words()));
}

bool StabilityChecker::Stands(const PartSet& present, int orientation, const PartSet& held) const {
  StandsQuery key{present, held, orientation};
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = memo_.find(key); it != memo_.end()) return it->second;
  }
  const StabilityModel& m = model_;
  bool stands = true;
  if (!present.Empty()) {
    const int o = std::clamp(orientation, 0, m.Orientations() - 1);
    const StateEquations state(m, present, held, o);
    const std::vector<kernels::EquilibriumBody>& bodies = state.bodies.bodies;
    // Groups: free bodies joined by contacts between free bodies.
    const int n = static_cast<int>(bodies.size());
    std::vector<int> group(n);
    std::iota(group.begin(), group.end(), 0);
    const auto find = [&](int b) {
      while (group[b] != b) b = group[b] = group[group[b]];
      return b;
    };
    for (const kernels::EquilibriumContact& c : state.contacts) {
      if (c.body_a < 0 || bodies[c.body_a].fixed || bodies[c.body_b].fixed) continue;
      const int ra = find(c.body_a), rb = find(c.body_b);
      group[std::max(ra, rb)] = std::min(ra, rb);
    }
    for (int root = 0; root < n && stands; ++root) {
      if (bodies[root].fixed || find(root) != root) continue;
      GroupKey group_key{PartSet(present.words()), PartSet(present.words()),
                         PartSet(present.words()), o};
      std::vector<kernels::EquilibriumBody> own = bodies;
      for (int b = 0; b < n; ++b) {
        if (!bodies[b].fixed && find(b) != root) own[b].fixed = true;  // another group's
        if (bodies[b].fixed || find(b) != root) continue;
        for (int part : state.bodies.members[b]) {
          group_key.parts.Set(part);
          if (state.on_fixture[part]) group_key.on_fixture.Set(part);
        }
      }
      std::vector<kernels::EquilibriumContact> contacts;
      for (std::size_t c = 0; c < state.contacts.size(); ++c) {
        const kernels::EquilibriumContact& contact = state.contacts[c];
        const bool a_in =
            contact.body_a >= 0 && !bodies[contact.body_a].fixed && find(contact.body_a) == root;
        const bool b_in = !bodies[contact.body_b].fixed && find(contact.body_b) == root;
        if (!a_in && !b_in) continue;
        contacts.push_back(contact);
        const auto [pa, pb] = state.contact_parts[c];
        if (!a_in && pa >= 0) group_key.fixed_touching.Set(pa);
        if (!b_in) group_key.fixed_touching.Set(pb);
      }
      kernels::EquilibriumRequest request = state.Request(m, o);
      request.bodies = own;
      request.contacts = contacts;
      stands = GroupStands(group_key, request);
    }
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  memo_.emplace(std::move(key), stands);
  return stands;
}

bool StabilityChecker::GroupStands(const GroupKey& key,
                                   const kernels::EquilibriumRequest& request) const {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = groups_.find(key); it != groups_.end()) return it->second;
  }
  const kernels::EquilibriumResult solution = kernels::SolveEquilibrium(request);
  const bool stands = solution.solved && solution.stands;
  const std::lock_guard<std::mutex> lock(mutex_);
  groups_.emplace(key, stands);
  return stands;
}

StateStability StabilityChecker::Check(const PartSet& present, int orientation, bool with_margin,
                                       const PartSet* held) const {
  const StabilityModel& m = model_;
  StateStability out;
  if (present.Empty()) return out;
  const int o = std::clamp(orientation, 0, m.Orientations() - 1);
  const StateEquations state(m, present, held ? *held : PartSet(present.words()), o);
  const Bodies& bodies = state.bodies;
  const std::vector<kernels::EquilibriumContact>& contacts = state.contacts;
  const std::vector<std::pair<int, int>>& contact_parts = state.contact_parts;
  kernels::EquilibriumRequest request = state.Request(m, o);
  if (with_margin) request.margin_cap = 1.0;
  const kernels::EquilibriumResult solution = kernels::SolveEquilibrium(request);
  out.solved = solution.solved;
  out.stands = solution.solved && solution.stands;
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    if (solution.forces.empty() || solution.forces[c].squaredNorm() < 1e-18) continue;
    out.forces.push_back(
        {contact_parts[c].second, contact_parts[c].first, contacts[c].point, solution.forces[c]});
  }
  if (!out.stands && solution.worst_body >= 0) {
    const std::vector<int>& body = bodies.members[solution.worst_body];
    out.part = body.front();
    out.body = body;
    out.net_force = solution.net_force;
    out.net_moment = solution.net_moment;
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      const auto [pa, pb] = contact_parts[c];
      const bool a_in = pa >= 0 && bodies.body_of[pa] == solution.worst_body;
      const bool b_in = bodies.body_of[pb] == solution.worst_body;
      if (a_in == b_in) continue;
      const int other = a_in ? pb : pa;
      if (other < 0) {
        out.on_fixture = true;
      } else if (std::find(out.supports.begin(), out.supports.end(), other) == out.supports.end()) {
        out.supports.push_back(other);
      }
    }
    std::sort(out.supports.begin(), out.supports.end());
    // The support polygon: points where a contact can push the body up, seen from above.
    const Vec3 up = m.Up(o);
    Vec3 across1, across2;
    kernels::OrthonormalFrame(up, across1, across2);
    std::vector<Eigen::Vector2d> below;
    for (const kernels::EquilibriumContact& c : contacts) {
      const bool on_b = c.body_b == solution.worst_body;
      const bool on_a = c.body_a >= 0 && c.body_a == solution.worst_body;
      if (on_a == on_b) continue;
      const Vec3 push = on_b ? c.normal : Vec3(-c.normal);  // the normal force on the body
      if (push.dot(up) <= 1e-9) continue;
      below.emplace_back(c.point.dot(across1), c.point.dot(across2));
    }
    out.support_points = static_cast<int>(below.size());
    if (!below.empty()) {
      const Vec3 center = bodies.bodies[solution.worst_body].center;
      out.outside_support =
          kernels::DistanceOutside(kernels::ConvexHull(std::move(below)),
                                   Eigen::Vector2d(center.dot(across1), center.dot(across2)));
    }
  } else if (!out.stands) {
    out.part = present.First();
  }
  if (with_margin && out.stands) out.margin = solution.margin;
  return out;
}

std::vector<PlanState> PlanStates(int parts, const std::vector<PlanStep>& steps) {
  std::vector<PlanState> out;
  PartSet present(WordsFor(parts));
  PartSet held(WordsFor(parts));
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const PlanStep& step = steps[s];
    // A hold lasts from the mate it follows through the next mate (or the end). A mate's state
    // is the subassembly it makes (in a two-handed plan, each is built on a fixture of its own);
    // an invert's, the parts it turns.
    if (step.kind == StepKind::kMate) {
      present = step.fixed;
      present |= step.moving;
      held = PartSet(WordsFor(parts));
      if (s + 1 < steps.size() && steps[s + 1].kind == StepKind::kHold) held = steps[s + 1].moving;
    } else if (step.kind == StepKind::kInvert) {
      present = step.moving;
      held = PartSet(WordsFor(parts));
    }
    out.push_back({present, held, step.orientation});
  }
  return out;
}

namespace {

// Whether the mate `step` reaches below the flat fixture under the parts it joins.
bool BelowFixture(const StabilityModel& model, const PlanStep& step) {
  return step.kind == StepKind::kMate &&
         !model.AboveFixture(step.moving, step.fixed, step.orientation);
}

}  // namespace

std::vector<StateStability> CheckPlanStability(const StabilityChecker& checker,
                                               const std::vector<PlanStep>& steps,
                                               bool with_margins) {
  std::vector<StateStability> out;
  const std::vector<PlanState> states = PlanStates(checker.model().parts, steps);
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const PlanState& state = states[s];
    if (BelowFixture(checker.model(), steps[s])) {
      StateStability below;
      below.stands = false;
      below.below_fixture = true;
      below.part = steps[s].moving.First();
      below.body = steps[s].moving.Members();
      out.push_back(std::move(below));
    } else {
      out.push_back(checker.Check(state.present, state.orientation, with_margins, &state.held));
    }
    out.back().held = state.held.Members();
  }
  return out;
}

bool PlanStands(const StabilityChecker& checker, const std::vector<PlanStep>& steps) {
  const std::vector<PlanState> states = PlanStates(checker.model().parts, steps);
  for (std::size_t s = 0; s < steps.size(); ++s) {
    if (BelowFixture(checker.model(), steps[s])) return false;
    if (!checker.Stands(states[s].present, states[s].orientation, states[s].held)) return false;
  }
  return true;
}

}  // namespace archimedes::planning
