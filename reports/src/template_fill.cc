#include "template_fill.h"

#include <algorithm>
#include <stdexcept>

namespace archimedes::reports {

std::string FillTemplate(const std::string& templ,
                         const std::vector<std::pair<std::string, std::string>>& fills) {
  std::vector<std::pair<std::size_t, std::size_t>> at;  // position, fill index
  for (std::size_t i = 0; i < fills.size(); ++i) {
    const std::size_t pos = templ.find(fills[i].first);
    if (pos == std::string::npos || templ.find(fills[i].first, pos + 1) != std::string::npos) {
      throw std::logic_error("the report template must hold " + fills[i].first + " once");
    }
    at.push_back({pos, i});
  }
  std::sort(at.begin(), at.end());
  std::string out;
  std::size_t from = 0;
  for (const auto& [pos, i] : at) {
    out.append(templ, from, pos - from);
    out += fills[i].second;
    from = pos + fills[i].first.size();
  }
  out.append(templ, from, std::string::npos);
  return out;
}


std::string ScriptText(std::string js) {
  for (std::size_t at = js.find("</"); at != std::string::npos; at = js.find("</", at + 3)) {
    js.replace(at, 2, "<\\/");
  }
  return js;
}

}  // namespace archimedes::reports
