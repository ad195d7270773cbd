#include "archimedes/kernels/polygon.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace archimedes::kernels {

namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

}  // namespace

std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points) {
  // Akl-Toussaint: points strictly inside the polygon of the extremes along x, y, x + y and
  // x - y are no corners of the hull, so they are dropped before the sort (a part's projected
  // vertices are mostly such; the hull is the same).
  if (points.size() > 64) {
    std::size_t extreme[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    // Counter-clockwise from the leftmost: min x, min x+y, min y, max x-y, max x, max x+y,
    // max y, min x-y; each as a key to minimise (the first of equals kept).
    const auto keys = [](const Eigen::Vector2d& q) {
      return std::array<double, 8>{q.x(),  q.x() + q.y(),  q.y(),  q.y() - q.x(),
                                   -q.x(), -q.x() - q.y(), -q.y(), q.x() - q.y()};
    };
    std::array<double, 8> least = keys(points[0]);
    for (std::size_t i = 1; i < points.size(); ++i) {
      const std::array<double, 8> k = keys(points[i]);
      for (int j = 0; j < 8; ++j) {
        if (k[j] < least[j]) {
          least[j] = k[j];
          extreme[j] = i;
        }
      }
    }
    std::vector<Eigen::Vector2d> ring;
    for (std::size_t e : extreme) {
      if (ring.empty() || points[e] != ring.back()) ring.push_back(points[e]);
    }
    while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
    if (ring.size() >= 3) {
      const double span = std::max(points[extreme[4]].x() - points[extreme[0]].x(),
                                   points[extreme[6]].y() - points[extreme[2]].y());
      const double margin = 1e-9 * span * span;
      // The ring's edges, listed once rather than indexed round the ring for every point.
      struct Edge {
        Eigen::Vector2d o, a;
      };
      std::vector<Edge> edges;
      for (std::size_t i = 0; i < ring.size(); ++i)
        edges.push_back({ring[i], ring[(i + 1) % ring.size()]});
      const auto strictly_inside = [&](const Eigen::Vector2d& q) {
        for (const Edge& e : edges) {
          if (!(Cross(e.o, e.a, q) > margin)) return false;
        }
        return true;
      };
      points.erase(std::remove_if(points.begin(), points.end(), strictly_inside), points.end());
    }
  }
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && Cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

double DistanceOutside(std::span<const Eigen::Vector2d> hull, const Eigen::Vector2d& point) {
  if (hull.empty()) return std::numeric_limits<double>::infinity();
  if (hull.size() == 1) return (hull[0] - point).norm();
  // Inside: left of or on every edge, and strictly left of one (a point on the line of a
  // polygon with no area is not inside it: its distance is to the segments).
  bool inside = hull.size() >= 3, left_of_one = false;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    const double turn = Cross(a, b, point);
    if (turn < 0) inside = false;
    left_of_one = left_of_one || turn > 0;
    const Eigen::Vector2d ab = b - a;
    const double t =
        ab.squaredNorm() > 0 ? std::clamp((point - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    nearest = std::min(nearest, (a + t * ab - point).norm());
  }
  return inside && left_of_one ? 0.0 : nearest;
}

double Turn(const Eigen::Vector2d* corner) {
  return (corner[1] - corner[0]).x() * (corner[2] - corner[0]).y() -
         (corner[2] - corner[0]).x() * (corner[1] - corner[0]).y();
}

void ClipPolygon(SmallPolygon& polygon, const Affine2& f) {
  SmallPolygon out;
  for (int i = 0; i < polygon.size; ++i) {
    const Eigen::Vector2d& p = polygon.vertex[i];
    const Eigen::Vector2d& q = polygon.vertex[(i + 1) % polygon.size];
    const double fp = f(p), fq = f(q);
    if (fp >= 0 && out.size < SmallPolygon::kMost) out.vertex[out.size++] = p;
    if ((fp >= 0) != (fq >= 0) && out.size < SmallPolygon::kMost) {
      out.vertex[out.size++] = p + (q - p) * (fp / (fp - fq));
    }
  }
  polygon = out;
}

double PolygonArea(const SmallPolygon& polygon) {
  double twice = 0;
  for (int i = 0; i < polygon.size; ++i) {
    const Eigen::Vector2d& p = polygon.vertex[i];
    const Eigen::Vector2d& q = polygon.vertex[(i + 1) % polygon.size];
    twice += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * std::abs(twice);
}

Eigen::Vector2d PolygonCentroid(const SmallPolygon& polygon) {
  double twice = 0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int i = 0; i < polygon.size; ++i) {
    const Eigen::Vector2d& p = polygon.vertex[i];
    const Eigen::Vector2d& q = polygon.vertex[(i + 1) % polygon.size];
    const double cross = p.x() * q.y() - q.x() * p.y();
    twice += cross;
    sum += (p + q) * cross;
  }
  return sum / (3 * twice);
}

std::array<Affine2, 3> InnerSides(const Eigen::Vector2d* corner) {
  const double sign = Turn(corner) > 0 ? 1.0 : -1.0;
  std::array<Affine2, 3> sides;
  for (int e = 0; e < 3; ++e) {
    // In scalars: an Eigen 2-vector built from two stores and read back as one stalls here.
    const double ex = corner[(e + 1) % 3].x() - corner[e].x();
    const double ey = corner[(e + 1) % 3].y() - corner[e].y();
    const double nx = -sign * ey, ny = sign * ex;
    sides[e] = {-(nx * corner[e].x() + ny * corner[e].y()), nx, ny};
  }
  return sides;
}

}  // namespace archimedes::kernels
