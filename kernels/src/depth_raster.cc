#include "archimedes/kernels/depth_raster.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "archimedes/kernels/directions.h"
#include "archimedes/kernels/polygon.h"

namespace archimedes::kernels {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

using Projected = DepthRender::Projected;

// A triangle's edges, set up once for the x-extents of its intersections with lines y = c
// (pixel coordinates): per edge t[e] -> t[e + 1], its open y-range and x as a function of y.
struct TriangleEdges {
  explicit TriangleEdges(const Projected (&t)[3]) {
    for (int e = 0; e < 3; ++e) {
      const Projected& p = t[e];
      const Projected& q = t[(e + 1) % 3];
      x[e] = p.x;
      y[e] = p.y;
      lo[e] = std::min(p.y, q.y);
      hi[e] = std::max(p.y, q.y);
      slope[e] = lo[e] < hi[e] ? (q.x - p.x) / (q.y - p.y) : 0.0;
    }
  }
  // The x-extent on the line y = `line`; false if the triangle does not meet it. Exact but for
  // rounding: the extremes lie at vertices on the line or where edges cross it. A row's strip
  // [y, y + 1] is its two lines and the vertices between them. A multiplication an edge, not
  // a division: a triangle's lines and centre lines, about 8 of them, share its 3 slopes.
  [[gnu::always_inline]] bool Extent(double line, double& xmin, double& xmax) const {
    constexpr double kInfinity = std::numeric_limits<double>::infinity();
    xmin = kInfinity;
    xmax = -kInfinity;
    for (int e = 0; e < 3; ++e) {
      const double crossing = x[e] + slope[e] * (line - y[e]);
      const bool crosses = lo[e] < line && line < hi[e];
      const bool on = y[e] == line;
      const double at = on ? x[e] : crossing;
      const bool meets = on || crosses;
      xmin = meets ? std::min(xmin, at) : xmin;
      xmax = meets ? std::max(xmax, at) : xmax;
    }
    return xmin <= xmax;
  }
  double x[3], y[3], lo[3], hi[3], slope[3];
};

// Dense local numbers for the ids a render meets, as met: open addressing sized by the
// render's triangles, so its cost follows the render's, not the part's number of planes.
class LocalIds {
 public:
  explicit LocalIds(std::size_t capacity) {
    std::size_t size = 16;
    while (size < 2 * capacity) size *= 2;
    slots_.assign(size, {-1, -1});
    mask_ = size - 1;
  }
  // The id's local number, and whether it is met for the first time.
  std::pair<int, bool> Of(int id) {
    if (id == last_id_) return {last_local_, false};  // a face's triangles come together
    std::size_t i = (static_cast<std::uint32_t>(id) * 0x9e3779b1u) & mask_;
    while (slots_[i].first >= 0 && slots_[i].first != id) i = (i + 1) & mask_;
    const bool first = slots_[i].first < 0;
    if (first) slots_[i] = {id, count_++};
    last_id_ = id;
    last_local_ = slots_[i].second;
    return {last_local_, first};
  }

 private:
  std::vector<std::pair<int, int>> slots_;  // (id, local number)
  std::size_t mask_ = 0;
  int count_ = 0, last_id_ = -1, last_local_ = -1;
};

// One pixel of margin around the projected extent (pixel coordinates).
PixelRect RectAround(double xmin, double xmax, double ymin, double ymax) {
  PixelRect r;
  r.x0 = static_cast<int>(std::floor(xmin)) - 1;
  r.y0 = static_cast<int>(std::floor(ymin)) - 1;
  r.x1 = static_cast<int>(std::floor(xmax)) + 2;
  r.y1 = static_cast<int>(std::floor(ymax)) + 2;
  return r;
}

}  // namespace

PixelRect FootprintRect(const RasterFrame& frame, std::span<const Vec3> vertices,
                        std::span<const Triangle> triangles) {
  if (triangles.empty()) return {};
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const Triangle& t : triangles) {
    for (std::uint32_t i : t) {
      const double x = (vertices[i].dot(frame.u) - frame.u_origin) / frame.pixel;
      const double y = (vertices[i].dot(frame.v) - frame.v_origin) / frame.pixel;
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
  }
  return RectAround(xmin, xmax, ymin, ymax);
}

namespace {

// The least and greatest projections of a convex polygon (counter-clockwise) on axes that turn
// counter-clockwise: the vertices where they are move forward round the polygon, so each axis
// continues from the last one's and a full turn costs one pass.
class TurningExtremes {
 public:
  explicit TurningExtremes(const std::vector<Eigen::Vector2d>& polygon) : p_(polygon) {}
  void Along(const Eigen::Vector2d& axis, double& lo, double& hi) {
    const std::size_t n = p_.size();
    if (!started_) {
      for (std::size_t i = 1; i < n; ++i) {
        if (p_[i].dot(axis) < p_[lo_].dot(axis)) lo_ = i;
        if (p_[i].dot(axis) > p_[hi_].dot(axis)) hi_ = i;
      }
      started_ = true;
    } else {
      for (std::size_t step = 0; step < n && p_[(hi_ + 1) % n].dot(axis) > p_[hi_].dot(axis);
           ++step) {
        hi_ = (hi_ + 1) % n;
      }
      for (std::size_t step = 0; step < n && p_[(lo_ + 1) % n].dot(axis) < p_[lo_].dot(axis);
           ++step) {
        lo_ = (lo_ + 1) % n;
      }
    }
    lo = p_[lo_].dot(axis);
    hi = p_[hi_].dot(axis);
  }

 private:
  const std::vector<Eigen::Vector2d>& p_;
  std::size_t lo_ = 0, hi_ = 0;
  bool started_ = false;
};

}  // namespace

double FootprintHullOverlap(const DepthImage& a, const DepthImage& b) {
  if (a.hull.empty() || b.hull.empty()) return -1.0;
  double smallest = std::numeric_limits<double>::infinity();
  // Over each hull's edge normals in turn, which turn counter-clockwise.
  const auto axes_of = [&](const std::vector<Eigen::Vector2d>& hull) {
    if (hull.size() < 2) return;
    TurningExtremes along_a(a.hull), along_b(b.hull);
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const Eigen::Vector2d edge = hull[(i + 1) % hull.size()] - hull[i];
      const double length = edge.norm();
      if (!(length > 0)) continue;
      const Eigen::Vector2d axis(-edge.y() / length, edge.x() / length);
      double amin, amax, bmin, bmax;
      along_a.Along(axis, amin, amax);
      along_b.Along(axis, bmin, bmax);
      smallest = std::min(smallest, std::min(amax, bmax) - std::max(amin, bmin));
    }
  };
  axes_of(a.hull);
  axes_of(b.hull);
  return std::isfinite(smallest) ? smallest : -1.0;
}

RasterFrame MakeRasterFrame(const Vec3& direction, const Bounds& scene, double pixel) {
  RasterFrame frame;
  frame.direction = direction.normalized();
  OrthonormalFrame(frame.direction, frame.u, frame.v);
  frame.pixel = pixel;
  double umin = std::numeric_limits<double>::infinity(), umax = -umin, vmin = umin, vmax = -umin;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner(c & 1 ? scene.max.x() : scene.min.x(), c & 2 ? scene.max.y() : scene.min.y(),
                      c & 4 ? scene.max.z() : scene.min.z());
    umin = std::min(umin, corner.dot(frame.u));
    umax = std::max(umax, corner.dot(frame.u));
    vmin = std::min(vmin, corner.dot(frame.v));
    vmax = std::max(vmax, corner.dot(frame.v));
  }
  // Two pixels of border so every footprint has an uncovered rim.
  frame.u_origin = umin - 2 * pixel;
  frame.v_origin = vmin - 2 * pixel;
  frame.width = static_cast<int>(std::ceil((umax - umin) / pixel)) + 4;
  frame.height = static_cast<int>(std::ceil((vmax - vmin) / pixel)) + 4;
  return frame;
}

std::vector<int> TrianglePlanes(std::span<const Vec3> vertices,
                                std::span<const Triangle> triangles) {
  std::vector<int> plane_of(triangles.size());
  if (triangles.empty()) return plane_of;
  Bounds bounds;
  for (const Vec3& p : vertices) bounds.Extend(p);
  const double quantum = 1e-6 * std::max(bounds.diagonal(), std::numeric_limits<double>::min());
  struct KeyHash {
    std::size_t operator()(const std::array<long long, 4>& k) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (long long v : k) h = (h ^ static_cast<std::uint64_t>(v)) * 0x100000001b3ull;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  std::unordered_map<std::array<long long, 4>, int, KeyHash> ids;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Vec3& a = vertices[triangles[i][0]];
    const Vec3 cross = (vertices[triangles[i][1]] - a).cross(vertices[triangles[i][2]] - a);
    const double length = cross.norm();
    const Vec3 n = length > 0 ? Vec3(cross / length) : Vec3::Zero();
    const std::array<long long, 4> key = {std::llround(n.x() * 1e6), std::llround(n.y() * 1e6),
                                          std::llround(n.z() * 1e6),
                                          std::llround(n.dot(a) / quantum)};
    plane_of[i] = ids.try_emplace(key, static_cast<int>(ids.size())).first->second;
  }
  return plane_of;
}

DepthImage RenderDepth(const RasterFrame& frame, std::span<const Vec3> vertices,
                       std::span<const Triangle> triangles, int margin_pixels,
                       const std::optional<PixelRect>& window) {
  const std::vector<int> plane_of = TrianglePlanes(vertices, triangles);
  return RenderDepth(frame, vertices, triangles, plane_of, margin_pixels, window);
}

DepthImage RenderDepth(const RasterFrame& frame, std::span<const Vec3> vertices,
                       std::span<const Triangle> triangles, std::span<const int> plane_of,
                       int margin_pixels, const std::optional<PixelRect>& window) {
  return DepthRender(frame, vertices, triangles, plane_of, margin_pixels, window).Rasterize();
}

DepthRender::DepthRender(const RasterFrame& frame, std::span<const Vec3> vertices,
                         std::span<const Triangle> triangles, std::span<const int> plane_of,
                         int margin_pixels, const std::optional<PixelRect>& window)
    : frame_(frame),
      triangles_(triangles),
      plane_of_(plane_of),
      margin_pixels_(margin_pixels),
      windowed_(window.has_value()) {
  projected_.resize(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Vec3& p = vertices[i];
    projected_[i] = {(p.dot(frame.u) - frame.u_origin) / frame.pixel,
                     (p.dot(frame.v) - frame.v_origin) / frame.pixel, p.dot(frame.direction)};
  }
  // With a window, only the triangles whose pixel rectangles meet it.
  if (window) {
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      const Triangle& t = triangles[i];
      const Projected &p = projected_[t[0]], &q = projected_[t[1]], &r = projected_[t[2]];
      const PixelRect own = RectAround(std::min({p.x, q.x, r.x}), std::max({p.x, q.x, r.x}),
                                       std::min({p.y, q.y, r.y}), std::max({p.y, q.y, r.y}));
      if (!Intersection(own, *window).empty()) kept_.push_back(static_cast<std::uint32_t>(i));
    }
  }
  const std::size_t count = window ? kept_.size() : triangles.size();
  if (count == 0) return;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  double dmin = xmin, dmax = -xmin;
  // The hull of the vertices the triangles use, each once.
  std::vector<char> used(vertices.size(), 0);
  for (std::size_t k = 0; k < count; ++k) {
    for (std::uint32_t i : triangles[Rendered(k)]) {
      xmin = std::min(xmin, projected_[i].x);
      xmax = std::max(xmax, projected_[i].x);
      ymin = std::min(ymin, projected_[i].y);
      ymax = std::max(ymax, projected_[i].y);
      dmin = std::min(dmin, projected_[i].depth);
      dmax = std::max(dmax, projected_[i].depth);
      used[i] = 1;
    }
  }
  std::vector<Eigen::Vector2d> points;
  points.reserve(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (used[i]) {
      points.emplace_back(frame.u_origin + projected_[i].x * frame.pixel,
                          frame.v_origin + projected_[i].y * frame.pixel);
    }
  }
  image_.hull = ConvexHull(std::move(points));
  rect_ = RectAround(xmin, xmax, ymin, ymax);
  if (window) {
    rect_ = Intersection(rect_, *window);
    if (rect_.empty()) {
      image_ = DepthImage{};
      return;
    }
  }
  image_.x0 = rect_.x0;
  image_.y0 = rect_.y0;
  image_.depth_min = static_cast<float>(dmin);
  image_.depth_max = static_cast<float>(dmax);
  rendered_ = count;
}

DepthImage DepthRender::Rasterize() && {
  DepthImage image = std::move(image_);
  const std::vector<Projected>& projected = projected_;
  const RasterFrame& frame = frame_;
  const int margin_pixels = margin_pixels_;
  if (rendered_ == 0) return image;
  const PixelRect& rect = rect_;
  const int cols = rect.x1 - rect.x0;
  const int rows = rect.y1 - rect.y0;
  image.front = cv::Mat1f(rows, cols, kInf);
  image.back = cv::Mat1f(rows, cols, -kInf);
  image.lower = cv::Mat1f(rows, cols, kInf);
  image.upper = cv::Mat1f(rows, cols, -kInf);
  image.front_corner = cv::Mat1f(rows + 1, cols + 1, kInf);
  image.back_corner = cv::Mat1f(rows + 1, cols + 1, -kInf);
  // Per pixel, the nearest plane among the triangles facing the viewer (they make the front
  // depth) with its depth range over the pixel and the nearest depth of any other triangle;
  // likewise the farthest plane among those facing away (the back depth). Where the nearest
  // plane lies wholly in front of everything else, the front depth is that plane's.
  constexpr int kNone = -1;
  struct PlaneCoefficients {
    double gx, gy, c;  // depth = c + gx x + gy y, image pixel coordinates
  };
  // Per plane met here (numbered as met), the depth plane of its first triangle.
  std::vector<PlaneCoefficients> coefficients;
  LocalIds planes_met(rendered_);
  // Per triangle, the x-extents of its rows' boundary lines (by0 .. by1 + 1).
  std::vector<double> line_lo, line_hi;
  // One record a pixel, so a triangle's visit touches one cache line there.
  struct PixelPlanes {
    int near_id = kNone, far_id = kNone;
    float near_lo = kInf, near_hi = -kInf, far_lo = kInf, far_hi = -kInf;
    float others_lo = kInf, others_hi = -kInf;
  };
  std::vector<PixelPlanes> pixel_planes(static_cast<std::size_t>(rows) * cols);

  for (std::size_t k = 0; k < rendered_; ++k) {
    const std::uint32_t index = Rendered(k);
    const Triangle& tri = triangles_[index];
    Projected t[3] = {projected[tri[0]], projected[tri[1]], projected[tri[2]]};
    for (Projected& p : t) {
      p.x -= image.x0;
      p.y -= image.y0;
    }
    const double tmin = std::min({t[0].depth, t[1].depth, t[2].depth});
    const double tmax = std::max({t[0].depth, t[1].depth, t[2].depth});
    const int by0 = std::max(0, static_cast<int>(std::floor(std::min({t[0].y, t[1].y, t[2].y}))));
    const int by1 = std::min(rows - 1, static_cast<int>(std::floor(std::max({t[0].y, t[1].y, t[2].y}))));
    // Signed doubled area and the depth plane's gradient in pixel coordinates.
    const double area = (t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[2].x - t[0].x) * (t[1].y - t[0].y);
    const bool flat = std::abs(area) < 1e-12;  // seen edge-on: no plane to interpolate
    double gx = 0, gy = 0;
    if (!flat) {
      gx = ((t[1].depth - t[0].depth) * (t[2].y - t[0].y) - (t[2].depth - t[0].depth) * (t[1].y - t[0].y)) / area;
      gy = ((t[2].depth - t[0].depth) * (t[1].x - t[0].x) - (t[1].depth - t[0].depth) * (t[2].x - t[0].x)) / area;
    }
    const auto plane = [&](double x, double y) { return t[0].depth + gx * (x - t[0].x) + gy * (y - t[0].y); };
    const double low_step = std::min(0.0, gx) + std::min(0.0, gy);
    const double high_step = std::max(0.0, gx) + std::max(0.0, gy);
    // Facing: with (u, v, d) right-handed the projected area has the sign of n.d, so a
    // negative area faces the viewer (its points start the lines: the front depth).
    const bool facing_front = area < 0;
    // Coplanar triangles (one face, tessellated) share a plane.
    int plane_id = kNone;
    if (!flat) {
      bool first;
      std::tie(plane_id, first) = planes_met.Of(plane_of_[index]);
      if (first) coefficients.push_back({gx, gy, t[0].depth - gx * t[0].x - gy * t[0].y});
    }
    // Each line bounds two rows and gives one row of corners: its extent is computed once.
    const int lines = std::max(0, by1 - by0 + 2);
    line_lo.assign(lines, std::numeric_limits<double>::infinity());
    line_hi.assign(lines, -std::numeric_limits<double>::infinity());
    const TriangleEdges edges(t);
    for (int i = 0; i < lines; ++i) edges.Extent(by0 + i, line_lo[i], line_hi[i]);
    for (int y = by0; y <= by1; ++y) {
      float* front = image.front[y];
      float* back = image.back[y];
      float* lower = image.lower[y];
      float* upper = image.upper[y];
      PixelPlanes* row_planes = pixel_planes.data() + static_cast<std::size_t>(y) * cols;
      // The strip [y, y + 1]: its two lines and the vertices between them.
      double sx0 = std::min(line_lo[y - by0], line_lo[y - by0 + 1]);
      double sx1 = std::max(line_hi[y - by0], line_hi[y - by0 + 1]);
      for (const Projected& p : t) {
        if (p.y > y && p.y < y + 1) {
          sx0 = std::min(sx0, p.x);
          sx1 = std::max(sx1, p.x);
        }
      }
      if (!(sx0 <= sx1)) continue;
      const int cx0 = std::max(0, static_cast<int>(std::floor(sx0)));
      const int cx1 = std::min(cols - 1, static_cast<int>(std::floor(sx1)));
      for (int x = cx0; x <= cx1; ++x) {
        // Conservative depth bounds over the pixel square: the plane is linear, so its extremes
        // over the square are at the corners the gradient's signs pick.
        double lo = tmin, hi = tmax;
        if (!flat) {
          const double c00 = plane(x, y);
          lo = std::max(tmin, c00 + low_step);
          hi = std::min(tmax, c00 + high_step);
        }
        lower[x] = std::min(lower[x], static_cast<float>(lo));
        upper[x] = std::max(upper[x], static_cast<float>(hi));
        const float flo = static_cast<float>(lo), fhi = static_cast<float>(hi);
        PixelPlanes& px = row_planes[x];
        if (plane_id == kNone) {  // edge-on: part of neither plane
          px.others_lo = std::min(px.others_lo, flo);
          px.others_hi = std::max(px.others_hi, fhi);
        } else if (facing_front) {
          if (px.near_id == plane_id) {
            px.near_lo = std::min(px.near_lo, flo);
            px.near_hi = std::max(px.near_hi, fhi);
          } else if (flo < px.near_lo) {
            if (px.near_id != kNone) px.others_lo = std::min(px.others_lo, px.near_lo);
            px.near_id = plane_id;
            px.near_lo = flo;
            px.near_hi = fhi;
          } else {
            px.others_lo = std::min(px.others_lo, flo);
          }
          px.others_hi = std::max(px.others_hi, fhi);
        } else {
          if (px.far_id == plane_id) {
            px.far_lo = std::min(px.far_lo, flo);
            px.far_hi = std::max(px.far_hi, fhi);
          } else if (fhi > px.far_hi) {
            if (px.far_id != kNone) px.others_hi = std::max(px.others_hi, px.far_hi);
            px.far_id = plane_id;
            px.far_lo = flo;
            px.far_hi = fhi;
          } else {
            px.others_hi = std::max(px.others_hi, fhi);
          }
          px.others_lo = std::min(px.others_lo, flo);
        }
      }
      if (flat) continue;
      // Pixel centres on the row's centre line inside the triangle, edges inclusive (a hair
      // wider) so a closed mesh leaves no cracks.
      const double cy = y + 0.5;
      double lx, rx;
      if (!edges.Extent(cy, lx, rx)) continue;
      const double hair = 1e-7;
      const int px0 = std::max(0, static_cast<int>(std::ceil(lx - 0.5 - hair)));
      const int px1 = std::min(cols - 1, static_cast<int>(std::floor(rx - 0.5 + hair)));
      for (int x = px0; x <= px1; ++x) {
        const float depth = static_cast<float>(std::clamp(plane(x + 0.5, cy), tmin, tmax));
        front[x] = std::min(front[x], depth);
        back[x] = std::max(back[x], depth);
      }
    }
    // Depths at the pixel corners inside the triangle (edges inclusive).
    if (!flat) {
      for (int y = by0; y <= std::min(rows, by1 + 1); ++y) {
        const double lx = line_lo[y - by0], rx = line_hi[y - by0];
        if (!(lx <= rx)) continue;
        const double hair = 1e-7;
        const int x0 = std::max(0, static_cast<int>(std::ceil(lx - hair)));
        const int x1 = std::min(cols, static_cast<int>(std::floor(rx + hair)));
        float* fc = image.front_corner[y];
        float* bc = image.back_corner[y];
        for (int x = x0; x <= x1; ++x) {
          const float depth = static_cast<float>(std::clamp(plane(x, y), tmin, tmax));
          fc[x] = std::min(fc[x], depth);
          bc[x] = std::max(bc[x], depth);
        }
      }
    }
  }
  image.simple = cv::Mat1b(rows, cols, static_cast<unsigned char>(0));
  for (int y = 0; y < rows; ++y) {
    const float* fc0 = image.front_corner[y];
    const float* fc1 = image.front_corner[y + 1];
    const float* bc0 = image.back_corner[y];
    const float* bc1 = image.back_corner[y + 1];
    const PixelPlanes* row_planes = pixel_planes.data() + static_cast<std::size_t>(y) * cols;
    unsigned char* simple = image.simple[y];
    for (int x = 0; x < cols; ++x) {
      const PixelPlanes& px = row_planes[x];
      const bool corners = fc0[x] < kInf && fc0[x + 1] < kInf && fc1[x] < kInf && fc1[x + 1] < kInf;
      bool linear = corners && px.near_id >= 0 && px.far_id >= 0 && px.near_hi < px.others_lo &&
                    px.far_lo > px.others_hi;
      // The planes must also give the depths at all four corners (cover the whole square).
      for (int c = 0; linear && c < 4; ++c) {
        const int cx = x + (c & 1), cy = y + (c >> 1);
        const float front_at = (c >> 1 ? fc1 : fc0)[cx], back_at = (c >> 1 ? bc1 : bc0)[cx];
        const PlaneCoefficients& n = coefficients[px.near_id];
        const PlaneCoefficients& f = coefficients[px.far_id];
        const double eps = 1e-4 * frame.pixel + 1e-6 * std::abs(front_at);
        linear = std::abs(front_at - (n.c + n.gx * cx + n.gy * cy)) <= eps &&
                 std::abs(back_at - (f.c + f.gx * cx + f.gy * cy)) <= eps;
      }
      simple[x] = linear;
    }
  }
  // Over the (2m + 1)^2 pixels around each pixel, the farthest front and the nearest back;
  // uncovered pixels (and those beyond the image) count as +inf and -inf, so only pixels at
  // least m inside the footprint keep finite values.
  const int m = std::max(1, margin_pixels);
  const cv::Mat square = cv::getStructuringElement(cv::MORPH_RECT, {2 * m + 1, 2 * m + 1});
  cv::dilate(image.front, image.front, square, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, kInf);
  cv::erode(image.back, image.back, square, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, -kInf);
  return image;
}

RasterPairResult CompareDepthImages(const DepthImage& a, const DepthImage& b, double tolerance,
                                    double slack) {
  RasterPairResult result;
  if (a.front.empty() || b.front.empty()) return result;
  PixelRect& r = result.overlap;
  r = Intersection({a.x0, a.y0, a.x0 + a.cols(), a.y0 + a.rows()},
                   {b.x0, b.y0, b.x0 + b.cols(), b.y0 + b.rows()});
  if (r.empty()) return result;
  const float tol = static_cast<float>(tolerance);
  const float weak = static_cast<float>(slack);
  // Nothing of the obstacle lies beyond the mover's nearest point: free without looking.
  const bool a_can_hit = DepthRangesMeet(a, b, slack);
  const bool b_can_hit = DepthRangesMeet(b, a, slack);
  bool a_strong = false, b_strong = false, a_weak = false, b_weak = false;
  // Pass 1: a decisive block, stopping as soon as both movers are decided. The depths are the
  // robust ones (over each pixel's neighbourhood), so a lead of separately tessellated faces
  // of one exact surface, narrow across d however long along it, is never decisive.
  for (int y = r.y0; y < r.y1; ++y) {
    if ((a_strong || !a_can_hit) && (b_strong || !b_can_hit)) break;
    const int ya = y - a.y0, yb = y - b.y0;
    const float* af = a.front[ya];
    const float* ab = a.back[ya];
    const float* bf = b.front[yb];
    const float* bb = b.back[yb];
    for (int x = r.x0; x < r.x1; ++x) {
      const int xa = x - a.x0, xb = x - b.x0;
      if (!a_strong && bb[xb] - af[xa] > tol) {
        a_strong = true;
        result.a_witness = {x, y, af[xa], bb[xb] - af[xa]};
      }
      if (!b_strong && ab[xa] - bf[xb] > tol) {
        b_strong = true;
        result.b_witness = {x, y, bf[xb], ab[xa] - bf[xb]};
      }
    }
  }
  // Pass 2, for a mover still undecided: the pixels where an exact sweep could hit. The lead
  // over a pixel is bounded exactly where both depths are linear there (at the corners), else
  // by the conservative bounds.
  const bool check_a = a_can_hit && !a_strong, check_b = b_can_hit && !b_strong;
  if (check_a) result.a_suspects = cv::Mat1b(r.y1 - r.y0, r.x1 - r.x0, static_cast<unsigned char>(0));
  if (check_b) result.b_suspects = cv::Mat1b(r.y1 - r.y0, r.x1 - r.x0, static_cast<unsigned char>(0));
  const auto corner_lead = [](const DepthImage& far, int xf, int yf, const DepthImage& near, int xn,
                              int yn) {
    float lead = -kInf;
    for (int c = 0; c < 4; ++c) {
      const int dx = c & 1, dy = c >> 1;
      lead = std::max(lead, far.back_corner(yf + dy, xf + dx) - near.front_corner(yn + dy, xn + dx));
    }
    return lead;
  };
  for (int y = r.y0; y < r.y1 && (check_a || check_b); ++y) {
    const int ya = y - a.y0, yb = y - b.y0;
    const float* al = a.lower[ya];
    const float* au = a.upper[ya];
    const unsigned char* as = a.simple[ya];
    const float* bl = b.lower[yb];
    const float* bu = b.upper[yb];
    const unsigned char* bs = b.simple[yb];
    for (int x = r.x0; x < r.x1; ++x) {
      const int xa = x - a.x0, xb = x - b.x0;
      if (!(au[xa] >= al[xa] && bu[xb] >= bl[xb])) continue;  // not touched by both
      const bool linear = as[xa] && bs[xb];
      if (check_a && (linear ? corner_lead(b, xb, yb, a, xa, ya) : bu[xb] - al[xa]) > weak) {
        a_weak = true;
        result.a_suspects(y - r.y0, x - r.x0) = 1;
      }
      if (check_b && (linear ? corner_lead(a, xa, ya, b, xb, yb) : au[xa] - bl[xb]) > weak) {
        b_weak = true;
        result.b_suspects(y - r.y0, x - r.x0) = 1;
      }
    }
  }
  const auto verdict = [&](bool can_hit, bool strong, bool maybe) {
    if (!can_hit) return RasterVerdict::kFree;
    if (strong) return RasterVerdict::kBlocked;
    return maybe ? RasterVerdict::kAmbiguous : RasterVerdict::kFree;
  };
  result.a_moves = verdict(a_can_hit, a_strong, a_weak);
  result.b_moves = verdict(b_can_hit, b_strong, b_weak);
  return result;
}

}  // namespace archimedes::kernels
