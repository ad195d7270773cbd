// The removability stage (seed 2.4.2's geometric engine): contacts and the liaison graph, the
// direction set, and the blocking relation over it, from depth rasters settled by Embree
// sweeps, combined with the contacts' infinitesimal constraints and the declared fits.
#pragma once

#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "archimedes/blocking/blocking_relation.h"
#include "archimedes/core/parallel.h"
#include "archimedes/kernels/contacts.h"
#include "archimedes/kernels/ray_sweep.h"
#include "archimedes/model/assembly.h"
#include "archimedes/model/part_scenes.h"

namespace archimedes {

namespace kernels {
class EmbreeDevice;
}

// `axes`, `default`, or a number N (the default set plus N Fibonacci-sphere directions).
struct DirectionSpec {
  enum class Kind { kAxes, kDefault, kFibonacci } kind = Kind::kDefault;
  int count = 0;

  // Throws InputError (naming the option) for anything else.
  static DirectionSpec Parse(const std::string& text);
  std::string ToString() const;
};

struct RemovabilityOptions {
  DirectionSpec directions;
  double contact_tolerance = 0.0;  // run units; > 0: the model's
  // Per part (run units, each at most contact_tolerance), or empty for the model's: a pair is
  // judged at the smaller of its parts' (validation's part_tolerances).
  std::vector<double> part_tolerances;
  double PartTolerance(int p) const {
    return part_tolerances.empty() ? contact_tolerance : part_tolerances[p];
  }
  double PairTolerance(int a, int b) const { return std::min(PartTolerance(a), PartTolerance(b)); }
  // Raster pixels across each part (RasterLevels).
  int part_resolution = 24;
  // Copies of a pair moved together (equal shapes, levels, tolerances and exact surfaces,
  // placed alike) take the first copy's contacts, and its test in each direction, moved.
  bool share_translated_pairs = true;
  // A coarser part's window (a pair of two levels) is rendered only for the pairs that its
  // outline (hull and depth range) and a few probe rays leave open; off, every window is
  // rendered (the same relation, slower: a check).
  bool settle_windows_early = true;
  double direction_angle = 0.0175;  // directions within 1 degree are one
  // Infinitesimal constraint: a is blocked along d by a contact normal n iff d.n exceeds the
  // larger of this and tolerance / sqrt(area of the normal's cluster): sliding along facets
  // that deviate from d by less than that sinks in by less than the tolerance over their size
  // (tessellated bores and fillets are faceted slightly askew).
  double tangent_slack = 1e-3;
  // Pairs that interpenetrate beyond the tolerance with no fit declared (validation finds
  // them): two solids already passing through each other cannot slide apart, so each blocks
  // the other in every direction.
  struct Interpenetrating {
    int part_a = -1, part_b = -1;
    double depth = 0.0;            // run units
    Vec3 point = Vec3::Zero();     // the deepest point found
    int inside = -1;               // the part lying wholly inside the other, or -1
  };
  std::vector<Interpenetrating> interpenetrating;
};

struct Contact {
  int part_a = -1, part_b = -1;  // a < b; normals point from a into b
  kernels::ContactPatch patch;
};

enum class DirectionOrigin : unsigned char { kAxis, kNeighbourhood, kContact, kDeclared, kFibonacci };
const char* DirectionOriginName(DirectionOrigin origin);

// Each part's raster pixel: its diagonal over part_resolution (never below half its
// tolerance), on levels a factor 4 apart from the median part's, the nearest level to its own:
// parts of like size share a level (and their images). A pair is compared at the finer of its
// two parts' pixels, the coarser part rendered there only around the finer one's footprint.
struct RasterLevels {
  double base = 1.0;       // the finest level's pixel, run units
  std::vector<int> level;  // per part: its pixel is base * 4^level
  double LevelPixel(int l) const { return std::ldexp(base, 2 * l); }
  double Pixel(int part) const { return LevelPixel(level[part]); }
  double PairPixel(int a, int b) const { return LevelPixel(std::min(level[a], level[b])); }
  int Levels() const;                          // 1 + the coarsest level
  double FinestPixel() const { return base; }  // some part is on level 0
  double CoarsestPixel() const { return level.empty() ? base : LevelPixel(Levels() - 1); }
};
struct RemovabilityStats {
  std::size_t renders = 0;         // (direction, part) depth images (one of d and -d each)
  // Pair tests of parts on different levels, each needing the coarser part rendered at the
  // pair's pixel around the finer one's footprint, and the window renders that served them
  // (a part's overlapping windows in one direction merged). Of the windows, those whose pairs
  // the window's outline (its hull and depth range) and probe rays settled were never
  // rendered: `window_renders` counts the rest.
  std::size_t window_pairs = 0, window_renders = 0, windows_outlined = 0;
  // Movers of pairs of two levels that probe rays met (kernels::ProbeSweepHit) before their
  // window was rendered.
  std::size_t blocked_by_probes = 0;
  std::size_t pair_tests = 0;      // (direction, pair) raster comparisons
  // (direction, pair) tests answered by an earlier pair's: the same two shapes placed alike,
  // moved together (RemovabilityOptions::share_translated_pairs).
  std::size_t shared_pair_tests = 0;
  std::size_t ambiguous = 0;  // of those, settled by Embree rays (probes or sweeps)
  // Of those, the ones the raster left open that a plane or an axis of the pair's contacts
  // settled free without a ray (kernels::PlaneSeparatesSweeps, CircleSeparatesSweeps).
  std::size_t settled_by_contacts = 0;
  // And those that needed a part's bounding sphere swept clear of the other
  // (kernels::SphereSeparatesSweeps): a ball leaving the raceway it does not touch.
  std::size_t settled_by_spheres = 0;
  // Partly covered suspect pixels the sweeps found nothing in, and of those the ones split
  // into cells (the rest cleared by exact clipping).
  std::size_t partial_pixels = 0, split_pixels = 0;
  std::size_t contact_pairs = 0;   // pairs examined for contacts
  std::size_t shared_contact_pairs = 0;  // of those, given a translated copy's contacts
  // Wall time of the phases, seconds (scenes: the parts' Embree BVHs, when the stage builds them).
  double scenes_seconds = 0, contacts_seconds = 0, render_seconds = 0, compare_seconds = 0;
};

struct RemovabilityResult {
  std::vector<Vec3> directions;
  std::vector<DirectionOrigin> direction_origins;
  std::vector<Contact> contacts;                // by pair, then largest patch first
  std::vector<std::pair<int, int>> liaisons;    // the contact graph: unique pairs, a < b
  BlockingRelation blocking;
  RasterLevels raster;  // the pixels the sweeps used (ExplainBlocking renders at them again)
  RemovabilityStats stats;
};

// Why an entry of the relation is set, with where it shows.
struct BlockingWitness {
  enum class Reason : unsigned char { kNone, kDeclaredFit, kInterpenetration, kContact, kCollision };
  Reason reason = Reason::kNone;
  // Contact: the patch's centroid; collision: where the mover meets the obstacle on its way;
  // interpenetration: the deepest point found.
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::Zero();  // contact: the normal the motion would press into (mover to obstacle)
  // Collision: how far the obstacle reaches along the motion from that point; interpenetration:
  // how deep the parts overlap.
  double depth = 0.0;
};

// Where a proof's blocking shows: `part`, of stuck group `group`, meets `by` there (a
// contact's centroid, where a collision starts, the deepest point of an interpenetration) when
// moving along `direction`. The report marks each in its group's colour.
struct ProofWitness {
  int group = -1, part = -1, by = -1, direction = -1;
  Vec3 point = Vec3::Zero();
};

// The witness of blocking[d][a][b] (reason kNone when it is not set): recomputed for this one
// entry as the stage decided it, for the proofs. `result` is ComputeRemovability's.
BlockingWitness ExplainBlocking(const Assembly& assembly, const RemovabilityOptions& options,
                                const RemovabilityResult& result, const PartScenes& scenes,
                                int d, int a, int b);

// Fits added after the relation was computed (inferred ones, explicit instances): each pair's
// entries become what the fit allows, as if it had been declared.
void ApplyAddedFits(std::span<const ResolvedFit> added, const RemovabilityOptions& options,
                    RemovabilityResult& result);

RasterLevels MakeRasterLevels(const Assembly& assembly, const RemovabilityOptions& options);

// The erosion margin in pixels.
int RasterMargin(double tolerance, double pixel);

// The inset and sample spacing of the Embree sweeps that settle ambiguous raster results.
kernels::SweepRequest SettlingSweep(double tolerance, double pixel);

// With the scenes of every part (BuildPartScenes), or building them.
RemovabilityResult ComputeRemovability(const Assembly& assembly,
                                       const RemovabilityOptions& options,
                                       const PartScenes& scenes, ParallelContext& parallel);
RemovabilityResult ComputeRemovability(const Assembly& assembly,
                                       const RemovabilityOptions& options,
                                       const kernels::EmbreeDevice& device,
                                       ParallelContext& parallel);

}  // namespace archimedes
