#include "archimedes/checks/validate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "archimedes/core/error.h"
#include "archimedes/core/names.h"
#include "archimedes/kernels/embree_scene.h"
#include "archimedes/kernels/interference.h"
#include "archimedes/kernels/mesh_topology.h"
#include "archimedes/model/translated_pairs.h"

namespace archimedes {

namespace {

void CheckNamesAndPoses(const Assembly& assembly) {
  if (assembly.parts.empty()) throw InputError(assembly.input, 0, "the assembly has no parts");
  std::map<std::string, const Part*> names;
  for (const Part& part : assembly.parts) {
    auto [it, inserted] = names.emplace(part.name, &part);
    if (!inserted) {
      throw InputError(part.source, 0,
                       fmt::format("duplicate instance name '{}' (also from '{}'): instance "
                                   "names must be unique",
                                   part.name, it->second->source));
    }
    if (const auto why = WhyNotRigid(part.transform)) {
      throw InputError(part.source, 0,
                       fmt::format("the pose of part '{}' is not rigid: {}", part.name, *why));
    }
    // Embree and the depth rasters work in single precision: past this, rays are invalid and
    // squared distances overflow (contacts vanish at 1e19, Embree aborts at 1.8e18).
    constexpr double kLargestCoordinate = 1e15;
    for (std::size_t i = 0; i < part.mesh.vertices.size(); ++i) {
      if (!part.mesh.vertices[i].allFinite()) continue;  // said by the mesh check
      const double largest = part.mesh.vertices[i].cwiseAbs().maxCoeff();
      if (largest <= kLargestCoordinate) continue;
      throw InputError(
          part.source, 0,
          fmt::format("part '{}': vertex {} has a coordinate of {:.3g} {}, beyond the +-{:.0e} "
                      "the geometry kernels (single precision) can place; give the .anf a "
                      "'units NAME SCALE' line that brings the model into range (e.g. "
                      "'units km 1e-6' for a mesh in mm, or 'units km' for STEP)",
                      part.name, i, largest, assembly.units.name, kLargestCoordinate));
    }
  }
}

void CheckAndCleanMesh(Part& part, double model_diagonal, PartMeshReport& report,
                       Diagnostics& diagnostics) {
  for (std::size_t i = 0; i < part.mesh.vertices.size(); ++i) {
    if (!part.mesh.vertices[i].allFinite()) {
      throw InputError(
          part.source, 0,
          fmt::format("part '{}': vertex {} has a NaN or infinite coordinate", part.name, i));
    }
  }
  if (part.mesh.triangles.empty()) {
    throw InputError(part.source, 0, fmt::format("part '{}' has an empty mesh", part.name));
  }
  const double length_scale = std::max(part.bounds.diagonal(), 1e-12 * model_diagonal);
  const double min_area = 1e-14 * length_scale * length_scale;
  std::vector<bool> degenerate;
  report.degenerate_triangles_dropped = kernels::FindDegenerateTriangles(
      part.mesh.vertices, part.mesh.triangles, min_area, degenerate);
  if (report.degenerate_triangles_dropped > 0) {
    const std::size_t before = part.mesh.triangles.size();
    std::vector<bool> keep(degenerate.size());
    for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = !degenerate[i];
    diagnostics.Warn("degenerate-triangles",
                     fmt::format("part '{}' ({}): dropped {} degenerate triangles of {}", part.name,
                                 part.source, report.degenerate_triangles_dropped, before),
                     static_cast<long long>(report.degenerate_triangles_dropped));
    part.mesh.KeepTriangles(keep);
    if (part.mesh.triangles.empty()) {
      throw InputError(part.source, 0,
                       fmt::format("part '{}' has only degenerate triangles: "
                                   "its mesh is empty",
                                   part.name));
    }
  }
  const kernels::EdgeTopology topo =
      kernels::AnalyzeEdges(part.mesh.vertices, part.mesh.triangles, 1e-9 * length_scale);
  // A mesh read as it is says nothing of its tessellation: its smooth edges tell how far its
  // facets may stand off the curved surface they approximate.
  if (part.deflection == 0 && part.mesh.surfaces.empty()) {
    part.deflection = kernels::EstimateChordalDeflection(part.mesh.vertices, part.mesh.triangles,
                                                         1e-9 * length_scale);
    report.estimated_deflection = part.deflection > 0;
  }
  report.boundary_edges = topo.boundary_edges;
  report.non_manifold_edges = topo.non_manifold_edges;
  report.inconsistent_edges = topo.inconsistent_edges;
  struct EdgeWarning {
    const char* code;
    std::size_t count;
    const char* what;  // {} is the count
  };
  const EdgeWarning warnings[] = {
      {"open-mesh", topo.boundary_edges,
       "the mesh is open ({} boundary edges); inside tests on it are unreliable"},
      {"non-manifold-mesh", topo.non_manifold_edges,
       "{} non-manifold edges (shared by three or more triangles)"},
      {"inconsistent-orientation", topo.inconsistent_edges,
       "{} edges where neighbouring triangles are oriented inconsistently"},
  };
  for (const EdgeWarning& w : warnings) {
    if (w.count == 0) continue;
    diagnostics.Warn(w.code,
                     fmt::format("part '{}' ({}): {}", part.name, part.source,
                                 fmt::format(fmt::runtime(w.what), w.count)),
                     static_cast<long long>(w.count));
  }
}

struct CandidatePair {
  int a, b;
};

}  // namespace

double ContactTolerance(const Assembly& assembly, const ValidationOptions& options) {
  if (options.absolute_tolerance > 0) return options.absolute_tolerance;
  return std::max(options.relative_tolerance * assembly.bounds().diagonal(),
                  2.0 * assembly.tessellation_tolerance());
}

double PairTolerance(const std::vector<double>& part_tolerances, double model_tolerance, int a,
                     int b) {
  if (part_tolerances.empty()) return model_tolerance;
  return std::min(part_tolerances[a], part_tolerances[b]);
}

std::vector<double> PartTolerances(const Assembly& assembly, double model_tolerance,
                                   const ValidationOptions& options) {
  std::vector<double> out;
  for (const Part& p : assembly.parts) {
    const double own = options.part_relative_tolerance * p.bounds.diagonal();
    // Never below what the part's own tessellation needs (both faces of a curved contact may
    // deviate by it).
    out.push_back(std::min(model_tolerance, std::max(own, 2.0 * p.deflection)));
  }
  return out;
}

bool InferableInterference(const Interpenetration& i, double depth_fraction) {
  return i.fit_radius > 0 && i.max_depth <= depth_fraction * i.fit_radius;
}

std::string UnitLine(const Assembly& assembly, const std::vector<int>& parts) {
  std::string name, names;
  for (int p : parts) {
    name += (name.empty() ? "" : "+") + assembly.parts[p].name;
    names += " " + QuoteName(assembly.parts[p].name);
  }
  return "unit " + QuoteName(name) + names;
}

namespace {

// The same triangles on the same vertices, each within `tolerance` (a part listed twice).
bool Coincident(const TriangleMesh& a, const TriangleMesh& b, double tolerance) {
  // Vertices first: copies of one mesh placed apart differ at the first of them.
  if (a.vertices.size() != b.vertices.size() || a.triangles.size() != b.triangles.size())
    return false;
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    if ((a.vertices[i] - b.vertices[i]).norm() > tolerance) return false;
  }
  return a.triangles == b.triangles;
}

}  // namespace

std::string FitLine(const Assembly& assembly, FitKind kind, int part, int onto,
                    const Vec3& direction) {
  const Vec3 d = direction.normalized();
  const auto c = [](double v) { return std::abs(v) < 5e-5 ? 0.0 : v; };
  return fmt::format("{} {} {} {:.4g} {:.4g} {:.4g}", FitKindName(kind),
                     QuoteName(assembly.parts[part].name), QuoteName(assembly.parts[onto].name),
                     c(d.x()), c(d.y()), c(d.z()));
}

ValidationReport ValidateAssembly(Assembly& assembly, const ValidationOptions& options,
                                  const kernels::EmbreeDevice& device, ParallelContext& parallel,
                                  Diagnostics& diagnostics, PartScenes* scenes) {
  CheckNamesAndPoses(assembly);
  ValidationReport report;
  const std::size_t n = assembly.parts.size();
  report.meshes.resize(n);
  const double diagonal = assembly.bounds().diagonal();
  std::vector<Diagnostics> per_part(n);
  parallel.ParallelFor(n, 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      CheckAndCleanMesh(assembly.parts[i], diagonal, report.meshes[i], per_part[i]);
    }
  });
  for (const Diagnostics& d : per_part) diagnostics.Merge(d);
  report.contact_tolerance = ContactTolerance(assembly, options);
  report.part_tolerances = PartTolerances(assembly, report.contact_tolerance, options);
  for (std::size_t i = 0; i < n; ++i) {
    if (report.part_tolerances[i] >= report.contact_tolerance) continue;
    const Part& part = assembly.parts[i];
    diagnostics.Warn(
        "small-part",
        fmt::format("part '{}' ({}) is {:.4g} {} across, small against the model's contact "
                    "tolerance {:.4g} {}: its contacts are judged at its own tolerance, {:.4g} {}",
                    part.name, part.source, part.bounds.diagonal(), assembly.units.name,
                    report.contact_tolerance, assembly.units.name, report.part_tolerances[i],
                    assembly.units.name));
  }
  if (scenes) *scenes = BuildPartScenes(assembly.parts, device, parallel);
  if (!options.check_interference) return report;

  std::vector<CandidatePair> pairs;
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      const double tol = PairTolerance(report.part_tolerances, report.contact_tolerance,
                                       static_cast<int>(a), static_cast<int>(b));
      const Bounds overlap = assembly.parts[a].bounds.Intersection(assembly.parts[b].bounds);
      if (overlap.empty() || (overlap.size().array() <= tol).any()) continue;
      if (assembly.declarations.HasFit(static_cast<int>(a), static_cast<int>(b))) continue;
      if (Coincident(assembly.parts[a].mesh, assembly.parts[b].mesh, tol)) {
        // Surfaces on surfaces never sample as inside each other: say so here.
        const Part &pa = assembly.parts[a], &pb = assembly.parts[b];
        report.interpenetrations.push_back(Interpenetration{static_cast<int>(a),
                                                            static_cast<int>(b), tol, 0.0,
                                                            pa.bounds.min, static_cast<int>(b)});
        diagnostics.Warn(
            "duplicate-part",
            fmt::format("parts '{}' ({}) and '{}' ({}) are the same mesh in the same place: one "
                        "of them is a duplicate; they block each other in every direction",
                        pa.name, pa.source, pb.name, pb.source));
        continue;
      }
      pairs.push_back({static_cast<int>(a), static_cast<int>(b)});
    }
  }
  report.pairs_checked = pairs.size();
  if (pairs.empty()) return report;
  // Each placement is checked once; its copies take the result, moved.
  const TranslatedPairs alike(assembly.parts, options.share_translated_pairs,
                              [&](int p, const TranslatedPairs&) {
                                return std::vector<double>{report.part_tolerances[p]};
                              });
  const std::vector<std::size_t> source = FirstAlike(alike, pairs.size(), [&](std::size_t i) {
    return std::pair{pairs[i].a, pairs[i].b};
  });
  std::vector<std::size_t> checked;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (source[i] == i) checked.push_back(i);
  }
  PartScenes own;
  if (!scenes) {
    std::vector<bool> needed(n, false);
    for (const std::size_t i : checked) needed[pairs[i].a] = needed[pairs[i].b] = true;
    own = BuildPartScenes(assembly.parts, device, parallel, needed);
  }
  const PartScenes& built = scenes ? *scenes : own;
  std::vector<kernels::InterferenceResult> results(pairs.size());
  parallel.ParallelFor(checked.size(), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) {
      const std::size_t i = checked[c];
      kernels::InterferenceRequest request;
      request.tolerance =
          PairTolerance(report.part_tolerances, report.contact_tolerance, pairs[i].a, pairs[i].b);
      results[i] = kernels::MeasureInterference(*built[pairs[i].a], *built[pairs[i].b], request);
    }
  });
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (source[i] == i) continue;
    results[i] = results[source[i]];
    kernels::TranslateInterference(results[i], alike.Shift(pairs[source[i]].a, pairs[i].a));
  }
  report.pairs_shared = pairs.size() - checked.size();
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (!results[i].interferes) continue;
    const Part& a = assembly.parts[pairs[i].a];
    const Part& b = assembly.parts[pairs[i].b];
    const int inside = results[i].a_inside_b ? pairs[i].a : results[i].b_inside_a ? pairs[i].b : -1;
    Interpenetration found{pairs[i].a,
                           pairs[i].b,
                           results[i].max_depth,
                           results[i].area_inside,
                           results[i].deepest_point,
                           inside};
    const kernels::InterferenceResult& r = results[i];
    // The shaft stands out of its bore on the side it came in from; standing out as far on
    // both, it comes down the axis (whose largest component is positive).
    const auto approach = [&](int shaft, const Vec3& axis) {
      const Bounds& bounds = assembly.parts[shaft].bounds;
      const double out = 0.5 * (bounds.min + bounds.max - 2 * r.overlap_centroid).dot(axis);
      return out >= -1e-3 * bounds.diagonal() ? Vec3(-axis) : axis;
    };
    if (inside < 0 && r.overlap_surface.kind == AnalyticSurface::Kind::kCylinder) {
      found.fit_part = r.a_is_inner ? pairs[i].a : pairs[i].b;
      found.fit_onto = r.a_is_inner ? pairs[i].b : pairs[i].a;
      found.fit_direction = approach(found.fit_part, r.overlap_surface.axis);
      found.fit_radius = r.overlap_surface.radius;
      found.fit_axis_point = r.overlap_surface.origin;
    } else if (inside < 0 && !r.overlap_axis.isZero()) {
      // A prismatic pin: the smaller part goes into the other along the overlap's axis.
      const bool a_smaller = a.bounds.diagonal() <= b.bounds.diagonal();
      found.fit_part = a_smaller ? pairs[i].a : pairs[i].b;
      found.fit_onto = a_smaller ? pairs[i].b : pairs[i].a;
      found.fit_direction = approach(found.fit_part, CanonicalAxis(r.overlap_axis));
    }
    report.interpenetrations.push_back(found);
    const Vec3& p = results[i].deepest_point;
    if (inside >= 0) {
      const Part& inner = assembly.parts[inside];
      const Part& outer = inside == pairs[i].a ? b : a;
      diagnostics.Warn(
          "part-inside-part",
          fmt::format("part '{}' lies wholly inside part '{}' (down to {:.4g} {} below its "
                      "surface, deepest near ({:.4g}, {:.4g}, {:.4g})): one of them is "
                      "misplaced or a duplicate; they block each other in every direction",
                      inner.name, outer.name, results[i].max_depth, assembly.units.name, p.x(),
                      p.y(), p.z()));
      continue;
    }
    if (options.inferred_depth_fraction > 0 &&
        InferableInterference(found, options.inferred_depth_fraction)) {
      continue;  // inference declares it, and the run says so
    }
    std::string advice;
    if (found.fit_radius > 0) {
      advice = fmt::format(
          "if this is a press fit (the overlap is a cylinder of radius {:.4g} {}), declare it in "
          "the .anf: '{}'",
          found.fit_radius, assembly.units.name,
          FitLine(assembly, FitKind::kPressfit, found.fit_part, found.fit_onto,
                  found.fit_direction));
    } else if (found.fit_part >= 0) {
      advice = fmt::format(
          "if this is a press or snap fit (the overlap's faces are parallel to one axis), declare "
          "it in the .anf: '{}'",
          FitLine(assembly, FitKind::kPressfit, found.fit_part, found.fit_onto,
                  found.fit_direction));
    } else {
      advice = fmt::format("if they are one piece, declare them a unit in the .anf: '{}'",
                           UnitLine(assembly, {pairs[i].a, pairs[i].b}));
    }
    diagnostics.Warn(
        "interpenetration",
        fmt::format("parts '{}' and '{}' interpenetrate by up to {:.4g} {} (over about {:.4g} "
                    "{}^2 of surface; deepest near ({:.4g}, {:.4g}, {:.4g})) and no fit is "
                    "declared, so they block each other in every direction: {}",
                    a.name, b.name, results[i].max_depth, assembly.units.name,
                    results[i].area_inside, assembly.units.name, p.x(), p.y(), p.z(), advice));
  }
  return report;
}

}  // namespace archimedes
