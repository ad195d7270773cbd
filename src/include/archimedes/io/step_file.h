// STEP (AP203/AP214/AP242) through OpenCASCADE XDE: product structure, names, placements, the
// file's length unit, and tessellation of every solid; AP242 tessellated shapes (which
// OpenCASCADE 7.6 does not translate) through io/step_tessellated.h.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "archimedes/core/diagnostics.h"
#include "archimedes/model/mesh.h"
#include "archimedes/model/pose.h"

namespace archimedes::io {

struct TessellationOptions {
  // Chordal deflection in millimetres; 0 means relative_deflection times the diagonal of the
  // whole file's bounding box.
  double linear_deflection_mm = 0.0;
  double relative_deflection = 2e-4;
  double angular_deflection = 0.5;  // radians
  // Whichever rule gives it, a part's deflection never exceeds this fraction of its own
  // bounding-box diagonal (a 3 mm nut in a model tens of metres across keeps its shape).
  double part_relative_deflection = 0.005;
};

struct StepLeaf {
  std::string product;     // product name (the part's base name)
  std::string path;        // occurrence path, e.g. "as1/nut-bolt-assembly/nut_1"
  Pose pose;               // product frame to file frame, translation in mm
  TriangleMesh mesh;       // file frame, mm
  double deflection_mm = 0.0;  // the chordal deflection its tessellation used
};

struct StepContent {
  std::vector<StepLeaf> leaves;  // in product-structure order
  std::string file_unit;         // canonical name of the file's length unit ("mm", "inch", ...)
  double deflection_mm = 0.0;    // the largest chordal deflection used (leaves may use less)
  std::vector<std::string> notes;  // products of several solids, split one part per solid
};

// Reads every leaf product occurrence; occurrences of products without a solid are a
// "missing-shape" warning. A file OpenCASCADE cannot read, or one with no solids (B-rep or
// tessellated), raises InputError naming it.
StepContent ReadStepFile(const std::filesystem::path& path, const TessellationOptions& options,
                         Diagnostics& diagnostics);

bool IsStepFile(const std::filesystem::path& path);

}  // namespace archimedes::io
