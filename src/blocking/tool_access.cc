#include "archimedes/blocking/tool_access.h"

#include <cmath>
#include <numbers>

#include "archimedes/kernels/directions.h"
#include "archimedes/kernels/ray_sweep.h"

namespace archimedes {

namespace {

// Start points of the approach rays: the axis, and rings at half and full radius.
std::vector<Vec3> ApproachOrigins(const Vec3& point, const Vec3& back, double radius) {
  std::vector<Vec3> origins = {point};
  if (radius <= 0) return origins;
  Vec3 u, v;
  kernels::OrthonormalFrame(back, u, v);
  for (const double r : {0.5 * radius, radius}) {
    const int samples = r < radius ? 8 : 16;
    for (int i = 0; i < samples; ++i) {
      const double a = 2.0 * std::numbers::pi * i / samples;
      origins.push_back(point + r * (std::cos(a) * u + std::sin(a) * v));
    }
  }
  return origins;
}

}  // namespace

std::vector<ToolAccess> ComputeToolAccess(const Assembly& assembly, const PartScenes& scenes,
                                          double offset) {
  std::vector<ToolAccess> out;
  for (const ResolvedTool& tool : assembly.declarations.tools) {
    ToolAccess access;
    if (const WorkcellEntry* e = assembly.workcell.Find(tool.tool, "radius"); e && e->length) {
      access.radius = *e->length;
    }
    const Vec3 back = -tool.direction.normalized();
    const std::vector<Vec3> origins = ApproachOrigins(tool.point + back * offset, back, access.radius);
    for (int p = 0; p < static_cast<int>(assembly.parts.size()); ++p) {
      if (!scenes[p]) continue;
      for (const Vec3& o : origins) {
        if (kernels::RayBlocked(*scenes[p], o, back)) {
          access.occluders.push_back(p);
          break;
        }
      }
    }
    out.push_back(std::move(access));
  }
  return out;
}

}  // namespace archimedes
