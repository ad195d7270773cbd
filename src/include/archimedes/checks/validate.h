// Validation of a loaded assembly: errors that stop the run (InputError) and warnings that
// are counted and reported while it goes on. Never changes geometry silently: the only edit,
// dropping degenerate triangles, is always reported.
#pragma once

#include <vector>

#include "archimedes/core/diagnostics.h"
#include "archimedes/core/parallel.h"
#include "archimedes/model/assembly.h"
#include "archimedes/model/part_scenes.h"

namespace archimedes {

struct ValidationOptions {
  // Contact tolerance as a fraction of the assembly's bounding-box diagonal. The tolerance
  // used is at least twice the tessellation deflection (both faces of a tessellated curved
  // contact may deviate by it).
  double relative_tolerance = 1e-4;
  double absolute_tolerance = 0.0;  // > 0 replaces the relative rule
  // Whichever rule gives it, a part's tolerance never exceeds this fraction of its own
  // bounding-box diagonal; a pair is judged at the smaller of its parts' tolerances.
  double part_relative_tolerance = 0.01;
  bool check_interference = true;
  // Copies of a pair moved together (one shape each up to a translation, equal tolerances,
  // placed alike) take the first pair's interference check, moved.
  bool share_translated_pairs = true;
  // > 0: a cylindrical interference at most this fraction of its radius deep gets no warning,
  // for inference makes it a fit (plan without --no-infer; InferenceOptions::max_depth_fraction).
  double inferred_depth_fraction = 0.0;
};

struct PartMeshReport {
  std::size_t degenerate_triangles_dropped = 0;
  std::size_t boundary_edges = 0;
  std::size_t non_manifold_edges = 0;
  std::size_t inconsistent_edges = 0;
  bool estimated_deflection = false;  // Part::deflection was measured on the mesh itself
};

struct Interpenetration {
  int part_a = -1, part_b = -1;  // a < b
  double max_depth = 0.0;        // run units
  double area = 0.0;             // surface area inside the other part, run units squared
  Vec3 deepest_point = Vec3::Zero();
  int inside = -1;  // the part that lies wholly inside the other, or -1
  // Where the overlap has an axis, the declaration that would make it a fit, `pressfit P Q d`
  // with P approaching Q along d (along the axis, from the side P stands out of): a cylinder
  // (a press fit's shaft P in its bore; fit_radius > 0, fit_axis_point on its axis), or faces
  // all along one direction (a prismatic pin, P the smaller part). `fit_part` is -1 otherwise.
  int fit_part = -1, fit_onto = -1;
  Vec3 fit_direction = Vec3::Zero();
  double fit_radius = 0.0;
  Vec3 fit_axis_point = Vec3::Zero();
};

// A cylindrical interference at most `depth_fraction` of its radius deep (what inference
// takes for a fit).
bool InferableInterference(const Interpenetration& i, double depth_fraction);

// The .anf line `unit "P+Q+..." P Q ...` for these parts.
std::string UnitLine(const Assembly& assembly, const std::vector<int>& parts);

// The .anf line `pressfit|threaded|snapfit P Q dx dy dz` for parts P and Q, names quoted where
// they need it, the direction to 4 digits (rounding noise shown as 0).
std::string FitLine(const Assembly& assembly, FitKind kind, int part, int onto, const Vec3& direction);

struct ValidationReport {
  double contact_tolerance = 0.0;  // run units: the model's (the largest a pair gets)
  std::vector<double> part_tolerances;  // run units, per part (at most contact_tolerance)
  std::vector<PartMeshReport> meshes;  // one per part
  std::vector<Interpenetration> interpenetrations;
  std::size_t pairs_checked = 0;
  // Of those, the ones given a translated copy's check (share_translated_pairs).
  std::size_t pairs_shared = 0;
};

// The tolerance ValidateAssembly uses for this assembly, and for each part.
double ContactTolerance(const Assembly& assembly, const ValidationOptions& options);
std::vector<double> PartTolerances(const Assembly& assembly, double model_tolerance,
                                   const ValidationOptions& options);

// The tolerance of a pair: the smaller of its parts' (the model's when none are given).
double PairTolerance(const std::vector<double>& part_tolerances, double model_tolerance, int a,
                     int b);

// Errors (InputError): no parts, an empty mesh, NaN or infinite coordinates, a transform that
// is not rigid, duplicate instance names. Warnings: degenerate triangles (dropped), open and
// non-manifold meshes, and interpenetrating pairs without a declared fit. When `scenes` is
// given it receives the scenes of every part (of the cleaned meshes), for later stages.
ValidationReport ValidateAssembly(Assembly& assembly, const ValidationOptions& options,
                                  const kernels::EmbreeDevice& device, ParallelContext& parallel,
                                  Diagnostics& diagnostics, PartScenes* scenes = nullptr);

}  // namespace archimedes
