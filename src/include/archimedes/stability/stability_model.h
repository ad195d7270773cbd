// What the stability rule needs from the geometry (DESIGN.md section 12), as plain data for
// the planner: each part's mass and centre of mass (uniform density), the contact points and
// normals over the contact patches' outlines, each part's lowest points in every orientation
// (where it can stand on the flat fixture), the fits and joints that hold parts together, and
// the parts a shaped fixture holds.
#pragma once

#include <optional>

#include "archimedes/blocking/removability.h"
#include "archimedes/model/assembly.h"
#include "archimedes/planning/stability.h"

namespace archimedes {

struct StabilityOptions {
  // Product-frame gravity without a workcell (plan --gravity); with one, the cell's -z.
  std::optional<Vec3> gravity;
  double friction = 0.5;  // plan --friction
};

// Mass and centre of a closed mesh (the divergence theorem; either winding). An open or flat
// mesh, whose volume is nothing beside its size, weighs as its surface.
struct MassProperties {
  double mass = 0.0;
  Vec3 center = Vec3::Zero();
};
MassProperties MeshMassProperties(const TriangleMesh& mesh);

planning::StabilityModel BuildStabilityModel(const Assembly& assembly,
                                             const RemovabilityResult& removability,
                                             double tolerance, const StabilityOptions& options);

}  // namespace archimedes
