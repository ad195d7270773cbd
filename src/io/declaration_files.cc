#include "archimedes/io/declaration_files.h"

#include <fmt/format.h>

#include <cmath>

#include "archimedes/core/error.h"
#include "io/text_lines.h"

namespace archimedes::io {

namespace {

std::string Join(const std::vector<std::string>& tokens, std::size_t from) {
  std::string out;
  for (std::size_t i = from; i < tokens.size(); ++i) {
    if (i > from) out += ' ';
    out += tokens[i];
  }
  return out;
}

double Number(const WordLine& line, std::size_t index, const char* what,
              const SourceLocation& where) {
  const std::string_view token = line.tokens[index];
  const auto value = ParseNumber(token);
  if (!value) throw InputError(where, fmt::format("{} '{}' is not a number", what, token));
  if (!std::isfinite(*value)) throw InputError(where, fmt::format("{} '{}' is not finite", what, token));
  return *value;
}

Vec3 Vector(const WordLine& line, std::size_t index, const char* what,
            const SourceLocation& where) {
  return Vec3(Number(line, index, what, where), Number(line, index + 1, what, where),
              Number(line, index + 2, what, where));
}

Vec3 Direction(const WordLine& line, std::size_t index, const SourceLocation& where) {
  const Vec3 d = Vector(line, index, "direction component", where);
  if (d.norm() < 1e-12) {
    throw InputError(where, fmt::format("zero direction ({} {} {}): give the approach direction, "
                                        "e.g. 0 0 -1",
                                        line.tokens[index], line.tokens[index + 1],
                                        line.tokens[index + 2]));
  }
  return d.normalized();
}

void RequireArity(const WordLine& line, std::size_t expected, const char* usage,
                  const SourceLocation& where) {
  if (line.tokens.size() != expected) {
    throw InputError(where, fmt::format("'{}' takes {} fields, found {}: expected '{}'",
                                        line.tokens[0], expected - 1, line.tokens.size() - 1,
                                        usage));
  }
}

void RequireAtLeast(const WordLine& line, std::size_t minimum, const char* usage,
                    const SourceLocation& where) {
  if (line.tokens.size() < minimum) {
    throw InputError(where, fmt::format("'{}' takes at least {} fields, found {}: expected '{}'",
                                        line.tokens[0], minimum - 1, line.tokens.size() - 1,
                                        usage));
  }
}

}  // namespace

Declarations ParseAnf(std::string_view text, const std::string& file_name) {
  Declarations d;
  d.file = file_name;
  for (const WordLine& line : SplitWordLines(text, file_name)) {
    const SourceLocation where{file_name, line.number};
    const std::string_view keyword = line.tokens[0];
    if (keyword == "units") {
      RequireArity(line, 3, "units NAME SCALE", where);
      if (d.units) {
        throw InputError(where, fmt::format("units are declared twice (first at line {})",
                                            d.units->where.line));
      }
      const double scale = Number(line, 2, "scale", where);
      if (!(scale > 0)) throw InputError(where, fmt::format("units scale must be positive, got {}", line.tokens[2]));
      d.units = UnitsDeclaration{std::string(line.tokens[1]), scale, where};
    } else if (keyword == "pressfit" || keyword == "threaded" || keyword == "snapfit") {
      RequireArity(line, 6, "pressfit|threaded|snapfit P Q dx dy dz", where);
      const FitKind kind = keyword == "pressfit"   ? FitKind::kPressfit
                           : keyword == "threaded" ? FitKind::kThreaded
                                                   : FitKind::kSnapfit;
      d.fits.push_back(FitDeclaration{kind, std::string(line.tokens[1]),
                                      std::string(line.tokens[2]), Direction(line, 3, where),
                                      where});
    } else if (keyword == "2-part-tool") {
      RequireArity(line, 10, "2-part-tool TOOL P_NN Q_NN x y z dx dy dz", where);
      d.tools.push_back(ToolDeclaration{std::string(line.tokens[1]), std::string(line.tokens[2]),
                                        std::string(line.tokens[3]),
                                        Vector(line, 4, "coordinate", where),
                                        Direction(line, 7, where), where});
    } else if (keyword == "subassembly") {
      RequireAtLeast(line, 3, "subassembly NAME P_NN Q_NN ...", where);
      SubassemblyDeclaration sub{std::string(line.tokens[1]), {}, where};
      for (std::size_t i = 2; i < line.tokens.size(); ++i) sub.parts.emplace_back(line.tokens[i]);
      d.subassemblies.push_back(std::move(sub));
    } else if (keyword == "unit") {
      RequireAtLeast(line, 4, "unit NAME P Q ...", where);
      PurchasedUnitDeclaration unit{std::string(line.tokens[1]), {}, where};
      for (std::size_t i = 2; i < line.tokens.size(); ++i) unit.parts.emplace_back(line.tokens[i]);
      d.purchased.push_back(std::move(unit));
    } else if (keyword == "gripper") {
      RequireAtLeast(line, 3, "gripper GRIPPER P ...", where);
      GripperDeclaration g{std::string(line.tokens[1]), {}, where};
      for (std::size_t i = 2; i < line.tokens.size(); ++i) g.parts.emplace_back(line.tokens[i]);
      d.grippers.push_back(std::move(g));
    } else {
      throw InputError(where, fmt::format("unknown declaration '{}' (expected units, pressfit, "
                                          "threaded, snapfit, 2-part-tool, subassembly, unit or "
                                          "gripper)",
                                          keyword));
    }
  }
  return d;
}

Declarations ReadAnfFile(const std::filesystem::path& path) {
  return ParseAnf(ReadTextFile(path), DisplayPath(path));
}

Workcell ParseWorkcell(std::string_view text, const std::string& file_name,
                       const Units& run_units) {
  Workcell cell;
  cell.file = file_name;
  const auto run_mm = MillimetresPerUnit(run_units.name);
  for (WordLine line : SplitWordLines(text, file_name)) {
    const SourceLocation where{file_name, line.number};
    if (line.tokens[0] == "fixture") {
      if (line.tokens.size() < 2 || line.tokens[1] != "holds") {
        throw InputError(where,
                         "expected 'fixture holds PART ...' (the parts a shaped fixture "
                         "holds), e.g. 'fixture holds alpin unpin hipin'");
      }
      if (line.tokens.size() < 3) throw InputError(where, "'fixture holds' names no parts");
      FixtureHolds holds;
      for (std::size_t i = 2; i < line.tokens.size(); ++i) holds.names.emplace_back(line.tokens[i]);
      holds.where = where;
      cell.fixture_holds.push_back(std::move(holds));
      continue;
    }
    if (line.tokens.size() < 4 || line.tokens[2] != "=") {
      throw InputError(where, "expected 'SUBJECT key = value [unit]', e.g. "
                              "'parallel_jaw grip_maximum = 7.1 cm'");
    }
    WorkcellEntry entry;
    entry.subject = std::string(line.tokens[0]);
    entry.key = std::string(line.tokens[1]);
    entry.where = where;
    // A trailing "( ... )" is a remark, as in the seed's example.
    std::size_t end = line.tokens.size();
    for (std::size_t i = 3; i < line.tokens.size(); ++i) {
      if (line.tokens[i].front() == '(') {
        if (line.tokens.back().back() != ')') {
          throw InputError(where, "a remark opened with '(' is not closed with ')'");
        }
        entry.remark = Join(line.tokens, i);
        entry.remark = entry.remark.substr(1, entry.remark.size() - 2);
        end = i;
        break;
      }
    }
    if (end == 3) throw InputError(where, fmt::format("'{} {}' has no value", entry.subject, entry.key));
    line.tokens.resize(end);
    entry.text = Join(line.tokens, 3);
    if (const auto number = ParseNumber(line.tokens[3])) {
      if (!std::isfinite(*number)) throw InputError(where, fmt::format("value '{}' is not finite", line.tokens[3]));
      if (line.tokens.size() > 5) {
        throw InputError(where, fmt::format("unexpected '{}' after the value and its unit",
                                            line.tokens[5]));
      }
      entry.number = *number;
      entry.text = std::string(line.tokens[3]);
      if (line.tokens.size() == 5) {
        entry.unit = std::string(line.tokens[4]);
        const auto unit_mm = MillimetresPerUnit(entry.unit);
        if (unit_mm && run_mm) entry.length = *number * *unit_mm / *run_mm;
      }
    }
    if (entry.subject == "inverter") {
      if (entry.key != "orientations") {
        throw InputError(where, fmt::format("unknown inverter setting '{}' (expected 'inverter "
                                            "orientations = 2' or '= 6')",
                                            entry.key));
      }
      if (!entry.number || (*entry.number != 2 && *entry.number != 6) || !entry.unit.empty()) {
        throw InputError(where, fmt::format("inverter orientations must be 2 (upright and "
                                            "inverted) or 6 (any product axis up), not '{}'",
                                            entry.text));
      }
    }
    cell.entries.push_back(std::move(entry));
  }
  return cell;
}

Workcell ReadWorkcellFile(const std::filesystem::path& path, const Units& run_units) {
  return ParseWorkcell(ReadTextFile(path), DisplayPath(path), run_units);
}

}  // namespace archimedes::io
