// The `program` pipeline: a plan written by `archimedes plan` (DIR/plan.txt and DIR/result.h5)
// translated into calls of the task library for the cell, as V+ or a JSON task list. With
// grasps "auto" the grasps are found on the geometry as planned (DIR/grasps.auto is written).
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace archimedes::pipelines {

struct ProgramRequest {
  std::filesystem::path plan_dir;
  std::filesystem::path workcell, locations;
  std::string grasps;          // a grasps file, or "auto"
  std::string target = "vplus";  // "vplus" or "json"
  std::filesystem::path out;   // empty: DIR/program.v2 or DIR/program.json
};

struct ProgramOutcome {
  std::size_t steps = 0, calls = 0;
  std::map<std::string, int> calls_by_routine;
  std::filesystem::path program_path;
  std::filesystem::path grasps_path;  // when the grasps were found (auto)
};

// Throws InputError naming file and line for bad input; writes nothing then.
ProgramOutcome RunProgram(const ProgramRequest& request);

}  // namespace archimedes::pipelines
