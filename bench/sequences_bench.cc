// Benchmark of the sequence engine (not a test): states per second of the exact counts, the
// time of count_linear on an assembly with about 2^20 states, and the time of the optimal plan
// on 100-part generated assemblies.
//
//   build/sequences_bench [--pins K] [--grid NX NY NZ] [--input FILE]...
// Each --input (an assembly the CLI reads) adds its two counts.
#include <fmt/format.h>
#include <sys/resource.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "archimedes/blocking/removability.h"
#include "archimedes/blocking/tool_access.h"
#include "archimedes/checks/validate.h"
#include "archimedes/datasets/generators.h"
#include "archimedes/io/assembly_loader.h"
#include "archimedes/kernels/embree_scene.h"
#include "archimedes/planning/enumeration.h"
#include "archimedes/planning/optimizer.h"
#include "archimedes/planning/sequence_planner.h"
#include "bench_util.h"

namespace fs = std::filesystem;
using namespace archimedes;
using bench::PeakRssMiB;
using bench::Seconds;

namespace {

// Load, validate and compute the blocking relation: the planner's input.
planning::SequenceProblem Problem(const fs::path& input) {
  ParallelContext parallel(0);
  io::LoadRequest load;
  load.input = input;
  Assembly assembly = io::LoadAssembly(load, parallel).assembly;
  kernels::EmbreeDevice device;
  PartScenes scenes;
  Diagnostics diagnostics;
  ValidationOptions validation;
  validation.check_interference = false;
  const ValidationReport report =
      ValidateAssembly(assembly, validation, device, parallel, diagnostics, &scenes);
  RemovabilityOptions options;
  options.contact_tolerance = report.contact_tolerance;
  const RemovabilityResult removability = ComputeRemovability(assembly, options, scenes, parallel);
  return planning::BuildSequenceProblem(
      assembly, removability, ComputeToolAccess(assembly, scenes, report.contact_tolerance));
}

void Count(const std::string& label, const planning::SequenceProblem& problem, bool trees) {
  const planning::SeparationOracle oracle(problem);
  planning::EnumerationRequest request;
  request.budget.max_seconds = 300;
  const auto start = std::chrono::steady_clock::now();
  const planning::ExactCount c =
      trees ? planning::CountTrees(oracle, problem.AllParts(), request)
            : planning::CountLinear(oracle, problem.AllParts(), request);
  const double s = Seconds(start);
  fmt::print("{:<44} {:>12} states {:>8.3f} s {:>12.0f} states/s  {} = {}{}\n", label, c.states, s,
             c.states / s, trees ? "count_trees" : "count_linear", c.decimal,
             c.exact ? "" : " (lower bound)");
}

void Optimize(const std::string& label, const planning::SequenceProblem& problem) {
  const planning::SeparationOracle oracle(problem);
  planning::OptimizeRequest request;
  const auto start = std::chrono::steady_clock::now();
  const planning::OptimizeResult r = planning::OptimizePlans(oracle, request);
  const double s = Seconds(start);
  if (r.ranked.empty()) {
    fmt::print("{:<44} no plan found ({} states settled, {:.3f} s)\n", label, r.expanded, s);
    return;
  }
  const planning::Plan& best = r.ranked.front();
  fmt::print("{:<44} {:>12} states {:>8.3f} s  cost {:g} (tool changes {}, inversions {}){}\n",
             label, r.expanded, s, best.cost, best.terms.tool_changes, best.terms.inversions,
             best.optimal ? ", optimal" : "");
}

}  // namespace

int main(int argc, char** argv) {
  int pins = 20;
  int grid[3] = {5, 5, 2};
  std::vector<fs::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--pins" && i + 1 < argc) {
      pins = std::stoi(argv[++i]);
    } else if (arg == "--grid" && i + 3 < argc) {
      for (int& g : grid) g = std::stoi(argv[++i]);
    } else if (arg == "--input" && i + 1 < argc) {
      inputs.emplace_back(argv[++i]);
    } else {
      fmt::print(stderr, "usage: sequences_bench [--pins K] [--grid NX NY NZ] [--input FILE]...\n");
      return 1;
    }
  }
  const fs::path scratch = fs::temp_directory_path() / fmt::format("archimedes-seqbench-{}", getpid());
  fs::create_directories(scratch);
  fmt::print("sequence engine benchmark: one thread, exact counts by memoized search over part "
             "sets\n\n");

  // k pins on a plate: the connected states are the plate with any subset of pins (2^k).
  const auto on_plate = datasets::GeneratePinsOnPlate(scratch / "pins", pins);
  const planning::SequenceProblem pins_problem = Problem(on_plate.entry);
  Count(fmt::format("{} pins on a plate ({} parts)", pins, pins + 1), pins_problem, false);
  const auto small = datasets::GeneratePinsOnPlate(scratch / "pins16", 16);
  Count("16 pins on a plate", Problem(small.entry), true);
  const auto cap = datasets::GeneratePinsThroughPlateAndCap(scratch / "cap", 10);
  const planning::SequenceProblem cap_problem = Problem(cap.entry);
  Count("10 pins through a plate and a cap", cap_problem, false);
  Count("10 pins through a plate and a cap", cap_problem, true);
  for (const fs::path& input : inputs) {
    const planning::SequenceProblem problem = Problem(input);
    // As loaded: no fits inferred, so not the relation `plan` counts on threaded products.
    const std::string label = input.filename().string() + " (no inference)";
    Count(label, problem, false);
    Count(label, problem, true);
  }

  // 100-part assemblies with two grippers: the optimal plan has one tool change.
  const auto g = datasets::GenerateBlockGrid(scratch / "grid", grid[0], grid[1], grid[2]);
  {
    std::ofstream anf(g.entry.parent_path() / "grid.anf");
    anf << "gripper vacuum block\ngripper parallel_jaw pin\n";
  }
  Optimize(fmt::format("optimal plan, {}-part block grid", g.parts), Problem(g.entry));
  const auto hundred = datasets::GeneratePinsOnPlate(scratch / "pins99", 99);
  {
    std::ofstream anf(hundred.entry.parent_path() / "pins_on_plate.anf");
    anf << "gripper vacuum plate\ngripper parallel_jaw pin\n";
  }
  Optimize("optimal plan, 99 pins on a plate", Problem(hundred.entry));
  fmt::print("\npeak RSS {:.0f} MiB\n", PeakRssMiB());
  fs::remove_all(scratch);
  return 0;
}
