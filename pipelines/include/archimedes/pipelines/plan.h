// The `plan` pipeline for one assembly: load, validate, removability, sequences; writes
// DIR/result.h5, DIR/plan.txt and DIR/report.html.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "archimedes/blocking/removability.h"
#include "archimedes/checks/validate.h"
#include "archimedes/core/diagnostics.h"
#include "archimedes/core/parallel.h"
#include "archimedes/inference/fit_inference.h"
#include "archimedes/io/assembly_loader.h"
#include "archimedes/model/assembly.h"
#include "archimedes/motions/multi_move.h"
#include "archimedes/outputs/result_file.h"
#include "archimedes/planning/sequence_planner.h"
#include "archimedes/stability/stability_model.h"

namespace archimedes::pipelines {

struct PlanRequest {
  io::LoadRequest load;
  ValidationOptions validation;
  RemovabilityOptions removability;  // contact_tolerance is taken from validation
  planning::SequenceOptions sequences;
  // Infer the press fits and threads the geometry shows (DIR/inferred.anf); the .anf's
  // declarations win. `plan --no-infer` clears it.
  bool infer = true;
  InferenceOptions inference;
  std::filesystem::path out_dir;
  bool write_report = true;  // DIR/report.html
  // Multi-move disassembly (DESIGN.md section 11; plan --motions): never, always, or only when
  // no monotone plan is found.
  enum class Motions { kMonotone, kMulti, kAuto };
  Motions motions = Motions::kMonotone;
  // Workcell mode: insert a part only while a grasp of its gripper is free (plan --grasps auto).
  bool check_grasps = false;
  // Stability under gravity (DESIGN.md section 12): on with a workcell, or with a gravity given
  // without one (plan --gravity); `plan --no-stability` turns it off.
  bool stability = true;
  StabilityOptions stability_options;
  int threads = 0;  // 0: all hardware threads
  // The process's memory bound (BoundProcessMemory), for the message when a stage reaches it;
  // 0 when none is set.
  unsigned long long memory_bound = 0;
  std::string memory_bound_rule;  // how the bound follows from the options, for that message
  // When set, the run uses this context's threads (a batch shares one pool between its
  // assemblies and their stages) and `threads` is ignored.
  ParallelContext* parallel = nullptr;
  // Called at the start of each stage (for progress on a terminal); may be empty.
  std::function<void(const std::string& stage)> on_stage;
};

struct PlanOutcome {
  Assembly assembly;
  ValidationReport validation;
  RemovabilityResult removability;
  planning::SequenceResult sequences;
  Diagnostics diagnostics;
  std::vector<std::string> load_notes;  // how files of several objects were split into parts
  std::vector<StageTiming> timings;
  std::string parameters_json;
  std::filesystem::path result_path;
  std::filesystem::path plan_path;
  std::filesystem::path report_path;
  // The fits inferred from the geometry (also in assembly.declarations.fits, after the
  // declared ones) and DIR/inferred.anf when there are any.
  std::vector<InferredFit> inferred;
  std::filesystem::path inferred_path;
  // When no plan exists: DIR/suggested.anf and how many declarations it suggests.
  std::filesystem::path suggested_path;
  int suggestions = 0;
  // When no plan exists: where the proof's blocking shows, for the report.
  std::vector<ProofWitness> witnesses;
  // The multi-move disassembly, when the search ran (PlanRequest::motions).
  std::optional<MultiMoveResult> motions;
};

// Runs the pipeline. Bad input raises InputError before anything is written; the result file
// appears only when complete.
PlanOutcome RunPlan(const PlanRequest& request);

const char* ToolVersion();

}  // namespace archimedes::pipelines
