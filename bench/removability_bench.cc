// Benchmark of the removability stage (not a test): wall time and pair-direction queries per
// second at 1 and 2 threads on AS1, the interlocking puzzles and a generated 1,000-part grid,
// side by side with a baseline answering sampled queries of the same relation with FCL.
//
//   build/removability_bench [--shared DIR] [--grid NX NY NZ] [--fcl-samples K] [--only TEXT]
//                            [--stage-only]   (the stage's figures alone, for profiling)
#include <fcl/fcl.h>
#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "archimedes/blocking/removability.h"
#include "archimedes/checks/validate.h"
#include "archimedes/core/memory.h"
#include "archimedes/datasets/generators.h"
#include "archimedes/io/assembly_loader.h"
#include "archimedes/kernels/depth_raster.h"
#include "archimedes/kernels/embree_scene.h"
#include "bench_util.h"
#include "exact_clipping.h"

namespace fs = std::filesystem;
using namespace archimedes;
using bench::PeakRssMiB;
using bench::Seconds;

namespace {

struct FclBaseline {
  double queries_per_second = 0;
  double agreement = 0;  // fraction of sampled queries where FCL and Archimedes agree
  double culled = 0;     // fraction answered by the broad phase alone
  std::size_t samples = 0;
  double step = 0;
  std::size_t mean_steps = 0;
};

using FclModel = fcl::BVHModel<fcl::OBBRSSd>;

struct FclModels {
  std::vector<std::shared_ptr<FclModel>> models;
  double thinnest = std::numeric_limits<double>::infinity();
};

FclModels BuildFclModels(const Assembly& a) {
  FclModels out;
  for (const Part& p : a.parts) {
    auto model = std::make_shared<FclModel>();
    std::vector<fcl::Vector3d> points(p.mesh.vertices.begin(), p.mesh.vertices.end());
    std::vector<fcl::Triangle> triangles;
    for (const Triangle& t : p.mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    model->beginModel();
    model->addSubModel(points, triangles);
    model->endModel();
    out.models.push_back(model);
    out.thinnest = std::min(out.thinnest, p.bounds.size().minCoeff());
  }
  return out;
}

// Each sampled (direction, a, b) query: a moves along d from `tol` away to where its bounds
// clear b's, with FCL's continuous collision, CCDC_NAIVE: num_max_iterations discrete
// collision checks along the translation (conservative advancement misses translations into a
// mesh, DESIGN.md section 7). `step` is the distance between checks (0: half the thinnest
// part). `threads` threads sample independently (their own random streams) until `samples`
// queries in all, or `budget` seconds.
// With `broad_phase`, only the part of the translation where the mover's box overlaps the
// obstacle's (grown by the tolerance) is checked, and a query where they never overlap is
// answered free without FCL, as any user would cull. FCL's naive CCD makes min(num_max_iterations, ceil(1 / toc_err)) checks (10,000
// at the default toc_err): toc_err is set so that every step asked for is checked.
FclBaseline RunFcl(const Assembly& a, const FclModels& fcl_models, const RemovabilityResult& ours, double tol,
                   double step, std::size_t samples, double budget, int threads, bool broad_phase = false) {
  FclBaseline out;
  out.step = step > 0 ? step : std::max(0.5 * fcl_models.thinnest, tol);
  const int n = static_cast<int>(a.parts.size());
  struct Tally {
    std::size_t queries = 0, agree = 0, steps = 0, culled = 0;
  };
  std::vector<Tally> tallies(threads);
  const auto start = std::chrono::steady_clock::now();
  const auto sample = [&](int thread) {
    std::mt19937_64 rng(12345 + thread);
    std::uniform_int_distribution<int> pick_part(0, n - 1);
    std::uniform_int_distribution<int> pick_direction(0, static_cast<int>(ours.directions.size()) - 1);
    Tally& tally = tallies[thread];
    const std::size_t quota = (samples + threads - 1) / threads;
    for (; tally.queries < quota && (tally.queries % 64 != 0 || Seconds(start) < budget); ++tally.queries) {
      const int d = pick_direction(rng);
      const int i = pick_part(rng);
      int j = pick_part(rng);
      if (j == i) j = (j + 1) % n;
      const Vec3& dir = ours.directions[d];
      const Bounds& bi = a.parts[i].bounds;
      const Bounds& bj = a.parts[j].bounds;
      double reach = -std::numeric_limits<double>::infinity();
      double from = std::numeric_limits<double>::infinity();
      for (int c = 0; c < 8; ++c) {
        const Vec3 pj(c & 1 ? bj.max.x() : bj.min.x(), c & 2 ? bj.max.y() : bj.min.y(), c & 4 ? bj.max.z() : bj.min.z());
        const Vec3 pi(c & 1 ? bi.max.x() : bi.min.x(), c & 2 ? bi.max.y() : bi.min.y(), c & 4 ? bi.max.z() : bi.min.z());
        reach = std::max(reach, pj.dot(dir));
        from = std::min(from, pi.dot(dir));
      }
      const double length = std::max(tol, reach - from + tol);
      double t0 = tol, t1 = tol + length;  // the mover's offsets along dir to check
      if (broad_phase) {
        // The offsets at which the mover's box overlaps the obstacle's (grown by tol), axis by
        // axis: only there can they collide.
        for (int k = 0; k < 3 && t0 <= t1; ++k) {
          const double lo = bj.min[k] - tol - bi.max[k], hi = bj.max[k] + tol - bi.min[k];
          if (std::abs(dir[k]) < 1e-12) {
            if (lo > 0 || hi < 0) t1 = t0 - 1;
            continue;
          }
          const double enter = lo / dir[k], leave = hi / dir[k];
          t0 = std::max(t0, std::min(enter, leave));
          t1 = std::min(t1, std::max(enter, leave));
        }
        if (t0 > t1) {
          ++tally.culled;
          tally.agree += !ours.blocking.Get(d, i, j);
          continue;
        }
      }
      fcl::ContinuousCollisionRequestd request;
      request.ccd_solver_type = fcl::CCDC_NAIVE;
      request.ccd_motion_type = fcl::CCDM_TRANS;
      request.num_max_iterations = static_cast<std::size_t>(std::ceil((t1 - t0) / out.step)) + 2;
      request.toc_err = 1.0 / static_cast<double>(request.num_max_iterations);
      tally.steps += request.num_max_iterations;
      fcl::ContinuousCollisionResultd result;
      fcl::Transform3d begin = fcl::Transform3d::Identity(), end = fcl::Transform3d::Identity();
      begin.translation() = t0 * dir;
      end.translation() = t1 * dir;
      fcl::continuousCollide(fcl_models.models[i].get(), begin, end, fcl_models.models[j].get(),
                             fcl::Transform3d::Identity(), fcl::Transform3d::Identity(), request, result);
      tally.agree += result.is_collide == ours.blocking.Get(d, i, j);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(sample, t);
  sample(0);
  for (std::thread& t : pool) t.join();
  const double seconds = Seconds(start);
  Tally all;
  for (const Tally& t : tallies) {
    all.queries += t.queries;
    all.agree += t.agree;
    all.steps += t.steps;
    all.culled += t.culled;
  }
  out.culled = static_cast<double>(all.culled) / std::max<std::size_t>(1, all.queries);
  out.samples = all.queries;
  out.queries_per_second = all.queries / seconds;
  out.agreement = static_cast<double>(all.agree) / std::max<std::size_t>(1, all.queries);
  out.mean_steps = all.steps / std::max<std::size_t>(1, all.queries - all.culled);
  return out;
}

// One untimed run warms the caches and the pool; then the median of repeated runs (at least 5
// and 0.5 s), so that a stage of a few milliseconds is not one noisy reading.
struct StageTiming {
  double seconds = 0;
  RemovabilityStats phases;  // of the median run
  int runs = 0;
};
StageTiming TimeStage(const Assembly& assembly, const RemovabilityOptions& options,
                      const kernels::EmbreeDevice& device, int threads,
                      RemovabilityResult& result) {
  ParallelContext parallel(threads);
  result = ComputeRemovability(assembly, options, device, parallel);
  std::vector<std::pair<double, RemovabilityStats>> runs;
  const auto first = std::chrono::steady_clock::now();
  while (runs.size() < 5 || (Seconds(first) < 0.5 && runs.size() < 1000)) {
    const auto start = std::chrono::steady_clock::now();
    result = ComputeRemovability(assembly, options, device, parallel);
    runs.emplace_back(Seconds(start), result.stats);
  }
  std::nth_element(runs.begin(), runs.begin() + runs.size() / 2, runs.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  return {runs[runs.size() / 2].first, runs[runs.size() / 2].second, static_cast<int>(runs.size())};
}

// Only the stage's own figures, without the baselines (for profiling the stage).
bool only_the_stage = false;

// The renderer alone: every part's own depth image in each direction the stage sweeps (one
// of each opposite pair), at its raster level, at 1 thread (median of repeated passes).
struct RenderFigures {
  double seconds = 0;               // one pass
  std::size_t triangle_setups = 0;  // triangles rendered in one pass
};

RenderFigures TimeRenders(const Assembly& assembly, const RemovabilityOptions& options,
                          const RemovabilityResult& result) {
  const RasterLevels& levels = result.raster;  // the stage's own
  std::vector<Vec3> swept;
  for (const Vec3& d : result.directions) {
    if (std::none_of(swept.begin(), swept.end(),
                     [&](const Vec3& e) { return d.dot(e) < -1 + 1e-12; }))
      swept.push_back(d);
  }
  std::vector<std::vector<int>> plane_of;
  for (const Part& part : assembly.parts)
    plane_of.push_back(kernels::TrianglePlanes(part.mesh.vertices, part.mesh.triangles));
  // One frame per direction and level, made before the timing, as the stage makes them.
  std::vector<kernels::RasterFrame> frames;
  for (const Vec3& d : swept) {
    for (int l = 0; l < levels.Levels(); ++l)
      frames.push_back(kernels::MakeRasterFrame(d, assembly.bounds(), levels.LevelPixel(l)));
  }
  RenderFigures figures;
  for (const Part& part : assembly.parts) figures.triangle_setups += part.mesh.triangles.size();
  figures.triangle_setups *= swept.size();
  std::vector<double> passes;
  const auto first = std::chrono::steady_clock::now();
  while (passes.size() < 3 || (Seconds(first) < 0.3 && passes.size() < 200)) {
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < swept.size(); ++k) {
      for (std::size_t p = 0; p < assembly.parts.size(); ++p) {
        const Part& part = assembly.parts[p];
        const kernels::RasterFrame& frame = frames[k * levels.Levels() + levels.level[p]];
        kernels::RenderDepth(frame, part.mesh.vertices, part.mesh.triangles, plane_of[p],
                             RasterMargin(options.PartTolerance(static_cast<int>(p)), frame.pixel));
      }
    }
    passes.push_back(Seconds(start));
  }
  std::nth_element(passes.begin(), passes.begin() + passes.size() / 2, passes.end());
  figures.seconds = passes[passes.size() / 2];
  return figures;
}

void Bench(const std::string& label, const fs::path& input, std::size_t fcl_samples,
           const io::TessellationOptions& tessellation = {}) {
  ParallelContext loader(2);
  io::LoadRequest load;
  load.input = input;
  load.tessellation = tessellation;
  const Assembly assembly = io::LoadAssembly(load, loader).assembly;
  kernels::EmbreeDevice device;
  RemovabilityOptions options;
  options.contact_tolerance = ContactTolerance(assembly, ValidationOptions{});
  const std::size_t n = assembly.parts.size();
  double seconds[3] = {0, 0, 0};
  RemovabilityStats phases[3];
  RemovabilityResult result;
  int repeats[3] = {0, 0, 0};
  for (int threads : {1, 2}) {
    const StageTiming timing = TimeStage(assembly, options, device, threads, result);
    seconds[threads] = timing.seconds;
    phases[threads] = timing.phases;
    repeats[threads] = timing.runs;
  }
  const double queries = static_cast<double>(result.directions.size()) * n * (n - 1);
  const auto ms = [](double s) { return 1000 * s; };
  const auto print_phases = [&] {
    fmt::print(
        "{:<34} stage at 1 / 2 threads (median of {} / {} runs): scenes {:.3g} / {:.3g} ms, "
        "contacts {:.3g} / {:.3g} ms, rasters {:.3g} / {:.3g} ms, pair tests {:.3g} / {:.3g} ms; "
        "{} contact searches ({} more taken from translated copies), {} renders ({} more in "
        "windows for {} pairs of two levels; {} windows only outlined, probe rays meeting {} "
        "of their movers), {} pair tests ({} more taken from translated "
        "copies), {} settled by rays, {} by contact planes or axes and {} by bounding spheres, "
        "{} of {} partly covered pixels split into cells\n",
        "", repeats[1], repeats[2], ms(phases[1].scenes_seconds), ms(phases[2].scenes_seconds),
        ms(phases[1].contacts_seconds), ms(phases[2].contacts_seconds),
        ms(phases[1].render_seconds), ms(phases[2].render_seconds), ms(phases[1].compare_seconds),
        ms(phases[2].compare_seconds),
        result.stats.contact_pairs - result.stats.shared_contact_pairs,
        result.stats.shared_contact_pairs, result.stats.renders, result.stats.window_renders,
        result.stats.window_pairs, result.stats.windows_outlined, result.stats.blocked_by_probes,
        result.stats.pair_tests, result.stats.shared_pair_tests, result.stats.ambiguous,
        result.stats.settled_by_contacts, result.stats.settled_by_spheres,
        result.stats.split_pixels, result.stats.partial_pixels);
  };
  // The physical limit: every triangle set up once a direction, at 1e8 triangle
  // setups a core-second.
  std::size_t triangles = 0;
  for (const Part& part : assembly.parts) triangles += part.mesh.triangles.size();
  const double limit = static_cast<double>(triangles) * result.directions.size() / 1e8;
  const RenderFigures renders = TimeRenders(assembly, options, result);
  const auto print_limit = [&] {
    fmt::print(
        "{:<34} physical limit ({} triangles x {} directions at 1e8 triangle setups a "
        "core-second): {:.3g} ms, the stage at 1 thread {:.0f}x it; every part rendered alone in "
        "each direction, one of each opposite pair (more than the stage renders: it renders only "
        "the parts of the pairs it tests; {} triangle setups) {:.3g} ms at 1 "
        "thread, {:.0f} ns a triangle\n",
        "", triangles, result.directions.size(), ms(limit), seconds[1] / limit,
        renders.triangle_setups, ms(renders.seconds),
        1e9 * renders.seconds / std::max<std::size_t>(1, renders.triangle_setups));
  };
  if (only_the_stage) {
    fmt::print("{:<34} {:>5} {:>4} {:>8.3f} {:>8.3f} {:>10.3g} {:>10.3g}\n", label, n,
               result.directions.size(), seconds[1], seconds[2], queries / seconds[1],
               queries / seconds[2]);
    print_phases();
    print_limit();
    std::fflush(stdout);
    return;
  }
  // The baseline: discrete checks at the contact tolerance, at 1 and 2 threads like
  // the stage. And, for reference, the fastest FCL setting that cannot tunnel through a whole
  // part: half the thinnest part.
  // FCL's BVHs are built outside its timed queries (the stage builds its Embree BVHs inside).
  double fcl_build = std::numeric_limits<double>::infinity();
  for (int repeat = 0; repeat < 5; ++repeat) {
    const auto start = std::chrono::steady_clock::now();
    const FclModels built = BuildFclModels(assembly);
    fcl_build = std::min(fcl_build, Seconds(start));
  }
  const FclModels fcl_models = BuildFclModels(assembly);
  const double tol = options.contact_tolerance;
  const FclBaseline fine1 = RunFcl(assembly, fcl_models, result, tol, tol, fcl_samples, 3.0, 1);
  const FclBaseline fine2 = RunFcl(assembly, fcl_models, result, tol, tol, fcl_samples, 3.0, 2);
  const FclBaseline coarse = RunFcl(assembly, fcl_models, result, tol, 0, fcl_samples, 3.0, 2);
  const FclBaseline culled1 = RunFcl(assembly, fcl_models, result, tol, tol, fcl_samples, 3.0, 1, true);
  const FclBaseline culled2 = RunFcl(assembly, fcl_models, result, tol, tol, fcl_samples, 3.0, 2, true);
  const double ours1 = queries / seconds[1], ours2 = queries / seconds[2];
  fmt::print("{:<34} {:>5} {:>4} {:>8.3f} {:>8.3f} {:>10.3g} {:>10.3g} {:>10.3g} {:>10.3g} {:>7.1f}x {:>7.1f}x "
             "{:>10.3g} {:>10.3g} {:>7.1f}x {:>7.1f}x {:>10.3g} {:>7.1f}x {:>8.0f}\n",
             label, n, result.directions.size(), seconds[1], seconds[2], ours1, ours2,
             fine1.queries_per_second, fine2.queries_per_second, ours1 / fine1.queries_per_second,
             ours2 / fine2.queries_per_second, culled1.queries_per_second, culled2.queries_per_second,
             ours1 / culled1.queries_per_second, ours2 / culled2.queries_per_second,
             coarse.queries_per_second, ours2 / coarse.queries_per_second, PeakRssMiB());
  print_phases();
  print_limit();
  if (result.stats.shared_pair_tests + result.stats.shared_contact_pairs > 0) {
    // FCL answers every pair on its own: the stage so too, for the ratio without the pattern.
    RemovabilityOptions each_own = options;
    each_own.share_translated_pairs = false;
    RemovabilityResult own;
    const double own1 = TimeStage(assembly, each_own, device, 1, own).seconds;
    const double own2 = TimeStage(assembly, each_own, device, 2, own).seconds;
    fmt::print(
        "{:<34} each pair its own contacts and tests (no copies shared): {:.3g} / {:.3g} s at "
        "1 / 2 threads (medians), ratio bp {:.1f}x / {:.1f}x\n",
        "", own1, own2, queries / own1 / culled1.queries_per_second,
        queries / own2 / culled2.queries_per_second);
  }
  fmt::print("{:<34} FCL at tolerance steps: {} samples, step {:.3g}, at most {} checks a query, agrees {:.1f}%;"
             " with the broad phase: {} samples, {:.1f}% culled, at most {} checks a query run, agrees {:.1f}%;"
             " at part steps: {} samples, step {:.3g}, {} checks, agrees {:.1f}%\n",
             "", fine2.samples, fine2.step, fine2.mean_steps, 100 * fine2.agreement, culled2.samples,
             100 * culled2.culled, culled2.mean_steps, 100 * culled2.agreement, coarse.samples,
             coarse.step, coarse.mean_steps, 100 * coarse.agreement);
  // Every query of the relation at FCL's sampled rate, plus its BVHs: the time FCL would need
  // to answer what the stage answers, at one thread.
  const double fcl_relation = fcl_build + queries / fine1.queries_per_second;
  // The 20x target: what it leaves the stage, beside what the stage's BVHs alone take.
  const double fcl_bp_relation = queries / culled1.queries_per_second;
  fmt::print(
      "{:<34} BVHs: FCL's {:.3g} ms (outside its rate), the stage's Embree {:.3g} ms (inside); the "
      "whole "
      "relation with FCL at 1 thread, BVHs included: {:.3g} s, {:.1f}x the stage's time; with "
      "the broad phase, BVHs not included: {:.3g} ms, a twentieth of it {:.3g} ms\n",
      "", 1000 * fcl_build, 1000 * phases[1].scenes_seconds, fcl_relation,
      fcl_relation / seconds[1], 1000 * fcl_bp_relation, 1000 * fcl_bp_relation / 20);
  // The exact check by projected-triangle clipping over the same meshes and directions, at
  // equal threads; where it and the stage differ (declared fits and contacts aside, they
  // should not).
  double exact_seconds[3] = {0, 0, 0};
  reference::ExactRelation exact;
  for (int threads : {1, 2}) {
    ParallelContext parallel(threads);
    const auto start = std::chrono::steady_clock::now();
    exact = reference::ExactClippingRelation(assembly, result.directions, tol, parallel);
    exact_seconds[threads] = Seconds(start);
  }
  std::size_t stage_only = 0, exact_only = 0;
  for (int d = 0; d < exact.directions; ++d) {
    for (int a = 0; a < exact.parts; ++a) {
      for (int b = 0; b < exact.parts; ++b) {
        if (a == b) continue;
        const bool ours = result.blocking.Get(d, a, b), theirs = exact.Get(d, a, b);
        stage_only += ours && !theirs;
        exact_only += theirs && !ours;
        if (ours != theirs && std::getenv("ARCHIMEDES_BENCH_LIST_DIFFERENCES")) {
          fmt::print("  differs: {} along ({:.3f}, {:.3f}, {:.3f}) by {}: stage {}, exact {}\n",
                     assembly.parts[a].name, result.directions[d].x(), result.directions[d].y(),
                     result.directions[d].z(), assembly.parts[b].name, ours, theirs);
        }
      }
    }
  }
  fmt::print(
      "{:<34} exact clipping ({} triangles): {:.3g} / {:.3g} s at 1 / 2 threads, the stage {:.2f}x "
      "/ {:.2f}x faster; {} triangle pairs clipped; differs on {} triples set only by the stage "
      "(fits, contacts and interference held) and {} set only by the exact check, of {}\n",
      "", triangles, exact_seconds[1], exact_seconds[2], exact_seconds[1] / seconds[1],
      exact_seconds[2] / seconds[2], exact.clipped, stage_only, exact_only, queries);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  KeepFreedMemoryForReuse();  // as the CLI runs
  fs::path shared = fs::path(ARCHIMEDES_SOURCE_DIR) / ".." / "shared" / "datasets";
  int grid[3] = {10, 10, 5};
  std::size_t fcl_samples = 20000;
  std::string only;  // run only the inputs whose label contains this
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--shared" && i + 1 < argc) shared = argv[++i];
    else if (arg == "--grid" && i + 3 < argc) {
      for (int& g : grid) g = std::stoi(argv[++i]);
    } else if (arg == "--fcl-samples" && i + 1 < argc) fcl_samples = std::stoul(argv[++i]);
    else if (arg == "--only" && i + 1 < argc) only = argv[++i];
    else if (arg == "--stage-only")
      only_the_stage = true;
    else {
      fmt::print(stderr,
                 "usage: {} [--shared DIR] [--grid NX NY NZ] [--fcl-samples K] [--only TEXT] "
                 "[--stage-only]\n",
                 argv[0]);
      return 1;
    }
  }
  fmt::print("Removability stage (contacts, directions, blocking) over the default directions.\n"
             "Queries = directions x N x (N-1) ordered (direction, part, part) triples of the\n"
             "blocking relation; q/s = queries per second of the whole stage (the median of\n"
             "repeated runs after one warm-up run; the parts' Embree BVHs are built in the stage).\n"
             "Baseline: FCL 0.7 continuousCollide on BVHModel<OBBRSSd> with CCDC_NAIVE and\n"
             "CCDM_TRANS (discrete checks along the translation; its conservative advancement\n"
             "misses translations into a mesh), the mover starting one contact tolerance away and\n"
             "moving until its bounds clear the other part's, on randomly sampled queries of the\n"
             "same relation (at most 3 s of them), sampled by 1 and by 2 threads. 'FCL tol': a\n"
             "check every contact tolerance, with no broad phase (the old baseline, kept for\n"
             "reference); 'FCL+bp': the same behind a swept-bounding-box broad phase that checks\n"
             "only where the boxes overlap, as a user would run it (the honest baseline: 'ratio\n"
             "bp'); 'FCL part': a check every half of\n"
             "the thinnest part (fewest checks that cannot step over a part), 2 threads. FCL's\n"
             "check cap (ceil(1 / toc_err)) is lifted so every step asked for is checked. Ratios\n"
             "compare equal thread counts: Archimedes q/s / FCL q/s at 1 and at 2 threads.\n\n");
  fmt::print("{:<34} {:>5} {:>4} {:>8} {:>8} {:>10} {:>10} {:>10} {:>10} {:>8} {:>8} {:>10} {:>10} {:>8} {:>8} {:>10} {:>8} {:>8}\n",
             "input", "parts", "dirs", "1 thr s", "2 thr s", "q/s 1 thr", "q/s 2 thr", "FCL tol 1",
             "FCL tol 2", "ratio 1", "ratio 2", "FCL+bp 1", "FCL+bp 2", "ratio bp1", "ratio bp2",
             "FCL part", "ratio", "peak MiB");
  const auto bench = [&](const std::string& label, const fs::path& input) {
    if (label.find(only) != std::string::npos) Bench(label, input, fcl_samples);
  };
  // Its own directory: two benches at once must not delete each other's inputs.
  const fs::path scratch =
      fs::temp_directory_path() / fmt::format("archimedes-bench-{}", static_cast<long>(getpid()));
  try {
    const auto generated = datasets::GenerateBlockGrid(scratch / "grid", grid[0], grid[1], grid[2]);
    if (fs::is_directory(shared / "step") && fs::is_directory(shared / "puzzles")) {
      bench("AS1 (as1-oc-214.stp)", shared / "step" / "as1-oc-214.stp");
      std::vector<fs::path> puzzles;
      for (const auto& group : fs::directory_iterator(shared / "puzzles")) {
        for (const auto& dir : fs::directory_iterator(group.path())) puzzles.push_back(dir.path());
      }
      std::sort(puzzles.begin(), puzzles.end());
      for (const auto& dir : puzzles) bench("puzzle " + dir.filename().string(), dir);
    } else {
      fmt::print("({} has no step/ and puzzles/: AS1 and the puzzles are skipped)\n", shared.string());
    }
    bench(fmt::format("grid {}x{}x{} blocks with pins", grid[0], grid[1], grid[2]), generated.entry);
    // Real CAD the project can ship: the generated STEP cases (curved contacts, fits, threads)
    // and the other shared STEP models.
    for (const char* name : {"cone-sleeves", "shaft-bore", "bolted-plates", "bearing-pump"}) {
      const std::string label = fmt::format("{} (generated STEP)", name);
      if (label.find(only) != std::string::npos) bench(label, datasets::GenerateByName(name, scratch / name, 1).entry);
    }
    // The pump tessellated finer (about 80,000 triangles), as real CAD often comes.
    {
      const std::string label = "bearing-pump fine (generated STEP)";
      io::TessellationOptions fine;
      fine.angular_deflection = 0.12;
      if (label.find(only) != std::string::npos)
        Bench(label,
              datasets::GenerateByName("bearing-pump", scratch / "bearing-pump-fine", 1).entry,
              fcl_samples, fine);
    }
    for (const char* file : {"dm1-oc-214.stp", "trj3_s1-ct-214.stp"}) {
      if (fs::exists(shared / "step" / file)) bench(file, shared / "step" / file);
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "removability_bench: {}\n", e.what());
    fs::remove_all(scratch);
    return 1;
  }
  fs::remove_all(scratch);
  return 0;
}
