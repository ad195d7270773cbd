#include "archimedes/pipelines/family.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "archimedes/core/error.h"
#include "archimedes/core/json_input.h"
#include "archimedes/core/names.h"
#include "archimedes/datasets/generators.h"
#include "archimedes/outputs/atomic_file.h"
#include "archimedes/reports/family_report.h"

namespace archimedes::pipelines {

namespace fs = std::filesystem;

namespace {

using nlohmann::json;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "cannot read the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

int LineOf(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  return at == std::string::npos ? 0 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// A line of an .asm file: its file token, its 16 pose numbers as written, its comment-free text.
struct AsmLine {
  std::string file;
  std::vector<std::string> pose;
};

std::vector<AsmLine> ReadFlatAsm(const fs::path& path, const fs::path& family) {
  std::vector<AsmLine> lines;
  std::istringstream in(ReadText(path));
  int number = 0;
  for (std::string text; std::getline(in, text);) {
    ++number;
    const LineWords words = SplitWordsOrThrow(text, path.string(), number);
    if (words.words.empty()) continue;
    AsmLine line;
    line.file = words.words[0];
    line.pose.assign(words.words.begin() + 1, words.words.end());
    if (fs::path(line.file).extension() == ".asm") {
      throw InputError(family.string(), 0,
                       fmt::format("the base {} nests '{}' (line {}): add, remove and replace edit "
                                   "flat .asm files only",
                                   path.string(), line.file, number));
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

std::string InstanceName(const AsmLine& line, int number) {
  return fmt::format("{}_{:02d}", fs::path(line.file).stem().string(), number);
}

void CopyInto(const fs::path& file, const fs::path& dir, const fs::path& family, std::string& token) {
  if (!fs::is_regular_file(file)) {
    throw InputError(family.string(), LineOf(ReadText(family), file.filename().string()),
                     fmt::format("no such part file '{}'", file.string()));
  }
  fs::create_directories(dir / "options");
  fs::copy_file(file, dir / "options" / file.filename(), fs::copy_options::overwrite_existing);
  token = (fs::path("options") / file.filename()).string();
}

// Writes the variant as an edited copy of the base directory; returns its input.
fs::path EditedVariant(const json& v, const fs::path& base, const fs::path& family, const fs::path& dir) {
  const std::string text = ReadText(family);
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  fs::copy(base.parent_path(), dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  std::vector<AsmLine> lines = ReadFlatAsm(base, family);
  const std::vector<AsmLine> original = lines;
  std::vector<bool> keep(lines.size(), true);
  std::vector<std::string> removed, grippers;
  auto find = [&](const std::string& name) {
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (InstanceName(lines[i], static_cast<int>(i) + 1) == name) return i;
    }
    throw InputError(family.string(), LineOf(text, '"' + name + '"'),
                     fmt::format("variant '{}': the base has no part '{}'", v.at("name").get<std::string>(), name));
  };
  if (v.contains("remove")) {
    for (const std::string name : v.at("remove")) {
      keep[find(name)] = false;
      removed.push_back(name);
    }
  }
  if (v.contains("replace")) {
    for (const auto& [name, file] : v.at("replace").items()) {
      CopyInto(family.parent_path() / file.get<std::string>(), dir, family, lines[find(name)].file);
    }
  }
  if (v.contains("add")) {
    for (const json& a : v.at("add")) {
      AsmLine line;
      CopyInto(family.parent_path() / a.at("file").get<std::string>(), dir, family, line.file);
      const json pose = a.value("pose", json::array({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}));
      if (!pose.is_array() || pose.size() != 16) {
        throw InputError(family.string(), LineOf(text, "\"pose\""), "a pose is 16 numbers (a row-major 4x4)");
      }
      for (const json& x : pose) line.pose.push_back(fmt::format("{:.17g}", x.get<double>()));
      if (a.contains("gripper")) {
        grippers.push_back(fmt::format("gripper {} {}", QuoteName(a.at("gripper").get<std::string>()),
                                       QuoteName(fs::path(line.file).stem().string())));
      }
      lines.push_back(std::move(line));
      keep.push_back(true);
    }
  }
  std::string asm_text = fmt::format("# variant '{}' of {}\n", v.at("name").get<std::string>(), base.filename().string());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!keep[i]) continue;
    asm_text += QuoteName(lines[i].file);
    for (const std::string& t : lines[i].pose) asm_text += " " + t;
    asm_text += "\n";
  }
  const fs::path entry = dir / base.filename();
  WriteFileAtomically(entry, asm_text);
  // The base's declarations, kept true of the variant: names of removed parts go, names of
  // replaced parts follow their replacement, and the added parts' grippers join.
  std::map<std::string, std::string> renamed;  // instance and bare names, old -> new
  std::set<std::string> instances, stems;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!keep[i]) continue;
    instances.insert(InstanceName(lines[i], static_cast<int>(i) + 1));
    stems.insert(fs::path(lines[i].file).stem().string());
  }
  for (std::size_t i = 0; i < original.size() && i < lines.size(); ++i) {
    if (original[i].file == lines[i].file) continue;
    renamed[InstanceName(original[i], static_cast<int>(i) + 1)] = InstanceName(lines[i], static_cast<int>(i) + 1);
    const std::string old_stem = fs::path(original[i].file).stem().string();
    if (!stems.count(old_stem)) renamed[old_stem] = fs::path(lines[i].file).stem().string();
  }
  auto translate = [&](const std::string& name) -> std::optional<std::string> {
    const auto it = renamed.find(name);
    const std::string n = it == renamed.end() ? name : it->second;
    if (instances.count(n) || stems.count(n)) return n;
    return std::nullopt;
  };
  const fs::path anf = dir / (base.stem().string() + ".anf");
  if (fs::exists(anf) || !grippers.empty()) {
    std::string kept;
    if (fs::exists(anf)) {
      std::istringstream in(ReadText(anf));
      int number = 0;
      for (std::string line; std::getline(in, line);) {
        ++number;
        const std::vector<std::string> tokens = SplitWordsOrThrow(line, anf.string(), number).words;
        if (tokens.empty() || tokens[0] == "units") {
          kept += line + "\n";
          continue;
        }
        // Which tokens are part names: lists after the keyword and its name, or the fixed
        // positions of fits and tool operations.
        const bool list = tokens[0] == "gripper" || tokens[0] == "subassembly" || tokens[0] == "unit";
        const std::size_t first = list ? 2 : tokens[0] == "2-part-tool" ? 2 : 1;
        const std::size_t last = list ? tokens.size() : std::min(tokens.size(), first + 2);
        std::vector<std::string> out(tokens.begin(), tokens.begin() + std::min(first, tokens.size()));
        bool lost = false;
        for (std::size_t t = first; t < last; ++t) {
          if (const auto n = translate(tokens[t])) {
            out.push_back(*n);
          } else {
            lost = true;
          }
        }
        out.insert(out.end(), tokens.begin() + last, tokens.end());
        // A fit or a tool operation without both its parts goes; a list keeps what is left.
        if ((!list && lost) || (list && out.size() <= first)) continue;
        std::string joined;
        for (const std::string& t : out) joined += (joined.empty() ? "" : " ") + QuoteName(t);
        kept += joined + "\n";
      }
    }
    for (const std::string& g : grippers) kept += g + "\n";
    WriteFileAtomically(anf, kept);
  }
  return entry;
}

}  // namespace

FamilyOutcome RunFamily(const FamilyRequest& request) {
  const fs::path family = request.family_file;
  const std::string text = ReadText(family);
  const json doc = ParseJsonInput<json>(text, family.string());
  if (!doc.is_object() || !doc.contains("variants") || !doc.at("variants").is_array()) {
    throw InputError(family.string(), 1, "a family file is a JSON object with \"base\" and \"variants\"");
  }
  if (!doc.contains("base") || !doc.at("base").is_string()) {
    throw InputError(family.string(), 1,
                     "the family file names no \"base\" (the product its variants change, a path)");
  }
  const OutputDirectory out_dir(request.out_dir);
  FamilyOutcome outcome;
  outcome.name = doc.value("name", family.stem().string());
  std::vector<BatchItem> items;
  std::set<std::string> names;
  const fs::path base = family.parent_path() / doc.at("base").get<std::string>();
  items.push_back({"base", base});
  names.insert("base");
  const fs::path variants_dir = request.out_dir / "variants";
  for (const json& v : doc.at("variants")) {
    if (!v.is_object() || !v.contains("name") || !v.at("name").is_string()) {
      throw InputError(family.string(), LineOf(text, "\"variants\""), "every variant needs a \"name\"");
    }
    const std::string name = v.at("name");
    const int line = LineOf(text, "\"name\": \"" + name + "\"");
    if (!names.insert(name).second) throw InputError(family.string(), line, fmt::format("two variants are named '{}'", name));
    for (const auto& [key, value] : v.items()) {
      static const std::set<std::string> kKeys = {"name", "add", "remove", "replace", "generator", "count", "input"};
      if (!kKeys.count(key)) {
        throw InputError(family.string(), line, fmt::format("variant '{}': unknown key '{}'", name, key));
      }
    }
    fs::path input;
    try {
      if (v.contains("generator")) {
        input = datasets::GenerateByName(v.at("generator"), variants_dir / name, v.value("count", 3)).entry;
      } else if (v.contains("input")) {
        input = family.parent_path() / v.at("input").get<std::string>();
      } else {
        input = EditedVariant(v, base, family, variants_dir / name);
      }
    } catch (const json::exception& e) {
      throw InputError(family.string(), line, fmt::format("variant '{}': {}", name, e.what()));
    } catch (const std::invalid_argument& e) {
      throw InputError(family.string(), line, fmt::format("variant '{}': {}", name, e.what()));
    }
    items.push_back({name, input});
  }

  BatchRequest batch;
  batch.items = std::move(items);
  for (BatchItem& item : batch.items) item.id = BatchItemId(item.id);
  batch.out_dir = request.out_dir;
  batch.threads = request.threads;
  batch.plan = request.plan;
  batch.on_progress = request.on_progress;
  batch.in_process = request.in_process;
  batch.write_batch_files = false;
  const BatchOutcome planned = RunBatch(batch);
  outcome.rows = planned.rows;

  // The platform line: the longest prefix every feasible variant's best sequence shares.
  const std::vector<std::string>* reference = nullptr;
  for (const BatchRow& r : outcome.rows) {
    if (!r.ok() || !r.feasible) continue;
    if (!reference) {
      reference = &r.sequence;
      outcome.platform = r.sequence;
      continue;
    }
    std::size_t k = 0;
    while (k < outcome.platform.size() && k < r.sequence.size() && outcome.platform[k] == r.sequence[k]) ++k;
    outcome.platform.resize(k);
  }
  const BatchRow& base_row = outcome.rows.front();
  for (const BatchRow& r : outcome.rows) {
    int divergence = -1;
    if (r.ok() && r.feasible && base_row.ok() && base_row.feasible) {
      const std::size_t n = std::min(r.sequence.size(), base_row.sequence.size());
      std::size_t k = 0;
      while (k < n && r.sequence[k] == base_row.sequence[k]) ++k;
      if (k < r.sequence.size() || k < base_row.sequence.size()) divergence = static_cast<int>(k);
    }
    outcome.divergence.push_back(divergence);
    outcome.cost_change.push_back(r.best_cost && base_row.best_cost ? *r.best_cost - *base_row.best_cost : std::nan(""));
  }

  FamilyTable table{outcome.platform, outcome.divergence, outcome.cost_change};
  outcome.family_h5 = request.out_dir / "family.h5";
  WriteBatchFile(outcome.family_h5, outcome.rows, planned.results, &table);
  std::vector<reports::FamilyReportRow> report_rows;
  for (std::size_t i = 0; i < outcome.rows.size(); ++i) {
    const fs::path report = request.out_dir / "assemblies" / outcome.rows[i].id / "report.html";
    report_rows.push_back({outcome.rows[i], fs::exists(report) ? fs::relative(report, request.out_dir).string() : "",
                           outcome.divergence[i], outcome.cost_change[i]});
  }
  outcome.family_html = request.out_dir / "family.html";
  WriteFileAtomically(outcome.family_html, reports::RenderFamilyReport(outcome.name, outcome.platform, report_rows));
  return outcome;
}

}  // namespace archimedes::pipelines
