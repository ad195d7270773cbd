#include "archimedes/model/workcell.h"

#include <algorithm>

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
    if (e.subject == "remark" || e.subject == "inverter") continue;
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

}  // namespace archimedes
