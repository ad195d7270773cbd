// Tool access (seed 2.4.3: weld sites visible to the laser welder; 5.1.1: tool
// accessibility): for each declared 2-part-tool operation, the parts that its approach passes
// through, going from its point back along -direction. The approach is a ray, or, when the
// workcell file gives the tool a radius ("laserspot1 radius = 0.03 inch"), a swept cylinder of
// that radius (rays on its axis and on rings around it). The operation can be done only while
// none of those parts is present.
#pragma once

#include <vector>

#include "archimedes/model/assembly.h"
#include "archimedes/model/part_scenes.h"

namespace archimedes {

struct ToolAccess {
  std::vector<int> occluders;  // ascending part indices
  double radius = 0.0;         // of the swept cylinder; 0 for a ray
};

// `offset` moves the ray's start off the surface the point lies on (the contact tolerance).
std::vector<ToolAccess> ComputeToolAccess(const Assembly& assembly, const PartScenes& scenes,
                                          double offset);

}  // namespace archimedes
