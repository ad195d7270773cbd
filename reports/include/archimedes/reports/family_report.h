// family.html: a product family's variants side by side: which stay assemblable, their best
// sequences and costs, the platform line they share and where each leaves the base's sequence.
#pragma once

#include <string>
#include <vector>

#include "archimedes/outputs/batch_file.h"

namespace archimedes::reports {

struct FamilyReportRow {
  BatchRow row;
  std::string report;   // the variant's report.html relative to family.html; empty if none
  int divergence = -1;  // first step unlike the base's; -1 when none
  double cost_change = 0;  // NaN when there is no plan to compare
};

std::string RenderFamilyReport(const std::string& name, const std::vector<std::string>& platform,
                               const std::vector<FamilyReportRow>& rows);

}  // namespace archimedes::reports
