#include "archimedes/model/declarations.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "archimedes/core/names.h"
#include "archimedes/model/assembly.h"

namespace archimedes {

const char* FitKindName(FitKind kind) {
  switch (kind) {
    case FitKind::kPressfit: return "pressfit";
    case FitKind::kThreaded: return "threaded";
    case FitKind::kSnapfit: return "snapfit";
  }
  return "?";
}

bool ResolvedDeclarations::HasFit(int a, int b) const {
  return std::any_of(fits.begin(), fits.end(), [&](const ResolvedFit& f) {
    return (f.part_a == a && f.part_b == b) || (f.part_a == b && f.part_b == a);
  });
}

namespace {

struct NameMatch {
  std::vector<int> parts;
  bool bare = false;
};

std::string ListNames(const std::vector<int>& scope, const std::vector<Part>& parts) {
  std::string list;
  const std::size_t shown = std::min<std::size_t>(scope.size(), 12);
  for (std::size_t i = 0; i < shown; ++i) {
    if (i) list += ", ";
    list += QuoteName(parts[scope[i]].name);
  }
  if (scope.size() > shown) list += fmt::format(", ... ({} parts)", scope.size());
  return list;
}

NameMatch Match(const std::string& name, const std::vector<int>& scope,
                const std::vector<Part>& parts, const SourceLocation& where) {
  NameMatch match;
  for (int i : scope) {
    if (parts[i].name == name) return NameMatch{{i}, false};
  }
  for (int i : scope) {
    if (parts[i].base_name == name) match.parts.push_back(i);
  }
  if (!match.parts.empty()) {
    match.bare = true;
    return match;
  }
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].name == name || parts[i].base_name == name) {
      throw InputError(where, fmt::format("part '{}' is not in the assembly this file declares "
                                          "(its parts: {})",
                                          name, ListNames(scope, parts)));
    }
  }
  throw InputError(where, fmt::format("unknown part '{}' (parts: {})", name,
                                      ListNames(scope, parts)));
}

int MatchOne(const std::string& name, const std::vector<int>& scope,
             const std::vector<Part>& parts, const SourceLocation& where) {
  NameMatch match = Match(name, scope, parts, where);
  if (match.parts.size() != 1) {
    throw InputError(where, fmt::format("'{}' names {} instances; this declaration needs one "
                                        "instance (e.g. {})",
                                        name, match.parts.size(), QuoteName(parts[match.parts[0]].name)));
  }
  return match.parts[0];
}

void ResolveFile(const ScopedDeclarations& file, const std::vector<Part>& parts,
                 ResolvedDeclarations& out, std::vector<SourceLocation>& gripper_where) {
  const Declarations& d = file.declarations;
  for (const FitDeclaration& fit : d.fits) {
    const NameMatch a = Match(fit.part_a, file.scope, parts, fit.where);
    const NameMatch b = Match(fit.part_b, file.scope, parts, fit.where);
    bool any = false;
    for (int pa : a.parts) {
      for (int pb : b.parts) {
        if (pa == pb) continue;
        out.fits.push_back(
            ResolvedFit{fit.kind, pa, pb, fit.direction, a.bare || b.bare, fit.where});
        any = true;
      }
    }
    if (!any) {
      throw InputError(fit.where, fmt::format("{} of part '{}' with itself",
                                              FitKindName(fit.kind), parts[a.parts[0]].name));
    }
  }
  for (const ToolDeclaration& tool : d.tools) {
    const int a = MatchOne(tool.part_a, file.scope, parts, tool.where);
    const int b = MatchOne(tool.part_b, file.scope, parts, tool.where);
    if (a == b) {
      throw InputError(tool.where, fmt::format("tool operation '{}' joins part '{}' to itself",
                                               tool.tool, parts[a].name));
    }
    out.tools.push_back(ResolvedTool{tool.tool, a, b, tool.point * file.length_scale,
                                     tool.direction, tool.where});
  }
  for (const SubassemblyDeclaration& sub : d.subassemblies) {
    ResolvedSubassembly resolved{sub.name, {}, sub.where};
    std::set<int> members;
    for (const std::string& name : sub.parts) {
      for (int p : Match(name, file.scope, parts, sub.where).parts) {
        if (!members.insert(p).second) {
          throw InputError(sub.where, fmt::format("subassembly '{}' lists part '{}' twice",
                                                  sub.name, parts[p].name));
        }
      }
    }
    if (members.size() < 2) {
      throw InputError(sub.where,
                       fmt::format("subassembly '{}' has {} part; it needs at least 2", sub.name,
                                   members.size()));
    }
    resolved.parts.assign(members.begin(), members.end());
    for (const ResolvedSubassembly& other : out.subassemblies) {
      std::vector<int> common;
      std::set_intersection(other.parts.begin(), other.parts.end(), resolved.parts.begin(),
                            resolved.parts.end(), std::back_inserter(common));
      const bool nested = common.size() == other.parts.size() ||
                          common.size() == resolved.parts.size();
      if (!common.empty() && !nested) {
        throw InputError(sub.where,
                         fmt::format("subassembly '{}' shares part '{}' with subassembly '{}' "
                                     "({}) without containing it or lying inside it",
                                     sub.name, parts[common[0]].name, other.name,
                                     other.where.ToString()));
      }
      if (other.name == resolved.name) {
        throw InputError(sub.where, fmt::format("subassembly '{}' is declared twice (also {})",
                                                sub.name, other.where.ToString()));
      }
    }
    out.subassemblies.push_back(std::move(resolved));
  }
  for (const GripperDeclaration& gripper : d.grippers) {
    for (const std::string& name : gripper.parts) {
      for (int p : Match(name, file.scope, parts, gripper.where).parts) {
        std::string& current = out.gripper_of_part[p];
        if (!current.empty() && current != gripper.gripper) {
          throw InputError(gripper.where,
                           fmt::format("part '{}' is given gripper '{}' but already has '{}' ({})",
                                       parts[p].name, gripper.gripper, current,
                                       gripper_where[p].ToString()));
        }
        current = gripper.gripper;
        gripper_where[p] = gripper.where;
      }
    }
  }
}

}  // namespace

void MergePurchasedUnits(std::vector<ScopedDeclarations>& files, std::vector<Part>& parts) {
  const int count = static_cast<int>(parts.size());
  std::vector<int> unit_of(count, -1);  // per part: the unit it goes into
  struct Unit {
    const PurchasedUnitDeclaration* declaration;
    std::vector<int> members;  // ascending
  };
  std::vector<Unit> units;
  for (const ScopedDeclarations& file : files) {
    for (const PurchasedUnitDeclaration& unit : file.declarations.purchased) {
      std::set<int> members;
      for (const std::string& name : unit.parts) {
        for (int p : Match(name, file.scope, parts, unit.where).parts) {
          if (!members.insert(p).second) {
            throw InputError(unit.where, fmt::format("unit '{}' lists part '{}' twice", unit.name, parts[p].name));
          }
          if (unit_of[p] >= 0) {
            const PurchasedUnitDeclaration& other = *units[unit_of[p]].declaration;
            throw InputError(unit.where, fmt::format("part '{}' is already in unit '{}' ({})", parts[p].name,
                                                     other.name, other.where.ToString()));
          }
        }
      }
      if (members.size() < 2) {
        throw InputError(unit.where, fmt::format("unit '{}' has {} part; it needs at least 2", unit.name,
                                                 members.size()));
      }
      for (const Unit& other : units) {
        if (other.declaration->name == unit.name) {
          throw InputError(unit.where, fmt::format("unit '{}' is declared twice (first at {})", unit.name,
                                                   other.declaration->where.ToString()));
        }
      }
      for (int p : members) unit_of[p] = static_cast<int>(units.size());
      units.push_back(Unit{&unit, {members.begin(), members.end()}});
    }
  }
  if (units.empty()) return;
  for (const Unit& unit : units) {
    for (int p = 0; p < count; ++p) {
      if (unit_of[p] < 0 && (parts[p].name == unit.declaration->name || parts[p].base_name == unit.declaration->name)) {
        throw InputError(unit.declaration->where, fmt::format("unit '{}' is named as part '{}'",
                                                              unit.declaration->name, parts[p].name));
      }
    }
  }
  std::vector<Part> merged;
  std::vector<int> new_index(count, -1);
  for (int p = 0; p < count; ++p) {
    const int u = unit_of[p];
    if (u < 0) {
      new_index[p] = static_cast<int>(merged.size());
      merged.push_back(std::move(parts[p]));
      continue;
    }
    const Unit& unit = units[u];
    if (p != unit.members.front()) {
      new_index[p] = new_index[unit.members.front()];
      continue;
    }
    Part part;
    part.name = part.base_name = unit.declaration->name;
    part.source = parts[p].source;
    for (int m : unit.members) {
      part.mesh.Append(parts[m].mesh);
      part.deflection = std::max(part.deflection, parts[m].deflection);
    }
    part.bounds = part.mesh.bounds();
    new_index[p] = static_cast<int>(merged.size());
    merged.push_back(std::move(part));
  }
  parts = std::move(merged);
  for (ScopedDeclarations& file : files) {
    std::set<int> scope;
    for (int p : file.scope) scope.insert(new_index[p]);
    file.scope.assign(scope.begin(), scope.end());
  }
}

ResolvedDeclarations ResolveDeclarations(const std::vector<ScopedDeclarations>& files,
                                         const std::vector<Part>& parts) {
  ResolvedDeclarations out;
  out.gripper_of_part.assign(parts.size(), std::string());
  std::vector<SourceLocation> gripper_where(parts.size());
  for (const ScopedDeclarations& file : files) {
    out.sources.push_back(file.declarations.file);
    ResolveFile(file, parts, out, gripper_where);
  }
  return out;
}

}  // namespace archimedes
