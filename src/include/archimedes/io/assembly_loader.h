// One entry point for every input of DESIGN.md section 3: an .asm file, a STEP assembly, a
// directory of meshes in assembled pose, or the ASAP layout (config.json final_state).
#pragma once

#include <filesystem>
#include <optional>

#include "archimedes/core/diagnostics.h"
#include "archimedes/core/parallel.h"
#include "archimedes/io/step_file.h"
#include "archimedes/model/assembly.h"

namespace archimedes::io {

struct LoadRequest {
  std::filesystem::path input;
  std::optional<std::filesystem::path> anf;       // replaces the top-level sibling .anf
  std::optional<std::filesystem::path> workcell;  // replaces the sibling .workcell
  TessellationOptions tessellation;
};

struct LoadResult {
  Assembly assembly;  // parts named and posed, declarations resolved; not yet validated
  Diagnostics diagnostics;
  std::vector<std::string> notes;  // how each file of several objects was split into parts
};

// Which reader an input goes to; InputError for a missing input or an unsupported format.
InputFormat DetectFormat(const std::filesystem::path& input);

LoadResult LoadAssembly(const LoadRequest& request, ParallelContext& parallel);

// The seed's instance name: stem + "_" + global instance number, two digits at least.
std::string InstanceName(const std::string& base_name, int number);

}  // namespace archimedes::io
