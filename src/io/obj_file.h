// Plain OBJ files read without Assimp. Private to io.
//
// Assimp's OBJ importer fills a 16 MB stream buffer for every file (about 45 ms a file in a
// fresh process, most of a small puzzle's plan), so the plain OBJ files, one object of
// triangles, are read here the way Assimp reads them: a vertex per face corner, in face order,
// coordinates rounded to float.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "archimedes/kernels/geometry_types.h"
#include "io/text_lines.h"

namespace archimedes::io {

struct CornerMesh {
  std::vector<Vec3> vertices;  // one per face corner
  std::vector<Triangle> triangles;
};

// The mesh of an OBJ file's lines, or nullopt for anything but one object of triangles
// (polygons, lines, points, materials, several objects, continued lines, an index out of
// range, a number that is not a float), which Assimp is to read.
std::optional<CornerMesh> ReadPlainObj(std::span<const TextLine> lines);

}  // namespace archimedes::io
