// The seed's assembly file (.asm): "FILE m00 m01 ... m33" per line, recursive through
// FILEs that are themselves .asm files; poses compose.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "archimedes/core/error.h"
#include "archimedes/model/pose.h"

namespace archimedes::io {

struct AsmInstance {
  std::filesystem::path source;  // the part's geometry file
  Pose pose;                     // part frame to world
  SourceLocation where;          // the line that placed it (innermost .asm)
};

struct AsmTree {
  std::vector<std::filesystem::path> files;   // every .asm file read; [0] is the top
  std::vector<std::vector<int>> instances_of;  // per file: instances under it, ascending
  std::vector<AsmInstance> instances;          // leaf parts in file order (depth first)
};

// Reads the tree. Missing files, malformed lines, poses that are not rigid and cycles raise
// InputError naming the file and line.
AsmTree ReadAsmTree(const std::filesystem::path& top);

bool IsAsmFile(const std::filesystem::path& path);

}  // namespace archimedes::io
