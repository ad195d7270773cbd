#include "archimedes/blocking/tool_access.h"

#include "archimedes/kernels/ray_sweep.h"

namespace archimedes {

std::vector<ToolAccess> ComputeToolAccess(const Assembly& assembly, const PartScenes& scenes,
                                          double offset) {
  std::vector<ToolAccess> out;
  for (const ResolvedTool& tool : assembly.declarations.tools) {
    ToolAccess access;
    const Vec3 back = -tool.direction.normalized();
    const Vec3 origin = tool.point + back * offset;
    for (int p = 0; p < static_cast<int>(assembly.parts.size()); ++p) {
      if (scenes[p] && kernels::RayBlocked(*scenes[p], origin, back)) access.occluders.push_back(p);
    }
    out.push_back(std::move(access));
  }
  return out;
}

}  // namespace archimedes
