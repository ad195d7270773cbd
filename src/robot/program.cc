#include "archimedes/robot/program.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>

#include "archimedes/core/names.h"
#include "archimedes/planning/orientation.h"
#include "archimedes/planning/plan_text.h"
#include "archimedes/robot/task_library.h"

namespace archimedes::robot {

namespace fs = std::filesystem;

namespace {

// The words of each non-empty line, names quoted where they need it (core/names.h).
std::vector<std::pair<int, std::vector<std::string>>> TokenLines(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "cannot read the file");
  std::vector<std::pair<int, std::vector<std::string>>> out;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    LineWords words = SplitWordsOrThrow(line, path.string(), number);
    if (!words.words.empty()) out.push_back({number, std::move(words.words)});
  }
  return out;
}

double Number(const std::string& token, const std::string& file, int line, const char* what) {
  try {
    std::size_t used = 0;
    const double v = std::stod(token, &used);
    if (used == token.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError(file, line, fmt::format("{} must be a finite number, not '{}'", what, token));
}

std::string BareName(const std::string& instance) {
  static const std::regex kNumbered("(.*)_[0-9]+");
  std::smatch m;
  return std::regex_match(instance, m, kNumbered) ? m[1].str() : instance;
}

std::string Num(double v) { return fmt::format("{:.4f}", v + 0.0); }
std::string Trans(const Vec3& p, double theta) {
  // Tool pointing down (pitch 180), turned by theta about z.
  return fmt::format("TRANS({}, {}, {}, 0, 180, {})", Num(p.x()), Num(p.y()), Num(p.z()), Num(theta));
}
std::string Quoted(const std::string& s) { return '"' + s + '"'; }

// The unit's box as the cell holds it.
Bounds InOrientation(const Bounds& b, int orientation) {
  Bounds out;
  for (int c = 0; c < 8; ++c) {
    out.Extend(planning::InOrientation(Vec3(c & 1 ? b.max.x() : b.min.x(), c & 2 ? b.max.y() : b.min.y(),
                                            c & 4 ? b.max.z() : b.min.z()),
                                       orientation));
  }
  return out;
}

}  // namespace

const Location* LocationTable::Find(const std::string& name) const {
  for (const Location& l : entries) {
    if (l.name == name) return &l;
  }
  return nullptr;
}

LocationTable ReadLocations(const fs::path& path) {
  LocationTable table;
  table.file = path.string();
  for (const auto& [line, t] : TokenLines(path)) {
    if (t.size() != 4 && t.size() != 5) {
      throw InputError(table.file, line, "a location is NAME x y z [theta]");
    }
    Location l;
    l.name = t[0];
    l.at = Vec3(Number(t[1], table.file, line, "x"), Number(t[2], table.file, line, "y"),
                Number(t[3], table.file, line, "z"));
    if (t.size() == 5) l.theta = Number(t[4], table.file, line, "theta");
    l.where = SourceLocation{table.file, line};
    if (table.Find(l.name)) throw InputError(table.file, line, fmt::format("location '{}' is given twice", l.name));
    table.entries.push_back(std::move(l));
  }
  return table;
}

const Grasp* GraspTable::Find(const std::string& instance) const {
  for (const Grasp& g : entries) {
    if (g.part == instance) return &g;
  }
  const std::string bare = BareName(instance);
  for (const Grasp& g : entries) {
    if (g.part == bare) return &g;
  }
  return nullptr;
}

GraspTable ReadGrasps(const fs::path& path) {
  GraspTable table;
  table.file = path.string();
  for (const auto& [line, t] : TokenLines(path)) {
    Grasp g;
    if (t.size() < 2) throw InputError(table.file, line, "a grasp is PART parallel_jaw WIDTH or PART vacuum [DX DY]");
    g.part = t[0];
    g.gripper = t[1];
    g.where = SourceLocation{table.file, line};
    if (g.gripper == "vacuum") {
      if (t.size() != 2 && t.size() != 4) throw InputError(table.file, line, "a vacuum grasp is PART vacuum [DX DY]");
      if (t.size() == 4) g.offset = Vec3(Number(t[2], table.file, line, "DX"), Number(t[3], table.file, line, "DY"), 0);
    } else {
      if (t.size() != 3) throw InputError(table.file, line, fmt::format("a {} grasp is PART {} WIDTH", g.gripper, g.gripper));
      g.width = Number(t[2], table.file, line, "WIDTH");
      if (g.width <= 0) throw InputError(table.file, line, "the grasp width must be positive");
    }
    table.entries.push_back(std::move(g));
  }
  return table;
}

std::string GraspFileText(const GraspTable& grasps) {
  std::string text;
  for (const Grasp& g : grasps.entries) {
    text += g.gripper == "vacuum"
                ? fmt::format("{} vacuum {:.4f} {:.4f}\n", QuoteName(g.part), g.offset.x(), g.offset.y())
                : fmt::format("{} {} {:.4f}\n", QuoteName(g.part), QuoteName(g.gripper), g.width);
  }
  return text;
}

const char* CellStateName(CellState state) {
  switch (state) {
    case CellState::kPlace: return "place";
    case CellState::kWeld: return "weld";
    case CellState::kFlip: return "flip";
    case CellState::kHold:
      return "hold";
  }
  return "?";
}

CellState NextState(CellState /*state*/, PlanVerb verb) {
  // Figure 4: every state reacts to every verb; the verb decides the next state.
  switch (verb) {
    case PlanVerb::kMate: return CellState::kPlace;
    case PlanVerb::kWeld: return CellState::kWeld;
    case PlanVerb::kInvert: return CellState::kFlip;
    case PlanVerb::kHold:
      return CellState::kHold;
  }
  return CellState::kPlace;
}

namespace {

// One step of plan.txt as words: "(", ")" and "," stand alone, names may be quoted, and only
// an unquoted word is one of the step's own words (with, by, using, ...).
class StepReader {
 public:
  StepReader(const std::string& line, const std::string& file, int number)
      : line_(line), file_(file), number_(number) {
    LineWords words = SplitWords(line, "(),");
    if (words.error) Fail(fmt::format("column {}: {}", words.error_column, *words.error));
    words_ = std::move(words.words);
    quoted_ = std::move(words.quoted);
  }
  bool AtWord(std::string_view word) const {
    return next_ < words_.size() && !quoted_[next_] && words_[next_] == word;
  }
  bool Accept(std::string_view word) {
    if (!AtWord(word)) return false;
    ++next_;
    return true;
  }
  void Expect(std::string_view word) {
    if (!Accept(word)) Fail(fmt::format("expected '{}'", word));
  }
  // Names up to (not including) the unquoted `stop`, or to the step's closing ')'.
  std::vector<std::string> NamesUntil(std::string_view stop) {
    std::vector<std::string> names;
    while (next_ < words_.size() && !AtWord(stop) && !(AtWord(")") && next_ + 1 == words_.size())) {
      if (!quoted_[next_] && (words_[next_] == "(" || words_[next_] == ")" || words_[next_] == ",")) {
        Fail(fmt::format("'{}' where a name was expected (quote names holding it)", words_[next_]));
      }
      names.push_back(words_[next_++]);
    }
    if (names.empty()) Fail(fmt::format("no name before '{}'", stop));
    return names;
  }
  std::string Name(std::string_view stop) {
    std::vector<std::string> names = NamesUntil(stop);
    if (names.size() != 1) Fail(fmt::format("expected one name before '{}', found {}", stop, names.size()));
    return names[0];
  }
  double NumberWord(const char* what) {
    if (next_ >= words_.size()) Fail(fmt::format("the step ends before its {}", what));
    return Number(words_[next_++], file_, number_, what);
  }
  Vec3 Triple(bool parenthesised) {
    if (parenthesised) Expect("(");
    Vec3 v;
    v.x() = NumberWord("x");
    Expect(",");
    v.y() = NumberWord("y");
    Expect(",");
    v.z() = NumberWord("z");
    if (parenthesised) Expect(")");
    return v;
  }
  void End() {
    Expect(")");
    if (next_ != words_.size()) Fail(fmt::format("unexpected '{}' after the step", words_[next_]));
  }
  [[noreturn]] void Fail(const std::string& why) const {
    throw InputError(file_, number_, fmt::format("not a plan step ({}): '{}'", why, line_));
  }

 private:
  const std::string& line_;
  const std::string& file_;
  int number_;
  std::vector<std::string> words_;
  std::vector<bool> quoted_;
  std::size_t next_ = 0;
};

}  // namespace

std::vector<PlanOperation> ParsePlanText(const std::string& text, const std::string& file) {
  std::vector<PlanOperation> plan;
  std::istringstream in(text);
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    PlanOperation op;
    op.text = line;
    op.line = number;
    StepReader step(line, file, number);
    if (!step.Accept("(")) {
      throw InputError(
          file, number,
          fmt::format("not a plan step (mate, weld, invert, turn or hold): '{}'", line));
    }
    if (step.Accept("mate")) {
      op.verb = PlanVerb::kMate;
      step.Accept("SubAssemblySet:");
      op.moving = step.NamesUntil("with");
      step.Expect("with");
      step.NamesUntil("by");
      step.Expect("by");
      op.direction = step.Triple(true);
      if (step.Accept("using")) op.gripper = step.Name(")");
      step.End();
    } else if (step.Accept("weld")) {
      op.verb = PlanVerb::kWeld;
      op.weld_part = step.Name("to");
      step.Expect("to");
      op.weld_other = step.Name("at");
      step.Expect("at");
      op.point = step.Triple(false);
      step.End();
    } else if (step.Accept("invert")) {
      op.verb = PlanVerb::kInvert;
      step.Expect("SubAssemblySet:");
      op.moving = step.NamesUntil(")");
      step.End();
    } else if (step.Accept("hold")) {
      op.verb = PlanVerb::kHold;
      op.moving = step.NamesUntil("through");
      for (const char* word : {"through", "the", "next", "step"}) step.Expect(word);
      step.End();
    } else if (step.Accept("turn")) {
      op.verb = PlanVerb::kInvert;
      step.Expect("SubAssemblySet:");
      op.moving = step.NamesUntil("from");
      const auto orientation = [&](const char* which) {
        const Vec3 up = step.Triple(true);
        step.Expect("up");
        const int o = planning::OrientationWithUp(up);
        if (o < 0) {
          throw InputError(file, number, fmt::format("the {} axis up of a turn must be a product axis "
                                                     "(one of +-x, +-y, +-z): '{}'",
                                                     which, line));
        }
        return o;
      };
      step.Expect("from");
      op.turn_from = orientation("first");
      step.Expect("to");
      op.turn_to = orientation("second");
      step.End();
    } else {
      throw InputError(
          file, number,
          fmt::format("not a plan step (mate, weld, invert, turn or hold): '{}'", line));
    }
    plan.push_back(std::move(op));
  }
  if (plan.empty()) throw InputError(file, 0, "the plan has no steps (no plan exists for this assembly?)");
  return plan;
}

std::vector<int> PlanOrientations(const std::vector<PlanOperation>& plan, const std::string& file) {
  const auto is_turn = [](const PlanOperation& op) { return op.verb == PlanVerb::kInvert && op.turn_from >= 0; };
  const auto is_inversion = [&](const PlanOperation& op) { return op.verb == PlanVerb::kInvert && !is_turn(op); };
  const auto first_turn = std::find_if(plan.begin(), plan.end(), is_turn);
  const bool odd = std::count_if(plan.begin(), first_turn, is_inversion) % 2 == 1;
  int orientation = first_turn == plan.end() ? (odd ? planning::kInverted : planning::kUpright)
                    : odd ? planning::InversionOf(first_turn->turn_from)
                          : first_turn->turn_from;
  if (first_turn != plan.end() && odd && first_turn->turn_from > planning::kInverted) {
    throw InputError(file, first_turn->line, "an inversion comes before this turn, which starts neither upright nor inverted");
  }
  std::vector<int> out;
  for (const PlanOperation& op : plan) {
    if (is_turn(op)) {
      if (op.turn_from != orientation) {
        throw InputError(file, op.line, fmt::format("this turn starts from {} up, but the product has {} up here: '{}'",
                                                    planning::FormatDirection(planning::UpAxis(op.turn_from)),
                                                    planning::FormatDirection(planning::UpAxis(orientation)), op.text));
      }
      orientation = op.turn_to;
    } else if (is_inversion(op)) {
      if (orientation > planning::kInverted) {
        throw InputError(file, op.line, fmt::format("an inversion needs the product upright or inverted, but it has "
                                                    "{} up here: '{}'",
                                                    planning::FormatDirection(planning::UpAxis(orientation)), op.text));
      }
      orientation = planning::InversionOf(orientation);
    }
    out.push_back(orientation);
  }
  return out;
}

std::vector<TaskCall> TranslatePlan(const std::vector<PlanOperation>& plan, const ProgramInput& in) {
  const LocationTable& locations = *in.locations;
  const GraspTable& grasps = *in.grasps;
  auto location = [&](const std::string& name, const PlanOperation& op) -> const Location& {
    if (const Location* l = locations.Find(name)) return *l;
    throw InputError(locations.file, 0,
                     fmt::format("no location '{}' (needed by {}:{}: {})", name, in.plan_file, op.line, op.text));
  };
  std::map<std::string, const PartPose*> part;
  Bounds all;
  for (const PartPose& p : in.parts) {
    part[p.name] = &p;
    all.Extend(p.bounds);
  }
  auto pose = [&](const std::string& name, const PlanOperation& op) -> const PartPose& {
    const auto it = part.find(name);
    if (it == part.end()) {
      throw InputError(in.plan_file, op.line, fmt::format("the plan names '{}', which is not a part of the assembly", name));
    }
    return *it->second;
  };
  // Parts in order of use, for their tray slots.
  std::vector<std::string> order;
  double pitch = 0;
  for (const PlanOperation& op : plan) {
    if (op.verb != PlanVerb::kMate) continue;
    for (const std::string& n : op.moving) {
      if (std::find(order.begin(), order.end(), n) == order.end()) order.push_back(n);
      const Vec3 size = pose(n, op).bounds.size();
      pitch = std::max(pitch, 1.5 * std::max(size.x(), size.y()));
    }
  }
  const double height = all.size().z();

  std::vector<TaskCall> calls;
  CellState state = CellState::kPlace;
  const std::vector<int> orientations = PlanOrientations(plan, in.plan_file);
  std::string gripper = "none";
  std::vector<std::string> present;
  // The last mate's place call and where it put the part; a hold armed before it, released
  // after the next mate.
  std::size_t last_place = 0;
  std::string last_place_at;
  std::optional<TaskCall> release;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const PlanOperation& op = plan[i];
    const int orientation = orientations[i];
    state = NextState(state, op.verb);
    if (op.verb == PlanVerb::kHold) {
      if (i == 0 || plan[i - 1].verb != PlanVerb::kMate || plan[i - 1].moving != op.moving) {
        throw InputError(
            in.plan_file, op.line,
            fmt::format("a hold follows the mate of the part it holds: '{}'", op.text));
      }
      calls.insert(calls.begin() + static_cast<std::ptrdiff_t>(last_place),
                   {"hold", {{"at", last_place_at}}, state, op.text});
      release = TaskCall{"release", {{"at", last_place_at}}, state, op.text};
      continue;
    }
    if (op.verb == PlanVerb::kMate) {
      const PartPose& moving = pose(op.moving.front(), op);
      const Grasp* grasp = grasps.Find(moving.name);
      if (!grasp) {
        throw InputError(grasps.file, 0, fmt::format("no grasp for part '{}' (placed at {}:{})", moving.name, in.plan_file, op.line));
      }
      if (!op.gripper.empty() && grasp->gripper != op.gripper) {
        throw InputError(grasp->where, fmt::format("part '{}' is grasped with '{}' here but the plan uses '{}' ({}:{})",
                                                   moving.name, grasp->gripper, op.gripper, in.plan_file, op.line));
      }
      if (grasp->gripper != "vacuum" && in.workcell) {
        const WorkcellEntry* low = in.workcell->Find(grasp->gripper, "grip_minimum");
        const WorkcellEntry* high = in.workcell->Find(grasp->gripper, "grip_maximum");
        const double lo = low && low->length ? *low->length : 0.0;
        const double hi = high && high->length ? *high->length : std::numeric_limits<double>::infinity();
        if (grasp->width < lo || grasp->width > hi) {
          throw InputError(grasp->where,
                           fmt::format("part '{}' needs a grasp {} {} wide, outside {}'s range {} to {} {} ({})",
                                       moving.name, Num(grasp->width), in.units, grasp->gripper, Num(lo), Num(hi),
                                       in.units, high ? high->where.ToString() : in.workcell->file));
        }
      }
      if (grasp->gripper != gripper) {
        calls.push_back({"tool.change", {{"from", Quoted(gripper)}, {"to", Quoted(grasp->gripper)}}, state,
                         fmt::format("{} -> {}", gripper, grasp->gripper)});
        gripper = grasp->gripper;
      }
      // Where the part goes: its centre over the fixture, its top as the cell holds it.
      Bounds unit;
      for (const std::string& n : op.moving) unit.Extend(pose(n, op).bounds);
      const Bounds held = InOrientation(unit, orientation);
      const Vec3 c = (held.min + held.max) / 2;
      // A flat fixture carries the parts present on their lowest level (DESIGN.md section 12;
      // no part goes in below it), so places are above that level; a shaped one holds the
      // product as modelled.
      double floor = 0.0;
      if (in.workcell && in.workcell->fixture_holds.empty()) {
        floor = held.min.z();
        for (const std::string& n : present) {
          floor = std::min(floor, InOrientation(pose(n, op).bounds, orientation).min.z());
        }
      }
      const Vec3 top(c.x(), c.y(), held.max.z() - floor);
      const Location& fixture = location("fixture", op);
      const Vec3 place = fixture.at + top;
      const std::size_t slot = std::find(order.begin(), order.end(), moving.name) - order.begin();
      const Location* own = locations.Find("tray." + moving.name);
      const Vec3 pick = own ? own->at : location("tray", op).at + Vec3(pitch * slot, 0, unit.size().z());
      const std::string clearance = Num(height + unit.size().z());
      last_place = calls.size();
      last_place_at = Trans(place, fixture.theta);
      if (grasp->gripper == "vacuum") {
        calls.push_back({"vac.pick.place",
                         {{"pick", Trans(pick, 0)}, {"place", Trans(place, fixture.theta)}, {"approach", clearance},
                          {"depart", clearance}, {"offset.x", Num(grasp->offset.x())}, {"offset.y", Num(grasp->offset.y())}},
                         state, op.text});
      } else {
        calls.push_back({"pj.pick.place",
                         {{"pick", Trans(pick, 0)}, {"place", Trans(place, fixture.theta)}, {"approach", clearance},
                          {"depart", clearance}, {"width", Num(grasp->width)}},
                         state, op.text});
      }
      present.insert(present.end(), op.moving.begin(), op.moving.end());
      // The step after a hold makes the part stand: the holder lets go.
      if (release) {
        calls.push_back(*release);
        calls.back().state = state;
        release.reset();
      }
    } else if (op.verb == PlanVerb::kWeld) {
      const Location& fixture = location("fixture", op);
      // The declared operation of this pair nearest the plan's point (plan text rounds it).
      const ToolPose* tool = nullptr;
      double nearest = std::numeric_limits<double>::infinity();
      for (const ToolPose& t : in.tools) {
        const bool pair = (t.part_a == op.weld_part && t.part_b == op.weld_other) ||
                          (t.part_a == op.weld_other && t.part_b == op.weld_part);
        const double distance = (planning::InOrientation(t.point, orientation) - op.point).norm();
        if (pair && distance < nearest) {
          nearest = distance;
          tool = &t;
        }
      }
      if (!tool) {
        throw InputError(in.plan_file, op.line, fmt::format("no 2-part-tool operation is declared between '{}' and "
                                                            "'{}' (the result file lists the declared ones): '{}'",
                                                            op.weld_part, op.weld_other, op.text));
      }
      calls.push_back({"weld", {{"tool", Quoted(tool->tool)}, {"at", Trans(fixture.at + op.point, fixture.theta)}}, state, op.text});
    } else {
      if (release) {
        throw InputError(
            in.plan_file, op.line,
            fmt::format("the product turns while the holder holds a part (a hold lasts "
                        "through the next mate): '{}'",
                        op.text));
      }
      const Location& inverter = location("inverter", op);
      Bounds unit;
      for (const std::string& n : op.moving) unit.Extend(pose(n, op).bounds);
      // Offsets of the product as it is presented: before the turn.
      const int before = op.turn_from >= 0 ? op.turn_from : planning::InversionOf(orientation);
      const Bounds held = InOrientation(unit, before);
      const Vec3 c = (held.min + held.max) / 2;
      if (op.turn_from < 0) {
        calls.push_back({"invert", {{"x.off", Num(c.x())}, {"y.off", Num(c.y())}, {"theta.off", Num(inverter.theta)}}, state, op.text});
      } else {
        const planning::OrientationTurn turn = planning::TurnOf(op.turn_to);
        calls.push_back({"turn",
                         {{"x.off", Num(c.x())}, {"y.off", Num(c.y())}, {"theta.off", Num(inverter.theta)},
                          {"about.x", Num(turn.about_x)}, {"about.y", Num(turn.about_y)}},
                         state, op.text});
      }
    }
  }
  return calls;
}

std::string EmitVPlus(const std::vector<TaskCall>& calls, const ProgramInput& in, const std::string& tool_version) {
  std::string out = fmt::format(".PROGRAM {}()\n", in.name);
  out += fmt::format("; Generated by archimedes {} from {}.\n", tool_version, fs::path(in.plan_file).filename().string());
  out += fmt::format("; Lengths in {}, angles in degrees; locations are TRANS(x, y, z, yaw, pitch, roll).\n", in.units);
  out += "; Task library:";
  for (const TaskRoutine& r : TaskLibrary()) out += " " + r.name;
  out += "\n";
  CellState state = CellState::kPlace;
  bool first = true;
  for (const TaskCall& c : calls) {
    if (first || c.state != state) out += fmt::format("    ; state: {}\n", CellStateName(c.state));
    first = false;
    state = c.state;
    const TaskRoutine& r = Routine(c.routine);
    std::vector<std::string> values;
    for (const std::string& p : r.parameters) {
      const auto it = std::find_if(c.arguments.begin(), c.arguments.end(), [&](const auto& a) { return a.first == p; });
      values.push_back(it == c.arguments.end() ? "0" : it->second);
    }
    if (!c.comment.empty()) out += fmt::format("    ; {}\n", c.comment);
    out += fmt::format("    CALL {}({})\n", c.routine, fmt::join(values, ", "));
  }
  out += ".END\n";
  return out;
}

std::string EmitJson(const std::vector<TaskCall>& calls, const ProgramInput& in, const std::string& tool_version) {
  nlohmann::ordered_json doc;
  doc["format"] = "archimedes-task-list";
  doc["tool_version"] = tool_version;
  doc["plan"] = in.plan_file;
  doc["units"] = in.units;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const TaskCall& c : calls) {
    nlohmann::ordered_json args;
    for (const auto& [k, v] : c.arguments) args[k] = v;
    list.push_back({{"routine", c.routine}, {"state", CellStateName(c.state)}, {"arguments", args}, {"step", c.comment}});
  }
  doc["calls"] = std::move(list);
  return doc.dump(2) + "\n";
}

}  // namespace archimedes::robot
