#include "archimedes/planning/plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>
#include <toml.hpp>

#include "archimedes/core/error.h"
#include "archimedes/core/json_input.h"

namespace archimedes::planning {

namespace {

double* WeightByName(CostWeights& w, const std::string& key) {
  static const std::map<std::string, double CostWeights::*> kFields = {
      {"tool_change", &CostWeights::tool_change},
      {"inversion", &CostWeights::inversion},
      {"direction_change", &CostWeights::direction_change},
      {"subassembly_operation", &CostWeights::subassembly_operation},
      {"distinct_direction", &CostWeights::distinct_direction},
      {"tree_depth", &CostWeights::tree_depth},
      {"hold", &CostWeights::hold}};
  const auto it = kFields.find(key);
  return it == kFields.end() ? nullptr : &(w.*(it->second));
}

constexpr const char* kKnownKeys =
    "tool_change, inversion, direction_change, subassembly_operation, distinct_direction, "
    "tree_depth, hold";

void SetWeight(CostWeights& w, const std::string& file, int line, const std::string& key,
               std::optional<double> value) {
  double* field = WeightByName(w, key);
  if (!field) {
    throw InputError(file, line,
                     fmt::format("unknown cost weight '{}' (known: {})", key, kKnownKeys));
  }
  if (!value) throw InputError(file, line, fmt::format("cost weight '{}' must be a number", key));
  if (!(*value >= 0.0) || !std::isfinite(*value)) {
    throw InputError(file, line,
                     fmt::format("cost weight '{}' must be finite and >= 0, not {}", key, *value));
  }
  *field = *value;
}

CostWeights LoadJson(const std::string& file, const std::string& text) {
  const nlohmann::json doc = ParseJsonInput(text, file);
  if (!doc.is_object()) throw InputError(file, 1, "a cost file holds one JSON object of weights");
  CostWeights w;
  for (const auto& [key, value] : doc.items()) {
    // nlohmann keeps no line numbers; find the key's first mention for the message.
    const std::size_t at = text.find('"' + key + '"');
    const int line = at == std::string::npos ? 0 : LineOfByte(text, at);
    SetWeight(w, file, line, key,
              value.is_number() ? std::optional<double>(value.get<double>()) : std::nullopt);
  }
  return w;
}

// Offset of the first byte that does not start a well-formed UTF-8 sequence (no overlongs,
// surrogates or code points past U+10FFFF), or npos.
std::size_t FirstInvalidUtf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    int length = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (c < 0x80)
      length = 1;
    else if (c >= 0xC2 && c <= 0xDF)
      length = 2;
    else if (c == 0xE0)
      length = 3, lo = 0xA0;
    else if (c == 0xED)
      length = 3, hi = 0x9F;
    else if (c >= 0xE1 && c <= 0xEF)
      length = 3;
    else if (c == 0xF0)
      length = 4, lo = 0x90;
    else if (c >= 0xF1 && c <= 0xF3)
      length = 4;
    else if (c == 0xF4)
      length = 4, hi = 0x8F;
    else
      return i;
    if (i + length > text.size()) return i;
    for (int k = 1; k < length; ++k) {
      const auto b = static_cast<unsigned char>(text[i + k]);
      if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) return i;
    }
    i += length;
  }
  return std::string_view::npos;
}

CostWeights LoadToml(const std::string& file, const std::string& text) {
  // TOML is UTF-8; toml11 3.7 reads past its buffer on some malformed sequences (found by
  // fuzzing), so they never reach it.
  if (const std::size_t bad = FirstInvalidUtf8(text); bad != std::string_view::npos) {
    throw InputError(
        file, LineOfByte(text, bad),
        fmt::format("not valid TOML: byte {} is not UTF-8 (TOML files are UTF-8)", bad + 1));
  }
  toml::value doc;
  try {
    std::istringstream in(text);
    doc = toml::parse(in, file);
  } catch (const toml::syntax_error& e) {
    const int line = static_cast<int>(e.location().line());
    throw InputError(file, line,
                     "not valid TOML (see the parser's report below)\n" + std::string(e.what()));
  }
  CostWeights w;
  for (const auto& [key, value] : doc.as_table()) {
    const int line = static_cast<int>(value.location().line());
    std::optional<double> number;
    if (value.is_floating()) number = value.as_floating();
    if (value.is_integer()) number = static_cast<double>(value.as_integer());
    SetWeight(w, file, line, key, number);
  }
  return w;
}

}  // namespace

CostWeights CostWeights::Load(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(file, 0, "cannot read the cost file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".json") return LoadJson(file, text);
  if (ext == ".toml") return LoadToml(file, text);
  throw InputError(file, 0, "a cost file must end in .json or .toml");
}

double CostTerms::Cost(const CostWeights& w) const {
  return w.tool_change * tool_changes + w.inversion * inversions +
         w.direction_change * direction_changes + w.subassembly_operation * subassembly_operations +
         w.distinct_direction * distinct_directions + w.tree_depth * tree_depth + w.hold * holds;
}

CostTerms MeasurePlan(const SequenceProblem& problem, const std::vector<PlanStep>& steps) {
  CostTerms terms;
  int last_gripper = -1;
  int last_direction = -1;
  std::vector<int> used_directions;
  // Tree depth: each part's current subassembly, and that subassembly's depth.
  std::vector<int> group(problem.parts, -1);
  std::vector<int> depth;
  for (const PlanStep& step : steps) {
    if (step.kind == StepKind::kInvert) ++terms.inversions;
    if (step.kind == StepKind::kHold) ++terms.holds;
    if (step.kind != StepKind::kMate) continue;
    if (step.gripper >= 0) {
      if (last_gripper >= 0 && step.gripper != last_gripper) ++terms.tool_changes;
      last_gripper = step.gripper;
    }
    if (step.moving.Count() > 1) ++terms.subassembly_operations;
    if (!step.fixed.Empty() && step.direction >= 0) {
      if (last_direction >= 0 && step.direction != last_direction) ++terms.direction_changes;
      last_direction = step.direction;
      if (std::find(used_directions.begin(), used_directions.end(), step.direction) ==
          used_directions.end()) {
        used_directions.push_back(step.direction);
      }
    }
    int node_depth = 0;
    const PartSet joined = [&] {
      PartSet all = step.moving;
      all |= step.fixed;
      return all;
    }();
    if (!step.fixed.Empty()) {
      int deepest = 0;
      joined.ForEach([&](int p) {
        if (group[p] >= 0) deepest = std::max(deepest, depth[group[p]]);
      });
      node_depth = deepest + 1;
    } else {
      step.moving.ForEach([&](int p) {
        if (group[p] >= 0) node_depth = std::max(node_depth, depth[group[p]]);
      });
    }
    depth.push_back(node_depth);
    joined.ForEach([&](int p) { group[p] = static_cast<int>(depth.size()) - 1; });
    terms.tree_depth = std::max(terms.tree_depth, node_depth);
  }
  terms.distinct_directions = static_cast<int>(used_directions.size());
  return terms;
}

std::vector<int> AssemblyOrder(const Plan& plan) {
  std::vector<int> order;
  std::vector<bool> placed;
  for (const PlanStep& step : plan.steps) {
    if (step.kind != StepKind::kMate) continue;
    step.moving.ForEach([&](int p) {
      if (static_cast<int>(placed.size()) <= p) placed.resize(p + 1, false);
      if (!placed[p]) {
        placed[p] = true;
        order.push_back(p);
      }
    });
  }
  return order;
}

}  // namespace archimedes::planning
