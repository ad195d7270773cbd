#include "archimedes/reports/batch_report.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "archimedes/reports/report.h"
#include "template_fill.h"

namespace archimedes::reports {

namespace assets {
std::string PagesCss();
std::string PagesJs();
std::string BatchHtml();
std::string BatchJs();
}  // namespace assets

std::string RenderBatchReport(const std::vector<BatchReportRow>& rows, const std::string& title) {
  using json = nlohmann::ordered_json;
  json data = json::array();
  auto finite = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  for (const BatchReportRow& r : rows) {
    const BatchRow& b = r.row;
    data.push_back(
        {{"id", b.id},
         {"input", b.input},
         {"error", b.error},
         {"parts", b.parts},
         {"inferred_fits", b.inferred_fits},
         {"feasible", b.feasible},
         {"score", b.score},
         {"best_cost", b.best_cost ? json(*b.best_cost) : json(nullptr)},
         {"count_linear", b.count_linear},
         {"count_trees", b.count_trees},
         {"log10_count_linear", b.ok() ? finite(b.log10_count_linear) : json(nullptr)},
         {"log10_count_trees", b.ok() ? finite(b.log10_count_trees) : json(nullptr)},
         {"counts_exact", b.counts_exact},
         {"seconds", b.seconds},
         {"report", r.report},
         {"level", b.first_removal_moves >= 0 ? json(b.first_removal_moves) : json(nullptr)}});
  }
  return FillTemplate(assets::BatchHtml(),
                      {{"@TITLE@", EscapeHtml(title)},
                       {"@DATA@", EscapeJsonForScript(data.dump(-1, ' ', false, json::error_handler_t::replace))},
                       {"/*@PAGES_CSS@*/", assets::PagesCss()},
                       {"//@PAGES_JS@", ScriptText(assets::PagesJs())},
                       {"//@APP@", ScriptText(assets::BatchJs())}});
}

}  // namespace archimedes::reports
