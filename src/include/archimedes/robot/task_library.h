// The task-level robot library the generated programs call (seed 2.4.5): the one place
// where its routines and their parameters are listed. Locations are (x, y, z, theta) in the
// cell frame, lengths in the run's unit, angles in degrees.
#pragma once

#include <string>
#include <vector>

namespace archimedes::robot {

struct TaskRoutine {
  std::string name;                     // as called in V+
  std::vector<std::string> parameters;  // in call order
  std::string summary;
};

// pj.pick.place, vac.pick.place, invert, tool.change, weld.
const std::vector<TaskRoutine>& TaskLibrary();
const TaskRoutine& Routine(const std::string& name);  // std::out_of_range if unknown

}  // namespace archimedes::robot
