// What every dataset of result.h5 holds: its description (axes in order) and the kind of
// quantity, from which its `units` attribute follows. The writer attaches both to every
// dataset it wrote, and a dataset missing here is a programming error; docs/result-h5.md lists
// the same paths (a test checks).
#pragma once

#include <span>
#include <string>

namespace archimedes {

enum class Quantity {
  kNone,           // names, flags, indices, counts: no units attribute
  kDimensionless,  // unit vectors, fractions: units "1"
  kLength,         // the run's unit
  kArea,           // the run's unit squared
  kSeconds,
};

struct DatasetInfo {
  const char* path;         // e.g. "/contacts/area"
  const char* description;  // what it holds, axes in order
  Quantity quantity;
};

std::span<const DatasetInfo> ResultDatasets();

// The info of the dataset at `path`, or nullptr.
const DatasetInfo* FindResultDataset(const std::string& path);

// The `units` attribute of a quantity in a run whose length unit is `unit` ("" for kNone).
std::string UnitsOf(Quantity quantity, const std::string& unit);

}  // namespace archimedes
