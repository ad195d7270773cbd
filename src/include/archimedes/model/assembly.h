// The in-memory model every stage reads: parts in assembled pose, units, declarations.
#pragma once

#include <string>
#include <vector>

#include "archimedes/model/declarations.h"
#include "archimedes/model/mesh.h"
#include "archimedes/model/pose.h"
#include "archimedes/model/units.h"
#include "archimedes/model/workcell.h"

namespace archimedes {

struct Part {
  std::string name;       // instance name, unique in the assembly ("alpin_02")
  std::string base_name;  // what a bare name in a declaration matches ("alpin")
  std::string source;     // the file the geometry came from
  Pose transform = Pose::Identity();  // local (source file) frame to world
  TriangleMesh mesh;                  // world space, run units
  Bounds bounds;                      // of mesh
  // Chordal deflection its tessellation used (run units); 0 for a mesh read as it is.
  double deflection = 0.0;
};

enum class InputFormat { kAssemblyFile, kStep, kMeshDirectory, kAsap, kSingleMesh };
const char* InputFormatName(InputFormat format);

struct Assembly {
  std::string input;  // as given on the command line
  InputFormat format = InputFormat::kAssemblyFile;
  Units units;
  std::vector<Part> parts;
  ResolvedDeclarations declarations;
  Workcell workcell;
  Bounds bounds() const;
  // The largest of the parts' tessellation deflections (run units); 0 when every mesh was read
  // as it is and has flat faces only.
  double tessellation_tolerance() const;
  int FindPart(const std::string& name) const;  // -1 if absent
};

}  // namespace archimedes
