// Filling the report templates. Private to reports.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace archimedes::reports {

// Puts each value where its marker is in the template; markers are found in the template
// alone, so nothing inside a value (a part named "@DATA@") is ever taken for one. Each marker
// must occur exactly once (std::logic_error otherwise).
std::string FillTemplate(const std::string& templ,
                         const std::vector<std::pair<std::string, std::string>>& fills);

// Script text that cannot close its <script> element early ("</" becomes "<\\/").
std::string ScriptText(std::string js);

}  // namespace archimedes::reports
