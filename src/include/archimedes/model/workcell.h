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

struct Workcell {
  std::string file;  // empty when none was given
  std::vector<WorkcellEntry> entries;

  const WorkcellEntry* Find(const std::string& subject, const std::string& key) const;
  // Gripper names in order of first appearance (subjects other than "remark", "inverter").
  std::vector<std::string> Grippers() const;
  // How many orientations the cell can hold the product in (planning/orientation.h): the
  // seed's inverter gives 2 (upright, inverted); `inverter orientations = 6` declares a
  // positioner that can also put the product's x or y axis up. Checked at load.
  int Orientations() const;
};

}  // namespace archimedes
