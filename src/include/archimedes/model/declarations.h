// Non-geometric declarations (the .anf file, seed figure 2): fits, tool operations,
// recommended subassemblies and grippers. Parsed as written, then resolved against the parts.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "archimedes/core/error.h"
#include "archimedes/model/mesh.h"

namespace archimedes {

struct Part;

enum class FitKind { kPressfit, kThreaded, kSnapfit };
const char* FitKindName(FitKind kind);

// Names are as written: a bare part name ("alpin", every instance) or an instance ("alpin_02").
struct FitDeclaration {
  FitKind kind = FitKind::kPressfit;
  std::string part_a, part_b;
  Vec3 direction = Vec3::Zero();  // P approaches Q along this; unit length after parsing
  SourceLocation where;
};

struct ToolDeclaration {
  std::string tool;
  std::string part_a, part_b;
  Vec3 point = Vec3::Zero();      // in the declaring file's units
  Vec3 direction = Vec3::Zero();  // unit length
  SourceLocation where;
};

struct SubassemblyDeclaration {
  std::string name;
  std::vector<std::string> parts;
  SourceLocation where;
};

struct GripperDeclaration {
  std::string gripper;
  std::vector<std::string> parts;
  SourceLocation where;
};

struct UnitsDeclaration {
  std::string name;
  double scale = 1.0;
  SourceLocation where;
};

// One .anf file as parsed.
// `unit NAME P Q ...`: a pre-assembled, purchased group (a bearing: rings and balls), planned
// as one part named NAME and never split.
struct PurchasedUnitDeclaration {
  std::string name;
  std::vector<std::string> parts;
  SourceLocation where;
};

struct Declarations {
  std::string file;
  std::optional<UnitsDeclaration> units;
  std::vector<FitDeclaration> fits;
  std::vector<ToolDeclaration> tools;
  std::vector<SubassemblyDeclaration> subassemblies;
  std::vector<GripperDeclaration> grippers;
  std::vector<PurchasedUnitDeclaration> purchased;

  bool empty() const {
    return !units && fits.empty() && tools.empty() && subassemblies.empty() && grippers.empty() &&
           purchased.empty();
  }
};

// Declarations resolved to part indices, with points in the run's unit.
struct ResolvedFit {
  FitKind kind = FitKind::kPressfit;
  int part_a = -1, part_b = -1;   // a approaches b along direction
  Vec3 direction = Vec3::Zero();
  bool from_bare_name = false;    // expanded from "every instance" names
  SourceLocation where;
};

struct ResolvedTool {
  std::string tool;
  int part_a = -1, part_b = -1;
  Vec3 point = Vec3::Zero();
  Vec3 direction = Vec3::Zero();
  SourceLocation where;
};

struct ResolvedSubassembly {
  std::string name;
  std::vector<int> parts;  // ascending
  SourceLocation where;
};

struct ResolvedDeclarations {
  std::vector<ResolvedFit> fits;
  std::vector<ResolvedTool> tools;
  std::vector<ResolvedSubassembly> subassemblies;
  std::vector<std::string> gripper_of_part;  // one per part; empty when none declared
  std::vector<std::string> sources;          // the .anf files that were read

  // True if some declared fit joins parts a and b (either order).
  bool HasFit(int a, int b) const;
};

// A declaration file together with the parts its names may refer to (the parts of the
// assembly file it belongs to) and the factor from its units to the run's.
struct ScopedDeclarations {
  Declarations declarations;
  std::vector<int> scope;         // part indices, ascending
  double length_scale = 1.0;      // multiply its points by this to get run units
};

// Replaces the members of every purchased unit by one part (their meshes together, named as
// the unit, at the place of its first member) and renumbers the files' scopes. A unit of one
// part, a part in two units, two units of one name, or a unit named as another part raise
// InputError naming file and line; later declarations name the unit, not its members.
void MergePurchasedUnits(std::vector<ScopedDeclarations>& files, std::vector<Part>& parts);

// Resolves names against parts. Unknown names, a fit of a part with itself, a part given two
// grippers, or a part in two overlapping subassemblies raise InputError naming file and line.
ResolvedDeclarations ResolveDeclarations(const std::vector<ScopedDeclarations>& files,
                                         const std::vector<Part>& parts);

}  // namespace archimedes
