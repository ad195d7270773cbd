// Tool access (seed 2.4.3: weld sites visible to the laser welder): for each declared
// 2-part-tool operation, the parts that the ray from its point back along -direction passes
// through. The operation can be done only while none of those parts is present.
#pragma once

#include <vector>

#include "archimedes/model/assembly.h"
#include "archimedes/model/part_scenes.h"

namespace archimedes {

struct ToolAccess {
  std::vector<int> occluders;  // ascending part indices
};

// `offset` moves the ray's start off the surface the point lies on (the contact tolerance).
std::vector<ToolAccess> ComputeToolAccess(const Assembly& assembly, const PartScenes& scenes,
                                          double offset);

}  // namespace archimedes
