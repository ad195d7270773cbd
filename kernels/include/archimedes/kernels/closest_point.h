// Closest point on a triangle (Ericson, Real-Time Collision Detection, 5.1.5).
#pragma once

#include "archimedes/kernels/geometry_types.h"

namespace archimedes::kernels {

Vec3 ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace archimedes::kernels
