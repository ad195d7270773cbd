// Stability under gravity (DESIGN.md section 12): does every part of a state stand, supported
// by the fixture and the parts present through their contacts, or held by a fit or joint with
// a present partner, or by a shaped fixture? The planner asks this of part sets in an
// orientation; the answer comes from one linear program per state (kernels/static_equilibrium.h)
// over plain data built from the geometry beforehand (stability/stability_model.h).
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "archimedes/kernels/geometry_types.h"
#include "archimedes/kernels/static_equilibrium.h"
#include "archimedes/planning/orientation.h"
#include "archimedes/planning/part_set.h"

namespace archimedes::planning {

struct StabilityModel {
  int parts = 0;
  // Workcell mode: gravity is the cell's -z, so in orientation o the product's -UpAxis(o).
  // Otherwise one orientation with gravity `gravity` (product frame, unit).
  bool workcell = true;
  Vec3 gravity = Vec3(0, 0, -1);
  double friction = 0.5;
  double tolerance = 0.0;     // run units: a part this close to the fixture's level rests on it
  double length_scale = 1.0;  // the product's size
  std::string units;          // the run's length unit, for messages
  std::vector<double> mass;   // per part (volume, uniform density)
  std::vector<Vec3> center;   // per part: centre of mass
  // Contact points between parts (a < b), normal from a into b, over their contact outlines.
  struct PointContact {
    int part_a = -1, part_b = -1;
    Vec3 point = Vec3::Zero();
    Vec3 normal = Vec3::Zero();
  };
  std::vector<PointContact> contacts;
  // Per orientation (kOrientationCount in workcell mode, else 1) and part: its lowest level
  // along the up direction, and its points within the tolerance of that level (the outline of
  // what it can stand on the fixture with).
  std::vector<std::vector<double>> lowest;
  std::vector<std::vector<std::vector<Vec3>>> bottom;
  // Pairs joined once both are present: declared or inferred fits (press, thread, snap) and
  // the tool operations between them (welds), which the plan does right after the mate.
  std::vector<std::pair<int, int>> joints;
  std::vector<int> fixture_parts;  // held by a shaped fixture whenever present
  std::string fixture_name = "fixture";

  Vec3 Up(int orientation) const { return workcell ? UpAxis(orientation) : Vec3(-gravity); }
  // A flat fixture is a plane under the parts present, at their lowest level: a part going in
  // must not reach below it (it would pass through the fixture). Only a turn seats the product
  // again, on its own lowest points. A shaped fixture is shaped to the product: any part may.
  bool AboveFixture(const PartSet& unit, const PartSet& present, int orientation) const;
  // The flat fixture's level under the parts present: their lowest, along Up(orientation).
  double FixtureLevel(const PartSet& present, int orientation) const;
  Vec3 Gravity(int orientation) const { return -Up(orientation); }
  int Orientations() const { return static_cast<int>(lowest.size()); }
};

// How a state stands.
struct StateStability {
  bool stands = true;
  bool solved = true;   // false: the solver failed on it (it is then taken as not standing)
  double margin = 0.0;  // the sideways margin, as a fraction of gravity (when asked for)
  // When it does not stand: a part of the body that falls, what holds it (its supports: the
  // parts it touches and whether it rests on the fixture), and the net load left on it, in
  // units of its weight (the force's direction is where it goes).
  int part = -1;
  std::vector<int> body;  // the parts joined to it
  std::vector<int> supports;
  bool on_fixture = false;
  Vec3 net_force = Vec3::Zero();
  Vec3 net_moment = Vec3::Zero();
  // Its support polygon: the contact points that can push it up (from the fixture and from
  // below), seen from above; how many, and how far its centre of mass lies outside their
  // convex hull across gravity (0: over it; a distance, run units).
  int support_points = 0;
  double outside_support = 0.0;
  // Per contact force (for the report): where it acts, on which part, by which (-1: the
  // fixture), and the force (in weights of the free bodies).
  struct Force {
    int part = -1, by = -1;
    Vec3 point = Vec3::Zero();
    Vec3 force = Vec3::Zero();
  };
  std::vector<Force> forces;
  std::vector<int> held;  // parts the cell holds in this state (plan steps `hold`)
  // The step put `part` in reaching below the flat fixture's level (AboveFixture): the state
  // is not checked further.
  bool below_fixture = false;
};

// A question Stands() answers: the parts present, those the cell holds, the orientation (a
// memo's key).
struct StandsQuery {
  PartSet set, held;
  int orientation = 0;
  bool operator==(const StandsQuery&) const = default;
};
struct StandsQueryHash {
  std::size_t operator()(const StandsQuery& k) const {
    return (k.set.Hash() * 31 + k.held.Hash()) * 31 + k.orientation;
  }
};

// Answers Stands() from a memo (shared between the searches that run side by side). A state's
// free bodies fall apart into groups that touch only each other, the fixture and the fixed
// bodies; each group is one program, memoised by what it depends on (its parts, the fixed
// parts it touches, those of it on the fixture, the orientation), so states that share a
// group share its answer.
class StabilityChecker {
 public:
  explicit StabilityChecker(StabilityModel model);

  const StabilityModel& model() const { return model_; }

  bool Stands(const PartSet& present, int orientation) const;
  // With the parts `held` in place by the cell (fixed, like a shaped fixture's).
  bool Stands(const PartSet& present, int orientation, const PartSet& held) const;
  // The whole answer, with the margin and forces when asked for (not memoised).
  StateStability Check(const PartSet& present, int orientation, bool with_margin,
                       const PartSet* held = nullptr) const;

 private:
  struct GroupKey {
    PartSet parts, fixed_touching, on_fixture;
    int orientation;
    bool operator==(const GroupKey&) const = default;
  };
  struct GroupKeyHash {
    std::size_t operator()(const GroupKey& k) const {
      return ((k.parts.Hash() * 31 + k.fixed_touching.Hash()) * 31 + k.on_fixture.Hash()) * 31 +
             k.orientation;
    }
  };
  bool GroupStands(const GroupKey& key, const kernels::EquilibriumRequest& request) const;

  StabilityModel model_;
  mutable std::mutex mutex_;
  mutable std::unordered_map<StandsQuery, bool, StandsQueryHash> memo_;
  mutable std::unordered_map<GroupKey, bool, GroupKeyHash> groups_;
};

// The states a plan passes through (after each step), in step order: the parts present (after
// a mate, the subassembly it makes: in a two-handed plan each is built on a fixture of its
// own), those the cell holds (a `hold` step lasts from the mate before it through the next
// mate), and the orientation.
struct PlanStep;
struct PlanState {
  PartSet present, held;
  int orientation = kUpright;
};
std::vector<PlanState> PlanStates(int parts, const std::vector<PlanStep>& steps);

// The stability of each state a plan passes through (after each step), in step order.
std::vector<StateStability> CheckPlanStability(const StabilityChecker& checker,
                                               const std::vector<PlanStep>& steps,
                                               bool with_margins);
// Whether every state of the plan stands (memoised: StabilityChecker::Stands).
bool PlanStands(const StabilityChecker& checker, const std::vector<PlanStep>& steps);

}  // namespace archimedes::planning
