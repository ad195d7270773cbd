// Direction sets for removability (DESIGN.md section 4): unit vectors, deduplicated within a
// small angle, in a deterministic order.
#pragma once

#include <span>
#include <vector>

#include "archimedes/kernels/geometry_types.h"

namespace archimedes::kernels {

// Exactly +x, -x, +y, -y, +z, -z, in that order.
std::vector<Vec3> AxisDirections();

// The 26 directions to the neighbours of a cube: the 6 axes first (in AxisDirections order),
// then the 12 edge and 8 corner diagonals.
std::vector<Vec3> NeighbourhoodDirections();

// n points spread evenly over the unit sphere (the golden-angle spiral).
std::vector<Vec3> FibonacciDirections(int n);

// Appends each candidate (normalised) unless it lies within `angle` radians of a direction
// already in `set`. Zero or non-finite candidates are skipped.
void AppendDistinct(std::vector<Vec3>& set, std::span<const Vec3> candidates, double angle);

// Index of the direction in `set` within `angle` radians of d, or -1.
int FindDirection(std::span<const Vec3> set, const Vec3& d, double angle);

// Two unit vectors completing d to a right-handed orthonormal frame (u, v, d), chosen
// deterministically from d alone.
void OrthonormalFrame(const Vec3& d, Vec3& u, Vec3& v);

}  // namespace archimedes::kernels
