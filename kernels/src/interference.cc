#include "archimedes/kernels/interference.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "archimedes/kernels/surface_fit.h"
#include "archimedes/kernels/triangle_samples.h"

namespace archimedes::kernels {

namespace {

// Samples `surface` where it lies within `box` and records those deep inside `solid`; returns
// how many lie outside it by more than twice the tolerance (flush faces of a part inside
// another, tessellated apart, stray by about the tolerance).
struct InsideSamples {
  std::vector<Vec3> points, normals;
  std::vector<double> areas;
};

std::size_t SampleInto(const TriangleScene& surface, const TriangleScene& solid, const Bounds& box,
                       double spacing, const InterferenceRequest& request,
                       AreaSamplePatterns& patterns, InterferenceResult& out,
                       InsideSamples* inside) {
  std::size_t outside = 0;
  const double near_reach = 2 * request.tolerance * (1 + 1e-6);
  const auto vertices = surface.vertices();
  const auto triangles = surface.triangles();
  for (std::size_t ti = 0; ti < triangles.size(); ++ti) {
    const Triangle& t = triangles[ti];
    const Vec3 &a = vertices[t[0]], &b = vertices[t[1]], &c = vertices[t[2]];
    Bounds tb;
    tb.Extend(a);
    tb.Extend(b);
    tb.Extend(c);
    if (!tb.Overlaps(box)) continue;
    // Cell centroids lie inside the triangle, so edges shared by two triangles are not
    // counted twice.
    ForEachAreaSample(a, b, c, spacing, patterns, [&](const Vec3& p, double area) {
      if (!box.Contains(p)) return;
      ++out.samples;
      // Most samples lie on a face the other part touches: a query within twice the
      // tolerance (a hair more, for Embree's float radius) settles them, far cheaper than an
      // unbounded one. Past it, the sample is outside by more than that or inside, and only
      // then is the true distance needed.
      ClosestPoint nearest = solid.Closest(p, near_reach);
      if (nearest.found && nearest.distance <= request.tolerance) return;
      if (!solid.Contains(p)) {
        outside += !(nearest.found && nearest.distance <= 2 * request.tolerance);
        return;
      }
      if (!nearest.found) nearest = solid.Closest(p);
      if (!nearest.found) return;
      ++out.samples_inside;
      out.area_inside += area;
      if (inside && !surface.normals()[ti].isZero()) {
        inside->points.push_back(p);
        inside->normals.push_back(surface.normals()[ti]);
        inside->areas.push_back(area);
      }
      if (nearest.distance > out.max_depth) {
        out.max_depth = nearest.distance;
        out.deepest_point = p;
      }
    });
  }
  return outside;
}

}  // namespace

void TranslateInterference(InterferenceResult& result, const Vec3& shift) {
  result.deepest_point += shift;
  result.overlap_centroid += shift;
  result.overlap_surface.origin += shift;
}

InterferenceResult MeasureInterference(const TriangleScene& a, const TriangleScene& b,
                                       const InterferenceRequest& request) {
  InterferenceResult out;
  const Bounds bounds_a = Bounds::Of(a.vertices()), bounds_b = Bounds::Of(b.vertices());
  const Bounds box = bounds_a.Intersection(bounds_b).Inflated(request.tolerance);
  if (box.empty()) return out;
  const double spacing =
      std::max(box.diagonal() / std::max(1, request.samples_per_box_edge), 1e-12);
  AreaSamplePatterns patterns(request.max_subdivisions);
  InsideSamples a_samples;
  const std::size_t a_outside = SampleInto(a, b, box, spacing, request, patterns, out, &a_samples);
  const std::size_t a_inside = out.samples_inside;
  InsideSamples b_samples;
  const std::size_t b_outside = SampleInto(b, a, box, spacing, request, patterns, out, &b_samples);
  const std::size_t b_inside = out.samples_inside - a_inside;
  out.interferes = out.samples_inside > 0;
  // Only a part whose whole surface lay in the sampled box can be wholly inside.
  const auto within = [&](const Bounds& inner, const Bounds& outer) {
    const Bounds reach = outer.Inflated(request.tolerance);
    return reach.Contains(inner.min) && reach.Contains(inner.max);
  };
  out.a_inside_b = a_inside > 0 && a_outside == 0 && within(bounds_a, bounds_b);
  out.b_inside_a = b_inside > 0 && b_outside == 0 && within(bounds_b, bounds_a);
  // The overlap lies on the shaft's surface inside the bore, or on the bore's inside the
  // shaft; either side's samples may hold more (a bore's rim inside an oversized pin, a
  // shaft's end in a blind bore): a's first, then b's.
  for (const bool from_a : {true, false}) {
    const InsideSamples& samples = from_a ? a_samples : b_samples;
    const SurfaceFit fit = FitSurface(samples.points, samples.normals, samples.areas,
                                      {.max_distance = 2 * request.tolerance});
    if (!fit.found) continue;
    out.overlap_surface = fit.surface;
    double outward = 0, total = 0;
    Vec3 centroid = Vec3::Zero();
    for (std::size_t i = 0; i < samples.points.size(); ++i) {
      outward += samples.areas[i] * samples.normals[i].dot(fit.surface.NormalAt(samples.points[i]));
      centroid += samples.areas[i] * samples.points[i];
      total += samples.areas[i];
    }
    out.a_is_inner = (outward > 0) == from_a;
    out.overlap_centroid = centroid / total;
    break;
  }
  if (out.overlap_surface.kind == AnalyticSurface::Kind::kOther && out.interferes) {
    Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
    Vec3 centroid = Vec3::Zero();
    double total = 0;
    for (const InsideSamples* samples : {&a_samples, &b_samples}) {
      for (std::size_t i = 0; i < samples->points.size(); ++i) {
        spread += samples->areas[i] * samples->normals[i] * samples->normals[i].transpose();
        centroid += samples->areas[i] * samples->points[i];
        total += samples->areas[i];
      }
    }
    if (total > 0) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(spread / total);
      const Vec3 axis = eig.eigenvectors().col(0).normalized();
      // Normals within about 13 degrees of square to the axis on average.
      constexpr double kSquare = 0.05;
      bool square = eig.eigenvalues()(0) <= kSquare;
      if (!square) {
        // The rims (a bore's faces inside the pin, as wide as the interference) lie across the
        // axis; a sample there stands for its whole cell, so a rim narrower than a cell may
        // weigh more than its area. The axis holds if the rest is square to it and the rims
        // are a small share.
        Eigen::Matrix3d lateral = Eigen::Matrix3d::Zero();
        double lateral_total = 0;
        for (const InsideSamples* samples : {&a_samples, &b_samples}) {
          for (std::size_t i = 0; i < samples->points.size(); ++i) {
            const Vec3& n = samples->normals[i];
            if (std::abs(n.dot(axis)) >= std::sqrt(0.5)) continue;
            lateral += samples->areas[i] * n * n.transpose();
            lateral_total += samples->areas[i];
          }
        }
        constexpr double kRimShare = 0.2;
        square = lateral_total >= (1 - kRimShare) * total &&
                 axis.dot(lateral * axis) <= kSquare * lateral_total;
      }
      if (square) out.overlap_axis = axis;
      out.overlap_centroid = centroid / total;
    }
  }
  return out;
}

}  // namespace archimedes::kernels
