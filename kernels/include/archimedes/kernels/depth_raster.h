// The seed's z-buffer test (report 2.4.2), in software: each part is projected orthographically
// along a direction d onto the plane normal to d, keeping per pixel the nearest and farthest
// depth x.d. Part a moving along +d hits b iff on some line parallel to d b has material
// beyond a's nearest point: max_b > min_a.
#pragma once

#include <algorithm>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <span>
#include <vector>

#include "archimedes/kernels/geometry_types.h"

namespace archimedes::kernels {

// The pixel grid of one direction, shared by every part so footprints line up.
struct RasterFrame {
  Vec3 direction = Vec3::UnitZ(), u = Vec3::UnitX(), v = Vec3::UnitY();
  double pixel = 1.0;                   // world length of a pixel side
  double u_origin = 0.0, v_origin = 0.0;  // world (u, v) of pixel (0, 0)'s corner
  int width = 0, height = 0;
};

// A frame covering `scene` (the bounds of every part) with square pixels of side `pixel`.
RasterFrame MakeRasterFrame(const Vec3& direction, const Bounds& scene, double pixel);

// One part's footprint in a frame: the rectangle [x0, x0 + cols) x [y0, y0 + rows) of pixels.
struct DepthImage {
  int x0 = 0, y0 = 0;
  // Robust depths, from the depths sampled at pixel centres: the farthest front and the
  // nearest back over the (2 margin + 1)^2 pixels around each pixel, +inf / -inf unless all of
  // those centres are covered. A lead between them survives any displacement of either
  // surface by less than `margin` pixels.
  cv::Mat1f front, back;
  // Conservative bounds of the depths over each pixel square (+inf / -inf where untouched).
  cv::Mat1f lower, upper;
  // Depths at pixel corners ((rows + 1) x (cols + 1)), and the pixels covered whole by one
  // plane in front and one behind (one face each, however tessellated): there the depths are
  // linear and the corners bound them exactly.
  cv::Mat1f front_corner, back_corner;
  cv::Mat1b simple;
  float depth_min = 0, depth_max = 0;  // over the whole part
  // Convex hull of the projected vertices, counter-clockwise, in world (u, v) units.
  std::vector<Eigen::Vector2d> hull;

  int cols() const { return front.cols; }
  int rows() const { return front.rows; }
};

struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // half-open, frame pixels
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  double area() const { return empty() ? 0.0 : static_cast<double>(x1 - x0) * (y1 - y0); }
};

// The pixels both rectangles hold (empty when they are apart), and the least rectangle
// holding both.
inline PixelRect Intersection(const PixelRect& a, const PixelRect& b) {
  return {std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
}
inline PixelRect Enclosing(const PixelRect& a, const PixelRect& b) {
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

// Per triangle, an id shared by the triangles of one plane (the same unit normal to 1e-6 and
// offset to 1e-6 of the mesh's size: a flat face however tessellated, and coplanar faces apart,
// as the projected depth planes it replaced grouped them), numbered as first seen. RenderDepth's
// linear pixels are those one plane covers; the ids depend only on the mesh, so a part's are found
// once for every direction.
std::vector<int> TrianglePlanes(std::span<const Vec3> vertices,
                                std::span<const Triangle> triangles);

// Renders a closed mesh. margin_pixels >= 1 sizes the robust depths' neighbourhood, so that
// parts touching along a face parallel to d (sliding contact), or on one curved surface
// tessellated twice, never give a decisive lead. With a window, only the pixels inside it
// are rendered, from the triangles that reach it (a big part seen at a small one's pixel): its
// pixels more than margin_pixels inside it hold what the whole image would; the hull and the
// depth range are those of the triangles kept. Empty when nothing reaches it.
// `plane_of` is TrianglePlanes(vertices, triangles); without it, it is found here.
DepthImage RenderDepth(const RasterFrame& frame, std::span<const Vec3> vertices,
                       std::span<const Triangle> triangles, std::span<const int> plane_of,
                       int margin_pixels, const std::optional<PixelRect>& window = std::nullopt);
DepthImage RenderDepth(const RasterFrame& frame, std::span<const Vec3> vertices,
                       std::span<const Triangle> triangles, int margin_pixels,
                       const std::optional<PixelRect>& window = std::nullopt);

// RenderDepth in two steps, so that a caller may look at the image's outline before paying
// for its pixels: the constructor keeps the triangles (those reaching the window) and finds
// their hull and depth range; Rasterize renders them, as RenderDepth does. The spans must
// outlive it.
class DepthRender {
 public:
  DepthRender(const RasterFrame& frame, std::span<const Vec3> vertices,
              std::span<const Triangle> triangles, std::span<const int> plane_of, int margin_pixels,
              const std::optional<PixelRect>& window = std::nullopt);
  // The image without its pixels: x0, y0, depth_min, depth_max and the hull as Rasterize
  // gives them, the planes empty (all of it empty when nothing reaches the window).
  const DepthImage& outline() const { return image_; }
  // With a window, the triangles that reach it (indices into the triangles given), else empty.
  std::span<const std::uint32_t> kept() const { return kept_; }
  DepthImage Rasterize() &&;

  struct Projected {
    double x, y, depth;  // pixel coordinates in the frame, and x.d
  };

 private:
  // The k-th triangle Rasterize renders, an index into triangles_ and plane_of_.
  std::uint32_t Rendered(std::size_t k) const {
    return windowed_ ? kept_[k] : static_cast<std::uint32_t>(k);
  }

  RasterFrame frame_;
  std::span<const Triangle> triangles_;
  std::span<const int> plane_of_;
  int margin_pixels_;
  bool windowed_;
  std::vector<Projected> projected_;
  std::vector<std::uint32_t> kept_;
  std::size_t rendered_ = 0;  // 0: nothing reaches the window (no image)
  PixelRect rect_;
  DepthImage image_;
};

enum class RasterVerdict : unsigned char { kFree = 0, kBlocked = 1, kAmbiguous = 2 };

// Whether anything of `fixed` lies beyond `mover`'s nearest point along d by more than
// `slack`: else the mover, moving along +d, cannot hit it (CompareDepthImages's first test;
// an image's outline is enough).
inline bool DepthRangesMeet(const DepthImage& mover, const DepthImage& fixed, double slack) {
  return fixed.depth_max - mover.depth_min > static_cast<float>(slack);
}

// The pixel rectangle RenderDepth gives the part in this frame (empty without triangles),
// from its vertices alone: the broad phase, before anything is rendered.
PixelRect FootprintRect(const RasterFrame& frame, std::span<const Vec3> vertices,
                        std::span<const Triangle> triangles);

// Where a decisive block was seen: the pixel (frame coordinates), the mover's robust front
// depth there and how far beyond it the obstacle reaches (the lead).
struct RasterWitness {
  int x = 0, y = 0;
  float mover_depth = 0, lead = 0;
};

struct RasterPairResult {
  RasterVerdict a_moves = RasterVerdict::kFree;  // a moving along +d, b fixed
  RasterVerdict b_moves = RasterVerdict::kFree;  // b moving along +d, a fixed
  RasterWitness a_witness, b_witness;  // set with a kBlocked verdict
  PixelRect overlap;  // the rectangle where both footprints lie
  // Over `overlap`: the pixels where an exact sweep of a (of b) could find a hit. A sweep
  // restricted to them decides an ambiguous verdict.
  cv::Mat1b a_suspects, b_suspects;
};

// How deeply the convex hulls of two footprints overlap: the smallest overlap of their
// projections over the hulls' edge normals, in world units (<= 0 when they are apart or only
// touch). Parts whose hulls overlap by less than the sweeps' inset cannot block each other.
double FootprintHullOverlap(const DepthImage& a, const DepthImage& b);

// kBlocked: at some pixel the obstacle's robust back lies beyond the mover's robust front by
// more than `tolerance`. kFree: even the conservative bounds leave the obstacle no more than
// `slack` ahead of the mover everywhere (an exact sweep whose samples lie `slack` inside their
// parts cannot hit there). Otherwise kAmbiguous, for the exact sweep to settle.
RasterPairResult CompareDepthImages(const DepthImage& a, const DepthImage& b, double tolerance,
                                    double slack = 0.0);

}  // namespace archimedes::kernels
