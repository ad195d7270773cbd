// Triangle meshes from files through Assimp (STL, OBJ, PLY, OFF, glTF/GLB, ...).
#pragma once

#include <filesystem>

#include "archimedes/core/diagnostics.h"
#include "archimedes/model/mesh.h"

namespace archimedes::io {

// True if the extension is a mesh format Assimp reads (not STEP, which OpenCASCADE reads).
bool IsMeshFile(const std::filesystem::path& path);

// All triangles of the file in its own frame (node transforms applied), vertices welded where
// bitwise equal. Missing or unreadable files, parse failures, NaN or infinite coordinates and
// files without triangles raise InputError naming the file (and line, for text formats).
TriangleMesh ReadMeshFile(const std::filesystem::path& path, Diagnostics& diagnostics);

}  // namespace archimedes::io
