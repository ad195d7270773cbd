#include "archimedes/model/units.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <utility>

namespace archimedes {

namespace {

struct UnitName {
  const char* spelling;
  const char* canonical;
  double millimetres;
};

constexpr std::array<UnitName, 20> kUnits = {{
    {"mm", "mm", 1.0},         {"millimetre", "mm", 1.0},   {"millimeter", "mm", 1.0},
    {"cm", "cm", 10.0},        {"centimetre", "cm", 10.0},  {"centimeter", "cm", 10.0},
    {"m", "m", 1000.0},        {"metre", "m", 1000.0},      {"meter", "m", 1000.0},
    {"um", "um", 1e-3},        {"micron", "um", 1e-3},      {"micrometre", "um", 1e-3},
    {"in", "inch", 25.4},      {"inch", "inch", 25.4},      {"inches", "inch", 25.4},
    {"ft", "ft", 304.8},       {"foot", "ft", 304.8},       {"feet", "ft", 304.8},
    {"mil", "mil", 0.0254},    {"km", "km", 1e6},
}};

const UnitName* Find(const std::string& name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const UnitName& unit : kUnits) {
    if (lower == unit.spelling) return &unit;
  }
  return nullptr;
}

}  // namespace

std::optional<double> MillimetresPerUnit(const std::string& name) {
  if (const UnitName* unit = Find(name)) return unit->millimetres;
  return std::nullopt;
}

std::string CanonicalUnitName(const std::string& name) {
  if (const UnitName* unit = Find(name)) return unit->canonical;
  return name;
}

}  // namespace archimedes
