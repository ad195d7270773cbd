// The workcell file (seed 2.4.6): "GRIPPER key = value [unit]" lines describing grippers.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "archimedes/core/error.h"

namespace archimedes {

struct WorkcellEntry {
  std::string subject;  // a gripper name, or "remark"
  std::string key;
  std::string text;                 // the value as written (without unit and remark)
  std::optional<double> number;     // set when the value is a number
  std::string unit;                 // its unit as written, empty if none
  std::optional<double> length;     // the number in the run's unit, when unit is a length
  std::string remark;               // a trailing "(...)" comment
  SourceLocation where;
};

// `fixture holds P Q ...`: the cell's fixture is shaped to hold these parts (bare names: every
// instance), whatever rests on them, in every orientation (DESIGN.md section 12).
struct FixtureHolds {
  std::vector<std::string> names;
  SourceLocation where;
};

struct Workcell {
  std::string file;  // empty when none was given
  std::vector<WorkcellEntry> entries;
  std::vector<FixtureHolds> fixture_holds;
  // The parts the fixture holds (ResolveFixture), ascending.
  std::vector<int> fixture_parts;

  const WorkcellEntry* Find(const std::string& subject, const std::string& key) const;
  // Gripper names in order of first appearance (subjects other than "remark", "inverter").
  std::vector<std::string> Grippers() const;
  // How many orientations the cell can hold the product in (planning/orientation.h): the
  // seed's inverter gives 2 (upright, inverted); `inverter orientations = 6` declares a
  // positioner that can also put the product's x or y axis up. Checked at load.
  int Orientations() const;
};

struct Part;
// Resolves the `fixture holds` names against the parts (an instance name, or a bare name for
// every instance); an unknown name raises InputError naming the file and line.
void ResolveFixture(Workcell& cell, const std::vector<Part>& parts);

}  // namespace archimedes
