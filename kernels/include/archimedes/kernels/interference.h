// How deeply two closed meshes interpenetrate: surface samples of each part that lie inside
// the other by more than a tolerance. Touching (within the tolerance) is not interference, so
// separately tessellated curved faces in exact contact do not count.
#pragma once

#include <cstddef>

#include "archimedes/kernels/embree_scene.h"
#include "archimedes/kernels/geometry_types.h"

namespace archimedes::kernels {

struct InterferenceRequest {
  double tolerance = 0.0;        // depths at or below this are contact, not interference
  int samples_per_box_edge = 32;  // sample spacing = overlap-box diagonal / this
  int max_subdivisions = 32;     // per triangle edge, bounds samples per triangle
};

struct InterferenceResult {
  bool interferes = false;
  double max_depth = 0.0;       // deepest sample, distance to the other part's surface
  double area_inside = 0.0;     // surface area (both parts) deeper than the tolerance, estimate
  std::size_t samples = 0;      // samples tested
  std::size_t samples_inside = 0;
  Vec3 deepest_point = Vec3::Zero();
  // One part lies wholly inside the other: no sample of its surface lies outside the other by
  // more than twice the tolerance, and some lie deeper inside than the tolerance.
  bool a_inside_b = false, b_inside_a = false;
  // The primitive a's samples inside b lie on, else b's inside a (SurfaceFit within twice the
  // tolerance; a press fit's shaft or bore: a cylinder), or kind kOther. `a_is_inner`: a is
  // the shaft (the fitted side's normals point away from the axis when it is the shaft).
  AnalyticSurface overlap_surface;
  bool a_is_inner = false;
  Vec3 overlap_centroid = Vec3::Zero();  // of the fitted side's samples (else of all inside)
  // When no primitive fits: the axis the overlap's normals are all nearly square to (a
  // prismatic pin's sides: the way it goes in), unit and of either sign; zero when the
  // normals spread every way (two blobs through each other).
  Vec3 overlap_axis = Vec3::Zero();
};

// The result moved by `shift` (its points and the fitted surface), as measured between copies
// of its two parts moved together.
void TranslateInterference(InterferenceResult& result, const Vec3& shift);

// a and b must be scenes of closed, outward-oriented meshes in one frame.
InterferenceResult MeasureInterference(const TriangleScene& a, const TriangleScene& b,
                                       const InterferenceRequest& request);

}  // namespace archimedes::kernels
