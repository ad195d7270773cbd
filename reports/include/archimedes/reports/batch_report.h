// batch.html: a self-contained page over a batch's rows: a sortable table, plots of the score
// distribution, parts against time and the counts (log scale), the failures with their
// messages, and a link to each assembly's own report.
#pragma once

#include <string>
#include <vector>

#include "archimedes/outputs/batch_file.h"

namespace archimedes::reports {

struct BatchReportRow {
  BatchRow row;
  std::string report;  // path of the assembly's report.html relative to batch.html; empty if none
};

std::string RenderBatchReport(const std::vector<BatchReportRow>& rows,
                              const std::string& title = "Archimedes batch");

}  // namespace archimedes::reports
