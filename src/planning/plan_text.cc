#include "archimedes/planning/plan_text.h"

#include <fmt/format.h>

#include <algorithm>

#include "archimedes/core/names.h"

namespace archimedes::planning {

namespace {

std::string Names(const SequenceProblem& problem, const PartSet& parts, bool descending) {
  std::vector<int> members = parts.Members();
  if (descending) std::reverse(members.begin(), members.end());
  std::string out;
  for (int p : members) out += (out.empty() ? "" : " ") + QuoteName(problem.names[p]);
  return out;
}

}  // namespace

// Directions print without negative zeros; points keep the seed's sign convention ("-0").
std::string FormatDirection(const Vec3& v) {
  return fmt::format("({:.4g}, {:.4g}, {:.4g})", v.x() + 0.0, v.y() + 0.0, v.z() + 0.0);
}

std::string FormatPlanStep(const SequenceProblem& problem, const PlanStep& step) {
  switch (step.kind) {
    case StepKind::kInvert:
      if (IsInversion(step.turned_from, step.orientation)) {
        return fmt::format("(invert SubAssemblySet: {})", Names(problem, step.moving, false));
      }
      return fmt::format("(turn SubAssemblySet: {} from {} up to {} up)", Names(problem, step.moving, false),
                         FormatDirection(UpAxis(step.turned_from)), FormatDirection(UpAxis(step.orientation)));
    case StepKind::kHold:
      return fmt::format("(hold {} through the next step)", Names(problem, step.moving, false));
    case StepKind::kWeld: {
      const ToolOperation& op = problem.tools[step.tool];
      const Vec3 p = problem.workcell ? InOrientation(op.point, step.orientation) : op.point;
      return fmt::format("(weld {} to {} at {:.4g}, {:.4g}, {:.4g})", QuoteName(problem.names[step.weld_part]),
                         QuoteName(problem.names[step.weld_other]), p.x(), p.y(), p.z());
    }
    case StepKind::kMate: {
      std::string moving;
      if (!step.unit_name.empty()) {
        moving = QuoteName(step.unit_name);
      } else if (step.moving.Count() == 1) {
        moving = QuoteName(problem.names[step.moving.First()]);
      } else {
        moving = "SubAssemblySet: " + Names(problem, step.moving, false);
      }
      // A part that touches nothing placed yet stands on the fixture.
      const std::string with =
          step.with.Empty() ? QuoteName(problem.fixture) : Names(problem, step.with, true);
      Vec3 shown = step.fixed.Empty() ? Vec3(0, 0, -1) : step.insertion;
      if (problem.workcell && !step.fixed.Empty()) shown = InOrientation(shown, step.orientation);
      std::string line = fmt::format("(mate {} with {} by {}", moving, with, FormatDirection(shown));
      if (step.gripper >= 0) line += " using " + QuoteName(problem.grippers[step.gripper]);
      return line + ")";
    }
  }
  return {};
}

std::string FormatPlan(const SequenceProblem& problem, const Plan& plan) {
  std::string text;
  for (const PlanStep& step : plan.steps) text += FormatPlanStep(problem, step) + "\n";
  return text;
}

}  // namespace archimedes::planning
