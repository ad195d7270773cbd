#include "archimedes/blocking/removability.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <set>
#include <span>
#include <stdexcept>
#include <unordered_map>

#include "archimedes/core/error.h"
#include "archimedes/kernels/depth_raster.h"
#include "archimedes/kernels/directions.h"
#include "archimedes/kernels/embree_scene.h"
#include "archimedes/kernels/ray_sweep.h"
#include "archimedes/model/translated_pairs.h"

namespace archimedes {

namespace {

using kernels::RasterVerdict;

// Pairs (a < b) whose bounds, inflated by `margin`, overlap; sorted.
std::vector<std::pair<int, int>> NearPairs(const std::vector<Part>& parts, double margin) {
  std::vector<int> order(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int x, int y) {
    return parts[x].bounds.min.x() < parts[y].bounds.min.x() ||
           (parts[x].bounds.min.x() == parts[y].bounds.min.x() && x < y);
  });
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Bounds& bi = parts[order[i]].bounds;
    for (std::size_t j = i + 1; j < order.size(); ++j) {
      const Bounds& bj = parts[order[j]].bounds;
      if (bj.min.x() > bi.max.x() + 2 * margin) break;
      if (bi.Overlaps(bj, 2 * margin)) {
        pairs.emplace_back(std::min(order[i], order[j]), std::max(order[i], order[j]));
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// A footprint's rectangle in a direction's plane, world units (empty: no footprint).
struct WorldRect {
  double u0 = 0, v0 = 0, u1 = 0, v1 = 0;
  bool empty() const { return !(u1 > u0 && v1 > v0); }
};

// Pairs whose footprints' rectangles overlap in one direction's plane; sorted.
std::vector<std::pair<int, int>> OverlappingFootprints(std::span<const WorldRect> rects) {
  std::vector<int> order;
  for (std::size_t i = 0; i < rects.size(); ++i) {
    if (!rects[i].empty()) order.push_back(static_cast<int>(i));
  }
  std::sort(order.begin(), order.end(), [&](int x, int y) {
    return rects[x].u0 < rects[y].u0 || (rects[x].u0 == rects[y].u0 && x < y);
  });
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const WorldRect& a = rects[order[i]];
    for (std::size_t j = i + 1; j < order.size(); ++j) {
      const WorldRect& b = rects[order[j]];
      if (b.u0 >= a.u1) break;
      if (b.v0 < a.v1 && a.v0 < b.v1) {
        pairs.emplace_back(std::min(order[i], order[j]), std::max(order[i], order[j]));
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

struct FitRule {
  std::vector<Vec3> removal;  // directions in which part_a may leave part_b
};

}  // namespace

DirectionSpec DirectionSpec::Parse(const std::string& text) {
  if (text == "axes") return {Kind::kAxes, 0};
  if (text == "default") return {Kind::kDefault, 0};
  int n = 0;
  std::size_t used = 0;
  try {
    n = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || used == 0 || n < 1 || n > 100000) {
    throw InputError("--directions", 0,
                     fmt::format("'{}' is not axes, default, or a number of extra directions "
                                 "from 1 to 100000",
                                 text));
  }
  return {Kind::kFibonacci, n};
}

std::string DirectionSpec::ToString() const {
  switch (kind) {
    case Kind::kAxes: return "axes";
    case Kind::kDefault: return "default";
    case Kind::kFibonacci: return std::to_string(count);
  }
  return "default";
}

const char* DirectionOriginName(DirectionOrigin origin) {
  switch (origin) {
    case DirectionOrigin::kAxis: return "axis";
    case DirectionOrigin::kNeighbourhood: return "neighbourhood";
    case DirectionOrigin::kContact: return "contact";
    case DirectionOrigin::kDeclared: return "declared";
    case DirectionOrigin::kFibonacci: return "fibonacci";
  }
  return "?";
}

RasterLevels MakeRasterLevels(const Assembly& assembly, const RemovabilityOptions& options) {
  RasterLevels levels;
  const int n = static_cast<int>(assembly.parts.size());
  if (n == 0) return levels;
  std::vector<double> own(n);
  for (int p = 0; p < n; ++p) {
    own[p] = std::max(assembly.parts[p].bounds.diagonal() / std::max(4, options.part_resolution),
                      0.5 * options.PartTolerance(p));
  }
  // Levels step by 4 from the median part's pixel, each part on the nearest (its pixel within
  // a factor 2 of its own): parts of like size share the median's pixel, as one pixel for
  // the whole model would give them, and only much bigger or smaller ones leave it. Frames
  // span the whole assembly: at most 2^24 pixels across it.
  std::vector<double> sorted = own;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const double median = sorted[n / 2] > 0 ? sorted[n / 2] : 1.0;
  const double finest = assembly.bounds().diagonal() / (1 << 24);
  std::vector<int> step(n);
  for (int p = 0; p < n; ++p) {
    step[p] =
        static_cast<int>(std::lround(std::log(std::max(own[p], finest) / median) / std::log(4.0)));
    while (median * std::pow(4.0, step[p]) < finest) ++step[p];
  }
  const int lowest = *std::min_element(step.begin(), step.end());
  levels.base = median * std::pow(4.0, lowest);
  levels.level.resize(n);
  for (int p = 0; p < n; ++p) levels.level[p] = step[p] - lowest;
  return levels;
}

int RasterLevels::Levels() const {
  return level.empty() ? 0 : 1 + *std::max_element(level.begin(), level.end());
}

int RasterMargin(double tolerance, double pixel) {
  return std::max(1, static_cast<int>(std::ceil(tolerance / pixel)));
}

kernels::SweepRequest SettlingSweep(double tolerance, double pixel) {
  kernels::SweepRequest sweep;
  // Deeper than the tessellation deviation (at most half the tolerance) on either side.
  sweep.inset = 0.75 * tolerance;
  sweep.spacing = 2 * pixel;
  return sweep;
}

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Declared fits, keyed (mover, fixed): the directions in which the mover may leave.
using FitRules = std::map<std::pair<int, int>, FitRule>;

// The parts whose contacts and tests a translated copy can take: one shape up to a
// translation, of equal raster level and tolerance, with the same exact surfaces placed alike
// on the shape. A pair's contacts and tests depend on nothing else.
TranslatedPairs PairsAlike(const Assembly& assembly, const RemovabilityOptions& options,
                           const RasterLevels& levels) {
  return TranslatedPairs(
      assembly.parts, options.share_translated_pairs, [&](int p, const TranslatedPairs& placed) {
        const TriangleMesh& mesh = assembly.parts[p].mesh;
        std::vector<double> traits{static_cast<double>(levels.level[p]), options.PartTolerance(p)};
        traits.insert(traits.end(), mesh.triangle_surface.begin(), mesh.triangle_surface.end());
        for (const AnalyticSurface& f : mesh.surfaces) {
          const Vec3 origin = placed.OnGrid(p, f.origin);
          traits.insert(traits.end(), {static_cast<double>(f.kind), origin.x(), origin.y(),
                                       origin.z(), f.axis.x(), f.axis.y(), f.axis.z(), f.radius,
                                       f.minor_radius, f.half_angle});
        }
        return traits;
      });
}

// A pair test's inputs up to a translation: the pair's placement and which movers are open.
struct TestKey {
  TranslatedPairs::Key pair;
  bool test_a = false, test_b = false;
  bool operator==(const TestKey&) const = default;
};
struct TestKeyHash {
  std::size_t operator()(const TestKey& k) const {
    return TranslatedPairs::KeyHash()(k.pair) * 4 + (k.test_a ? 2 : 0) + (k.test_b ? 1 : 0);
  }
};

// Contacts of every pair whose bounds come within the tolerance; the liaison graph gets the
// pairs with contacts.
void FindAllContacts(const std::vector<Part>& parts, const std::vector<std::pair<int, int>>& near,
                     const PartScenes& scenes, const RemovabilityOptions& options,
                     const TranslatedPairs& alike, ParallelContext& parallel,
                     RemovabilityResult& result, std::set<std::pair<int, int>>& liaisons) {
  // The pairs searched, and the copies that take a searched pair's contacts moved.
  const std::vector<std::size_t> source =
      FirstAlike(alike, near.size(), [&](std::size_t i) { return near[i]; });
  std::vector<std::size_t> searched;
  for (std::size_t i = 0; i < near.size(); ++i) {
    if (source[i] == i) searched.push_back(i);
  }
  std::vector<kernels::PairContacts> found(near.size());
  parallel.ParallelFor(searched.size(), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t s = begin; s < end; ++s) {
      const std::size_t i = searched[s];
      const auto [a, b] = near[i];
      kernels::ContactRequest request;
      request.tolerance = options.PairTolerance(a, b);
      // The exact surfaces, when both meshes carry them for every triangle.
      const TriangleMesh &ma = parts[a].mesh, &mb = parts[b].mesh;
      if (ma.triangle_surface.size() == ma.triangles.size() &&
          mb.triangle_surface.size() == mb.triangles.size()) {
        request.surfaces_a = ma.surfaces;
        request.surfaces_b = mb.surfaces;
        request.surface_of_a = ma.triangle_surface;
        request.surface_of_b = mb.triangle_surface;
      }
      found[i] = kernels::FindContacts(*scenes[a], *scenes[b], request);
    }
  });
  result.stats.shared_contact_pairs = near.size() - searched.size();
  for (std::size_t i = 0; i < near.size(); ++i) {
    for (kernels::ContactPatch patch : found[source[i]].patches) {
      if (source[i] != i)
        kernels::TranslatePatch(patch, alike.Shift(near[source[i]].first, near[i].first));
      result.contacts.push_back(Contact{near[i].first, near[i].second, std::move(patch)});
    }
    if (!found[source[i]].empty()) liaisons.insert(near[i]);
  }
}

// Explicit instances always apply; "every instance" names apply to the pairs that are near
// each other (the seed: all instances of contacts between the named parts).
void AddFitRule(const ResolvedFit& fit, FitRules& fits) {
  // a approaches b along d: in disassembly a leaves b along -d, and b leaves a along +d; but
  // a thread's b is in place first (a nut goes onto its bolt, never the bolt into a loose
  // nut), so b never leaves a while a is on it.
  fits[{fit.part_a, fit.part_b}].removal.push_back(-fit.direction);
  FitRule& reverse = fits[{fit.part_b, fit.part_a}];
  if (fit.kind != FitKind::kThreaded) reverse.removal.push_back(fit.direction);
}

FitRules DeclaredFits(const Assembly& assembly, const std::vector<std::pair<int, int>>& near,
                      std::set<std::pair<int, int>>& liaisons) {
  FitRules fits;
  for (const ResolvedFit& fit : assembly.declarations.fits) {
    const std::pair<int, int> pair{std::min(fit.part_a, fit.part_b), std::max(fit.part_a, fit.part_b)};
    if (fit.from_bare_name && !std::binary_search(near.begin(), near.end(), pair)) continue;
    AddFitRule(fit, fits);
    liaisons.insert(pair);
  }
  return fits;
}

void BuildDirections(const Assembly& assembly, const RemovabilityOptions& options,
                     RemovabilityResult& result) {
  const auto add = [&](std::span<const Vec3> candidates, DirectionOrigin origin) {
    kernels::AppendDistinct(result.directions, candidates, options.direction_angle);
    result.direction_origins.resize(result.directions.size(), origin);
  };
  if (options.directions.kind == DirectionSpec::Kind::kAxes) {
    add(kernels::AxisDirections(), DirectionOrigin::kAxis);
    return;
  }
  const auto neighbourhood = kernels::NeighbourhoodDirections();
  add(std::span(neighbourhood).first(6), DirectionOrigin::kAxis);
  add(std::span(neighbourhood).subspan(6), DirectionOrigin::kNeighbourhood);
  std::vector<Vec3> derived;
  for (const Contact& c : result.contacts) {
    const auto& p = c.patch;
    if ((p.kind_a == kernels::SurfaceKind::kPlane || p.kind_b == kernels::SurfaceKind::kPlane) &&
        !p.normal.isZero()) {
      derived.push_back(p.normal);
      derived.push_back(-p.normal);
    }
    if (!p.axis.isZero()) {
      derived.push_back(p.axis);
      derived.push_back(-p.axis);
    }
  }
  add(derived, DirectionOrigin::kContact);
  std::vector<Vec3> declared;
  for (const ResolvedFit& f : assembly.declarations.fits) {
    declared.push_back(f.direction);
    declared.push_back(-f.direction);
  }
  for (const ResolvedTool& t : assembly.declarations.tools) {
    declared.push_back(t.direction);
    declared.push_back(-t.direction);
  }
  add(declared, DirectionOrigin::kDeclared);
  if (options.directions.kind == DirectionSpec::Kind::kFibonacci) {
    add(kernels::FibonacciDirections(options.directions.count), DirectionOrigin::kFibonacci);
  }
}

struct PairSettlement {
  bool a_blocked = false, b_blocked = false, ambiguous = false;
  BlockingWitness a_witness, b_witness;  // with a block, when asked for
  bool a_by_raster = false;  // a's witness is a raster pixel's (the mover's point on its line)
  // The raster left it open and it was settled without a ray: by a contact's plane or axis
  // alone, or by a bounding sphere too.
  bool by_contacts = false, by_spheres = false;
  int partial_pixels = 0, split_pixels = 0;  // of the sub-pixel settling (RemovabilityStats)
};

BlockingWitness RasterWitnessAt(const kernels::RasterFrame& f, const kernels::RasterWitness& w) {
  BlockingWitness out;
  out.reason = BlockingWitness::Reason::kCollision;
  out.point = (f.u_origin + (w.x + 0.5) * f.pixel) * f.u + (f.v_origin + (w.y + 0.5) * f.pixel) * f.v +
              static_cast<double>(w.mover_depth) * f.direction;
  out.depth = w.lead;
  return out;
}

// Whether a part's footprint covers the frame pixel (x, y) to its four corners.
bool CoversPixel(const kernels::DepthImage& image, int x, int y) {
  const int ix = x - image.x0, iy = y - image.y0;
  if (ix < 0 || iy < 0 || ix >= image.cols() || iy >= image.rows()) return false;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  return image.front_corner(iy, ix) < kInf && image.front_corner(iy, ix + 1) < kInf &&
         image.front_corner(iy + 1, ix) < kInf && image.front_corner(iy + 1, ix + 1) < kInf;
}

// Sub-pixel cells per pixel side for a settling sweep: cells of at most sqrt(2) tolerances,
// so that a collision wider than twice the tolerance (it holds a disc of that diameter) holds
// a cell's centre, for pixels up to 90 tolerances (the raster's are rarely larger).
int CellsPerPixel(double pixel, double tol) {
  constexpr int kMostCells = 64;
  return std::clamp(static_cast<int>(std::ceil(pixel / (std::numbers::sqrt2 * tol))), 1, kMostCells);
}

// What a pair's contacts offer to settle its sweeps without a ray (SettlePair): their normals,
// from the pair's lesser part into the other, tried as separating planes; and the axes of its
// cylindrical and conical ones, about which circles are tried. Each once (an axis: one line).
struct Separators {
  std::vector<Vec3> normals;
  std::vector<std::pair<Vec3, Vec3>> axes;  // a point on each, and its unit direction
};
// Adds what contact `c` offers, its normal turned from part `from` (one of the contact's) into
// the other.
void AddSeparators(const Contact& c, int from, Separators& s) {
  if (!c.patch.normal.isZero()) {
    const Vec3 normal = c.part_a == from ? c.patch.normal : Vec3(-c.patch.normal);
    if (std::none_of(s.normals.begin(), s.normals.end(),
                     [&](const Vec3& m) { return m.dot(normal) > 1 - 1e-12; })) {
      s.normals.push_back(normal);
    }
  }
  const AnalyticSurface& surface = c.patch.surface;
  if ((c.patch.exact || c.patch.fitted) && (surface.kind == AnalyticSurface::Kind::kCylinder ||
                                            surface.kind == AnalyticSurface::Kind::kCone)) {
    const Vec3 axis = surface.axis.normalized();
    const auto same_line = [&](const std::pair<Vec3, Vec3>& other) {
      const Vec3 offset = surface.origin - other.first;
      return std::abs(other.second.dot(axis)) > 1 - 1e-12 &&
             (offset - offset.dot(axis) * axis).norm() <= 1e-9 * (1 + surface.origin.norm());
    };
    if (std::none_of(s.axes.begin(), s.axes.end(), same_line))
      s.axes.emplace_back(surface.origin, axis);
  }
}

using PairSeparators = std::map<std::pair<int, int>, Separators>;
PairSeparators SeparatorsOf(std::span<const Contact> contacts) {
  PairSeparators pairs;
  for (const Contact& c : contacts) {
    const int lesser = std::min(c.part_a, c.part_b);
    AddSeparators(c, lesser, pairs[{lesser, std::max(c.part_a, c.part_b)}]);
  }
  return pairs;
}

// Probe rays a part casts at a pair's other part (ProbeMover).
constexpr int kProbesPerPart = 4;

// A pixel rectangle in world (u, v) units: footprints of different levels compared.
WorldRect WorldOf(const kernels::RasterFrame& f, const kernels::PixelRect& r) {
  if (r.empty()) return {};
  return {f.u_origin + r.x0 * f.pixel, f.v_origin + r.y0 * f.pixel, f.u_origin + r.x1 * f.pixel,
          f.v_origin + r.y1 * f.pixel};
}

// The movers of a pair its images' outlines (hull and depth range) leave open: footprints
// that at most touch (hulls overlapping less than half the sweeps' inset in every direction
// of the plane) cannot block, nor can an obstacle wholly behind a mover. SettlePair's first
// tests, so that a window's pixels are rendered only for the pairs it must look at.
std::array<bool, 2> OpenAfterOutlines(const kernels::DepthImage& ia, const kernels::DepthImage& ib,
                                      bool test_a, bool test_b, double inset) {
  if (kernels::FootprintHullOverlap(ia, ib) < 0.5 * inset) return {false, false};
  // The sweeps' samples lie `inset` inside their parts, so a lead below that (less a hair for
  // rounding) cannot make them hit.
  return {test_a && kernels::DepthRangesMeet(ia, ib, 0.99 * inset),
          test_b && kernels::DepthRangesMeet(ib, ia, 0.99 * inset)};
}

// Up to `count` of a part's triangles (of `candidates`, all of them when empty) whose centres
// project into `rect` (another part's footprint in the frame's plane), spread over the list:
// where a probe ray (ProbeSweepHit) is likeliest to meet that part. At most 64 are looked at,
// evenly spaced, so that the choice costs little beside the render it may save.
std::vector<std::uint32_t> ProbeTriangles(const kernels::TriangleScene& part,
                                          const kernels::RasterFrame& f, const WorldRect& rect,
                                          int count, std::span<const std::uint32_t> candidates) {
  const auto vertices = part.vertices();
  const auto triangles = part.triangles();
  const std::size_t listed = candidates.empty() ? triangles.size() : candidates.size();
  const std::size_t stride = std::max<std::size_t>(1, listed / 64);
  std::vector<std::uint32_t> inside;
  for (std::size_t k = 0; k < listed; k += stride) {
    const auto i = candidates.empty() ? static_cast<std::uint32_t>(k) : candidates[k];
    const Triangle& t = triangles[i];
    const Vec3 centre = (vertices[t[0]] + vertices[t[1]] + vertices[t[2]]) / 3.0;
    const double u = centre.dot(f.u), v = centre.dot(f.v);
    if (u > rect.u0 && u < rect.u1 && v > rect.v0 && v < rect.v1) inside.push_back(i);
  }
  if (inside.size() <= static_cast<std::size_t>(count)) return inside;
  std::vector<std::uint32_t> chosen(count);
  for (int k = 0; k < count; ++k) chosen[k] = inside[(2 * k + 1) * inside.size() / (2 * count)];
  return chosen;
}

// Probe rays (ProbeSweepHit) for a mover moving along f's direction against `fixed`, from a
// few triangles of each (of its candidates, when given) over the other's footprint: the mover's
// samples along d, the fixed part's along -d. The first hit, or none.
std::optional<kernels::SweepHit> ProbeMover(const kernels::RasterFrame& f,
                                            const kernels::TriangleScene& mover,
                                            const kernels::TriangleScene& fixed,
                                            const WorldRect& mover_footprint,
                                            const WorldRect& fixed_footprint, double inset,
                                            std::span<const std::uint32_t> mover_candidates = {},
                                            std::span<const std::uint32_t> fixed_candidates = {}) {
  const std::vector<std::uint32_t> of_mover =
      ProbeTriangles(mover, f, fixed_footprint, kProbesPerPart, mover_candidates);
  if (auto hit = kernels::ProbeSweepHit(mover, fixed, f.direction, inset, of_mover)) return hit;
  const std::vector<std::uint32_t> of_fixed =
      ProbeTriangles(fixed, f, mover_footprint, kProbesPerPart, fixed_candidates);
  return kernels::ProbeSweepHit(fixed, mover, -f.direction, inset, of_fixed);
}

// One pair in one direction's frame: the raster's verdicts, the ambiguous ones settled by
// Embree sweeps from their suspect pixels (a ray per pixel). Only the movers flagged are
// tested. Where that finds nothing and suspect pixels are only partly covered by either part
// (two corners overlapping, say), the collision may be smaller than a pixel: those where some
// sample can meet the other part at all (clipped exactly) are split into cells, each casting
// its own ray. Most such pixels are the seams of sliding faces, where none can.
struct SettleOptions {
  bool witnesses = false;  // where each block is (BlockingWitness)
  // The movers flagged already passed OpenAfterOutlines and missed their probe rays (a
  // window's pairs, before its pixels were rendered): neither is made again.
  bool screened = false;
};
PairSettlement SettlePair(const kernels::RasterFrame& f, const kernels::DepthImage& ia,
                          const kernels::DepthImage& ib, const kernels::TriangleScene& sa,
                          const kernels::TriangleScene& sb, bool test_a, bool test_b, double tol,
                          const kernels::SweepRequest& settling, const Separators& separators,
                          const SettleOptions& settle_options) {
  PairSettlement o;
  const bool witnesses = settle_options.witnesses;
  // Footprints that at most touch, or a mover with the other part wholly behind it, cannot
  // block: no raster, no rays (OpenAfterOutlines).
  if (!settle_options.screened) {
    const std::array<bool, 2> open = OpenAfterOutlines(ia, ib, test_a, test_b, settling.inset);
    test_a = open[0];
    test_b = open[1];
  }
  if (!test_a && !test_b) return o;
  // The sweeps' samples lie `inset` inside their parts, so a lead below that (less a hair for
  // rounding) cannot make them hit.
  const kernels::RasterPairResult r = kernels::CompareDepthImages(ia, ib, tol, 0.99 * settling.inset);
  // A contact's plane that the mover leaves or slides along, with the parts on its two sides,
  // or a circle about a contact's axis along the motion, settles it free: no sample of either
  // sweep can meet the other part. So does a part's bounding sphere swept clear of the other.
  enum class Proof { kNone, kContact, kSphere };
  const auto separated = [&](const kernels::TriangleScene& mover,
                             const kernels::TriangleScene& fixed, double sign) {
    const auto& normals = separators.normals;
    const auto& axes = separators.axes;
    constexpr double kAlong = 0.99985;  // within 1 degree
    if (std::any_of(normals.begin(), normals.end(),
                    [&](const Vec3& n) {
                      return kernels::PlaneSeparatesSweeps(mover, fixed, f.direction,
                                                           settling.inset, sign * n);
                    }) ||
        std::any_of(axes.begin(), axes.end(), [&](const std::pair<Vec3, Vec3>& axis) {
          return std::abs(axis.second.dot(f.direction)) >= kAlong &&
                 kernels::CircleSeparatesSweeps(mover, fixed, f.direction, settling.inset,
                                                axis.first);
        })) {
      return Proof::kContact;
    }
    return kernels::SphereSeparatesSweeps(mover, fixed, f.direction, settling.inset)
               ? Proof::kSphere
               : Proof::kNone;
  };
  const bool a_unsure = test_a && r.a_moves == RasterVerdict::kAmbiguous;
  const bool b_unsure = test_b && r.b_moves == RasterVerdict::kAmbiguous;
  // A few probe rays first: they meet most of the blocked movers the raster left unsure, for
  // which every proof would be tried and fail before a sweep found the hit.
  const auto footprint = [&](const kernels::DepthImage& image) {
    return WorldOf(f, {image.x0, image.y0, image.x0 + image.cols(), image.y0 + image.rows()});
  };
  std::optional<kernels::SweepHit> a_probe, b_probe;
  if (a_unsure && !settle_options.screened) {
    a_probe = ProbeMover(f, sa, sb, footprint(ia), footprint(ib), settling.inset);
  }
  if (b_unsure && !settle_options.screened) {
    b_probe = ProbeMover(f, sb, sa, footprint(ib), footprint(ia), settling.inset);
  }
  const Proof a_proof = a_unsure && !a_probe ? separated(sa, sb, -1.0) : Proof::kNone;
  const Proof b_proof = b_unsure && !b_probe ? separated(sb, sa, 1.0) : Proof::kNone;
  const bool a_open = a_unsure && !a_probe && a_proof == Proof::kNone;
  const bool b_open = b_unsure && !b_probe && b_proof == Proof::kNone;
  const bool by_rays = a_probe || b_probe || a_open || b_open;
  const bool proven = (a_unsure || b_unsure) && !by_rays;
  o.by_spheres = proven && (a_proof == Proof::kSphere || b_proof == Proof::kSphere);
  o.by_contacts = proven && !o.by_spheres;
  o.a_blocked = test_a && (r.a_moves == RasterVerdict::kBlocked || a_probe);
  o.b_blocked = test_b && (r.b_moves == RasterVerdict::kBlocked || b_probe);
  const auto witness_of = [](const kernels::SweepHit& hit) {
    return BlockingWitness{BlockingWitness::Reason::kCollision, hit.point, Vec3::Zero(), hit.depth};
  };
  if (witnesses && o.a_blocked) {
    o.a_by_raster = !a_probe;
    o.a_witness = a_probe ? witness_of(*a_probe) : RasterWitnessAt(f, r.a_witness);
  }
  if (witnesses && o.b_blocked) {
    o.b_witness = b_probe ? witness_of(*b_probe) : RasterWitnessAt(f, r.b_witness);
  }
  o.ambiguous = by_rays;
  if (!a_open && !b_open) return o;
  // Sweep only from the suspect pixels, grown by one for samples on their edges.
  const auto settle = [&](const kernels::TriangleScene& mover, const kernels::TriangleScene& fixed,
                          const cv::Mat1b& suspects, BlockingWitness& witness) {
    kernels::SweepRequest sweep = settling;
    sweep.direction = f.direction;
    kernels::SweepRequest::Window window{f.u, f.v, f.u_origin, f.v_origin, f.pixel,
                                         r.overlap.x0 - 1, r.overlap.y0 - 1, {}};
    cv::Mat1b padded;
    cv::copyMakeBorder(suspects, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
    cv::dilate(padded, window.mask, cv::Mat());
    const int cells = CellsPerPixel(f.pixel, tol);
    sweep.window = std::move(window);
    std::optional<kernels::SweepHit> hit = kernels::FirstSweepHit(mover, fixed, sweep);
    if (!hit && cells > 1) {
      cv::Mat1b& mask = sweep.window->mask;
      int split = 0;
      for (int y = 0; y < mask.rows; ++y) {
        for (int x = 0; x < mask.cols; ++x) {
          const int fx = sweep.window->x0 + x, fy = sweep.window->y0 + y;
          // Only the split pixels are swept again: the rest found nothing already. The ring the
          // dilation added is left out: the raster bounds every line there clear.
          const bool partial = padded(y, x) && !(CoversPixel(ia, fx, fy) && CoversPixel(ib, fx, fy));
          mask(y, x) = partial ? 2 : 0;
          split += partial;
        }
      }
      // Only the pixels where a sample can meet the other part at all are split, found by
      // exact clipping: a seam of sliding faces has many partly covered pixels and none such.
      o.partial_pixels += split;
      if (split > 0) split = kernels::KeepSplitPixelsThatCanHit(mover, fixed, sweep, mask);
      o.split_pixels += split;
      // The sweep keeps two candidates per cell: split pixels go a batch at a time, so that a
      // batch holds at most about half a million cells (72 MiB of candidates).
      sweep.window->cells = cells;
      const int per_batch = std::max(1, (1 << 19) / (cells * cells));
      if (split > 0 && split <= per_batch) hit = kernels::FirstSweepHit(mover, fixed, sweep);
      if (split > per_batch) {
        const cv::Mat1b kept = mask.clone();
        for (int first = 0; first < split && !hit; first += per_batch) {
          int index = 0;
          for (int y = 0; y < mask.rows; ++y) {
            for (int x = 0; x < mask.cols; ++x) {
              const bool in_batch = kept(y, x) == 2 && index >= first && index < first + per_batch;
              index += kept(y, x) == 2;
              mask(y, x) = in_batch ? 2 : 0;
            }
          }
          hit = kernels::FirstSweepHit(mover, fixed, sweep);
        }
      }
    }
    if (hit && witnesses) witness = witness_of(*hit);
    return hit.has_value();
  };
  if (a_open) o.a_blocked = settle(sa, sb, r.a_suspects, o.a_witness);
  if (b_open) o.b_blocked = settle(sb, sa, r.b_suspects, o.b_witness);
  return o;
}

// The window a coarser part is rendered in around a finer one's footprint `other`.
kernels::PixelRect PairWindow(const kernels::RasterFrame& frame, double tolerance,
                              const kernels::PixelRect& other) {
  const int margin = RasterMargin(tolerance, frame.pixel);
  return {other.x0 - margin - 1, other.y0 - margin - 1, other.x1 + margin + 1,
          other.y1 + margin + 1};
}

// The images of a pair at its pixel in `frame`: each part's own where it is at that level,
// else (the coarser part) rendered in a window around the other's footprint, wide enough for
// its robust depths there to be those of the whole image.
kernels::DepthImage RenderAtPairPixel(const kernels::RasterFrame& frame, const Part& part,
                                      double tolerance, const kernels::PixelRect& other) {
  return kernels::RenderDepth(frame, part.mesh.vertices, part.mesh.triangles,
                              RasterMargin(tolerance, frame.pixel),
                              PairWindow(frame, tolerance, other));
}

// A coarser part's windows in one direction, merged where that renders fewer extra pixels
// than `pixels_saved` (what one render fewer saves: each render projects all the part's
// triangles and tests them against its window, about as costly a triangle as 8 pixels
// rendered): a plate of many triangles around each of its bolts and their nuts, whose windows
// overlap, is rendered once, and a box under spaced pins once a pin. Any window holding a
// pair's holds its values there (RenderDepth), so the answers do not depend on the merging.
// In order of their left edges, each window tries the last few clusters only (a plate under
// thousands of pins stays linear). Returns each window's cluster and sets `rects` to the
// clusters' rectangles.
std::vector<int> ClusterWindows(std::span<const kernels::PixelRect> windows, double pixels_saved,
                                std::vector<kernels::PixelRect>& rects) {
  std::vector<int> order(windows.size()), cluster(windows.size(), -1);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int x, int y) {
    return windows[x].x0 < windows[y].x0 || (windows[x].x0 == windows[y].x0 && x < y);
  });
  rects.clear();
  for (int i : order) {
    constexpr std::size_t kClustersTried = 8;
    for (std::size_t c = rects.size() > kClustersTried ? rects.size() - kClustersTried : 0;
         c < rects.size() && cluster[i] < 0; ++c) {
      const kernels::PixelRect& r = rects[c];
      const kernels::PixelRect& w = windows[i];
      const kernels::PixelRect merged = kernels::Enclosing(r, w);
      // The pixels the merged rectangle renders beyond the cluster's and the window's.
      const double extra = merged.area() - r.area() - w.area() + kernels::Intersection(r, w).area();
      if (extra <= pixels_saved) {
        rects[c] = merged;
        cluster[i] = static_cast<int>(c);
      }
    }
    if (cluster[i] < 0) {
      cluster[i] = static_cast<int>(rects.size());
      rects.push_back(windows[i]);
    }
  }
  return cluster;
}

// Bytes of depth images a batch of directions may hold (a pixel holds about 25 bytes).
constexpr double kImageBytesPerBatch = 256.0 * (1 << 20);
constexpr double kBytesPerPixel = 25.0;

// Depth rasters per (direction, part), compared per (direction, pair), the ambiguous ones
// settled by Embree sweeps from their suspect pixels. Pairs with a declared fit are skipped,
// and so is a mover the contacts already block (the relation is the union of both): only
// the parts of the pairs still open in a direction are rendered in it.
void SweepAllDirections(const Assembly& assembly, const RemovabilityOptions& options,
                        const PartScenes& scenes, const FitRules& fits,
                        const TranslatedPairs& alike, ParallelContext& parallel,
                        RemovabilityResult& result) {
  const auto& parts = assembly.parts;
  const int n = static_cast<int>(parts.size());
  const int num_directions = static_cast<int>(result.directions.size());
  const Bounds scene = assembly.bounds();
  if (n == 0) return;
  const RasterLevels& levels = result.raster;
  const int num_levels = levels.Levels();
  // a moving along -d against b is b moving along +d against a: of each direction and its
  // exact opposite only the first is swept, and the answers are mirrored.
  std::vector<int> swept, opposite(num_directions, -1);
  for (int d = 0; d < num_directions; ++d) {
    for (int e = 0; e < d; ++e) {
      if (result.directions[d].dot(result.directions[e]) < -1 + 1e-12) opposite[d] = e;
    }
    if (opposite[d] < 0) {
      swept.push_back(d);
    } else {
      opposite[opposite[d]] = d;
    }
  }
  const int num_swept = static_cast<int>(swept.size());
  // Directions per batch, so that the images of a batch stay within a byte budget: a part's
  // footprint is at most its diagonal across, in pixels of its level.
  double bytes_per_direction = 0;
  for (int p = 0; p < n; ++p) {
    const double side = parts[p].bounds.diagonal() / levels.Pixel(p) + 4;
    bytes_per_direction += kBytesPerPixel * side * side;
  }
  const int batch =
      static_cast<int>(std::clamp(kImageBytesPerBatch / std::max(1.0, bytes_per_direction), 1.0,
                                  static_cast<double>(std::max(1, num_swept))));
  const PairSeparators separators = SeparatorsOf(result.contacts);
  const Separators none;
  const auto separators_of = [&](int a, int b) -> const Separators& {  // a < b
    const auto it = separators.find({a, b});
    return it == separators.end() ? none : it->second;
  };
  // Each part's planes, for every direction's renders.
  std::vector<std::vector<int>> plane_of(n);
  parallel.ParallelFor(n, 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) {
      plane_of[p] = kernels::TrianglePlanes(parts[p].mesh.vertices, parts[p].mesh.triangles);
    }
  });
  const auto start_render = [&](const kernels::RasterFrame& frame, int p,
                                const std::optional<kernels::PixelRect>& window) {
    return kernels::DepthRender(frame, parts[p].mesh.vertices, parts[p].mesh.triangles, plane_of[p],
                                RasterMargin(options.PartTolerance(p), frame.pixel), window);
  };
  for (int first = 0; first < num_swept; first += batch) {
    const int count = std::min(batch, num_swept - first);
    // One frame per direction and level, all with the same axes.
    std::vector<kernels::RasterFrame> frames(static_cast<std::size_t>(count) * num_levels);
    for (int k = 0; k < count; ++k) {
      for (int l = 0; l < num_levels; ++l) {
        frames[static_cast<std::size_t>(k) * num_levels + l] = kernels::MakeRasterFrame(
            result.directions[swept[first + k]], scene, levels.LevelPixel(l));
      }
    }
    const auto frame_of = [&](int k, int level) -> const kernels::RasterFrame& {
      return frames[static_cast<std::size_t>(k) * num_levels + level];
    };
    auto phase = Clock::now();
    std::vector<kernels::PixelRect> rects(static_cast<std::size_t>(count) * n);
    std::vector<WorldRect> footprints(rects.size());
    parallel.ParallelFor(rects.size(), 64, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        const int k = static_cast<int>(i / n), p = static_cast<int>(i % n);
        const kernels::RasterFrame& f = frame_of(k, levels.level[p]);
        rects[i] = kernels::FootprintRect(f, parts[p].mesh.vertices, parts[p].mesh.triangles);
        footprints[i] = WorldOf(f, rects[i]);
      }
    });
    struct Task {
      int k, a, b;
      bool test_a, test_b;  // the movers still open
      int window = -1;      // the coarser part's window render (levels differ), in `windows`
    };
    std::vector<Task> tasks;
    std::vector<std::pair<std::size_t, Task>> copies;  // a task answered by an earlier one's
    std::vector<char> needed(rects.size(), 0);
    std::unordered_map<TestKey, std::size_t, TestKeyHash> first_task;
    for (int k = 0; k < count; ++k) {
      const int d = swept[first + k];
      const std::size_t row = static_cast<std::size_t>(k) * n;
      first_task.clear();
      for (const auto& [a, b] : OverlappingFootprints(std::span(footprints).subspan(row, n))) {
        if (fits.count({a, b})) continue;
        const Task task{k, a, b, !result.blocking.Get(d, a, b), !result.blocking.Get(d, b, a)};
        if (!task.test_a && !task.test_b) continue;
        if (alike.enabled()) {
          const TestKey key{alike.Of(a, b), task.test_a, task.test_b};
          const auto [it, inserted] = first_task.try_emplace(key, tasks.size());
          if (!inserted) {
            copies.emplace_back(it->second, task);
            continue;
          }
        }
        tasks.push_back(task);
        // The finer part's own image; the coarser one is rendered around it with the pair.
        const int level = std::min(levels.level[a], levels.level[b]);
        if (levels.level[a] == level) needed[row + a] = 1;
        if (levels.level[b] == level) needed[row + b] = 1;
      }
    }
    std::vector<std::size_t> renders;
    for (std::size_t i = 0; i < needed.size(); ++i) {
      if (needed[i]) renders.push_back(i);
    }
    // The coarser part of a pair of different levels is rendered at the pair's pixel in a
    // window: per (direction, coarser part, pair pixel), the windows of its pairs, merged.
    struct WindowRender {
      int k, part, level;
      kernels::PixelRect rect;
    };
    std::vector<WindowRender> windows;
    {
      // (k, coarser part, finer level): the tasks it serves.
      std::map<std::array<int, 3>, std::vector<std::size_t>> served_by;
      for (std::size_t i = 0; i < tasks.size(); ++i) {
        const Task& t = tasks[i];
        if (levels.level[t.a] == levels.level[t.b]) continue;
        ++result.stats.window_pairs;
        const int coarser = levels.level[t.a] > levels.level[t.b] ? t.a : t.b;
        served_by[{t.k, coarser, std::min(levels.level[t.a], levels.level[t.b])}].push_back(i);
      }
      std::vector<kernels::PixelRect> wanted, merged;
      for (const auto& [key, served] : served_by) {
        const auto [k, coarser, level] = key;
        wanted.clear();
        for (std::size_t i : served) {
          const int finer = tasks[i].a == coarser ? tasks[i].b : tasks[i].a;
          wanted.push_back(PairWindow(frame_of(k, level), options.PartTolerance(coarser),
                                      rects[static_cast<std::size_t>(k) * n + finer]));
        }
        const std::vector<int> cluster =
            ClusterWindows(wanted, parts[coarser].mesh.triangles.size() / 8.0, merged);
        const int first_window = static_cast<int>(windows.size());
        for (const kernels::PixelRect& rect : merged) windows.push_back({k, coarser, level, rect});
        for (std::size_t j = 0; j < served.size(); ++j) {
          tasks[served[j]].window = first_window + cluster[j];
        }
      }
    }
    std::vector<kernels::DepthImage> images(rects.size());
    parallel.ParallelFor(renders.size(), 1, [&](std::size_t begin, std::size_t end) {
      for (std::size_t r = begin; r < end; ++r) {
        const std::size_t i = renders[r];
        const int k = static_cast<int>(i / n), p = static_cast<int>(i % n);
        images[i] = start_render(frame_of(k, levels.level[p]), p, std::nullopt).Rasterize();
      }
    });
    result.stats.renders += renders.size();
    result.stats.render_seconds += Since(phase);
    phase = Clock::now();
    struct Outcome {
      bool a_blocked = false, b_blocked = false, ambiguous = false, by_contacts = false,
           by_spheres = false;
      int partial_pixels = 0, split_pixels = 0, probe_blocks = 0;
    };
    std::vector<Outcome> outcomes(tasks.size());
    // Work in groups: the tasks of one window, which renders it once and lets it go when they
    // are done (the windows of a batch are never all held), and the rest 16 at a time.
    std::vector<std::vector<std::size_t>> groups(windows.size());
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      if (tasks[i].window >= 0) {
        groups[tasks[i].window].push_back(i);
      } else {
        if (groups.size() == windows.size() || groups.back().size() == 16) groups.emplace_back();
        groups.back().push_back(i);
      }
    }
    std::atomic<std::size_t> outlined = 0;
    parallel.ParallelFor(groups.size(), 1, [&](std::size_t begin, std::size_t end) {
      // Per task of a group, its movers still open and those probe rays met.
      std::vector<std::array<bool, 2>> open, probed;
      for (std::size_t g = begin; g < end; ++g) {
        const std::vector<std::size_t>& group = groups[g];
        open.assign(group.size(), {true, true});
        probed.assign(group.size(), {false, false});
        std::optional<kernels::DepthRender> window_render;
        kernels::DepthImage window;
        const auto image_of = [&](const Task& t, int p) -> const kernels::DepthImage& {
          const int level = std::min(levels.level[t.a], levels.level[t.b]);
          if (levels.level[p] == level) return images[static_cast<std::size_t>(t.k) * n + p];
          return window_render ? window_render->outline() : window;
        };
        // Whether this group's pairs passed the outline tests and probe rays already.
        const bool window_screened = g < windows.size() && options.settle_windows_early;
        if (g < windows.size() && !options.settle_windows_early) {
          const WindowRender& w = windows[g];
          window = start_render(frame_of(w.k, w.level), w.part, w.rect).Rasterize();
        } else if (g < windows.size()) {
          // A window's pixels are rendered only for the movers that its outline leaves open
          // and a few probe rays do not meet: most of its blocked ones they do.
          const WindowRender& w = windows[g];
          window_render.emplace(start_render(frame_of(w.k, w.level), w.part, w.rect));
          // The coarser part's probes are of the triangles its window keeps.
          const std::span<const std::uint32_t> kept = window_render->kept();
          bool pixels_needed = false;
          for (std::size_t j = 0; j < group.size(); ++j) {
            const Task& t = tasks[group[j]];
            const kernels::RasterFrame& f = frame_of(t.k, w.level);
            const double inset = SettlingSweep(options.PairTolerance(t.a, t.b), f.pixel).inset;
            open[j] =
                OpenAfterOutlines(image_of(t, t.a), image_of(t, t.b), t.test_a, t.test_b, inset);
            if (!open[j][0] && !open[j][1]) continue;
            const std::size_t row = static_cast<std::size_t>(t.k) * n;
            const std::span<const std::uint32_t> of_a =
                t.a == w.part ? kept : std::span<const std::uint32_t>();
            const std::span<const std::uint32_t> of_b =
                t.b == w.part ? kept : std::span<const std::uint32_t>();
            const WorldRect &fa = footprints[row + t.a], &fb = footprints[row + t.b];
            probed[j] = {
                open[j][0] && ProbeMover(f, *scenes[t.a], *scenes[t.b], fa, fb, inset, of_a, of_b),
                open[j][1] && ProbeMover(f, *scenes[t.b], *scenes[t.a], fb, fa, inset, of_b, of_a)};
            open[j] = {open[j][0] && !probed[j][0], open[j][1] && !probed[j][1]};
            pixels_needed |= open[j][0] || open[j][1];
          }
          if (pixels_needed) {
            window = std::move(*window_render).Rasterize();
          } else {
            ++outlined;
          }
          window_render.reset();
        }
        for (std::size_t j = 0; j < group.size(); ++j) {
          const Task& t = tasks[group[j]];
          Outcome& out = outcomes[group[j]];
          const bool test_a = t.test_a && open[j][0], test_b = t.test_b && open[j][1];
          if (test_a || test_b) {
            const double tol = options.PairTolerance(t.a, t.b);
            const kernels::RasterFrame& f =
                frame_of(t.k, std::min(levels.level[t.a], levels.level[t.b]));
            const PairSettlement o = SettlePair(
                f, image_of(t, t.a), image_of(t, t.b), *scenes[t.a], *scenes[t.b], test_a, test_b,
                tol, SettlingSweep(tol, f.pixel), separators_of(t.a, t.b),
                {.witnesses = false, .screened = window_screened});
            out = {o.a_blocked,  o.b_blocked,      o.ambiguous,   o.by_contacts,
                   o.by_spheres, o.partial_pixels, o.split_pixels};
          }
          out.a_blocked |= probed[j][0];
          out.b_blocked |= probed[j][1];
          out.probe_blocks = probed[j][0] + probed[j][1];
        }
      }
    });
    result.stats.windows_outlined += outlined;
    result.stats.window_renders += windows.size() - outlined;
    result.stats.pair_tests += tasks.size();
    result.stats.shared_pair_tests += copies.size();
    result.stats.compare_seconds += Since(phase);
    const auto record = [&](const Task& task, const Outcome& outcome) {
      const int d = swept[first + task.k], back = opposite[d];
      if (outcome.a_blocked) {
        result.blocking.Set(d, task.a, task.b);
        if (back >= 0) result.blocking.Set(back, task.b, task.a);
      }
      if (outcome.b_blocked) {
        result.blocking.Set(d, task.b, task.a);
        if (back >= 0) result.blocking.Set(back, task.a, task.b);
      }
    };
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      record(tasks[i], outcomes[i]);
      result.stats.ambiguous += outcomes[i].ambiguous;
      result.stats.settled_by_contacts += outcomes[i].by_contacts;
      result.stats.settled_by_spheres += outcomes[i].by_spheres;
      result.stats.blocked_by_probes += outcomes[i].probe_blocks;
      result.stats.partial_pixels += outcomes[i].partial_pixels;
      result.stats.split_pixels += outcomes[i].split_pixels;
    }
    for (const auto& [original, copy] : copies) record(copy, outcomes[original]);
  }
}

// How far a motion may press into a contact normal's cluster before it is blocked: sliding
// along a facet of size L tilted by t into the other part sinks it by L t, and within the
// tolerance that is tessellation, not a constraint. A B-rep's normals are exact: no slack
// beyond rounding.
double ContactSlack(const RemovabilityOptions& options, double tol, const kernels::ContactPatch& patch,
                    const kernels::NormalCluster& cluster) {
  if (patch.exact) return options.tangent_slack;
  const double size = std::sqrt(cluster.area);
  return std::max(options.tangent_slack, tol / std::max(size, tol));
}

// Infinitesimal constraints of the contacts: a may move along d only if d.n <= slack for
// every contact normal n pointing from a into b.
void ApplyContactConstraints(const RemovabilityOptions& options, const FitRules& fits,
                             RemovabilityResult& result) {
  for (const Contact& c : result.contacts) {
    if (fits.count({c.part_a, c.part_b})) continue;
    for (const kernels::NormalCluster& cluster : c.patch.normals) {
      const double slack = ContactSlack(options, options.PairTolerance(c.part_a, c.part_b), c.patch, cluster);
      for (int d = 0; d < result.blocking.directions(); ++d) {
        const double along = result.directions[d].dot(cluster.normal);
        if (along > slack) result.blocking.Set(d, c.part_a, c.part_b);
        if (-along > slack) result.blocking.Set(d, c.part_b, c.part_a);
      }
    }
  }
}

// A pair with a declared fit may separate only along the declared approach, reversed.
void ApplyFits(const RemovabilityOptions& options, const FitRules& fits, RemovabilityResult& result) {
  const double cos_angle = std::cos(options.direction_angle);
  for (const auto& [pair, rule] : fits) {
    for (int d = 0; d < result.blocking.directions(); ++d) {
      const bool allowed = std::any_of(rule.removal.begin(), rule.removal.end(), [&](const Vec3& r) {
        return result.directions[d].dot(r) >= cos_angle;
      });
      result.blocking.Set(d, pair.first, pair.second, !allowed);
    }
  }
}

}  // namespace

void ApplyAddedFits(std::span<const ResolvedFit> added, const RemovabilityOptions& options,
                    RemovabilityResult& result) {
  FitRules fits;
  std::set<std::pair<int, int>> liaisons(result.liaisons.begin(), result.liaisons.end());
  for (const ResolvedFit& fit : added) {
    AddFitRule(fit, fits);
    liaisons.insert({std::min(fit.part_a, fit.part_b), std::max(fit.part_a, fit.part_b)});
  }
  ApplyFits(options, fits, result);
  result.liaisons.assign(liaisons.begin(), liaisons.end());
}

RemovabilityResult ComputeRemovability(const Assembly& assembly,
                                       const RemovabilityOptions& options,
                                       const kernels::EmbreeDevice& device,
                                       ParallelContext& parallel) {
  const auto start = Clock::now();
  const PartScenes scenes = BuildPartScenes(assembly.parts, device, parallel);
  const double scenes_seconds = Since(start);
  RemovabilityResult result = ComputeRemovability(assembly, options, scenes, parallel);
  result.stats.scenes_seconds = scenes_seconds;
  return result;
}

RemovabilityResult ComputeRemovability(const Assembly& assembly,
                                       const RemovabilityOptions& options,
                                       const PartScenes& scenes, ParallelContext& parallel) {
  RemovabilityResult result;
  const auto& parts = assembly.parts;
  const int n = static_cast<int>(parts.size());
  const auto start = Clock::now();
  const std::vector<std::pair<int, int>> near = NearPairs(parts, options.contact_tolerance);
  result.stats.contact_pairs = near.size();
  std::set<std::pair<int, int>> liaisons;
  result.raster = MakeRasterLevels(assembly, options);
  const TranslatedPairs alike = PairsAlike(assembly, options, result.raster);
  FindAllContacts(parts, near, scenes, options, alike, parallel, result, liaisons);
  result.stats.contacts_seconds = Since(start);
  const FitRules fits = DeclaredFits(assembly, near, liaisons);
  BuildDirections(assembly, options, result);
  result.blocking = BlockingRelation(static_cast<int>(result.directions.size()), n);
  ApplyContactConstraints(options, fits, result);
  // Set before the sweeps: a pair blocked both ways is not rendered.
  for (const auto& [a, b, depth, point, inside] : options.interpenetrating) {
    if (fits.count({a, b})) continue;
    for (int d = 0; d < result.blocking.directions(); ++d) {
      result.blocking.Set(d, a, b);
      result.blocking.Set(d, b, a);
    }
    liaisons.insert({std::min(a, b), std::max(a, b)});
  }
  result.liaisons.assign(liaisons.begin(), liaisons.end());
  SweepAllDirections(assembly, options, scenes, fits, alike, parallel, result);
  ApplyFits(options, fits, result);
  return result;
}

BlockingWitness ExplainBlocking(const Assembly& assembly, const RemovabilityOptions& options,
                                const RemovabilityResult& result, const PartScenes& scenes,
                                int d, int a, int b) {
  using Reason = BlockingWitness::Reason;
  BlockingWitness out;
  if (!result.blocking.Get(d, a, b)) return out;
  if (assembly.declarations.HasFit(a, b)) {
    out.reason = Reason::kDeclaredFit;
    return out;
  }
  for (const auto& i : options.interpenetrating) {
    if ((i.part_a == a && i.part_b == b) || (i.part_a == b && i.part_b == a)) {
      return BlockingWitness{Reason::kInterpenetration, i.point, Vec3::Zero(), i.depth};
    }
  }
  const Vec3& direction = result.directions[d];
  for (const Contact& c : result.contacts) {
    if (!((c.part_a == a && c.part_b == b) || (c.part_a == b && c.part_b == a))) continue;
    const double sign = c.part_a == a ? 1.0 : -1.0;  // normals point from part_a into part_b
    for (const kernels::NormalCluster& cluster : c.patch.normals) {
      if (sign * direction.dot(cluster.normal) >
          ContactSlack(options, options.PairTolerance(a, b), c.patch, cluster)) {
        return BlockingWitness{Reason::kContact, c.patch.centroid, sign * cluster.normal, 0.0};
      }
    }
  }
  // A collision further on: the pair tested again as the stage tests it.
  const double tol = options.PairTolerance(a, b);
  const RasterLevels& levels = result.raster;
  if (levels.level.size() != assembly.parts.size()) {
    throw std::logic_error("ExplainBlocking: the result holds no raster levels for this assembly");
  }
  const int level = std::min(levels.level[a], levels.level[b]);
  const kernels::RasterFrame frame =
      kernels::MakeRasterFrame(direction, assembly.bounds(), levels.LevelPixel(level));
  const auto own = [&](int p) {
    return kernels::RenderDepth(frame, assembly.parts[p].mesh.vertices,
                                assembly.parts[p].mesh.triangles,
                                RasterMargin(options.PartTolerance(p), frame.pixel));
  };
  const int finer = levels.level[a] == level ? a : b, coarser = finer == a ? b : a;
  const kernels::DepthImage fine_image = own(finer);
  const kernels::DepthImage coarse_image =
      levels.level[coarser] == level
          ? own(coarser)
          : RenderAtPairPixel(frame, assembly.parts[coarser], options.PartTolerance(coarser),
                              kernels::FootprintRect(frame, assembly.parts[finer].mesh.vertices,
                                                     assembly.parts[finer].mesh.triangles));
  const kernels::DepthImage& image_a = finer == a ? fine_image : coarse_image;
  const kernels::DepthImage& image_b = finer == a ? coarse_image : fine_image;
  // The separators as the stage tried them, the normals turned from a into b.
  Separators between;
  for (const Contact& c : result.contacts) {
    if ((c.part_a == a && c.part_b == b) || (c.part_a == b && c.part_b == a)) {
      AddSeparators(c, a, between);
    }
  }
  const PairSettlement settled =
      SettlePair(frame, image_a, image_b, *scenes[a], *scenes[b], true, false, tol,
                 SettlingSweep(tol, frame.pixel), between, {.witnesses = true});
  out = settled.a_witness;
  out.reason = Reason::kCollision;
  if (settled.a_by_raster) {
    // From the mover's point on the pixel's line, where it meets the obstacle and how deep the
    // line runs in it (the pixel's lead when the ray misses: the robust depths come from its
    // neighbourhood).
    const kernels::RayHit hit = scenes[b]->FirstHit(out.point, direction);
    if (hit.hit) {
      out.point += hit.distance * direction;
      const kernels::RayHit exit = scenes[b]->FirstHit(out.point, direction, scenes[b]->hit_step());
      out.depth = exit.hit ? exit.distance : out.depth;
    }
  }
  return out;
}

}  // namespace archimedes
