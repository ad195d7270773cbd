#include "archimedes/robot/task_library.h"

#include <stdexcept>

namespace archimedes::robot {

const std::vector<TaskRoutine>& TaskLibrary() {
  static const std::vector<TaskRoutine> kLibrary = {
      {"pj.pick.place",
       {"pick", "place", "approach", "depart", "width"},
       "parallel-jaw pick and place: above `pick` at `approach`, guarded move down, close the "
       "jaws to `width`, up to `depart`, joint move above `place`, guarded move down, release"},
      {"vac.pick.place",
       {"pick", "place", "approach", "depart", "offset.x", "offset.y"},
       "vacuum pick and place, as pj.pick.place, with the suction cup at the grasp offset "
       "from the part's centre (so that it is not put on a hole)"},
      {"invert",
       {"x.off", "y.off", "theta.off"},
       "present the subassembly on the fixture to the inverter with these offsets from the "
       "centre of its jaws, turn it over (180 degrees about x), return it to the fixture"},
      {"turn",
       {"x.off", "y.off", "theta.off", "about.x", "about.y"},
       "present the subassembly on the fixture to the positioner with these offsets from the "
       "centre of its jaws, turn it to `about.x` degrees about x, then `about.y` about y, from "
       "the product as modelled (so that the axis the next insertions need points up), return "
       "it to the fixture"},
      {"tool.change", {"from", "to"}, "change the gripper on the quick-change wrist"},
      {"weld", {"tool", "at"}, "a joining operation with `tool` at location `at`"},
      {"hold",
       {"at"},
       "arm the cell's holder (a clamp or a second hand) at `at`: it closes on the part the "
       "next pick-and-place puts there before the gripper lets go, and keeps it in place "
       "(the part does not stand on its own until the next step)"},
      {"release", {"at"}, "the holder at `at` lets go: the step just done makes the part stand"},
  };
  return kLibrary;
}

const TaskRoutine& Routine(const std::string& name) {
  for (const TaskRoutine& r : TaskLibrary()) {
    if (r.name == name) return r;
  }
  throw std::out_of_range("no task routine named " + name);
}

}  // namespace archimedes::robot
