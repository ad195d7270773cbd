// An exact blocking check by projected-triangle clipping, written apart from the stage (it
// shares no kernel with it): a reference the tests hold the relation to, and the removability
// benchmark's second baseline.
//
// Part a moving along d hits part b iff some triangle of a and some triangle of b overlap, in
// their projections on the plane normal to d, in a region wider than `tol` where b lies more
// than `tol` ahead of a (narrower overlaps are two tessellations of one flush surface). The overlap
// is a convex polygon (a triangle clipped by a triangle), and the depth difference is affine on it,
// so its greatest value is at a vertex: the test is exact up to floating point. Per direction,
// every part's projected triangles are binned on a uniform grid; pairs whose projected bounds
// overlap are compared, each triangle of one against the other's triangles in the cells it covers,
// stopping once both orders of the pair are blocked.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <vector>

#include "archimedes/core/parallel.h"
#include "archimedes/kernels/directions.h"
#include "archimedes/model/assembly.h"

namespace archimedes::reference {

struct ExactRelation {
  int directions = 0, parts = 0;
  std::vector<std::uint8_t> blocked;  // [d][a][b]: a moving along d hits b
  std::uint64_t clipped = 0;          // triangle pairs clipped
  bool Get(int d, int a, int b) const {
    return blocked[(static_cast<std::size_t>(d) * parts + a) * parts + b] != 0;
  }
};

namespace exact_detail {

using Point = Eigen::Vector2d;

struct Flat {  // a triangle projected on the plane normal to d
  Point corner[3];
  double depth0, depth_x, depth_y;  // depth = depth0 + depth_x * x + depth_y * y
  Point lo, hi;
  double Depth(const Point& p) const { return depth0 + depth_x * p.x() + depth_y * p.y(); }
};

struct FlatPart {
  std::vector<Flat> flats;
  Point lo{1e300, 1e300}, hi{-1e300, -1e300};
  double depth_lo = 1e300, depth_hi = -1e300;
  // The grid: cells x cells over [lo, hi], each listing the flats whose bounds meet it.
  int cells = 1;
  Point cell_size{1, 1};
  std::vector<std::uint32_t> start, members;
};

inline FlatPart Project(const TriangleMesh& mesh, const Vec3& d, const Vec3& u, const Vec3& v,
                        double min_area) {
  FlatPart part;
  for (const Triangle& t : mesh.triangles) {
    Flat f;
    Eigen::Vector3d depth;
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = mesh.vertices[t[k]];
      f.corner[k] = Point(p.dot(u), p.dot(v));
      depth[k] = p.dot(d);
    }
    const Point e1 = f.corner[1] - f.corner[0], e2 = f.corner[2] - f.corner[0];
    const double twice = e1.x() * e2.y() - e1.y() * e2.x();
    if (std::abs(twice) <= 2 * min_area) continue;  // edge-on: no area of its own
    // The depth plane through the three corners.
    const double dz1 = depth[1] - depth[0], dz2 = depth[2] - depth[0];
    f.depth_x = (dz1 * e2.y() - dz2 * e1.y()) / twice;
    f.depth_y = (dz2 * e1.x() - dz1 * e2.x()) / twice;
    f.depth0 = depth[0] - f.depth_x * f.corner[0].x() - f.depth_y * f.corner[0].y();
    f.lo = f.corner[0].cwiseMin(f.corner[1]).cwiseMin(f.corner[2]);
    f.hi = f.corner[0].cwiseMax(f.corner[1]).cwiseMax(f.corner[2]);
    part.lo = part.lo.cwiseMin(f.lo);
    part.hi = part.hi.cwiseMax(f.hi);
    part.depth_lo = std::min(part.depth_lo, depth.minCoeff());
    part.depth_hi = std::max(part.depth_hi, depth.maxCoeff());
    part.flats.push_back(f);
  }
  if (part.flats.empty()) return part;
  part.cells =
      std::clamp(static_cast<int>(std::sqrt(static_cast<double>(part.flats.size()))), 1, 256);
  part.cell_size = ((part.hi - part.lo) / part.cells).cwiseMax(Point(1e-300, 1e-300));
  std::vector<std::uint32_t> count(static_cast<std::size_t>(part.cells) * part.cells + 1, 0);
  const auto range = [&](const Point& lo, const Point& hi, int& x0, int& y0, int& x1, int& y1) {
    x0 = std::clamp(static_cast<int>((lo.x() - part.lo.x()) / part.cell_size.x()), 0,
                    part.cells - 1);
    y0 = std::clamp(static_cast<int>((lo.y() - part.lo.y()) / part.cell_size.y()), 0,
                    part.cells - 1);
    x1 = std::clamp(static_cast<int>((hi.x() - part.lo.x()) / part.cell_size.x()), 0,
                    part.cells - 1);
    y1 = std::clamp(static_cast<int>((hi.y() - part.lo.y()) / part.cell_size.y()), 0,
                    part.cells - 1);
  };
  for (int pass = 0; pass < 2; ++pass) {
    for (std::uint32_t i = 0; i < part.flats.size(); ++i) {
      int x0, y0, x1, y1;
      range(part.flats[i].lo, part.flats[i].hi, x0, y0, x1, y1);
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          const std::size_t cell = static_cast<std::size_t>(y) * part.cells + x;
          if (pass == 0) {
            ++count[cell + 1];
          } else {
            part.members[count[cell]++] = i;
          }
        }
      }
    }
    if (pass == 0) {
      for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
      part.start = count;
      part.members.resize(count.back());
    }
  }
  return part;
}

// The part of `polygon` on the inner side of the line through p, q (inside = sign * cross > 0).
inline int Clip(const Point* in, int n, const Point& p, const Point& q, double sign, Point* out) {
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

// The overlap of two flats: whether it has more than `min_area`, and the greatest depth of b
// over a and of a over b on it.
inline bool Overlap(const Flat& a, const Flat& b, double min_area, double tol, double& b_ahead,
                    double& a_ahead) {
  Point buffer[2][12];
  int n = 3;
  std::copy(a.corner, a.corner + 3, buffer[0]);
  const Point e1 = b.corner[1] - b.corner[0], e2 = b.corner[2] - b.corner[0];
  const double sign = e1.x() * e2.y() - e1.y() * e2.x() > 0 ? 1.0 : -1.0;
  int from = 0;
  for (int k = 0; k < 3 && n > 0; ++k) {
    n = Clip(buffer[from], n, b.corner[k], b.corner[(k + 1) % 3], sign, buffer[1 - from]);
    from = 1 - from;
  }
  if (n < 3) return false;
  double twice = 0, perimeter = 0;
  for (int i = 0; i < n; ++i) {
    const Point& p = buffer[from][i];
    const Point& q = buffer[from][(i + 1) % n];
    twice += p.x() * q.y() - q.x() * p.y();
    perimeter += (q - p).norm();
  }
  // Thinner than the tolerance across (twice the area over the perimeter): two tessellations
  // of one flush surface, as a bolt in its hole, not an overlap.
  if (std::abs(twice) <= 2 * min_area || std::abs(twice) < tol * perimeter) return false;
  b_ahead = a_ahead = -1e300;
  for (int i = 0; i < n; ++i) {
    const double gap = b.Depth(buffer[from][i]) - a.Depth(buffer[from][i]);
    b_ahead = std::max(b_ahead, gap);
    a_ahead = std::max(a_ahead, -gap);
  }
  return true;
}

}  // namespace exact_detail

inline ExactRelation ExactClippingRelation(const Assembly& assembly,
                                           const std::vector<Vec3>& directions, double tol,
                                           ParallelContext& parallel) {
  using namespace exact_detail;
  ExactRelation out;
  out.directions = static_cast<int>(directions.size());
  out.parts = static_cast<int>(assembly.parts.size());
  const int n = out.parts;
  out.blocked.assign(static_cast<std::size_t>(out.directions) * n * n, 0);
  Bounds all;
  for (const Part& p : assembly.parts) all.Extend(p.mesh.bounds());
  const double scale = std::max(all.size().maxCoeff(), 1e-300);
  const double min_area = 1e-12 * scale * scale;
  std::atomic<std::uint64_t> clipped{0};
  for (int d = 0; d < out.directions; ++d) {
    const Vec3 dir = directions[d].normalized();
    Vec3 u, v;
    kernels::OrthonormalFrame(dir, u, v);
    std::vector<FlatPart> flat(n);
    parallel.ParallelFor(n, 1, [&](std::size_t begin, std::size_t end) {
      for (std::size_t p = begin; p < end; ++p)
        flat[p] = Project(assembly.parts[p].mesh, dir, u, v, min_area);
    });
    std::vector<std::pair<int, int>> pairs;  // a < b, projections overlapping
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        const FlatPart& fa = flat[a];
        const FlatPart& fb = flat[b];
        if (fa.flats.empty() || fb.flats.empty()) continue;
        if ((fa.hi.array() <= fb.lo.array()).any() || (fb.hi.array() <= fa.lo.array()).any())
          continue;
        pairs.emplace_back(a, b);
      }
    }
    parallel.ParallelFor(pairs.size(), 1, [&](std::size_t begin, std::size_t end) {
      std::vector<std::uint32_t> seen;
      std::uint32_t stamp = 0;
      std::uint64_t local = 0;
      for (std::size_t k = begin; k < end; ++k) {
        const auto [a, b] = pairs[k];
        const FlatPart& fa = flat[a];
        const FlatPart& fb = flat[b];
        // a along d can hit b only if b reaches ahead of a somewhere, and b along d a only if
        // a reaches ahead of b.
        const bool a_possible = fb.depth_hi > fa.depth_lo + tol;
        const bool b_possible = fa.depth_hi > fb.depth_lo + tol;
        bool a_hits_b = false, b_hits_a = false;
        seen.assign(fb.flats.size(), 0);
        stamp = 0;
        for (const Flat& ta : fa.flats) {
          if ((!a_possible || a_hits_b) && (!b_possible || b_hits_a)) break;
          if ((ta.hi.array() <= fb.lo.array()).any() || (fb.hi.array() <= ta.lo.array()).any())
            continue;
          ++stamp;
          const int x0 = std::clamp(static_cast<int>((ta.lo.x() - fb.lo.x()) / fb.cell_size.x()), 0,
                                    fb.cells - 1);
          const int y0 = std::clamp(static_cast<int>((ta.lo.y() - fb.lo.y()) / fb.cell_size.y()), 0,
                                    fb.cells - 1);
          const int x1 = std::clamp(static_cast<int>((ta.hi.x() - fb.lo.x()) / fb.cell_size.x()), 0,
                                    fb.cells - 1);
          const int y1 = std::clamp(static_cast<int>((ta.hi.y() - fb.lo.y()) / fb.cell_size.y()), 0,
                                    fb.cells - 1);
          for (int y = y0; y <= y1; ++y) {
            for (int x = x0; x <= x1; ++x) {
              const std::size_t cell = static_cast<std::size_t>(y) * fb.cells + x;
              for (std::uint32_t m = fb.start[cell]; m < fb.start[cell + 1]; ++m) {
                const std::uint32_t i = fb.members[m];
                if (seen[i] == stamp) continue;
                seen[i] = stamp;
                const Flat& tb = fb.flats[i];
                if ((ta.hi.array() <= tb.lo.array()).any() ||
                    (tb.hi.array() <= ta.lo.array()).any())
                  continue;
                double b_ahead, a_ahead;
                ++local;
                if (!Overlap(ta, tb, min_area, tol, b_ahead, a_ahead)) continue;
                a_hits_b = a_hits_b || b_ahead > tol;
                b_hits_a = b_hits_a || a_ahead > tol;
              }
            }
          }
        }
        if (a_hits_b) out.blocked[(static_cast<std::size_t>(d) * n + a) * n + b] = 1;
        if (b_hits_a) out.blocked[(static_cast<std::size_t>(d) * n + b) * n + a] = 1;
      }
      clipped += local;
    });
  }
  out.clipped = clipped.load();
  return out;
}

}  // namespace archimedes::reference
