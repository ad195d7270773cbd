// An exact blocking check by projected-triangle clipping, apart from the removability stage (it
// shares none of its kernels: no rasters, no ray sweeps): a reference the tests hold the
// relation to, and the removability benchmark's second baseline.
//
// Part a moving along d hits part b iff some triangle of a and some triangle of b overlap, in
// their projections on the plane normal to d, in a region wider than `tol` where b lies more
// than `tol` ahead of a (narrower overlaps are two tessellations of one flush surface). The
// overlap is a convex polygon (a triangle clipped by a triangle) and the depth difference is
// affine on it, so its greatest value is at a vertex: the test is exact up to floating point
// (kernels/translation_gap.h clips and bins the triangles). Pairs whose projected bounds
// overlap are compared, each triangle of one against the other's in the grid cells it covers,
// stopping once both orders of the pair are blocked.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "archimedes/core/parallel.h"
#include "archimedes/kernels/directions.h"
#include "archimedes/kernels/translation_gap.h"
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

inline ExactRelation ExactClippingRelation(const Assembly& assembly,
                                           const std::vector<Vec3>& directions, double tol,
                                           ParallelContext& parallel) {
  ExactRelation out;
  out.directions = static_cast<int>(directions.size());
  out.parts = static_cast<int>(assembly.parts.size());
  const int n = out.parts;
  out.blocked.assign(static_cast<std::size_t>(out.directions) * n * n, 0);
  Bounds all;
  for (const Part& p : assembly.parts) all.Extend(p.mesh.bounds());
  const double scale = std::max(all.size().maxCoeff(), 1e-300);
  std::atomic<std::uint64_t> clipped{0};
  for (int d = 0; d < out.directions; ++d) {
    const Vec3 dir = directions[d].normalized();
    Vec3 u, v;
    kernels::OrthonormalFrame(dir, u, v);
    std::vector<kernels::ProjectedSurface> flat(n);
    parallel.ParallelFor(n, 1, [&](std::size_t begin, std::size_t end) {
      for (std::size_t p = begin; p < end; ++p) {
        const TriangleMesh& mesh = assembly.parts[p].mesh;
        flat[p] = kernels::ProjectSurface(mesh.vertices, mesh.triangles, dir, u, v, scale);
      }
    });
    std::vector<std::pair<int, int>> pairs;  // a < b, projections overlapping
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        if (flat[a].empty() || flat[b].empty()) continue;
        if (!kernels::BoxesApart(flat[a].lo, flat[a].hi, flat[b].lo, flat[b].hi, 0))
          pairs.emplace_back(a, b);
      }
    }
    parallel.ParallelFor(pairs.size(), 1, [&](std::size_t begin, std::size_t end) {
      std::vector<std::uint32_t> seen;
      std::uint32_t stamp = 0;
      std::uint64_t local = 0;
      for (std::size_t k = begin; k < end; ++k) {
        const auto [a, b] = pairs[k];
        const kernels::ProjectedSurface& fa = flat[a];
        const kernels::ProjectedSurface& fb = flat[b];
        // a along d can hit b only if b reaches ahead of a somewhere, and b along d a only if
        // a reaches ahead of b.
        const bool a_possible = fb.depth_hi > fa.depth_lo + tol;
        const bool b_possible = fa.depth_hi > fb.depth_lo + tol;
        bool a_hits_b = false, b_hits_a = false;
        seen.assign(fb.triangles.size(), 0);
        stamp = 0;
        for (const kernels::ProjectedTriangle& ta : fa.triangles) {
          if ((!a_possible || a_hits_b) && (!b_possible || b_hits_a)) break;
          if (kernels::BoxesApart(ta.lo, ta.hi, fb.lo, fb.hi, 0)) continue;
          kernels::ForEachTriangleNear(fb, ta.lo, ta.hi, seen, stamp, [&](std::uint32_t i) {
            const kernels::ProjectedTriangle& tb = fb.triangles[i];
            double least, most;
            if (kernels::BoxesApart(ta.lo, ta.hi, tb.lo, tb.hi, 0)) return;
            ++local;
            if (!kernels::OverlapGaps(ta, Eigen::Vector2d::Zero(), 0, tb, tol, least, most)) return;
            a_hits_b = a_hits_b || most > tol;
            b_hits_a = b_hits_a || least < -tol;
          });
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
