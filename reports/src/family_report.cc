#include "archimedes/reports/family_report.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "archimedes/reports/report.h"
#include "template_fill.h"

namespace archimedes::reports {

namespace assets {
std::string PagesCss();
std::string PagesJs();
std::string FamilyHtml();
std::string FamilyJs();
}  // namespace assets

std::string RenderFamilyReport(const std::string& name, const std::vector<std::string>& platform,
                               const std::vector<FamilyReportRow>& rows) {
  using json = nlohmann::ordered_json;
  json list = json::array();
  for (const FamilyReportRow& r : rows) {
    const BatchRow& b = r.row;
    list.push_back({{"id", b.id}, {"input", b.input}, {"error", b.error}, {"feasible", b.feasible},
                    {"best_cost", b.best_cost ? json(*b.best_cost) : json(nullptr)},
                    {"cost_change", std::isfinite(r.cost_change) ? json(r.cost_change) : json(nullptr)},
                    {"divergence", r.divergence}, {"sequence", b.sequence}, {"score", b.score},
                    {"report", r.report}});
  }
  const json data = {{"name", name}, {"platform", platform}, {"rows", list}};
  return FillTemplate(assets::FamilyHtml(),
                      {{"@TITLE@", EscapeHtml("Archimedes family: " + name)},
                       {"@DATA@", EscapeJsonForScript(data.dump(-1, ' ', false, json::error_handler_t::replace))},
                       {"/*@PAGES_CSS@*/", assets::PagesCss()},
                       {"//@PAGES_JS@", ScriptText(assets::PagesJs())},
                       {"//@APP@", ScriptText(assets::FamilyJs())}});
}

}  // namespace archimedes::reports
