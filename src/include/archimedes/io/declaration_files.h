// Readers for the non-geometric files: the .anf declarations and the workcell file.
#pragma once

#include <filesystem>

#include "archimedes/model/declarations.h"
#include "archimedes/model/units.h"
#include "archimedes/model/workcell.h"

namespace archimedes::io {

// Parses an .anf file (seed figure 2). Syntax errors, unknown keywords, wrong arity and zero
// or non-finite directions raise InputError with file and line. Names are resolved later.
Declarations ReadAnfFile(const std::filesystem::path& path);
Declarations ParseAnf(std::string_view text, const std::string& file_name);

// Parses a workcell file: "SUBJECT key = value [unit] [(remark)]" per line. Numbers with a
// length unit are also given in `run_units`.
Workcell ReadWorkcellFile(const std::filesystem::path& path, const Units& run_units);
Workcell ParseWorkcell(std::string_view text, const std::string& file_name,
                       const Units& run_units);

}  // namespace archimedes::io
