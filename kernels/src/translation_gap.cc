#include "archimedes/kernels/translation_gap.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace archimedes::kernels {
namespace {

using Point = Eigen::Vector2d;

// The part of the convex polygon `in` on the inner side of the line p -> q (inner: sign *
// cross > 0), into `out`; returns its size.
int ClipByLine(const Point* in, int n, const Point& p, const Point& q, double sign, Point* out) {
  const Point e = q - p;
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const Point& a = in[i];
    const Point& b = in[(i + 1) % n];
    const double fa = sign * (e.x() * (a.y() - p.y()) - e.y() * (a.x() - p.x()));
    const double fb = sign * (e.x() * (b.y() - p.y()) - e.y() * (b.x() - p.x()));
    if (fa >= 0) out[m++] = a;
    if ((fa >= 0) != (fb >= 0)) out[m++] = a + (b - a) * (fa / (fa - fb));
  }
  return m;
}

}  // namespace

ProjectedSurface ProjectSurface(std::span<const Vec3> vertices, std::span<const Triangle> triangles,
                                const Vec3& d, const Vec3& u, const Vec3& v, double scale) {
  ProjectedSurface s;
  // Outward or inward wound: the signed volume says which, so that "facing d" means outward.
  double volume = 0;
  for (const Triangle& t : triangles)
    volume += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
  const double outward = volume >= 0 ? 1.0 : -1.0;
  const double min_area = 1e-12 * scale * scale;
  s.lo = Point::Constant(std::numeric_limits<double>::infinity());
  s.hi = -s.lo;
  s.depth_lo = std::numeric_limits<double>::infinity();
  s.depth_hi = -s.depth_lo;
  for (const Triangle& t : triangles) {
    const Vec3& a = vertices[t[0]];
    const Vec3& b = vertices[t[1]];
    const Vec3& c = vertices[t[2]];
    ProjectedTriangle p;
    const double depth[3] = {a.dot(d), b.dot(d), c.dot(d)};
    p.corner[0] = Point(a.dot(u), a.dot(v));
    p.corner[1] = Point(b.dot(u), b.dot(v));
    p.corner[2] = Point(c.dot(u), c.dot(v));
    const Point e1 = p.corner[1] - p.corner[0], e2 = p.corner[2] - p.corner[0];
    const double twice = e1.x() * e2.y() - e1.y() * e2.x();
    if (std::abs(twice) <= 2 * min_area) continue;
    // Whether its outward normal points along d.
    p.facing_d = outward * (b - a).cross(c - a).dot(d) > 0;
    const double dz1 = depth[1] - depth[0], dz2 = depth[2] - depth[0];
    p.depth_x = (dz1 * e2.y() - dz2 * e1.y()) / twice;
    p.depth_y = (dz2 * e1.x() - dz1 * e2.x()) / twice;
    p.depth0 = depth[0] - p.depth_x * p.corner[0].x() - p.depth_y * p.corner[0].y();
    p.lo = p.corner[0].cwiseMin(p.corner[1]).cwiseMin(p.corner[2]);
    p.hi = p.corner[0].cwiseMax(p.corner[1]).cwiseMax(p.corner[2]);
    s.lo = s.lo.cwiseMin(p.lo);
    s.hi = s.hi.cwiseMax(p.hi);
    s.depth_lo = std::min({s.depth_lo, depth[0], depth[1], depth[2]});
    s.depth_hi = std::max({s.depth_hi, depth[0], depth[1], depth[2]});
    const double spread =
        std::max({depth[0], depth[1], depth[2]}) - std::min({depth[0], depth[1], depth[2]});
    if (spread <= 1e-9 * scale) s.face_depths.push_back(depth[0]);
    s.triangles.push_back(p);
  }
  std::sort(s.face_depths.begin(), s.face_depths.end());
  s.face_depths.erase(std::unique(s.face_depths.begin(), s.face_depths.end(),
                                  [&](double x, double y) { return y - x <= 1e-9 * scale; }),
                      s.face_depths.end());
  if (s.triangles.empty()) return s;
  s.cells =
      std::clamp(static_cast<int>(std::sqrt(static_cast<double>(s.triangles.size()))), 1, 256);
  s.cell = ((s.hi - s.lo) / s.cells).cwiseMax(Point::Constant(1e-300));
  std::vector<std::uint32_t> count(static_cast<std::size_t>(s.cells) * s.cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::uint32_t i = 0; i < s.triangles.size(); ++i) {
      const ProjectedTriangle& p = s.triangles[i];
      const int x0 =
          std::clamp(static_cast<int>((p.lo.x() - s.lo.x()) / s.cell.x()), 0, s.cells - 1);
      const int y0 =
          std::clamp(static_cast<int>((p.lo.y() - s.lo.y()) / s.cell.y()), 0, s.cells - 1);
      const int x1 =
          std::clamp(static_cast<int>((p.hi.x() - s.lo.x()) / s.cell.x()), 0, s.cells - 1);
      const int y1 =
          std::clamp(static_cast<int>((p.hi.y() - s.lo.y()) / s.cell.y()), 0, s.cells - 1);
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          const std::size_t cell = static_cast<std::size_t>(y) * s.cells + x;
          if (pass == 0) {
            ++count[cell + 1];
          } else {
            s.members[count[cell]++] = i;
          }
        }
      }
    }
    if (pass == 0) {
      for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
      s.start = count;
      s.members.resize(count.back());
    }
  }
  return s;
}

bool OverlapGaps(const ProjectedTriangle& a, const Eigen::Vector2d& shift, double lift,
                 const ProjectedTriangle& b, double tol, double& least, double& most) {
  // a's triangle, displaced, clipped by b's three sides.
  Point buffer[2][12];
  int n = 3, from = 0;
  for (int k = 0; k < 3; ++k) buffer[0][k] = a.corner[k] + shift;
  const Point e1 = b.corner[1] - b.corner[0], e2 = b.corner[2] - b.corner[0];
  const double sign = e1.x() * e2.y() - e1.y() * e2.x() > 0 ? 1.0 : -1.0;
  for (int k = 0; k < 3 && n >= 3; ++k) {
    n = ClipByLine(buffer[from], n, b.corner[k], b.corner[(k + 1) % 3], sign, buffer[1 - from]);
    from = 1 - from;
  }
  if (n < 3) return false;
  // Twice the area (about the first vertex: from the origin, a point-sized polygon's terms
  // cancel to rounding noise far larger than its area) and the perimeter.
  double twice = 0, perimeter = 0;
  const Point& origin = buffer[from][0];
  for (int k = 0; k < n; ++k) {
    const Point p = buffer[from][k] - origin;
    const Point q = buffer[from][(k + 1) % n] - origin;
    twice += p.x() * q.y() - q.x() * p.y();
    perimeter += (q - p).norm();
  }
  if (!(std::abs(twice) > tol * perimeter) || perimeter <= 0) return false;
  least = std::numeric_limits<double>::infinity();
  most = -least;
  for (int k = 0; k < n; ++k) {
    const Point& p = buffer[from][k];
    const double gap = b.Depth(p) - (a.Depth(p - shift) + lift);
    least = std::min(least, gap);
    most = std::max(most, gap);
  }
  return true;
}

double ContactDistance(const ProjectedSurface& moving, const Eigen::Vector3d& offset,
                       const ProjectedSurface& still, double tol) {
  constexpr double kNever = std::numeric_limits<double>::infinity();
  if (moving.empty() || still.empty()) return kNever;
  const Point shift(offset.x(), offset.y());
  const double lift = offset.z();
  if (BoxesApart(moving.lo + shift, moving.hi + shift, still.lo, still.hi, tol)) return kNever;
  if (still.depth_hi < moving.depth_lo + lift - tol) return kNever;  // all of it behind
  double best = kNever;
  std::vector<std::uint32_t> seen(still.triangles.size(), 0);
  std::uint32_t stamp = 0;
  for (const ProjectedTriangle& ta : moving.triangles) {
    // Only the mover's faces that face along d and the other's that face against it can meet.
    if (!ta.facing_d) continue;
    const Point lo = ta.lo + shift, hi = ta.hi + shift;
    if (BoxesApart(lo, hi, still.lo, still.hi, tol)) continue;
    ForEachTriangleNear(still, lo, hi, seen, stamp, [&](std::uint32_t i) {
      const ProjectedTriangle& tb = still.triangles[i];
      double least, most;
      if (best == 0 || tb.facing_d || BoxesApart(lo, hi, tb.lo, tb.hi, tol) ||
          !OverlapGaps(ta, shift, lift, tb, tol, least, most)) {
        return;
      }
      if (most < -tol) return;                          // the other's face lies behind
      best = least <= tol ? 0 : std::min(best, least);  // touching ahead, or crossing: no move
    });
    if (best == 0) return 0;
  }
  return best;
}

}  // namespace archimedes::kernels
