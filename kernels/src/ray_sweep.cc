#include "archimedes/kernels/ray_sweep.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <span>
#include <unordered_map>
#include <vector>

#include "archimedes/kernels/closest_point.h"
#include "archimedes/kernels/directions.h"
#include "archimedes/kernels/polygon.h"

namespace archimedes::kernels {

namespace {

// The triangle a sweep samples: shrunk about its incentre so that samples keep `inset` from
// its edges too (the inward offset alone leaves points next to the silhouette of faces seen
// head-on), with its unit inward normal. A triangle narrower than that (`small`) is sampled
// at its incentre only (its three corners). None for a degenerate triangle.
struct SampledTriangle {
  Vec3 corner[3];
  Vec3 inward;
  bool small;
};

std::optional<SampledTriangle> SampledTriangleOf(const Vec3& a, const Vec3& b, const Vec3& c,
                                                 double inset) {
  const Vec3 cross = (b - a).cross(c - a);
  const double doubled_area = cross.norm();
  if (!(doubled_area > 0)) return std::nullopt;
  const double la = (b - c).norm(), lb = (c - a).norm(), lc = (a - b).norm();
  const double perimeter = la + lb + lc;
  const Vec3 incentre = (la * a + lb * b + lc * c) / perimeter;
  const double inradius = doubled_area / perimeter;
  const double keep = inradius > inset ? 1.0 - inset / inradius : 0.0;
  return SampledTriangle{{incentre + keep * (a - incentre), incentre + keep * (b - incentre),
                          incentre + keep * (c - incentre)},
                         -cross / doubled_area,
                         keep == 0.0};
}

// Whether a sweep drops a candidate sample at `point` (moved in along `inward` from its
// triangle, narrower than the inset when `small`), whatever its ray meets: where the part is
// thinner than the inset, the point would lie outside it (a ray from the surface point inward
// meets the part's surface again within the inset); a small triangle gives only its incentre,
// which may lie next to an edge of the part, and is kept only if it is truly `inset` inside.
bool Discarded(const TriangleScene& surface, const Vec3& point, const Vec3& inward, bool small,
               double inset) {
  if (inset > 0 && surface.FirstHit(point - inset * inward, inward, 0.01 * inset, inset).hit) {
    return true;
  }
  return small && surface.Closest(point, 0.9 * inset).found;
}

// A sample's ray (at `point`, moved in along `inward` from its triangle, narrower than the
// inset when `small`): the hit, unless it meets nothing or the sweep drops the sample.
std::optional<SweepHit> CastSample(const TriangleScene& surface, const TriangleScene& obstacle,
                                   const Vec3& direction, double inset, const Vec3& point,
                                   const Vec3& inward, bool small) {
  const RayHit hit = obstacle.FirstHit(point, direction);
  if (!hit.hit) return std::nullopt;
  // Only a sample that meets the obstacle is checked for lying truly inside its part (most
  // meet nothing, and these checks cost a ray or a query each).
  if (Discarded(surface, point, inward, small, inset)) return std::nullopt;
  SweepHit out;
  out.point = point + hit.distance * direction;
  out.distance = hit.distance;
  // How far the line runs inside the obstacle: to the next face it crosses.
  const RayHit exit = obstacle.FirstHit(out.point, direction, obstacle.hit_step());
  out.depth = exit.hit ? exit.distance : 0.0;
  return out;
}

// A point in window pixel coordinates.
Eigen::Vector2d WindowPixel(const SweepRequest::Window& w, const Vec3& q) {
  return Eigen::Vector2d((q.dot(w.u) - w.u_origin) / w.pixel - w.x0, (q.dot(w.v) - w.v_origin) / w.pixel - w.y0);
}

// The longest side of a projected triangle.
double LongestSide(const Eigen::Vector2d* p) {
  return std::max({(p[1] - p[0]).norm(), (p[2] - p[1]).norm(), (p[0] - p[2]).norm()});
}

// The sweep's rule for a triangle seen edge-on in a window (narrower than half a pixel across
// its longest side): it is sampled on its edges, the farthest-back point of each of its lines.
bool SampledOnEdges(const Eigen::Vector2d* p) { return std::abs(Turn(p)) < 0.5 * LongestSide(p); }

// The gradients of the barycentric coordinates of corners 1 and 2 over a projected triangle.
void BarycentricGradients(const Eigen::Vector2d* p, Eigen::Vector2d& g1, Eigen::Vector2d& g2) {
  const double det = Turn(p);
  const Eigen::Vector2d e1 = p[1] - p[0], e2 = p[2] - p[0];
  g1 = Eigen::Vector2d(e2.y() / det, -e2.x() / det);
  g2 = Eigen::Vector2d(-e1.y() / det, e1.x() / det);
}

// Of the points p(i / steps), i = 0..steps, of the segment p(t) = p0 + t (p1 - p0) in window
// pixels, a range of i holding every one inside `box` (and one more each side, for rounding):
// empty (first > last) when none is.
std::pair<int, int> StepsInRect(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1,
                                const cv::Rect& box, int steps) {
  double t0 = 0, t1 = 1;
  constexpr double kSlack = 1e-6;  // pixels: the points are formed in world units, then binned
  const double lo[2] = {box.x - kSlack, box.y - kSlack};
  const double hi[2] = {box.x + box.width + kSlack, box.y + box.height + kSlack};
  for (int axis = 0; axis < 2; ++axis) {
    const double start = p0[axis], delta = p1[axis] - p0[axis];
    if (delta == 0) {
      if (start < lo[axis] || start > hi[axis]) return {1, 0};
      continue;
    }
    double enter = (lo[axis] - start) / delta, leave = (hi[axis] - start) / delta;
    if (enter > leave) std::swap(enter, leave);
    t0 = std::max(t0, enter);
    t1 = std::min(t1, leave);
  }
  if (t0 > t1) return {1, 0};
  return {std::max(0, static_cast<int>(std::floor(t0 * steps)) - 1),
          std::min(steps, static_cast<int>(std::ceil(t1 * steps)) + 1)};
}

// Casts rays from inset samples of `surface` along `direction` against `obstacle`. Rays from
// points on one line parallel to the direction are nested (the one starting farthest back
// covers the rest), so samples are binned on a grid across the direction and the
// farthest-back sample of each cell is cast. So is the first sample each cell gets, as it
// comes: any sample's hit is a collision, and a blocked mover is most often met before the
// whole window is sampled (sampling, not casting, is most of a sweep's cost).
std::optional<SweepHit> AnySampleHits(const TriangleScene& surface, const TriangleScene& obstacle,
                                      const Vec3& direction, const SweepRequest& request) {
  Vec3 u, v;
  OrthonormalFrame(direction, u, v);
  const double cell = 0.5 * request.spacing;
  struct Candidate {
    double depth;
    Vec3 point;
    Vec3 inward;
    bool from_small_triangle;  // its lateral distance to the surface is not known
  };
  // Farthest-back candidate per cell: with a window, one cell per pixel of its mask (dense);
  // without, cells of half the spacing (hashed). A small triangle's candidate may turn out not
  // to lie inside its part, so the farthest-back one of the other triangles is kept beside it
  // (a thin part's cells would otherwise be lost to the small triangles of its ends).
  constexpr double kNowhere = std::numeric_limits<double>::infinity();
  struct Slot {
    Candidate any{kNowhere, Vec3::Zero(), Vec3::Zero(), false};
    Candidate regular{kNowhere, Vec3::Zero(), Vec3::Zero(), false};
    // The first candidate's depth and kind: it was cast when it came, and is still `any` (or
    // `regular`) while that depth is, as a candidate replaces one only when farther back.
    double first_depth = kNowhere;
    bool first_regular = false;
    // Whether the slot had no candidate before.
    bool Offer(const Candidate& c) {
      const bool first = any.depth == kNowhere;
      if (first) {
        first_depth = c.depth;
        first_regular = !c.from_small_triangle;
      }
      if (c.depth < any.depth) any = c;
      if (!c.from_small_triangle && c.depth < regular.depth) regular = c;
      return first;
    }
  };
  const auto cast = [&](const Candidate& candidate) {
    return CastSample(surface, obstacle, direction, request.inset, candidate.point,
                      candidate.inward, candidate.from_small_triangle);
  };
  std::optional<SweepHit> found;  // by a cell's first candidate
  const auto offer = [&](Slot& slot, const Candidate& c) {
    if (slot.Offer(c) && !found) found = cast(c);
  };
  std::unordered_map<std::uint64_t, Slot> best;
  std::vector<Slot> dense;
  std::vector<int> first_slot;  // per window pixel: its first candidate in `dense`, or -1
  const int split = request.window ? std::max(1, request.window->cells) : 1;
  if (request.window) {
    const cv::Mat1b& mask = request.window->mask;
    first_slot.assign(static_cast<std::size_t>(mask.rows) * mask.cols, -1);
    int slots = 0;
    for (int y = 0; y < mask.rows; ++y) {
      for (int x = 0; x < mask.cols; ++x) {
        if (!mask(y, x)) continue;
        first_slot[static_cast<std::size_t>(y) * mask.cols + x] = slots;
        slots += mask(y, x) == 2 ? split * split : 1;
      }
    }
    dense.assign(slots, Slot{});
  }
  // Summed-area table of the window's mask, to skip triangles whose projection covers no
  // marked pixel.
  cv::Mat1i marked;
  cv::Rect marked_box;
  if (request.window) {
    cv::integral(request.window->mask, marked, CV_32S);
    marked_box = cv::boundingRect(request.window->mask);
  }
  const auto vertices = surface.vertices();
  // With a window, each vertex's (u, v) and the sides of the window it lies beyond (a bit
  // each: below u, above u, below v, above v), found once rather than once a triangle: a
  // triangle whose corners all lie beyond one side misses the window.
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  std::vector<Eigen::Vector2d> uv;
  std::vector<unsigned char> beyond;
  if (request.window) {
    const auto& w = *request.window;
    u0 = w.u_origin + w.x0 * w.pixel;
    u1 = u0 + w.mask.cols * w.pixel;
    v0 = w.v_origin + w.y0 * w.pixel;
    v1 = v0 + w.mask.rows * w.pixel;
    uv.resize(vertices.size());
    beyond.resize(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const double pu = vertices[i].dot(w.u), pv = vertices[i].dot(w.v);
      uv[i] = {pu, pv};
      beyond[i] =
          static_cast<unsigned char>((pu < u0) | (pu > u1) << 1 | (pv < v0) << 2 | (pv > v1) << 3);
    }
  }
  for (const Triangle& t : surface.triangles()) {
    if (found) return found;
    const Vec3& a0 = vertices[t[0]];
    const Vec3& b0 = vertices[t[1]];
    const Vec3& c0 = vertices[t[2]];
    if (request.window) {
      // Skip triangles whose projection misses the window entirely.
      if (beyond[t[0]] & beyond[t[1]] & beyond[t[2]]) continue;
      const auto& w = *request.window;
      const auto px = [&](double value, double origin, int limit) {
        return std::clamp(static_cast<int>(std::floor((value - origin) / w.pixel)), 0, limit);
      };
      const Eigen::Vector2d &pa = uv[t[0]], &pb = uv[t[1]], &pc = uv[t[2]];
      const int x0 = px(std::min({pa.x(), pb.x(), pc.x()}), u0, w.mask.cols);
      const int x1 = px(std::max({pa.x(), pb.x(), pc.x()}), u0, w.mask.cols - 1) + 1;
      const int y0 = px(std::min({pa.y(), pb.y(), pc.y()}), v0, w.mask.rows);
      const int y1 = px(std::max({pa.y(), pb.y(), pc.y()}), v0, w.mask.rows - 1) + 1;
      if (x1 <= x0 || y1 <= y0 ||
          marked(y1, x1) - marked(y0, x1) - marked(y1, x0) + marked(y0, x0) == 0) {
        continue;
      }
    }
    const std::optional<SampledTriangle> sampled = SampledTriangleOf(a0, b0, c0, request.inset);
    if (!sampled) continue;
    const Vec3 &a = sampled->corner[0], &b = sampled->corner[1], &c = sampled->corner[2];
    const Vec3& inward = sampled->inward;
    const bool small = sampled->small;
    // The slot in `dense` of a point at window pixel coordinates (px, py), or -1 off the mask.
    const auto slot_at = [&](double px, double py) {
      const auto& w = *request.window;
      const int x = static_cast<int>(std::floor(px)), y = static_cast<int>(std::floor(py));
      if (x < 0 || y < 0 || x >= w.mask.cols || y >= w.mask.rows || !w.mask(y, x)) return -1;
      int index = first_slot[static_cast<std::size_t>(y) * w.mask.cols + x];
      if (w.mask(y, x) == 2) {
        const int cx = std::clamp(static_cast<int>((px - x) * split), 0, split - 1);
        const int cy = std::clamp(static_cast<int>((py - y) * split), 0, split - 1);
        index += cy * split + cx;
      }
      return index;
    };
    const auto add = [&](const Vec3& on_triangle) {
      const Vec3 p = on_triangle + request.inset * inward;
      const double depth = p.dot(direction);
      if (request.window) {
        const auto& w = *request.window;
        const int index = slot_at((p.dot(w.u) - w.u_origin) / w.pixel - w.x0,
                                  (p.dot(w.v) - w.v_origin) / w.pixel - w.y0);
        if (index < 0) return;
        offer(dense[index], Candidate{depth, p, inward, small});
        return;
      }
      const auto cu = static_cast<std::int64_t>(std::floor(p.dot(u) / cell));
      const auto cv = static_cast<std::int64_t>(std::floor(p.dot(v) / cell));
      const std::uint64_t key = (static_cast<std::uint64_t>(cu) << 32) ^ static_cast<std::uint32_t>(cv);
      offer(best[key], Candidate{depth, p, inward, small});
    };
    if (request.window && !small) {
      // Sample where it matters: the marked pixels the (shrunk) triangle projects onto, at
      // 2 x 2 points a pixel, or a split pixel's cell centres (the farthest-back point of each
      // centre's line is on a triangle covering it, so a collision holding a centre is met).
      // A triangle seen edge-on projects to a segment; the farthest-back point of each of its
      // lines lies on its boundary, so its edges are sampled instead.
      const auto& w = *request.window;
      const Eigen::Vector2d projected[3] = {WindowPixel(w, a), WindowPixel(w, b), WindowPixel(w, c)};
      const Eigen::Vector2d &A = projected[0], &B = projected[1], &C = projected[2];
      if (!SampledOnEdges(projected)) {
        const int px0 = std::max(0, static_cast<int>(std::floor(std::min({A.x(), B.x(), C.x()}))));
        const int px1 = std::min(w.mask.cols - 1, static_cast<int>(std::floor(std::max({A.x(), B.x(), C.x()}))));
        const int py0 = std::max(0, static_cast<int>(std::floor(std::min({A.y(), B.y(), C.y()}))));
        const int py1 = std::min(w.mask.rows - 1, static_cast<int>(std::floor(std::max({A.y(), B.y(), C.y()}))));
        // Where add() would bin a sample and its depth, both affine over the triangle.
        const Eigen::Vector2d shift(request.inset * inward.dot(w.u) / w.pixel,
                                    request.inset * inward.dot(w.v) / w.pixel);
        const double depth_a = (a + request.inset * inward).dot(direction);
        const double depth_ab = (b - a).dot(direction), depth_ac = (c - a).dot(direction);
        Eigen::Vector2d g1, g2;
        BarycentricGradients(projected, g1, g2);
        const Eigen::Vector2d g3 = -g1 - g2;
        // The barycentric coordinates are affine in q too: their greatest values over a pixel's
        // sample points tell a pixel wholly outside the triangle without testing each point.
        for (int y = py0; y <= py1; ++y) {
          for (int x = px0; x <= px1; ++x) {
            if (!w.mask(y, x)) continue;
            const int side = w.mask(y, x) == 2 ? split : 2;  // samples across the pixel
            const Eigen::Vector2d centre(x + 0.5, y + 0.5);
            const double reach = 0.5 - 0.5 / side;  // from the centre to the outermost samples
            const double l1c = (centre - A).dot(g1), l2c = (centre - A).dot(g2);
            const auto most = [&](double at_centre, const Eigen::Vector2d& g) {
              return at_centre + reach * (std::abs(g.x()) + std::abs(g.y()));
            };
            constexpr double kSlack = 1e-9;  // rounding: never skip a pixel a sample may be in
            if (most(l1c, g1) < -kSlack || most(l2c, g2) < -kSlack ||
                most(1 - l1c - l2c, g3) < -kSlack) {
              continue;
            }
            // Row by row, only the samples between the row's crossings of the three edges.
            for (int row = 0; row < side; ++row) {
              const double dy = (row + 0.5) / side - 0.5;
              const double base[3] = {l1c + dy * g1.y(), l2c + dy * g2.y(), 1 - l1c - l2c + dy * g3.y()};
              const double slope[3] = {g1.x(), g2.x(), g3.x()};
              double lo = -0.5, hi = 0.5;  // offsets from the centre's column
              for (int e = 0; e < 3; ++e) {
                if (slope[e] > 0) lo = std::max(lo, -base[e] / slope[e]);
                else if (slope[e] < 0) hi = std::min(hi, -base[e] / slope[e]);
                else if (base[e] < 0) hi = -1;
              }
              if (hi < lo) continue;
              const int k0 = std::max(0, static_cast<int>(std::floor((lo + 0.5) * side - 0.5)));
              const int k1 = std::min(side - 1, static_cast<int>(std::ceil((hi + 0.5) * side - 0.5)));
              for (int k = k0; k <= k1; ++k) {
                const double dx = (k + 0.5) / side - 0.5;
                const double l1 = base[0] + dx * slope[0], l2 = base[1] + dx * slope[1];
                if (l1 < 0 || l2 < 0 || l1 + l2 > 1) continue;
                // As add() would bin it, without forming the point unless it is farther back.
                const int index = slot_at(x + 0.5 + dx + shift.x(), y + 0.5 + dy + shift.y());
                if (index < 0) continue;
                const double depth = depth_a + l1 * depth_ab + l2 * depth_ac;
                // Not a small triangle's: it can only replace the slot's regular candidate,
                // which is never ahead of the slot's farthest back.
                Slot& slot = dense[index];
                if (depth < slot.regular.depth) {
                  offer(slot,
                        Candidate{depth, a + l1 * (b - a) + l2 * (c - a) + request.inset * inward,
                                  inward, small});
                }
              }
            }
          }
        }
        continue;
      }
      for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
        // Spaced by their projection: the points of an edge along the direction share a line,
        // of which only the farthest back (an end) counts.
        const double step = 0.5 * request.spacing / split;
        const Vec3 along = to - from;
        const double across = (along - along.dot(direction) * direction).norm();
        const int steps = std::clamp(static_cast<int>(std::ceil(across / step)), 1,
                                     4 * split * request.max_subdivisions);
        // Where add() would bin each point and its depth, affine in the edge's parameter; only
        // those that can land on the mask's marked rectangle are looked at, and a point is
        // formed only where it is farther back than its slot's.
        const Vec3 start = from + request.inset * inward;
        const Eigen::Vector2d q0 = WindowPixel(w, start),
                              q1 = WindowPixel(w, to + request.inset * inward);
        const double depth0 = start.dot(direction), depth_step = along.dot(direction);
        // An edge of one step (a triangle smaller than a pixel, mostly) has only its two ends,
        // which slot_at places as well as StepsInRect would.
        const auto [first, last] =
            steps == 1 ? std::pair(0, 1) : StepsInRect(q0, q1, marked_box, steps);
        for (int i = first; i <= last; ++i) {
          const double s = static_cast<double>(i) / steps;
          const int index = slot_at(q0.x() + s * (q1.x() - q0.x()), q0.y() + s * (q1.y() - q0.y()));
          if (index < 0) continue;
          const double depth = depth0 + s * depth_step;
          Slot& slot = dense[index];
          if (depth < slot.regular.depth) {
            offer(slot, Candidate{depth, start + s * along, inward, small});
          }
        }
      }
      continue;
    }
    const double longest = std::max({(b - c).norm(), (c - a).norm(), (a - b).norm()});
    const int n = !small ? std::clamp(static_cast<int>(std::ceil(longest / request.spacing)), 1,
                                      request.max_subdivisions)
                         : 0;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n - i; ++j) {
        const double s = n > 0 ? static_cast<double>(i) / n : 0.0;
        const double r = n > 0 ? static_cast<double>(j) / n : 0.0;
        add(a + s * (b - a) + r * (c - a));
      }
    }
  }
  if (found) return found;
  // Each cell's farthest-back candidates, unless cast already as its first.
  std::vector<Candidate> ordered;
  const auto take = [&](const Slot& slot) {
    if (slot.any.depth < kNowhere && slot.any.depth != slot.first_depth)
      ordered.push_back(slot.any);
    if (slot.any.from_small_triangle && slot.regular.depth < kNowhere &&
        !(slot.first_regular && slot.regular.depth == slot.first_depth)) {
      ordered.push_back(slot.regular);
    }
  };
  if (request.window) {
    for (const Slot& slot : dense) take(slot);
  } else {
    std::vector<std::pair<std::uint64_t, Slot>> keyed(best.begin(), best.end());
    std::sort(keyed.begin(), keyed.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& [key, slot] : keyed) take(slot);
  }
  for (const Candidate& candidate : ordered) {
    if (auto hit = cast(candidate)) return hit;
  }
  return std::nullopt;
}

// The split-pixel filter's pieces, in window pixel coordinates with depths along the
// direction: an obstacle's triangle as it is, and a mover's samples, which lie on its
// triangles shrunk and moved inward by the inset (as AnySampleHits forms them): an area
// (affine depth), an edge-on triangle's three edges, or a tiny triangle's incentre.
struct FilterPiece {
  enum class Kind { kArea, kSegments, kPoint } kind = Kind::kPoint;
  Eigen::Vector2d corner[3];
  double depth[3];  // at the corners
  Eigen::Vector2d lo, hi;
  double depth_lo = 0, depth_hi = 0;
  Affine2 plane;  // kArea (and an obstacle's triangle): the depth over the projection
  std::array<Affine2, 3> sides;  // an obstacle's triangle and kArea: InnerSides(corner)
  int corners() const { return kind == Kind::kPoint ? 1 : 3; }
};

// Whether the pixel square [x, x + 1] x [y, y + 1] meets the triangle of inner `sides` (up to
// rounding): no side is negative over the whole square.
bool SquareMeets(const std::array<Affine2, 3>& sides, int x, int y) {
  for (const Affine2& side : sides) {
    const double most =
        side.c + side.gx * (side.gx > 0 ? x + 1 : x) + side.gy * (side.gy > 0 ? y + 1 : y);
    if (most < -1e-9 * (std::abs(side.gx) + std::abs(side.gy))) return false;
  }
  return true;
}

Affine2 DepthPlane(const Eigen::Vector2d* corner, const double* depth) {
  Eigen::Vector2d g1, g2;
  BarycentricGradients(corner, g1, g2);
  const Eigen::Vector2d grad = (depth[1] - depth[0]) * g1 + (depth[2] - depth[0]) * g2;
  return {depth[0] - grad.dot(corner[0]), grad.x(), grad.y()};
}

void Bound(FilterPiece& piece) {
  piece.lo = piece.hi = piece.corner[0];
  piece.depth_lo = piece.depth_hi = piece.depth[0];
  for (int i = 1; i < piece.corners(); ++i) {
    piece.lo = piece.lo.cwiseMin(piece.corner[i]);
    piece.hi = piece.hi.cwiseMax(piece.corner[i]);
    piece.depth_lo = std::min(piece.depth_lo, piece.depth[i]);
    piece.depth_hi = std::max(piece.depth_hi, piece.depth[i]);
  }
}

// Where samples of `piece` (moving with `sign` along the direction) have `fixed` ahead on
// their line: the bounding box of that region, or none.
std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> RegionAhead(const FilterPiece& piece,
                                                                      const FilterPiece& fixed,
                                                                      double sign) {
  const std::array<Affine2, 3>& sides = fixed.sides;
  const auto lead = [&](const Eigen::Vector2d& q, double sample_depth) {
    return sign * (fixed.plane(q) - sample_depth);
  };
  switch (piece.kind) {
    case FilterPiece::Kind::kPoint: {
      const Eigen::Vector2d& q = piece.corner[0];
      for (const Affine2& side : sides) {
        if (side(q) < 0) return std::nullopt;
      }
      if (!(lead(q, piece.depth[0]) > 0)) return std::nullopt;
      return std::pair{q, q};
    }
    case FilterPiece::Kind::kSegments: {
      // Every corner strictly outside one side (or with the obstacle behind it) leaves no
      // point of any edge: most pairs end here, before any clipping.
      for (const Affine2& side : sides) {
        if (side(piece.corner[0]) < 0 && side(piece.corner[1]) < 0 && side(piece.corner[2]) < 0)
          return std::nullopt;
      }
      if (lead(piece.corner[0], piece.depth[0]) < 0 && lead(piece.corner[1], piece.depth[1]) < 0 &&
          lead(piece.corner[2], piece.depth[2]) < 0)
        return std::nullopt;
      std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> box;
      for (int e = 0; e < 3; ++e) {
        const Eigen::Vector2d& p = piece.corner[e];
        const Eigen::Vector2d& q = piece.corner[(e + 1) % 3];
        const double dp = piece.depth[e], dq = piece.depth[(e + 1) % 3];
        double t0 = 0, t1 = 1;
        const auto clip = [&](double f0, double f1) {  // keep f >= 0, f linear in t
          if (f0 < 0 && f1 < 0) t1 = -1;
          else if (f0 < 0) t0 = std::max(t0, f0 / (f0 - f1));
          else if (f1 < 0) t1 = std::min(t1, f0 / (f0 - f1));
        };
        for (const Affine2& side : sides) clip(side(p), side(q));
        clip(lead(p, dp), lead(q, dq));
        if (t0 > t1) continue;
        const Eigen::Vector2d a = p + t0 * (q - p), b = p + t1 * (q - p);
        if (!(std::max(lead(a, dp + t0 * (dq - dp)), lead(b, dp + t1 * (dq - dp))) > 0)) continue;
        const Eigen::Vector2d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
        box = box ? std::pair{box->first.cwiseMin(lo), box->second.cwiseMax(hi)} : std::pair{lo, hi};
      }
      return box;
    }
    case FilterPiece::Kind::kArea: {
      // An affine function at most 0 at every corner leaves no area: most pairs end here,
      // before any clipping.
      const auto none_inside = [&](const Affine2& f) {
        return f(piece.corner[0]) <= 0 && f(piece.corner[1]) <= 0 && f(piece.corner[2]) <= 0;
      };
      const Affine2 ahead{sign * (fixed.plane.c - piece.plane.c),
                          sign * (fixed.plane.gx - piece.plane.gx),
                          sign * (fixed.plane.gy - piece.plane.gy)};
      if (none_inside(ahead)) return std::nullopt;
      for (const Affine2& side : sides) {
        if (none_inside(side)) return std::nullopt;
      }
      SmallPolygon polygon;
      for (int i = 0; i < 3; ++i) polygon.vertex[i] = piece.corner[i];
      polygon.size = 3;
      for (const Affine2& side : sides) ClipPolygon(polygon, side);
      if (polygon.size >= 3) ClipPolygon(polygon, ahead);
      if (polygon.size < 3 || !(PolygonArea(polygon) > 1e-12)) return std::nullopt;
      Eigen::Vector2d lo = polygon.vertex[0], hi = lo;
      for (int i = 1; i < polygon.size; ++i) {
        lo = lo.cwiseMin(polygon.vertex[i]);
        hi = hi.cwiseMax(polygon.vertex[i]);
      }
      return std::pair{lo, hi};
    }
  }
  return std::nullopt;
}

}  // namespace

int KeepSplitPixelsThatCanHit(const TriangleScene& a, const TriangleScene& b,
                              const SweepRequest& request, cv::Mat1b& mask) {
  const SweepRequest::Window& w = *request.window;
  const Vec3& d = request.direction;
  std::vector<int> index_of(static_cast<std::size_t>(mask.rows) * mask.cols, -1);
  // Summed counts of split pixels, (rows + 1) x (cols + 1).
  const int stride = mask.cols + 1;
  std::vector<int> sums(static_cast<std::size_t>(mask.rows + 1) * stride, 0);
  int split = 0;
  for (int y = 0; y < mask.rows; ++y) {
    int row = 0;
    for (int x = 0; x < mask.cols; ++x) {
      if (mask(y, x) == 2) {
        index_of[static_cast<std::size_t>(y) * mask.cols + x] = split++;
        ++row;
      }
      sums[static_cast<std::size_t>(y + 1) * stride + x + 1] = sums[static_cast<std::size_t>(y) * stride + x + 1] + row;
    }
  }
  if (split == 0) return 0;
  const auto marked = [&](int y, int x) { return sums[static_cast<std::size_t>(y) * stride + x]; };
  // The split pixels a box (grown by `margin` pixels) touches: whether any, and `visit(k, x, y)`
  // for each when asked.
  const auto split_pixels_in = [&](Eigen::Vector2d lo, Eigen::Vector2d hi, double margin, auto&& visit) {
    lo.array() -= margin;
    hi.array() += margin;
    if (hi.x() < 0 || hi.y() < 0 || lo.x() >= mask.cols || lo.y() >= mask.rows) return false;
    const int x0 = std::max(0, static_cast<int>(std::floor(lo.x())));
    // A box ending on a pixel's edge does not reach into it.
    const int x1 = std::min(mask.cols - 1, std::max(x0, static_cast<int>(std::ceil(hi.x())) - 1));
    const int y0 = std::max(0, static_cast<int>(std::floor(lo.y())));
    const int y1 = std::min(mask.rows - 1, std::max(y0, static_cast<int>(std::ceil(hi.y())) - 1));
    if (marked(y1 + 1, x1 + 1) - marked(y0, x1 + 1) - marked(y1 + 1, x0) + marked(y0, x0) == 0) return false;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const int k = index_of[static_cast<std::size_t>(y) * mask.cols + x];
        if (k >= 0) visit(k, x, y);
      }
    }
    return true;
  };
  const auto none = [](int, int, int) {};
  // Each part as an obstacle (its triangles, listed per split pixel) and as a mover (the
  // pieces its samples lie on).
  struct Part {
    std::vector<FilterPiece> fixed, pieces;
    std::vector<std::pair<int, int>> listing;  // (split pixel, fixed triangle)
    // Per split pixel, its triangles (CSR) with how far each reaches (read without the piece).
    struct Listed {
      double reach;
      int fixed;
    };
    std::vector<int> start;
    std::vector<Listed> fixed_in;
    std::span<const Listed> FixedIn(int k) const {
      return {fixed_in.data() + start[k], static_cast<std::size_t>(start[k + 1] - start[k])};
    }
  };
  // How far ahead a piece reaches moving with `sign` along the direction: an obstacle
  // triangle can be met only by a piece reaching less far (its samples behind it).
  const auto reach = [](const FilterPiece& piece, double sign) {
    return sign > 0 ? piece.depth_hi : -piece.depth_lo;
  };
  std::vector<Eigen::Vector2d> at;  // per vertex of a part, in window pixels
  const auto prepare = [&](const TriangleScene& scene, double obstacle_sign, Part& part) {
    const auto vertices = scene.vertices();
    at.resize(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) at[i] = WindowPixel(w, vertices[i]);
    for (const Triangle& t : scene.triangles()) {
      // Samples lie within the inset of their triangle: farther from every split pixel,
      // neither role touches one.
      const Eigen::Vector2d& q0 = at[t[0]];
      const Eigen::Vector2d& q1 = at[t[1]];
      const Eigen::Vector2d& q2 = at[t[2]];
      if (!split_pixels_in(q0.cwiseMin(q1).cwiseMin(q2), q0.cwiseMax(q1).cwiseMax(q2),
                           request.inset / w.pixel + 1e-9, none)) {
        continue;
      }
      const Vec3 p[3] = {vertices[t[0]], vertices[t[1]], vertices[t[2]]};
      FilterPiece f;
      f.kind = FilterPiece::Kind::kArea;
      for (int i = 0; i < 3; ++i) {
        f.corner[i] = at[t[i]];
        f.depth[i] = p[i].dot(d);
      }
      Bound(f);
      const std::optional<SampledTriangle> sampled =
          SampledTriangleOf(p[0], p[1], p[2], request.inset);
      if (!sampled) continue;
      // Seen edge-on, an obstacle's triangle hides nothing: a line meeting it crosses the
      // part's other faces too, which answer for it.
      const double longest = LongestSide(f.corner);
      if (std::abs(Turn(f.corner)) > 1e-9 * longest * longest) {
        f.plane = DepthPlane(f.corner, f.depth);
        f.sides = InnerSides(f.corner);
        bool listed = false;
        // Listed in the split pixels its projection meets, not all its box does (slivers).
        split_pixels_in(f.lo, f.hi, 0.0, [&](int k, int x, int y) {
          if (!SquareMeets(f.sides, x, y)) return;
          if (!listed) part.fixed.push_back(f);
          listed = true;
          part.listing.emplace_back(k, static_cast<int>(part.fixed.size()) - 1);
        });
      }
      // The samples, as AnySampleHits forms them: on the sampled triangle moved in by the inset.
      FilterPiece piece;
      const Vec3 lift = request.inset * sampled->inward;
      for (int i = 0; i < 3; ++i) {
        piece.corner[i] = WindowPixel(w, sampled->corner[i] + lift);
        piece.depth[i] = (sampled->corner[i] + lift).dot(d);
      }
      if (sampled->small) {
        piece.kind = FilterPiece::Kind::kPoint;
      } else if (SampledOnEdges(piece.corner)) {
        piece.kind = FilterPiece::Kind::kSegments;
      } else {
        piece.kind = FilterPiece::Kind::kArea;
        piece.plane = DepthPlane(piece.corner, piece.depth);
        piece.sides = InnerSides(piece.corner);
      }
      Bound(piece);
      if (split_pixels_in(piece.lo, piece.hi, 0.0, none)) part.pieces.push_back(piece);
    }
    part.start.assign(split + 1, 0);
    for (const auto& [k, j] : part.listing) ++part.start[k + 1];
    for (int k = 0; k < split; ++k) part.start[k + 1] += part.start[k];
    part.fixed_in.resize(part.listing.size());
    std::vector<int> next(part.start.begin(), part.start.end() - 1);
    for (const auto& [k, j] : part.listing) {
      part.fixed_in[next[k]++] = {reach(part.fixed[j], obstacle_sign), j};
    }
    // Each pixel's triangles farthest reaching first: a pass stops at the first behind a piece.
    for (int k = 0; k < split; ++k) {
      std::sort(part.fixed_in.begin() + part.start[k], part.fixed_in.begin() + part.start[k + 1],
                [](const Part::Listed& x, const Part::Listed& y) { return x.reach > y.reach; });
    }
  };
  Part pa, pb;
  prepare(a, -1.0, pa);  // a is the obstacle of b moving back
  prepare(b, 1.0, pb);
  std::vector<char> keep(split, 0);
  std::vector<int> seen;
  const auto pass = [&](const Part& mover, const Part& obstacle, double sign) {
    seen.assign(obstacle.fixed.size(), -1);
    for (int i = 0; i < static_cast<int>(mover.pieces.size()); ++i) {
      const FilterPiece& piece = mover.pieces[i];
      split_pixels_in(piece.lo, piece.hi, 0.0, [&](int k, int x, int y) {
        // An area's samples in a pixel its triangle does not meet are none: what they meet
        // ahead is found from the pixels they are in.
        if (piece.kind == FilterPiece::Kind::kArea && !SquareMeets(piece.sides, x, y)) return;
        // The obstacle wholly behind the piece, here and in the rest of the pixel's list.
        const double behind = -reach(piece, -sign);
        for (const auto& [ahead, j] : obstacle.FixedIn(k)) {
          if (ahead <= behind) break;
          if (seen[j] == i) continue;
          seen[j] = i;
          const FilterPiece& f = obstacle.fixed[j];
          // Apart across the direction: nothing to clip.
          if (piece.lo.x() > f.hi.x() || piece.hi.x() < f.lo.x() || piece.lo.y() > f.hi.y() ||
              piece.hi.y() < f.lo.y()) {
            continue;
          }
          const auto region = RegionAhead(piece, f, sign);
          if (region) {
            split_pixels_in(region->first, region->second, 0.0,
                            [&](int r, int, int) { keep[r] = 1; });
          }
        }
      });
    }
  };
  pass(pa, pb, 1.0);
  pass(pb, pa, -1.0);
  int kept = 0;
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      const int k = index_of[static_cast<std::size_t>(y) * mask.cols + x];
      if (k < 0) continue;
      if (keep[k]) {
        ++kept;
      } else {
        mask(y, x) = 0;
      }
    }
  }
  return kept;
}

namespace {

// Calls visit(sampled, lifted) for each of `part`'s triangles a sweep samples, with the corners
// of its sampled triangle moved in by the inset (lifted[0..2]): their hull holds every sample
// a sweep forms on it. Stops when visit returns false.
template <typename Visit>
void ForEachSamplePiece(const TriangleScene& part, double inset, Visit&& visit) {
  const auto vertices = part.vertices();
  for (const Triangle& t : part.triangles()) {
    const std::optional<SampledTriangle> sampled =
        SampledTriangleOf(vertices[t[0]], vertices[t[1]], vertices[t[2]], inset);
    if (!sampled) continue;
    const Vec3 lift = inset * sampled->inward;
    const Vec3 lifted[3] = {sampled->corner[0] + lift, sampled->corner[1] + lift,
                            sampled->corner[2] + lift};
    if (!visit(*sampled, lifted)) return;
  }
}

// Rounding for the separation proofs: Embree's rays are single precision, so a gap of a few
// ulps of the coordinates (and of the parts' size) proves nothing.
double SeparationMargin(const TriangleScene& a, const TriangleScene& b, double inset) {
  Bounds bounds = a.bounds();
  bounds.Extend(b.bounds());
  const double reach = std::max(bounds.min.cwiseAbs().maxCoeff(), bounds.max.cwiseAbs().maxCoeff());
  return 1e-5 * (bounds.diagonal() + reach) + 1e-3 * inset;
}

}  // namespace

bool PlaneSeparatesSweeps(const TriangleScene& a, const TriangleScene& b, const Vec3& direction,
                          double inset, const Vec3& normal) {
  if (normal.dot(direction) < 0) return false;
  // Along sign x the normal: the least of a part's vertices (its surface, which rays meet).
  const auto lowest = [&](const TriangleScene& part, double sign) {
    double least = std::numeric_limits<double>::infinity();
    for (const Vec3& p : part.vertices()) least = std::min(least, sign * p.dot(normal));
    return least;
  };
  // Whether every sample of `part` a sweep can cast from lies beyond `bound` along sign x the
  // normal: each within the hull of its sampled triangle's corners moved in by the inset, and
  // a small triangle's (its incentre) not where a sweep drops it.
  const auto beyond = [&](const TriangleScene& part, double bound, double sign) {
    bool all = true;
    ForEachSamplePiece(part, inset, [&](const SampledTriangle& sampled, const Vec3* lifted) {
      for (int i = 0; i < 3; ++i) {
        if (sign * lifted[i].dot(normal) > bound) continue;
        if (sampled.small && Discarded(part, lifted[i], sampled.inward, true, inset)) break;
        all = false;
        return false;
      }
      return true;
    });
    return all;
  };
  const double margin = SeparationMargin(a, b, inset);
  // a's samples beyond b's highest vertex, b's short of a's lowest.
  return beyond(a, -lowest(b, -1.0) + margin, 1.0) && beyond(b, -lowest(a, 1.0) + margin, -1.0);
}

namespace {

// A piece of a part across a direction, about a line along it: the least and greatest distance
// of its projection from the line, and its depths.
struct RadialExtent {
  double near = 0, far = 0, depth_lo = 0, depth_hi = 0;
  bool small = false;  // a sample piece of a triangle narrower than the inset: `point` alone
  Vec3 point = Vec3::Zero(), inward = Vec3::Zero();
};

RadialExtent RadialExtentOf(const Vec3* corner, const Vec3& centre, const Vec3& u, const Vec3& v,
                            const Vec3& direction) {
  Eigen::Vector2d p[3];
  RadialExtent e{0, 0, std::numeric_limits<double>::infinity(),
                 -std::numeric_limits<double>::infinity()};
  for (int i = 0; i < 3; ++i) {
    const Vec3 off = corner[i] - centre;
    p[i] = Eigen::Vector2d(off.dot(u), off.dot(v));
    e.far = std::max(e.far, p[i].norm());
    e.depth_lo = std::min(e.depth_lo, corner[i].dot(direction));
    e.depth_hi = std::max(e.depth_hi, corner[i].dot(direction));
  }
  // The triangle counter-clockwise, as DistanceOutside takes a polygon.
  if (Turn(p) < 0) std::swap(p[1], p[2]);
  e.near = DistanceOutside(p, Eigen::Vector2d::Zero());
  return e;
}

// Whether no ray along `sign` x the direction from a sample of `pieces` meets a triangle of
// `triangles`, split by the circle of `radius`: the pairs not apart across it need the
// triangle wholly behind the sample's start, or the sample one a sweep drops (`dropped`).
template <typename Dropped>
bool ApartOrBehind(std::span<const RadialExtent> pieces, std::span<const RadialExtent> triangles,
                   double radius, double sign, double margin, Dropped&& dropped) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // How far ahead (along the motion) the triangles not within the circle, not outside it,
  // and all of them reach; and how far back the pieces within, outside and across start.
  double reach_not_in = -kInf, reach_not_out = -kInf;
  for (const RadialExtent& t : triangles) {
    const double reach = sign > 0 ? t.depth_hi : -t.depth_lo;
    if (t.far > radius) reach_not_in = std::max(reach_not_in, reach);
    if (t.near < radius) reach_not_out = std::max(reach_not_out, reach);
  }
  const double reach_all = std::max(reach_not_in, reach_not_out);
  for (const RadialExtent& p : pieces) {
    const double start = sign > 0 ? p.depth_lo : -p.depth_hi;
    const double reach = p.far < radius - margin    ? reach_not_out
                         : p.near > radius + margin ? reach_not_in
                                                    : reach_all;
    if (!(reach < start - margin) && !(p.small && dropped(p))) return false;
  }
  return true;
}

}  // namespace

bool CircleSeparatesSweeps(const TriangleScene& a, const TriangleScene& b, const Vec3& direction,
                           double inset, const Vec3& centre) {
  Vec3 u, v;
  OrthonormalFrame(direction, u, v);
  // A part's samples (the sampled triangles' corners moved in by the inset, whose hull holds a
  // triangle's samples), and its triangles, about the line.
  const auto pieces_of = [&](const TriangleScene& part) {
    std::vector<RadialExtent> pieces;
    ForEachSamplePiece(part, inset, [&](const SampledTriangle& sampled, const Vec3* lifted) {
      RadialExtent piece = RadialExtentOf(lifted, centre, u, v, direction);
      piece.small = sampled.small;
      piece.point = lifted[0];
      piece.inward = sampled.inward;
      pieces.push_back(piece);
      return true;
    });
    return pieces;
  };
  const auto triangles_of = [&](const TriangleScene& part) {
    std::vector<RadialExtent> triangles;
    const auto vertices = part.vertices();
    for (const Triangle& t : part.triangles()) {
      const Vec3 corner[3] = {vertices[t[0]], vertices[t[1]], vertices[t[2]]};
      triangles.push_back(RadialExtentOf(corner, centre, u, v, direction));
    }
    return triangles;
  };
  const double margin = SeparationMargin(a, b, inset);
  const auto nearest = [](std::span<const RadialExtent> extents) {
    double least = std::numeric_limits<double>::infinity();
    for (const RadialExtent& e : extents) least = std::min(least, e.near);
    return least;
  };
  // One sweep proven by either circle: the other part's nearest approach (its elements all
  // outside or on it), or just inside the mover's (its samples all outside it).
  const auto proven = [&](const TriangleScene& mover, std::span<const RadialExtent> pieces,
                          std::span<const RadialExtent> triangles, double sign) {
    const auto dropped = [&](const RadialExtent& p) {
      return Discarded(mover, p.point, p.inward, true, inset);
    };
    return ApartOrBehind(pieces, triangles, nearest(triangles), sign, margin, dropped) ||
           ApartOrBehind(pieces, triangles, nearest(pieces) - 2 * margin, sign, margin, dropped);
  };
  // a's sweep first: when it is not proven, b's extents are not needed.
  return proven(a, pieces_of(a), triangles_of(b), 1.0) &&
         proven(b, pieces_of(b), triangles_of(a), -1.0);
}

namespace {

// The distance between segments p0 p1 and q0 q1 (Ericson, Real-Time Collision Detection,
// 5.1.9).
double SegmentDistance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a == 0 && e == 0) return r.norm();
  if (a == 0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e == 0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p0 + s * d1 - (q0 + t * d2)).norm();
}

// Whether the segment p0 p1 comes within `reach` of triangle (a, b, c): through it, or from an
// end to the triangle, or to one of its edges (where the nearest points of disjoint ones lie).
bool SegmentNearTriangle(const Vec3& p0, const Vec3& p1, const Vec3& a, const Vec3& b,
                         const Vec3& c, double reach) {
  const auto near_point = [&](const Vec3& p) {
    return (ClosestPointOnTriangle(p, a, b, c) - p).norm() <= reach;
  };
  if (near_point(p0) || near_point(p1)) return true;
  const Vec3 n = (b - a).cross(c - a);
  const double s0 = n.dot(p0 - a), s1 = n.dot(p1 - a);
  if ((s0 <= 0 && s1 >= 0) || (s0 >= 0 && s1 <= 0)) {
    // Where it crosses the triangle's plane (in it: the edges below decide).
    if (s0 != s1 && near_point(p0 + (s0 / (s0 - s1)) * (p1 - p0))) return true;
  }
  return SegmentDistance(p0, p1, a, b) <= reach || SegmentDistance(p0, p1, b, c) <= reach ||
         SegmentDistance(p0, p1, c, a) <= reach;
}

// Whether the sphere about a's box centre holding its vertices, swept along `direction`, stays
// farther than `clearance` from every triangle of b.
bool SweptSphereClears(const TriangleScene& a, const TriangleScene& b, const Vec3& direction,
                       double clearance) {
  if (a.vertices().empty() || b.vertices().empty()) return true;
  const Vec3& centre = a.bounding_sphere().centre;
  const double reach = a.bounding_sphere().radius + clearance;
  // The path starts at the centre: b within reach of it fails at once (a sphere about a part
  // that b sits in or beside), for one query rather than a pass over b.
  if (b.Closest(centre, reach).found) return false;
  // Past b's box along the direction by the reach, the centre's path is farther than that from
  // all of b.
  Vec3 far_corner;
  for (int k = 0; k < 3; ++k) {
    far_corner[k] = direction[k] > 0 ? b.bounds().max[k] : b.bounds().min[k];
  }
  const Vec3 end = centre + std::max(0.0, (far_corner - centre).dot(direction) + reach) * direction;
  const auto vertices = b.vertices();
  const auto spheres = b.triangle_spheres();
  const Vec3 path = end - centre;
  const double length2 = path.squaredNorm();
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    // First by the triangle's sphere: its centre's (squared) distance from the path.
    const Vec3 off = spheres[i].centre - centre;
    const double along = length2 > 0 ? std::clamp(off.dot(path) / length2, 0.0, 1.0) : 0.0;
    const double bound = reach + spheres[i].radius;
    if ((off - along * path).squaredNorm() > bound * bound) continue;
    const Triangle& t = b.triangles()[i];
    if (SegmentNearTriangle(centre, end, vertices[t[0]], vertices[t[1]], vertices[t[2]], reach)) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool SphereSeparatesSweeps(const TriangleScene& a, const TriangleScene& b, const Vec3& direction,
                           double inset) {
  const double clearance = inset + SeparationMargin(a, b, inset);
  // The smaller part's sphere first: the likelier to clear.
  const bool a_first = a.bounds().diagonal() <= b.bounds().diagonal();
  const auto a_clears = [&] { return SweptSphereClears(a, b, direction, clearance); };
  const auto b_clears = [&] { return SweptSphereClears(b, a, -direction, clearance); };
  return a_first ? a_clears() || b_clears() : b_clears() || a_clears();
}

std::optional<SweepHit> FirstSweepHit(const TriangleScene& a, const TriangleScene& b,
                                      const SweepRequest& request) {
  if (auto hit = AnySampleHits(a, b, request.direction, request)) return hit;
  // b's sample moving back along -d meets a at `point`: the same encounter seen from b.
  return AnySampleHits(b, a, -request.direction, request);
}

std::optional<SweepHit> ProbeSweepHit(const TriangleScene& a, const TriangleScene& b,
                                      const Vec3& direction, double inset,
                                      std::span<const std::uint32_t> triangles) {
  const auto vertices = a.vertices();
  for (std::uint32_t index : triangles) {
    const Triangle& t = a.triangles()[index];
    const std::optional<SampledTriangle> sampled =
        SampledTriangleOf(vertices[t[0]], vertices[t[1]], vertices[t[2]], inset);
    if (!sampled) continue;
    const Vec3 point = (sampled->corner[0] + sampled->corner[1] + sampled->corner[2]) / 3.0 +
                       inset * sampled->inward;
    if (auto hit = CastSample(a, b, direction, inset, point, sampled->inward, sampled->small)) {
      return hit;
    }
  }
  return std::nullopt;
}

bool SweepBlocked(const TriangleScene& a, const TriangleScene& b, const SweepRequest& request) {
  return FirstSweepHit(a, b, request).has_value();
}

bool RayBlocked(const TriangleScene& scene, const Vec3& point, const Vec3& direction,
                double length) {
  return scene.FirstHit(point, direction, 0.0, length).hit;
}

}  // namespace archimedes::kernels
