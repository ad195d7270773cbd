// Length units. A run has one unit; every length in the model and the outputs is in it.
#pragma once

#include <optional>
#include <string>

#include "archimedes/core/error.h"

namespace archimedes {

// Millimetres per unit for the names we know (mm, cm, m, um, inch/in, ft/foot, ...),
// or nullopt for a name we cannot convert.
std::optional<double> MillimetresPerUnit(const std::string& name);

// The spelling written to outputs for a known unit ("inch" for "in", "mm" for "millimetre").
std::string CanonicalUnitName(const std::string& name);

struct Units {
  std::string name = "mm";
  // Lengths in geometry files that carry no unit of their own (STL, OBJ, ...) are multiplied by
  // this to give lengths in `name` (the SCALE of the .anf `units NAME SCALE` line).
  double unitless_scale = 1.0;
  // The .anf `units` line that set them (file empty: the default or the STEP file's own).
  SourceLocation where;
};

}  // namespace archimedes
