// Triangle meshes from files through Assimp (STL, OBJ, PLY, OFF, glTF/GLB, ...).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "archimedes/core/diagnostics.h"
#include "archimedes/model/mesh.h"

namespace archimedes::io {

// True if the extension is a mesh format Assimp reads (not STEP, which OpenCASCADE reads).
bool IsMeshFile(const std::filesystem::path& path);

// One object of a mesh file: an OBJ `o`/`g` object, an ASCII STL `solid`, a glTF mesh node
// instance (its primitives together), ... (Assimp's scene nodes that hold meshes), in the
// file's frame (node transforms composed), vertices welded where bitwise equal.
struct MeshObject {
  std::string name;  // as the file names it; may be empty
  TriangleMesh mesh;
};

// The file's objects with triangles, in the file's order. Missing or unreadable files, parse
// failures, NaN or infinite coordinates and files without triangles raise InputError naming
// the file (and line, for text formats).
std::vector<MeshObject> ReadMeshObjects(const std::filesystem::path& path, Diagnostics& diagnostics);

// All triangles of the file as one mesh (its objects together).
TriangleMesh ReadMeshFile(const std::filesystem::path& path, Diagnostics& diagnostics);

}  // namespace archimedes::io
