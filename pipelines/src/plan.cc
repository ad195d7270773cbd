#include "archimedes/pipelines/plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <memory>
#include <new>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <thread>
#include <tuple>

#include "archimedes/core/error.h"
#include "archimedes/core/names.h"
#include "archimedes/core/parallel.h"
#include "archimedes/kernels/embree_scene.h"
#include "archimedes/outputs/atomic_file.h"
#include "archimedes/reports/report.h"
#include "archimedes/robot/grasp_finder.h"

namespace archimedes::pipelines {

namespace {

class StageClock {
 public:
  explicit StageClock(const PlanRequest& request, std::vector<StageTiming>& timings)
      : request_(request), timings_(timings) {}

  template <typename Fn>
  auto Run(const std::string& name, Fn&& fn) {
    if (request_.on_stage) request_.on_stage(name);
    const auto start = std::chrono::steady_clock::now();
    struct Record {
      StageClock* clock;
      std::string name;
      std::chrono::steady_clock::time_point start;
      ~Record() {
        clock->timings_.push_back(StageTiming{
            name, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
      }
    } record{this, name, start};
    try {
      return fn();
    } catch (const std::bad_alloc&) {
      throw OutOfMemoryError(
          request_.load.input.string(), 0,
          request_.memory_bound > 0
              ? fmt::format("ran out of memory in the {} stage: the process is bounded to {} "
                            "MiB ({}); raise --max-memory for a model this large",
                            name, request_.memory_bound >> 20, request_.memory_bound_rule)
              : fmt::format("ran out of memory in the {} stage", name));
    }
  }

 private:
  const PlanRequest& request_;
  std::vector<StageTiming>& timings_;
};

std::string ParametersJson(const PlanRequest& request, const PlanOutcome& outcome) {
  nlohmann::ordered_json p;
  const io::TessellationOptions& t = request.load.tessellation;
  p["units"] = {{"name", outcome.assembly.units.name},
                {"unitless_scale", outcome.assembly.units.unitless_scale}};
  p["tessellation"] = {{"linear_deflection_mm", t.linear_deflection_mm},
                       {"relative_deflection", t.relative_deflection},
                       {"angular_deflection", t.angular_deflection},
                       {"deflection_used", outcome.assembly.tessellation_tolerance()}};
  p["contact_tolerance"] = outcome.validation.contact_tolerance;
  p["relative_tolerance"] = request.validation.relative_tolerance;
  p["absolute_tolerance"] = request.validation.absolute_tolerance;
  p["interference_check"] = request.validation.check_interference;
  p["infer"] = request.infer;
  p["directions"] = request.removability.directions.ToString();
  p["raster_part_resolution"] = request.removability.part_resolution;
  p["raster_pixel"] = outcome.removability.raster.FinestPixel();
  p["raster_pixel_max"] = outcome.removability.raster.CoarsestPixel();
  p["direction_angle"] = request.removability.direction_angle;
  p["tangent_slack"] = request.removability.tangent_slack;
  const planning::SequenceOptions& s = request.sequences;
  p["connected"] = s.connected;
  p["top_k"] = s.top_k;
  p["cost_weights"] = {{"tool_change", s.weights.tool_change},
                       {"inversion", s.weights.inversion},
                       {"direction_change", s.weights.direction_change},
                       {"subassembly_operation", s.weights.subassembly_operation},
                       {"distinct_direction", s.weights.distinct_direction},
                       {"tree_depth", s.weights.tree_depth}};
  p["budget"] = {{"max_states", s.budget.max_states},
                 {"max_memory_bytes", s.budget.max_memory_bytes},
                 {"max_seconds", s.budget.max_seconds},
                 {"count_work", s.count_work}};
  p["workcell_mode"] = outcome.sequences.problem.workcell;
  p["grasps_checked"] = outcome.sequences.problem.grasps.enabled;
  p["declarations"] = outcome.assembly.declarations.sources;
  p["workcell"] = outcome.assembly.workcell.file;
  p["format"] = InputFormatName(outcome.assembly.format);
  return p.dump();
}

// plan.txt: the plan in the seed's format, or the proof that none exists as '#' lines; then,
// when the multi-move search ran, its disassembly, a line a move (or why there is none).
std::string PlanFileText(const PlanOutcome& outcome) {
  const planning::SequenceResult& r = outcome.sequences;
  std::string text = r.plan_text;
  if (text.empty()) {
    for (const std::string& line : r.proof) text += "# " + line + "\n";
  }
  if (const auto& m = outcome.motions) {
    if (m->found) {
      text +=
          fmt::format("# multi-move disassembly: {} moves, the first removal at move {}{}\n",
                      m->motions.size(), m->first_removal_moves, m->optimal ? " (the fewest)" : "");
      std::vector<std::string> names;
      for (const Part& p : outcome.assembly.parts) names.push_back(p.name);
      for (const Motion& motion : m->motions) {
        text += FormatMotion(motion, names, outcome.removability.directions) + "\n";
      }
    } else if (!m->stopped_by.empty()) {
      text += fmt::format(
          "# multi-move disassembly: the search budget ran out ({}) after {} configurations\n",
          m->stopped_by, m->states);
    } else {
      text += fmt::format(
          "# multi-move disassembly: none exists along these directions ({} configurations)\n",
          m->states);
    }
  }
  return text;
}

// DIR/suggested.anf when no plan exists: for every stuck group of the proof, the declarations
// that would remove it (a press fit for each cylindrical interference in it, with its
// direction; else a unit of the group, which no translation splits), each with its evidence.
struct Suggestions {
  std::string text;
  int count = 0;
};
Suggestions SuggestedAnf(const PlanOutcome& outcome) {
  Suggestions out;
  if (!outcome.sequences.plan_text.empty()) return out;
  const Assembly& assembly = outcome.assembly;
  int group_number = 0;
  for (const planning::StuckGroup& group : outcome.sequences.geometric.proof.groups) {
    ++group_number;
    std::string fits;
    for (const Interpenetration& i : outcome.validation.interpenetrations) {
      if (i.fit_part < 0 || !group.parts.Test(i.part_a) || !group.parts.Test(i.part_b)) continue;
      ++out.count;
      const std::string over = i.fit_radius > 0
                                   ? fmt::format("over a cylinder of radius {:.4g} {}", i.fit_radius, assembly.units.name)
                                   : std::string("over faces parallel to the direction");
      fits += fmt::format("{}  # interference {:.4g} {} deep {}\n",
                          FitLine(assembly, FitKind::kPressfit, i.fit_part, i.fit_onto, i.fit_direction), i.max_depth,
                          assembly.units.name, over);
    }
    if (fits.empty()) {
      ++out.count;
      std::string names;
      group.parts.ForEach([&](int p) { names += " " + QuoteName(assembly.parts[p].name); });
      fits = fmt::format("unit {}{}  # no translation along the {} directions splits them\n",
                         QuoteName(fmt::format("stuck group {}", group_number)), names,
                         outcome.removability.directions.size());
    }
    out.text += fits;
  }
  if (out.count > 0) {
    out.text = "# Declarations that would remove each obstacle of the proof in plan.txt:\n"
               "# add them to the .anf and plan again.\n" +
               out.text;
  }
  return out;
}

// The inferred fits join the declarations (after the .anf's: their lines are those of
// DIR/inferred.anf) and the relation; their pairs leave the interferences without a fit.
void InferredFitsBecomeDeclarations(PlanOutcome& outcome, RemovabilityOptions& options,
                                    RemovabilityResult& result) {
  std::vector<ResolvedFit> added;
  for (std::size_t k = 0; k < outcome.inferred.size(); ++k) {
    // Line 3 onward: inferred.anf's two comment lines come first.
    added.push_back(ToResolvedFit(outcome.inferred[k], "inferred.anf", static_cast<int>(k) + 3));
  }
  ApplyAddedFits(added, options, result);
  ResolvedDeclarations& declarations = outcome.assembly.declarations;
  declarations.fits.insert(declarations.fits.end(), added.begin(), added.end());
  // Declared pairs were never listed: only the inferred ones leave.
  std::erase_if(outcome.validation.interpenetrations,
                [&](const Interpenetration& i) { return declarations.HasFit(i.part_a, i.part_b); });
  std::erase_if(options.interpenetrating, [&](const RemovabilityOptions::Interpenetrating& i) {
    return declarations.HasFit(i.part_a, i.part_b);
  });
}

// A point or normal as the proof prints it: 4 digits, rounding noise far below its largest
// coordinate shown as 0.
std::string Point(const Vec3& p) {
  const double noise = 1e-9 * p.cwiseAbs().maxCoeff();
  const auto c = [&](double v) { return std::abs(v) <= noise ? 0.0 : v; };
  return fmt::format("({:.4g}, {:.4g}, {:.4g})", c(p.x()), c(p.y()), c(p.z()));
}

// ExplainBlocking, each entry recomputed once: the proof's notes and the report's witness
// points ask for many of the same. Used from one thread at a time.
class BlockingExplainer {
 public:
  BlockingExplainer(const Assembly& assembly, const RemovabilityOptions& options,
                    const RemovabilityResult& result, const PartScenes& scenes)
      : assembly_(assembly), options_(options), result_(result), scenes_(scenes) {}
  const BlockingWitness& Explain(int d, int a, int b) {
    const auto [it, inserted] = cache_.try_emplace({d, a, b});
    if (inserted) it->second = ExplainBlocking(assembly_, options_, result_, scenes_, d, a, b);
    return it->second;
  }

 private:
  const Assembly& assembly_;
  const RemovabilityOptions& options_;
  const RemovabilityResult& result_;
  const PartScenes& scenes_;
  std::map<std::tuple<int, int, int>, BlockingWitness> cache_;
};

// The witnesses a proof of infeasibility gives for what it names, from the geometry. Entry
// notes recompute one pair in one direction each, so a proof naming many stops giving them.
planning::BlockingNotes ProofNotes(const Assembly& assembly, const RemovabilityOptions& options,
                                   std::shared_ptr<BlockingExplainer> explainer) {
  constexpr int kMaxEntryNotes = 500;
  auto entries = std::make_shared<int>(0);
  planning::BlockingNotes notes;
  const std::string unit = assembly.units.name;
  notes.pair = [&assembly, &options, unit](int a, int b) -> std::string {
    for (const auto& i : options.interpenetrating) {
      if ((i.part_a == a && i.part_b == b) || (i.part_a == b && i.part_b == a)) {
        if (i.inside >= 0) {
          return fmt::format(
              "{} lies wholly inside {} (down to {:.4g} {} below its surface, near {}), so "
              "each blocks the other in every direction",
              assembly.parts[i.inside].name, assembly.parts[i.inside == a ? b : a].name, i.depth,
              unit, Point(i.point));
        }
        return fmt::format(
            "they interpenetrate by up to {:.4g} {} (deepest near {}) and no fit is declared, "
            "so each blocks the other in every direction",
            i.depth, unit, Point(i.point));
      }
    }
    return {};
  };
  notes.entry = [explainer, unit, entries](int d, int a, int b) -> std::string {
    if (++*entries > kMaxEntryNotes) return {};
    const BlockingWitness& w = explainer->Explain(d, a, b);
    switch (w.reason) {
      case BlockingWitness::Reason::kDeclaredFit:
        return "their fit (declared or inferred)";
      case BlockingWitness::Reason::kContact:
        return fmt::format("contact at {}, normal {}", Point(w.point), Point(w.normal));
      case BlockingWitness::Reason::kCollision:
        if (w.depth <= 0) return "a collision further on";
        return fmt::format("meets it at {}, {:.4g} {} deep", Point(w.point), w.depth, unit);
      case BlockingWitness::Reason::kInterpenetration:
        return fmt::format("interpenetration, {:.4g} {} deep", w.depth, unit);
      case BlockingWitness::Reason::kNone:
        break;
    }
    return {};
  };
  return notes;
}

// Where each stuck group's blocking shows: for each part and what blocks it (one point a pair,
// whatever the direction), in turn across the groups so that each gets its share of at most
// kMaxWitnesses.
std::vector<ProofWitness> ProofWitnesses(const planning::SequenceResult& sequences,
                                         BlockingExplainer& explainer) {
  constexpr std::size_t kMaxWitnesses = 64;
  const std::vector<planning::StuckGroup>& groups = sequences.geometric.proof.groups;
  std::vector<ProofWitness> out;
  if (!sequences.ranked.empty() || groups.empty()) return out;
  std::vector<std::vector<ProofWitness>> candidates(groups.size());
  std::set<std::pair<int, int>> seen;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (const planning::Blocker& blocker : groups[g].blockers) {
      blocker.by.ForEach([&](int b) {
        if (candidates[g].size() < kMaxWitnesses &&
            seen.insert({std::min(blocker.part, b), std::max(blocker.part, b)}).second) {
          candidates[g].push_back({static_cast<int>(g), blocker.part, b, blocker.direction, {}});
        }
      });
    }
  }
  for (std::size_t round = 0; out.size() < kMaxWitnesses; ++round) {
    bool any = false;
    for (std::vector<ProofWitness>& c : candidates) {
      if (round >= c.size() || out.size() >= kMaxWitnesses) continue;
      any = true;
      ProofWitness w = c[round];
      const BlockingWitness& why = explainer.Explain(w.direction, w.part, w.by);
      if (why.reason == BlockingWitness::Reason::kNone ||
          why.reason == BlockingWitness::Reason::kDeclaredFit) {
        continue;  // no place to show
      }
      w.point = why.point;
      out.push_back(w);
    }
    if (!any) break;
  }
  return out;
}

}  // namespace

const char* ToolVersion() { return ARCHIMEDES_VERSION; }

PlanOutcome RunPlan(const PlanRequest& request) {
  const auto run_start = std::chrono::steady_clock::now();
  PlanOutcome outcome;
  std::optional<ParallelContext> own;
  ParallelContext& parallel = request.parallel ? *request.parallel : own.emplace(request.threads);
  StageClock clock(request, outcome.timings);
  const OutputDirectory out_dir(request.out_dir);  // before the work, not after it

  io::LoadResult loaded =
      clock.Run("load", [&] { return io::LoadAssembly(request.load, parallel); });
  outcome.assembly = std::move(loaded.assembly);
  outcome.diagnostics = std::move(loaded.diagnostics);
  outcome.load_notes = std::move(loaded.notes);
  if (request.stability_options.gravity && !outcome.assembly.workcell.file.empty()) {
    throw InputError("--gravity", 0,
                     fmt::format("the workcell {} sets gravity (the cell's -z, the product turned "
                                 "as each step says): give --gravity only without a workcell",
                                 outcome.assembly.workcell.file));
  }

  std::optional<kernels::EmbreeDevice> device;  // made in a stage: it can meet the memory bound
  PartScenes scenes;  // built once for validation, reused by removability
  ValidationOptions validation = request.validation;
  if (request.infer) validation.inferred_depth_fraction = request.inference.max_depth_fraction;
  outcome.validation = clock.Run("validate", [&] {
    device.emplace();
    return ValidateAssembly(outcome.assembly, validation, *device, parallel, outcome.diagnostics,
                            &scenes);
  });
  RemovabilityOptions removability = request.removability;
  removability.contact_tolerance = outcome.validation.contact_tolerance;
  removability.part_tolerances = outcome.validation.part_tolerances;
  for (const Interpenetration& i : outcome.validation.interpenetrations) {
    removability.interpenetrating.push_back(
        {i.part_a, i.part_b, i.max_depth, i.deepest_point, i.inside});
  }
  outcome.removability = clock.Run("removability", [&] {
    RemovabilityResult result = ComputeRemovability(outcome.assembly, removability, scenes, parallel);
    if (request.infer) {
      outcome.inferred = InferFits(InferenceInput{&outcome.assembly, outcome.validation.interpenetrations,
                                                  &result, &removability},
                                   request.inference);
      InferredFitsBecomeDeclarations(outcome, removability, result);
    }
    return result;
  });
  outcome.sequences = clock.Run("sequences", [&] {
    const std::vector<ToolAccess> access =
        ComputeToolAccess(outcome.assembly, scenes, outcome.validation.contact_tolerance);
    planning::SequenceProblem problem =
        planning::BuildSequenceProblem(outcome.assembly, outcome.removability, access);
    if (request.check_grasps && problem.workcell) {
      robot::GraspOptionsInput grasp_input;
      for (const Part& part : outcome.assembly.parts) grasp_input.meshes.push_back(&part.mesh);
      grasp_input.gripper_of_part = outcome.assembly.declarations.gripper_of_part;
      grasp_input.workcell = &outcome.assembly.workcell;
      problem.grasps.enabled = true;
      problem.grasps.candidates.resize(problem.orientations);
      problem.grasps.labels.resize(problem.orientations);
      for (int o = 0; o < problem.orientations; ++o) {
        for (const auto& candidates : robot::ComputeGraspCandidates(grasp_input, *device, o)) {
          std::vector<planning::PartSet> sets;
          std::vector<std::string> labels;
          for (const robot::GraspCandidate& c : candidates) {
            planning::PartSet set(problem.words());
            for (int b : c.blockers) set.Set(b);
            sets.push_back(std::move(set));
            labels.push_back(robot::GraspLabel(c.grasp));
          }
          problem.grasps.candidates[o].push_back(std::move(sets));
          problem.grasps.labels[o].push_back(std::move(labels));
        }
      }
    }
    const bool stability =
        request.stability && (problem.workcell || request.stability_options.gravity);
    if (stability) {
      problem.stability = std::make_shared<const planning::StabilityChecker>(
          BuildStabilityModel(outcome.assembly, outcome.removability,
                              outcome.validation.contact_tolerance, request.stability_options));
    }
    planning::SequenceOptions sequences = request.sequences;
    sequences.parallel = &parallel;
    auto explainer = std::make_shared<BlockingExplainer>(outcome.assembly, removability,
                                                         outcome.removability, scenes);
    planning::SequenceResult result = planning::PlanSequences(
        std::move(problem), sequences, ProofNotes(outcome.assembly, removability, explainer));
    outcome.witnesses = ProofWitnesses(result, *explainer);
    return result;
  });
  const bool multi =
      request.motions == PlanRequest::Motions::kMulti ||
      (request.motions == PlanRequest::Motions::kAuto && !outcome.sequences.feasible);
  if (multi) {
    outcome.motions = clock.Run("motions", [&] {
      MultiMoveRequest motions;
      motions.directions = outcome.removability.directions;
      motions.tolerance = outcome.validation.contact_tolerance;
      motions.max_states = request.sequences.budget.max_states;
      motions.max_seconds = request.sequences.budget.max_seconds;
      return PlanMultiMove(outcome.assembly, motions);
    });
  }
  outcome.parameters_json = ParametersJson(request, outcome);

  clock.Run("write", [&] {
    const auto write_start = std::chrono::steady_clock::now();
    std::error_code ec;
    // An earlier run's outputs go first, its result.h5 (the mark of a complete set) before
    // the rest: a run stopped part-way leaves none of them beside its own.
    for (const char* earlier : {"result.h5", "plan.txt", "report.html", "inferred.anf", "suggested.anf"}) {
      std::filesystem::remove(request.out_dir / earlier, ec);
    }
    outcome.result_path = request.out_dir / "result.h5";
    ResultFileWriter writer(outcome.result_path);
    writer.WriteHeader(ResultHeader{ToolVersion(), outcome.assembly.input,
                                    outcome.assembly.units.name, outcome.parameters_json});
    // A test aid: hold the write stage open, its temporary in place, to interrupt it there.
    if (const char* pause = std::getenv("ARCHIMEDES_TEST_PAUSE_IN_WRITE")) {
      std::this_thread::sleep_for(std::chrono::duration<double>(std::atof(pause)));
    }
    writer.WriteParts(outcome.assembly);
    writer.WriteInferredFits(outcome.inferred);
    writer.WriteValidation(outcome.validation, outcome.diagnostics);
    writer.WriteRemovability(outcome.removability);
    writer.WriteSequences(outcome.sequences);
    if (outcome.motions) {
      writer.WriteMotions(*outcome.motions, static_cast<int>(outcome.assembly.parts.size()),
                          outcome.removability.directions);
    }
    // The write stage's own time is not known until it ends: /timings holds it up to here, and
    // the total since the run began.
    std::vector<StageTiming> timings = outcome.timings;
    const auto now = std::chrono::steady_clock::now();
    timings.push_back({"write", std::chrono::duration<double>(now - write_start).count()});
    timings.push_back({"total", std::chrono::duration<double>(now - run_start).count()});
    writer.WriteTimings(timings);
    // plan.txt and report.html go first: a result.h5 on disk means the run's outputs are all
    // there.
    outcome.plan_path = request.out_dir / "plan.txt";
    WriteFileAtomically(outcome.plan_path, PlanFileText(outcome));
    // inferred.anf and suggested.anf only when there is something to say (an earlier run's
    // went above).
    if (!outcome.inferred.empty()) {
      outcome.inferred_path = request.out_dir / "inferred.anf";
      WriteFileAtomically(outcome.inferred_path, InferredAnfText(outcome.assembly, outcome.inferred));
    }
    const Suggestions suggested = SuggestedAnf(outcome);
    if (suggested.count > 0) {
      outcome.suggested_path = request.out_dir / "suggested.anf";
      WriteFileAtomically(outcome.suggested_path, suggested.text);
      outcome.suggestions = suggested.count;
    }
    if (request.write_report) {
      outcome.report_path = request.out_dir / "report.html";
      reports::WriteReport(
          outcome.report_path,
          reports::RenderReport(reports::ReportInput{
              outcome.assembly, outcome.validation, outcome.diagnostics, outcome.removability,
              outcome.sequences, outcome.timings, ToolVersion(), outcome.inferred,
              outcome.witnesses, outcome.motions ? &*outcome.motions : nullptr}));
    }
    writer.Commit();
    return 0;
  });
  return outcome;
}

}  // namespace archimedes::pipelines
