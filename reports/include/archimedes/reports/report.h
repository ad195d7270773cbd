// The HTML report (`DIR/report.html`): one self-contained page, working offline, with the
// run's summary, a 3D viewer playing the ranked sequences as flying parts, the liaison graph,
// the blocking heatmaps and the ranked sequences. three.js and all data are inlined.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "archimedes/blocking/removability.h"
#include "archimedes/checks/validate.h"
#include "archimedes/core/diagnostics.h"
#include "archimedes/inference/fit_inference.h"
#include "archimedes/model/assembly.h"
#include "archimedes/outputs/result_file.h"
#include "archimedes/planning/sequence_planner.h"

namespace archimedes::reports {

struct ReportInput {
  const Assembly& assembly;
  const ValidationReport& validation;
  const Diagnostics& diagnostics;
  const RemovabilityResult& removability;
  const planning::SequenceResult& sequences;
  const std::vector<StageTiming>& timings;
  std::string tool_version;
  std::span<const InferredFit> inferred = {};  // declarations inferred from the geometry
  std::span<const ProofWitness> witnesses = {};  // of the proof, when there is no plan
  const MultiMoveResult* motions = nullptr;      // when the multi-move search ran
};

struct ReportOptions {
  // Meshes beyond this many triangles in all are simplified for display (only); the page
  // says so.
  std::size_t display_triangles = 150'000;
};

std::string RenderReport(const ReportInput& input, const ReportOptions& options = {});

// Writes to a temporary name next to `path`, then renames.
void WriteReport(const std::filesystem::path& path, const std::string& html);

// Text made safe for HTML element content and attribute values.
std::string EscapeHtml(const std::string& text);
// JSON made safe inside <script type="application/json">: no '<', '>' or '&' characters, and
// no U+2028 / U+2029 line separators.
std::string EscapeJsonForScript(const std::string& json);

}  // namespace archimedes::reports
