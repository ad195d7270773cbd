// archimedes: the command line (DESIGN.md section 5). Exit codes: 0 done, 1 bad input,
// 2 internal error.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "archimedes/core/error.h"
#include "archimedes/core/memory.h"
#include "archimedes/core/names.h"
#include "archimedes/core/parallel.h"
#include "archimedes/outputs/atomic_file.h"
#include "archimedes/pipelines/batch.h"
#include "archimedes/pipelines/family.h"
#include "archimedes/pipelines/plan.h"
#include "archimedes/pipelines/program.h"

namespace {

constexpr int kExitBadInput = 1;
constexpr int kExitInternal = 2;

// plan, batch and family take it alike.
constexpr const char* kCountWorkHelp =
    "steps of work each exact count (linear, trees, and under gravity their standing counts) may "
    "take before it is reported as a lower bound (states and the moves and splits examined, and "
    "8 a contact point for each stability program; the same on every machine, unlike "
    "--time-limit)";

std::string CountText(const archimedes::planning::ExactCount& c) {
  std::string text = c.decimal.size() <= 24 ? c.decimal : fmt::format("~10^{:.2f}", c.log10);
  if (!c.exact) {
    text = fmt::format(">= {} (lower bound: the {} budget ran out{})", text, c.stopped_by,
                       c.bound_from.empty() ? "" : "; " + c.bound_from);
  }
  return text;
}

void PrintSequences(const archimedes::planning::SequenceResult& s) {
  namespace planning = archimedes::planning;
  // A search cut by its budget proves nothing: no plan found is not "no plan exists".
  const bool cut = s.geometric.exhausted || (s.problem.stability && s.optimized.exhausted);
  const char* verdict = s.feasible ? "feasible"
                        : cut      ? "unknown (the search budget ran out)"
                                   : "NOT feasible";
  fmt::print(
      "  sequences  {}; linear {}, trees {}{}{}{}\n", verdict, CountText(s.counts.linear),
      CountText(s.counts.trees),
      s.counts.standing ? ", linear standing " + CountText(*s.counts.standing) : "",
      s.counts.standing_trees ? ", trees standing " + CountText(*s.counts.standing_trees) : "",
      s.problem.workcell ? " (workcell mode)" : "");
  for (const std::string& note : s.notes) fmt::print("  note       {}\n", note);
  fmt::print(
      "  score      {:.1f} of 100 (cost {:.2f}, directions {:.2f}, freedom {:.2f}, free parts "
      "{:.2f})\n",
      s.score.score, s.score.cost, s.score.directions, s.score.freedom, s.score.free_parts);
  if (s.ranked.empty()) {
    if (!s.proof.empty()) fmt::print("  proof      {}\n", s.proof.front());
    // Every stuck group on the console; the witnesses are in plan.txt.
    const auto& groups = s.geometric.proof.groups;
    if (groups.size() > 1) {
      for (std::size_t g = 0; g < groups.size(); ++g) {
        std::string names;
        groups[g].parts.ForEach([&](int p) {
          names += (names.empty() ? "" : " ") + archimedes::QuoteName(s.problem.names[p]);
        });
        fmt::print("             group {}: {{{}}}\n", g + 1, names);
      }
    }
    if (s.geometric.proof.connectivity_only || (s.problem.stability && s.geometric.feasible)) {
      for (std::size_t k = 1; k < s.proof.size(); ++k) fmt::print("             {}\n", s.proof[k]);
    } else if (s.proof.size() > 1) {
      fmt::print(
          "             (what blocks each part and where, direction by direction: {} line{} in "
          "plan.txt)\n",
          s.proof.size() - 1, s.proof.size() == 2 ? "" : "s");
    }
    return;
  }
  const planning::Plan& best = s.ranked.front();
  std::string terms;
  const auto values = best.terms.Values();
  for (std::size_t i = 0; i < values.size(); ++i) {
    // Holds arise only under the stability rule: shown when a plan has one.
    if (planning::CostTerms::kNames[i] == std::string_view("holds") && values[i] == 0) continue;
    terms += fmt::format("{}{} {}", i ? ", " : "", planning::CostTerms::kNames[i], values[i]);
  }
  fmt::print("  best plan  cost {:g} ({}); {} steps, {}{}\n", best.cost, terms, best.steps.size(),
             best.origin, best.optimal ? ", optimal" : "");
  if (s.problem.stability && !s.stability.empty()) {
    const auto& states = s.stability.front();
    std::size_t least = 0;
    for (std::size_t k = 1; k < states.size(); ++k) {
      if (states[k].margin < states[least].margin - 1e-9) least = k;  // the first of equals
    }
    fmt::print("  stability  every state stands under gravity (friction {:g}){}\n",
               s.problem.stability->model().friction,
               states.empty() ? std::string()
                              : fmt::format("; least sideways margin {:.3g} g, after step {}",
                                            states[least].margin, least + 1));
  }
  if (s.ranked.size() > 1) {
    std::string costs;
    for (const auto& plan : s.ranked)
      costs += fmt::format("{}{:g}", costs.empty() ? "" : " ", plan.cost);
    fmt::print("  top {}      costs {}\n", s.ranked.size(), costs);
  }
  // One screen: the first steps of the plan.
  constexpr int kShown = 16;
  int shown = 0;
  std::size_t begin = 0;
  while (begin < s.plan_text.size() && shown < kShown) {
    const std::size_t end = s.plan_text.find('\n', begin);
    fmt::print("    {}\n", s.plan_text.substr(begin, end - begin));
    ++shown;
    begin = end == std::string::npos ? s.plan_text.size() : end + 1;
  }
  if (best.steps.size() > static_cast<std::size_t>(kShown)) {
    fmt::print("    ... {} more steps in plan.txt\n", best.steps.size() - kShown);
  }
}

// As plan's bound. Supervised (the default), a batch (or family) plans in worker processes, one
// assembly at a time each: each worker bounds itself. In one process (--in-process, MPI
// ranks), the process is bounded for every assembly its threads may plan at once.
void BoundBatchMemory(archimedes::pipelines::PlanRequest& plan, int threads, bool supervised) {
  const unsigned long long per_assembly = 4ULL * plan.sequences.budget.max_memory_bytes;
  if (supervised) {
    plan.memory_bound = per_assembly;
    plan.memory_bound_rule = "4 x --max-memory, in each worker process";
    return;
  }
  const int workers = archimedes::ParallelContext(threads).threads();
  plan.memory_bound = archimedes::BoundProcessMemory(workers * per_assembly);
  plan.memory_bound_rule = fmt::format("4 x --max-memory x {} threads", workers);
}

// plan, batch and family take --motions alike.
void AddMotionsOption(CLI::App* command, std::string& value) {
  command
      ->add_option("--motions", value,
                   "monotone: one translation a part or subassembly (with a proof when none "
                   "exists); multi: also search disassembly by several partial moves of groups "
                   "(interlocking puzzles, latches), the fewest moves to the first removal; auto: "
                   "multi only when no monotone plan is found")
      ->capture_default_str()
      ->check(CLI::IsMember({"monotone", "multi", "auto"}));
}

// plan, batch and family take the stability rule's options alike (DESIGN.md section 12).
struct StabilityFlags {
  std::vector<double> gravity;
  bool off = false;
};

void AddStabilityOptions(CLI::App* command, archimedes::pipelines::PlanRequest& plan,
                         StabilityFlags& flags) {
  command
      ->add_option("--gravity", flags.gravity,
                   "without a workcell: check that every state stands under gravity along "
                   "X Y Z (the product's frame; with a workcell gravity is the cell's -z)")
      ->expected(3);
  command
      ->add_option("--friction", plan.stability_options.friction,
                   "Coulomb friction coefficient of every contact and the fixture, for the "
                   "stability rule")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command->add_flag("--no-stability", flags.off,
                    "do not require every state to stand under gravity (on by default with a "
                    "workcell or --gravity)");
}

// Throws InputError for a zero or non-finite gravity.
void ApplyStabilityOptions(const StabilityFlags& flags, archimedes::pipelines::PlanRequest& plan) {
  plan.stability = !flags.off;
  if (flags.gravity.empty()) return;
  const archimedes::Vec3 g(flags.gravity[0], flags.gravity[1], flags.gravity[2]);
  if (!g.allFinite() || g.norm() < 1e-12) {
    throw archimedes::InputError("--gravity", 0, "the gravity direction must be a non-zero vector");
  }
  plan.stability_options.gravity = g.normalized();
}

archimedes::pipelines::PlanRequest::Motions MotionsMode(const std::string& value) {
  using Motions = archimedes::pipelines::PlanRequest::Motions;
  return value == "multi" ? Motions::kMulti : value == "auto" ? Motions::kAuto : Motions::kMonotone;
}

void PrintSummary(const archimedes::pipelines::PlanOutcome& outcome) {
  const archimedes::Assembly& a = outcome.assembly;
  long long triangles = 0;
  for (const auto& p : a.parts) triangles += static_cast<long long>(p.mesh.triangles.size());
  fmt::print("archimedes plan: {} ({}, units {})\n", a.input, archimedes::InputFormatName(a.format),
             a.units.name);
  fmt::print("  parts      {} ({} triangles)\n", a.parts.size(), triangles);
  for (const std::string& note : outcome.load_notes) fmt::print("  split      {}\n", note);
  if (a.tessellation_tolerance() > 0) {
    const bool measured =
        std::any_of(outcome.validation.meshes.begin(), outcome.validation.meshes.end(),
                    [](const auto& m) { return m.estimated_deflection; });
    fmt::print("  tessellation deflection {:.4g} {}{}\n", a.tessellation_tolerance(), a.units.name,
               measured ? " (measured on the meshes' smooth edges)" : "");
  }
  fmt::print("  contact tolerance {:.4g} {}\n", outcome.validation.contact_tolerance, a.units.name);
  fmt::print("  declarations {} fits, {} tool operations, {} subassemblies ({})\n",
             a.declarations.fits.size() - outcome.inferred.size(), a.declarations.tools.size(),
             a.declarations.subassemblies.size(),
             a.declarations.sources.empty()
                 ? std::string("no .anf")
                 : fmt::format("{}", fmt::join(a.declarations.sources, ", ")));
  if (!outcome.inferred.empty()) {
    std::map<std::string, int> by_kind;
    for (const auto& f : outcome.inferred) ++by_kind[archimedes::FitKindName(f.kind)];
    std::string kinds;
    for (const auto& [kind, count] : by_kind)
      kinds += fmt::format("{}{} {}", kinds.empty() ? "" : ", ", count, kind);
    fmt::print("  inferred   {} fits from the geometry ({}): {}\n", outcome.inferred.size(), kinds,
               outcome.inferred_path.string());
  }
  std::map<std::string, int> by_code;
  for (const auto& w : outcome.diagnostics.warnings()) ++by_code[w.code];
  std::string codes;
  for (const auto& [code, count] : by_code) codes += fmt::format(" {} x{}", code, count);
  fmt::print("  warnings   {}{}\n", outcome.diagnostics.warnings().size(), codes);
  fmt::print("  interpenetrating pairs without a declared fit: {}\n",
             outcome.validation.interpenetrations.size());
  const auto& r = outcome.removability;
  fmt::print("  contacts   {} patches between {} liaison pairs\n", r.contacts.size(),
             r.liaisons.size());
  fmt::print(
      "  blocking   {} directions, {} blocked (direction, part, part) triples; raster "
      "pixels {} {}, {} pair tests{}, {} settled by rays, {} by contact planes or axes and {} by "
      "bounding spheres\n",
      r.directions.size(), r.blocking.Count(),
      r.raster.CoarsestPixel() > r.raster.FinestPixel()
          ? fmt::format("{:.4g} to {:.4g}", r.raster.FinestPixel(), r.raster.CoarsestPixel())
          : fmt::format("{:.4g}", r.raster.FinestPixel()),
      a.units.name, r.stats.pair_tests,
      r.stats.shared_pair_tests > 0
          ? fmt::format(" (and {} taken from translated copies)", r.stats.shared_pair_tests)
          : "",
      r.stats.ambiguous, r.stats.settled_by_contacts, r.stats.settled_by_spheres);
  fmt::print(
      "             contacts {:.2f} s, depth rasters {:.2f} s, pair tests and sweeps {:.2f} s\n",
      r.stats.contacts_seconds, r.stats.render_seconds, r.stats.compare_seconds);
  PrintSequences(outcome.sequences);
  if (const auto& m = outcome.motions) {
    if (m->found) {
      fmt::print(
          "  motions    level {}{}: {} moves in all to take every part apart, {} configurations\n",
          m->first_removal_moves, m->optimal ? " (the fewest moves to the first removal)" : "",
          m->motions.size(), m->states);
    } else {
      fmt::print("  motions    {} ({} configurations)\n",
                 m->stopped_by.empty()
                     ? "no multi-move disassembly along these directions"
                     : "unknown (the search budget ran out: " + m->stopped_by + ")",
                 m->states);
    }
  }
  double total = 0;
  for (const auto& t : outcome.timings) total += t.seconds;
  fmt::print("  time       {:.2f} s\n", total);
  fmt::print("  wrote      {}, {}, {}\n", outcome.result_path.string(), outcome.plan_path.string(),
             outcome.report_path.string());
  if (outcome.suggestions > 0) {
    fmt::print(
        "  suggested  {} declaration{} that would remove the proof's obstacles: {} (add them "
        "to the .anf and plan again)\n",
        outcome.suggestions, outcome.suggestions == 1 ? "" : "s", outcome.suggested_path.string());
  }
}

}  // namespace

int main(int argc, char** argv) {
  archimedes::KeepFreedMemoryForReuse();
  archimedes::InstallInterruptCleanup();
  CLI::App app{"Archimedes: assembly sequence planning from CAD models."};
  app.require_subcommand(1);
  app.set_version_flag("--version", archimedes::pipelines::ToolVersion());

  archimedes::pipelines::PlanRequest plan;
  std::string input, out_dir, anf, workcell;
  bool no_interference = false;
  CLI::App* plan_cmd = app.add_subcommand(
      "plan",
      "Plan one assembly: contacts, blocking, counts of all sequences, the cheapest plan; writes "
      "DIR/result.h5, DIR/plan.txt and DIR/report.html.");
  plan_cmd
      ->add_option("INPUT", input,
                   "an .asm file, a STEP file (.stp/.step), a directory of meshes in "
                   "assembled pose, or an ASAP directory with config.json")
      ->required();
  plan_cmd->add_option("--out", out_dir, "output directory (default: INPUT's stem + '-plan')");
  plan_cmd->add_option("--threads", plan.threads, "worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  plan_cmd->add_option("--anf", anf, "declarations file (default: the input's sibling .anf)");
  plan_cmd->add_option("--workcell", workcell,
                       "workcell file (default: the input's sibling .workcell)");
  plan_cmd
      ->add_option("--tessellation-tolerance", plan.load.tessellation.linear_deflection_mm,
                   "STEP chordal deflection in mm (default: relative, see below)")
      ->check(CLI::PositiveNumber);
  plan_cmd
      ->add_option("--tessellation-relative", plan.load.tessellation.relative_deflection,
                   "STEP chordal deflection as a fraction of the model's diagonal")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  plan_cmd
      ->add_option("--tessellation-angle", plan.load.tessellation.angular_deflection,
                   "STEP angular deflection in radians")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  plan_cmd
      ->add_option("--contact-tolerance", plan.validation.absolute_tolerance,
                   "contact tolerance in the run's unit (default: relative, see below)")
      ->check(CLI::PositiveNumber);
  plan_cmd
      ->add_option("--contact-relative", plan.validation.relative_tolerance,
                   "contact tolerance as a fraction of the model's diagonal (at least twice "
                   "the tessellation deflection)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  std::string directions = "default";
  plan_cmd
      ->add_option("--directions", directions,
                   "direction set: axes (the 6 axes), default (26-neighbourhood, contact "
                   "normals and axes, declared directions), or N (default plus N evenly "
                   "spread directions)")
      ->capture_default_str();
  plan_cmd
      ->add_option("--raster-resolution", plan.removability.part_resolution,
                   "depth-raster pixels across each part (its pixel: the power-of-two step at or "
                   "below its diagonal over this, never below half its contact tolerance; a "
                   "pair is compared at its finer part's pixel)")
      ->capture_default_str()
      ->check(CLI::Range(4, 4096));
  plan_cmd->add_flag("--no-interference-check", no_interference,
                     "skip the search for interpenetrating parts");
  bool no_infer = false;
  plan_cmd->add_flag("--no-infer", no_infer,
                     "infer no press fits or threads from the geometry (default: infer them, "
                     "write DIR/inferred.anf; the .anf's declarations win)");
  std::string plan_motions = "monotone";
  AddMotionsOption(plan_cmd, plan_motions);
  StabilityFlags plan_stability;
  AddStabilityOptions(plan_cmd, plan, plan_stability);
  std::string plan_grasps;
  plan_cmd
      ->add_option("--grasps", plan_grasps,
                   "auto: in workcell mode, insert a part only while its gripper can take hold "
                   "of it (grasps found from the geometry, against the parts present)")
      ->check(CLI::IsMember({"auto"}));
  plan_cmd
      ->add_flag("--connected,!--no-connected", plan.sequences.connected,
                 "require every intermediate subassembly to be connected through contacts "
                 "(default; in workcell mode the planner lets parts stand on the fixture)")
      ->capture_default_str();
  std::string cost_file;
  plan_cmd
      ->add_option("--cost", cost_file,
                   "cost weights, JSON or TOML: tool_change, inversion, direction_change, "
                   "subassembly_operation, distinct_direction, tree_depth, hold (default: "
                   "tool_change = inversion = hold = 1, the rest 0)")
      ->check(CLI::ExistingFile);
  plan_cmd->add_option("--top", plan.sequences.top_k, "rank the K cheapest sequences")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  plan_cmd
      ->add_option("--max-states", plan.sequences.budget.max_states,
                   "search budget: states per search (past it counts are lower bounds)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  std::size_t max_memory_mib = plan.sequences.budget.max_memory_bytes >> 20;
  plan_cmd->add_option("--max-memory", max_memory_mib, "search budget: memory per search, MiB")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  plan_cmd
      ->add_option("--time-limit", plan.sequences.budget.max_seconds,
                   "search budget: seconds of the sequence stage (its searches share them)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  plan_cmd->add_option("--count-work", plan.sequences.count_work, kCountWorkHelp)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);

  archimedes::pipelines::PlanRequest batch_plan;
  std::vector<std::string> batch_inputs;
  std::string manifest, batch_out = "batch", batch_directions = "default", batch_cost;
  int batch_threads = 0;
  bool resume = false, in_process = false, batch_no_interference = false;
  std::size_t batch_memory_mib = batch_plan.sequences.budget.max_memory_bytes >> 20;
  CLI::App* batch_cmd = app.add_subcommand(
      "batch",
      "Plan many assemblies in parallel; writes DIR/batch.h5, DIR/batch.html and each "
      "assembly's outputs in DIR/assemblies/ID.");
  batch_cmd->add_option("INPUT", batch_inputs, "assemblies to plan (as for plan)");
  batch_cmd
      ->add_option("--manifest", manifest,
                   "a text file listing inputs, one per line ('#' comments; paths relative "
                   "to the manifest)")
      ->check(CLI::ExistingFile);
  batch_cmd->add_option("--out", batch_out, "output directory")->capture_default_str();
  batch_cmd
      ->add_option("--threads", batch_threads,
                   "worker processes, each planning one assembly at a time (default: all cores; "
                   "with --in-process or --mpi, threads shared by the assemblies)")
      ->check(CLI::NonNegativeNumber);
  batch_cmd->add_flag("--resume", resume,
                      "keep the assemblies already complete in DIR; plan the rest");
  batch_cmd->add_option("--directions", batch_directions, "direction set (as for plan)")
      ->capture_default_str();
  batch_cmd
      ->add_flag("--connected,!--no-connected", batch_plan.sequences.connected,
                 "connectivity rule (as for plan)")
      ->capture_default_str();
  batch_cmd->add_option("--cost", batch_cost, "cost weights, JSON or TOML (as for plan)")
      ->check(CLI::ExistingFile);
  batch_cmd->add_option("--top", batch_plan.sequences.top_k, "rank the K cheapest sequences")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  batch_cmd
      ->add_option("--max-states", batch_plan.sequences.budget.max_states,
                   "per-assembly limit: states per search")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  batch_cmd
      ->add_option("--max-memory", batch_memory_mib,
                   "per-assembly limit: memory per count, MiB; the process is bounded to 4 x this "
                   "x --threads")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  batch_cmd
      ->add_option("--time-limit", batch_plan.sequences.budget.max_seconds,
                   "per-assembly limit: seconds of the sequence stage (its searches share them)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  batch_cmd->add_option("--count-work", batch_plan.sequences.count_work, kCountWorkHelp)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  batch_cmd->add_flag("--no-interference-check", batch_no_interference,
                      "skip the search for interpenetrating parts");
  bool batch_no_infer = false;
  batch_cmd->add_flag("--no-infer", batch_no_infer, "infer no fits or threads (as for plan)");
  std::string batch_motions = "monotone";
  AddMotionsOption(batch_cmd, batch_motions);
  StabilityFlags batch_stability;
  AddStabilityOptions(batch_cmd, batch_plan, batch_stability);
  bool no_reports = false;
  batch_cmd->add_flag("--no-reports", no_reports,
                      "write no report.html per assembly (batch.html still)");
  bool use_mpi = false;
  batch_cmd->add_flag(
      "--mpi", use_mpi,
      "run under mpirun: the ranks share the inputs, rank 0 writes the batch files");
  batch_cmd->add_flag("--in-process", in_process,
                      "plan in this process only (no supervising process: a crash ends the batch, "
                      "and --resume continues it)");

  std::string family_file, family_out = "family";
  int family_threads = 0;
  bool family_in_process = false;
  archimedes::pipelines::PlanRequest family_plan;
  CLI::App* family_cmd = app.add_subcommand(
      "family",
      "Plan a product family (a base and its variants, from a JSON family file) and "
      "compare them; writes DIR/family.h5 and DIR/family.html.");
  family_cmd->add_option("FAMILY_FILE", family_file, "the family file (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  family_cmd->add_option("--out", family_out, "output directory")->capture_default_str();
  family_cmd
      ->add_option("--threads", family_threads,
                   "worker processes, as for batch (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  family_cmd
      ->add_option("--time-limit", family_plan.sequences.budget.max_seconds,
                   "per-variant limit: seconds of the sequence stage (its searches share them)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  family_cmd->add_option("--count-work", family_plan.sequences.count_work, kCountWorkHelp)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  std::size_t family_memory_mib = family_plan.sequences.budget.max_memory_bytes >> 20;
  family_cmd->add_option("--max-memory", family_memory_mib, "per-variant limit (as for batch)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  family_cmd->add_flag("--in-process", family_in_process,
                       "plan in this process only (as for batch)");
  bool family_no_infer = false;
  family_cmd->add_flag("--no-infer", family_no_infer, "infer no fits or threads (as for plan)");
  std::string family_motions = "monotone";
  AddMotionsOption(family_cmd, family_motions);
  StabilityFlags family_stability;
  AddStabilityOptions(family_cmd, family_plan, family_stability);

  std::string program_dir, program_workcell, program_locations, program_grasps,
      program_target = "vplus", program_out;
  CLI::App* program_cmd = app.add_subcommand(
      "program",
      "Translate DIR's plan (from plan) into a robot program: calls of the task library, "
      "as V+ source or a JSON task list.");
  program_cmd->add_option("DIR", program_dir, "an output directory of archimedes plan")
      ->required()
      ->check(CLI::ExistingDirectory);
  program_cmd
      ->add_option("--workcell", program_workcell, "the workcell file (grippers and their ranges)")
      ->required()
      ->check(CLI::ExistingFile);
  program_cmd
      ->add_option("--locations", program_locations, "named cell locations: NAME x y z [theta]")
      ->required()
      ->check(CLI::ExistingFile);
  program_cmd
      ->add_option("--grasps", program_grasps,
                   "grasps: a file of PART parallel_jaw WIDTH | PART vacuum [DX DY] lines, or auto "
                   "(found from the geometry at each step; written to DIR/grasps.auto)")
      ->required()
      ->check(CLI::ExistingFile | CLI::IsMember({"auto"}));
  program_cmd->add_option("--target", program_target, "vplus or json")
      ->capture_default_str()
      ->check(CLI::IsMember({"vplus", "json"}));
  program_cmd->add_option("--out", program_out,
                          "output file (default: DIR/program.v2 or DIR/program.json)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  const bool terminal = isatty(fileno(stderr));
  try {
    if (plan_cmd->parsed()) {
      plan.load.input = input;
      if (!anf.empty()) plan.load.anf = anf;
      if (!workcell.empty()) plan.load.workcell = workcell;
      plan.validation.check_interference = !no_interference;
      plan.infer = !no_infer;
      plan.check_grasps = plan_grasps == "auto";
      ApplyStabilityOptions(plan_stability, plan);
      plan.motions = plan_motions == "multi" ? archimedes::pipelines::PlanRequest::Motions::kMulti
                     : plan_motions == "auto"
                         ? archimedes::pipelines::PlanRequest::Motions::kAuto
                         : archimedes::pipelines::PlanRequest::Motions::kMonotone;
      plan.removability.directions = archimedes::DirectionSpec::Parse(directions);
      if (!cost_file.empty())
        plan.sequences.weights = archimedes::planning::CostWeights::Load(cost_file);
      plan.sequences.budget.max_memory_bytes = max_memory_mib << 20;
      // Loading and the geometry stages are bounded too, not only the counts.
      plan.memory_bound =
          archimedes::BoundProcessMemory(4 * plan.sequences.budget.max_memory_bytes);
      plan.memory_bound_rule = "4 x --max-memory";
      std::filesystem::path in(input);
      if (out_dir.empty()) {
        const std::string stem = in.has_stem() ? in.stem().string() : in.filename().string();
        out_dir = (in.filename().empty() ? in.parent_path().filename().string() : stem) + "-plan";
      }
      plan.out_dir = out_dir;
      const auto start = std::chrono::steady_clock::now();
      if (terminal) {
        plan.on_stage = [start](const std::string& stage) {
          const double t =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          fmt::print(stderr, "archimedes: [{:6.2f} s] {}\n", t, stage);
        };
      }
      const auto outcome = archimedes::pipelines::RunPlan(plan);
      for (const auto& w : outcome.diagnostics.warnings()) {
        fmt::print(stderr, "archimedes: warning: {}\n", w.message);
      }
      PrintSummary(outcome);
    }
    if (batch_cmd->parsed()) {
      namespace pl = archimedes::pipelines;
      std::vector<pl::BatchItem> items;
      if (!manifest.empty()) items = pl::ReadManifest(manifest);
      std::vector<std::filesystem::path> paths(batch_inputs.begin(), batch_inputs.end());
      for (pl::BatchItem& item : pl::ItemsFor(paths)) items.push_back(std::move(item));
      if (items.empty()) {
        throw archimedes::InputError("batch", 0, "no input: give INPUT... or --manifest FILE");
      }
      items = [&] {  // ids unique over the manifest and the command line together
        std::vector<std::filesystem::path> all;
        for (const pl::BatchItem& item : items) all.push_back(item.input);
        return pl::ItemsFor(all);
      }();
      pl::BatchRequest request;
      request.items = std::move(items);
      request.out_dir = batch_out;
      request.threads = batch_threads;
      request.resume = resume;
      request.in_process = in_process;
      batch_plan.validation.check_interference = !batch_no_interference;
      batch_plan.infer = !batch_no_infer;
      batch_plan.motions = MotionsMode(batch_motions);
      ApplyStabilityOptions(batch_stability, batch_plan);
      batch_plan.write_report = !no_reports;
      batch_plan.removability.directions = archimedes::DirectionSpec::Parse(batch_directions);
      if (!batch_cost.empty())
        batch_plan.sequences.weights = archimedes::planning::CostWeights::Load(batch_cost);
      batch_plan.sequences.budget.max_memory_bytes = batch_memory_mib << 20;
      BoundBatchMemory(batch_plan, batch_threads, !in_process && !use_mpi);
      request.plan = batch_plan;
      const std::size_t step = std::max<std::size_t>(1, request.items.size() / 10);
      request.on_progress = [terminal, step](const pl::BatchProgress& p) {
        const double rate = p.seconds > 0 ? p.done / p.seconds : 0;
        const std::string line =
            fmt::format("batch: {}/{} done, {} failed, {:.2f}/s, ETA {:.0f} s", p.done, p.total,
                        p.failed, rate, rate > 0 ? (p.total - p.done) / rate : 0.0);
        if (terminal) {
          fmt::print(stderr, "\r{:<70}{}", line, p.done == p.total ? "\n" : "");
        } else if (p.done % step == 0 || p.done == p.total) {
          fmt::print(stderr, "{}\n", line);
        }
      };
      int rank = 0;
      if (use_mpi) request.on_progress = nullptr;  // ranks print no interleaved progress lines
      const pl::BatchOutcome outcome =
          use_mpi ? pl::RunBatchMpi(request, rank) : pl::RunBatch(request);
      if (rank != 0) return 0;
      std::size_t failed = 0, feasible = 0;
      for (const auto& row : outcome.rows) {
        failed += !row.ok();
        feasible += row.ok() && row.feasible;
      }
      fmt::print(
          "archimedes batch: {} assemblies ({} already complete), {} planned, {} failed, {} "
          "feasible\n",
          outcome.rows.size(), outcome.skipped, outcome.rows.size() - failed, failed, feasible);
      for (const auto& row : outcome.rows) {
        if (!row.ok()) fmt::print("  failed     {}: {}\n", row.id, row.error);
      }
      fmt::print("  wrote      {}, {}\n", outcome.batch_h5.string(), outcome.batch_html.string());
    }
    if (program_cmd->parsed()) {
      archimedes::pipelines::ProgramRequest request;
      request.plan_dir = program_dir;
      request.workcell = program_workcell;
      request.locations = program_locations;
      request.grasps = program_grasps;
      request.target = program_target;
      request.out = program_out;
      const archimedes::pipelines::ProgramOutcome outcome =
          archimedes::pipelines::RunProgram(request);
      std::string counts;
      for (const auto& [r, n] : outcome.calls_by_routine) counts += fmt::format(" {} x{}", r, n);
      fmt::print("archimedes program: {} plan steps -> {} calls:{}\n  wrote      {}\n",
                 outcome.steps, outcome.calls, counts, outcome.program_path.string());
    }
    if (family_cmd->parsed()) {
      namespace pl = archimedes::pipelines;
      pl::FamilyRequest request;
      request.family_file = family_file;
      request.out_dir = family_out;
      request.threads = family_threads;
      request.in_process = family_in_process;
      family_plan.infer = !family_no_infer;
      family_plan.motions = MotionsMode(family_motions);
      ApplyStabilityOptions(family_stability, family_plan);
      family_plan.sequences.budget.max_memory_bytes = family_memory_mib << 20;
      BoundBatchMemory(family_plan, family_threads, !family_in_process);
      request.plan = family_plan;
      const pl::FamilyOutcome outcome = pl::RunFamily(request);
      fmt::print("archimedes family: {} ({} variants, the base first)\n", outcome.name,
                 outcome.rows.size());
      fmt::print("  platform   {} shared steps: {}\n", outcome.platform.size(),
                 archimedes::JoinNames(outcome.platform));
      const auto& base = outcome.rows.front();
      for (std::size_t i = 0; i < outcome.rows.size(); ++i) {
        const auto& r = outcome.rows[i];
        std::string what = !r.ok()      ? "error: " + r.error
                           : r.feasible ? "assemblable"
                                        : "NOT assemblable";
        if (r.best_cost) what += fmt::format(", cost {:g}", *r.best_cost);
        if (std::isfinite(outcome.cost_change[i]) && i > 0)
          what += fmt::format(" ({:+g})", outcome.cost_change[i]);
        const int d = outcome.divergence[i];
        if (i > 0 && d >= 0) {
          what += fmt::format(
              "; leaves the base at step {}: {} instead of {}", d + 1,
              d < static_cast<int>(r.sequence.size()) ? archimedes::QuoteName(r.sequence[d])
                                                      : "(ends)",
              d < static_cast<int>(base.sequence.size()) ? archimedes::QuoteName(base.sequence[d])
                                                         : "(the end)");
        }
        fmt::print("  {:<18} {}\n", r.id, what);
      }
      fmt::print("  wrote      {}, {}\n", outcome.family_h5.string(), outcome.family_html.string());
    }
  } catch (const archimedes::InputError& e) {
    fmt::print(stderr, "archimedes: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    // plan's stages name their input and stage; this is what is left (batch, family, program).
    fmt::print(stderr, "archimedes: error: out of memory\n");
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "archimedes: internal error: {}\n", e.what());
    return kExitInternal;
  }
  return 0;
}
