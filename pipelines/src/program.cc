#include "archimedes/pipelines/program.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iterator>

#include "archimedes/core/error.h"
#include "archimedes/core/parallel.h"
#include "archimedes/io/assembly_loader.h"
#include "archimedes/io/declaration_files.h"
#include "archimedes/kernels/embree_scene.h"
#include "archimedes/outputs/atomic_file.h"
#include "archimedes/outputs/result_file.h"
#include "archimedes/pipelines/plan.h"
#include "archimedes/robot/grasp_finder.h"
#include "archimedes/robot/program.h"

namespace archimedes::pipelines {

namespace {

namespace rb = robot;

// The tessellation the plan used (its parameters, as PlanRequest writes them), so that the
// grasps are found on the planned meshes.
io::TessellationOptions PlannedTessellation(const std::string& parameters_json) {
  io::TessellationOptions options;
  const auto parameters = nlohmann::json::parse(parameters_json, nullptr, false);
  if (parameters.is_object() && parameters.contains("tessellation") && parameters["tessellation"].is_object()) {
    const auto& t = parameters["tessellation"];
    options.linear_deflection_mm = t.value("linear_deflection_mm", options.linear_deflection_mm);
    options.relative_deflection = t.value("relative_deflection", options.relative_deflection);
    options.angular_deflection = t.value("angular_deflection", options.angular_deflection);
  }
  return options;
}

}  // namespace

ProgramOutcome RunProgram(const ProgramRequest& request) {
  const std::filesystem::path& dir = request.plan_dir;
  const ResultSummary result = ReadResultSummary(dir / "result.h5");
  std::ifstream plan_in(dir / "plan.txt");
  if (!plan_in) throw InputError((dir / "plan.txt").string(), 0, "no plan.txt (run archimedes plan first)");
  const std::string plan_text((std::istreambuf_iterator<char>(plan_in)), std::istreambuf_iterator<char>());
  // A robot releases each part where the plan places it: only a plan known to stand.
  if (result.ranked > 0 && !result.first_stands) {
    throw InputError((dir / "result.h5").string(), 0,
                     "the plan was not checked to stand under gravity (planned with "
                     "--no-stability, or by a version before format 5): a robot would release "
                     "parts that may fall; plan again with the stability rule");
  }
  Units units;
  units.name = result.units;
  const Workcell cell = io::ReadWorkcellFile(request.workcell, units);
  const rb::LocationTable locations = rb::ReadLocations(request.locations);
  const bool auto_grasps = request.grasps == "auto";
  rb::GraspTable grasps;
  if (!auto_grasps) grasps = rb::ReadGrasps(request.grasps);

  rb::ProgramInput program;
  program.units = result.units;
  program.plan_file = (dir / "plan.txt").string();
  for (std::size_t i = 0; i < result.names.size(); ++i) program.parts.push_back({result.names[i], result.bounds[i]});
  for (const auto& t : result.tools) {
    program.tools.push_back({t.tool, result.names[t.part_a], result.names[t.part_b], t.point});
  }
  program.workcell = &cell;
  program.locations = &locations;
  program.grasps = &grasps;
  const std::vector<rb::PlanOperation> steps = rb::ParsePlanText(plan_text, program.plan_file);

  ProgramOutcome outcome;
  if (auto_grasps) {
    // The geometry again, as planned, to find grasps step by step.
    ParallelContext parallel(0);
    io::LoadRequest load;
    load.input = result.input;
    load.tessellation = PlannedTessellation(result.parameters);
    const Assembly assembly = io::LoadAssembly(load, parallel).assembly;
    std::vector<const TriangleMesh*> meshes;
    for (const Part& part : assembly.parts) meshes.push_back(&part.mesh);
    kernels::EmbreeDevice device;
    grasps = rb::FindPlanGrasps(steps, result.names, meshes, cell, device, program.plan_file);
    grasps.file = (dir / "grasps.auto").string();
    outcome.grasps_path = grasps.file;
  }
  const std::vector<rb::TaskCall> calls = rb::TranslatePlan(steps, program);
  const bool json = request.target == "json";
  outcome.program_path = request.out.empty() ? dir / (json ? "program.json" : "program.v2") : request.out;
  // Only once every step translated: nothing is written for a plan with an error.
  if (auto_grasps) {
    WriteFileAtomically(outcome.grasps_path, "# grasps found by archimedes program --grasps auto\n" + rb::GraspFileText(grasps));
  }
  WriteFileAtomically(outcome.program_path, json ? rb::EmitJson(calls, program, ToolVersion())
                                                 : rb::EmitVPlus(calls, program, ToolVersion()));
  outcome.steps = steps.size();
  outcome.calls = calls.size();
  for (const rb::TaskCall& c : calls) ++outcome.calls_by_routine[c.routine];
  return outcome;
}

}  // namespace archimedes::pipelines
