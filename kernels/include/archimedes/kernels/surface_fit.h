// Least-squares primitives for a cluster of surface samples (points with their facets'
// normals): the plane, cylinder, cone or sphere a tessellation approximates, so that mesh
// inputs get the analytic surfaces a B-rep would have given.
#pragma once

#include <span>

#include "archimedes/kernels/geometry_types.h"

namespace archimedes::kernels {

struct SurfaceFitRequest {
  // Every point must lie within this of the fitted surface (a tessellation is within its
  // chordal deflection of the surface it approximates).
  double max_distance = 0.0;
  double normal_angle = 0.0523;  // 3 degrees: facet normals of one kind agree within this
};

struct SurfaceFit {
  bool found = false;
  AnalyticSurface surface;  // kind kPlane, kCylinder, kCone or kSphere when found
  double max_distance = 0.0;  // of the points from it
};

// Tries the plane, then the cylinder, the cone and the sphere, and keeps the first whose
// points all lie within the request's distance. `normals` are unit and share one orientation
// (all outward of one side); `weights` are the samples' areas. Spans have one size.
SurfaceFit FitSurface(std::span<const Vec3> points, std::span<const Vec3> normals,
                      std::span<const double> weights, const SurfaceFitRequest& request);

}  // namespace archimedes::kernels
