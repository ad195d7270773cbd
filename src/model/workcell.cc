#include "archimedes/model/workcell.h"

#include <fmt/format.h>

#include <algorithm>

#include "archimedes/model/assembly.h"

namespace archimedes {

const WorkcellEntry* Workcell::Find(const std::string& subject, const std::string& key) const {
  for (const WorkcellEntry& e : entries) {
    if (e.subject == subject && e.key == key) return &e;
  }
  return nullptr;
}

std::vector<std::string> Workcell::Grippers() const {
  std::vector<std::string> names;
  for (const WorkcellEntry& e : entries) {
    if (e.subject == "remark" || e.subject == "inverter" || e.subject == "fixture") continue;
    if (std::find(names.begin(), names.end(), e.subject) == names.end()) {
      names.push_back(e.subject);
    }
  }
  return names;
}

int Workcell::Orientations() const {
  const WorkcellEntry* e = Find("inverter", "orientations");
  return e && e->number ? static_cast<int>(*e->number) : 2;
}

void ResolveFixture(Workcell& cell, const std::vector<Part>& parts) {
  cell.fixture_parts.clear();
  for (const FixtureHolds& holds : cell.fixture_holds) {
    for (const std::string& name : holds.names) {
      bool found = false;
      for (int p = 0; p < static_cast<int>(parts.size()); ++p) {
        if (parts[p].name == name || parts[p].base_name == name) {
          cell.fixture_parts.push_back(p);
          found = true;
        }
      }
      if (!found) {
        throw InputError(holds.where, fmt::format("the fixture holds '{}', which is no part of "
                                                  "the assembly (a part or instance name)",
                                                  name));
      }
    }
  }
  std::sort(cell.fixture_parts.begin(), cell.fixture_parts.end());
  cell.fixture_parts.erase(std::unique(cell.fixture_parts.begin(), cell.fixture_parts.end()),
                           cell.fixture_parts.end());
}

}  // namespace archimedes
