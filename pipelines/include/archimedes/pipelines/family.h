// The `family` pipeline: a base assembly and its variants (parts added, removed or replaced,
// or another input or generated assembly), planned as a batch, then compared: which variants
// stay assemblable, how the best sequence and its cost change, the sequence prefix every
// variant shares (the platform line) and where each one leaves the base's sequence. Writes
// DIR/family.h5 and DIR/family.html; each variant's outputs are in DIR/assemblies/NAME.
//
// The family file is JSON (paths relative to it):
//   {"name": "enclosure", "base": "base/enclosure.asm",
//    "variants": [
//      {"name": "fan", "add": [{"file": "options/fan.obj", "pose": [16 numbers, row-major],
//                               "gripper": "vacuum"}]},
//      {"name": "open", "remove": ["lid_09"]},
//      {"name": "connector", "replace": {"board_06": "options/board2.obj"}},
//      {"name": "pins4", "generator": "pins-plate-cap", "count": 4},
//      {"name": "other", "input": "other.stp"}]}
// add, remove and replace edit the base .asm (a flat one: lines of part files); removed and
// replaced names are instance names of the base.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "archimedes/pipelines/batch.h"

namespace archimedes::pipelines {

struct FamilyRequest {
  std::filesystem::path family_file;
  std::filesystem::path out_dir;
  int threads = 0;
  PlanRequest plan;  // settings for every variant
  std::function<void(const BatchProgress&)> on_progress;
  bool in_process = false;
};

struct FamilyOutcome {
  std::string name;
  std::vector<BatchRow> rows;            // the base first, then the variants in file order
  std::vector<std::string> platform;     // shared prefix of the feasible variants' sequences
  std::vector<int> divergence;           // per row: first step unlike the base's; -1: none
  std::vector<double> cost_change;       // per row: best cost minus the base's; NaN if none
  std::filesystem::path family_h5, family_html;
};

FamilyOutcome RunFamily(const FamilyRequest& request);

}  // namespace archimedes::pipelines
