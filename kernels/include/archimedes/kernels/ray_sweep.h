// Exact sweep checks with Embree: does part a, translated along d to infinity, pass through
// part b? Sample points on a's surface, pulled into a by `inset`, cast rays along d against b;
// sample points of b, pulled into b, cast rays along -d against a. The inset makes touching
// and sliding contacts (and tessellation gaps below it) free, as the definition requires.
#pragma once

#include <opencv2/core/mat.hpp>
#include <optional>
#include <span>

#include "archimedes/kernels/embree_scene.h"
#include "archimedes/kernels/geometry_types.h"

namespace archimedes::kernels {

struct SweepRequest {
  Vec3 direction = Vec3::UnitZ();  // unit
  double inset = 0.0;              // how far samples are pulled inside their part
  double spacing = 1.0;            // target distance between samples on a triangle
  int max_subdivisions = 16;       // per triangle edge
  // When set, only samples whose projection falls in a marked pixel are cast: pixel (x, y)
  // covers u in [u_origin + (x0 + x) * pixel, ...+ pixel), likewise v with y0 + y. A pixel
  // marked 1 casts from its farthest-back sample; one marked 2 is split into cells x cells
  // squares, each casting through its centre (a collision smaller than the pixel is found
  // when it holds a cell's centre). Each pixel or cell also casts from the first sample it
  // gets, as it comes, so that a collision is mostly met before the whole window is sampled.
  struct Window {
    Vec3 u, v;
    double u_origin = 0, v_origin = 0, pixel = 1;
    int x0 = 0, y0 = 0;
    cv::Mat1b mask;
    int cells = 1;
  };
  std::optional<Window> window;
};

// Where a sweep found a moving part meeting the fixed one: the point on the fixed part's
// surface that the mover's sample reaches, how far the mover travels to get there, and how
// deep the line then runs inside the fixed part.
struct SweepHit {
  Vec3 point = Vec3::Zero();
  double distance = 0.0, depth = 0.0;
};

// The first hit of a moving along request.direction against b (b's samples moving the other
// way against a count too), or none.
std::optional<SweepHit> FirstSweepHit(const TriangleScene& a, const TriangleScene& b,
                                      const SweepRequest& request);

// Before a sweep splits pixels into cells: clears the split marks (2) in `mask` (laid out as
// request.window's mask) of the pixels where no sample of either sweep can meet the other
// part. For each sample piece of a (its triangles shrunk and moved inward by the inset, as
// the sweep forms its samples) and each triangle of b whose projections overlap, the region
// where b lies ahead is clipped exactly; likewise b's pieces against a's triangles behind.
// Pixels no region touches are cleared. Returns how many marks are kept.
int KeepSplitPixelsThatCanHit(const TriangleScene& a, const TriangleScene& b,
                              const SweepRequest& request, cv::Mat1b& mask);

// Whether the plane normal to `normal` (unit, pointing from b's side to a's, not against the
// direction: normal.d >= 0) proves that neither sweep of FirstSweepHit can hit, wherever it
// casts: every sample of a (as the sweeps form them) lies beyond every vertex of b along the
// normal, and every sample of b short of every vertex of a, by more than rounding. A ray along
// d from a's samples never comes nearer b's side, nor one along -d from b's nearer a's: a part
// resting on another and lifted off it, or slid along their plane, is free without a ray.
bool PlaneSeparatesSweeps(const TriangleScene& a, const TriangleScene& b, const Vec3& direction,
                          double inset, const Vec3& normal);

// Whether a circle about `centre`'s line along the direction proves that neither sweep of
// FirstSweepHit can hit, wherever it casts: every sample of a mover and triangle of the other
// part lie apart across it (one within it, one outside), or else the triangle is wholly behind
// the sample's motion, by more than rounding. The circle's radius is the other part's nearest
// approach to the line, or just inside the mover's. A pin leaving its bore along the bore's
// axis, head first, is free without a ray.
bool CircleSeparatesSweeps(const TriangleScene& a, const TriangleScene& b, const Vec3& direction,
                           double inset, const Vec3& centre);

// Whether a bounding sphere proves that neither sweep of FirstSweepHit can hit, wherever it
// casts: the sphere about a's box centre holding a's vertices, swept along the direction,
// stays farther than the inset (and rounding) from every triangle of b; or b's, swept the
// other way, from a's. Every sample of either sweep lies within the inset of its part's
// surface, so no ray from a's can reach b, nor one from b's reach a. A ball leaving the
// raceway it does not touch is free without a ray.
bool SphereSeparatesSweeps(const TriangleScene& a, const TriangleScene& b, const Vec3& direction,
                           double inset);

// Rays along `direction` against b from one sample of each of a's triangles listed (the
// centroid of the triangle as a sweep shrinks it, moved in by the inset, and dropped where a
// sweep drops its samples): the first hit, or none. A hit is a collision, as FirstSweepHit's
// are (its samples are points of the same shrunk triangles); none proves nothing. A few such
// rays meet most blocked movers before anything is rendered for them.
std::optional<SweepHit> ProbeSweepHit(const TriangleScene& a, const TriangleScene& b,
                                      const Vec3& direction, double inset,
                                      std::span<const std::uint32_t> triangles);

// True iff a moving along request.direction hits b.
bool SweepBlocked(const TriangleScene& a, const TriangleScene& b, const SweepRequest& request);

// True iff the segment from `point` along `direction` (unit) for `length` hits the scene:
// the visibility ray for welds and tools.
bool RayBlocked(const TriangleScene& scene, const Vec3& point, const Vec3& direction,
                double length = std::numeric_limits<double>::infinity());

}  // namespace archimedes::kernels
