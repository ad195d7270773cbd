#include "archimedes/core/names.h"

#include <fmt/format.h>

#include "archimedes/core/error.h"

namespace archimedes {

namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f' || c == '\n'; }

}  // namespace

bool NameNeedsQuotes(std::string_view name) {
  // The words plan.txt's steps are made of, so a part so named is not read as one.
  for (const std::string_view reserved : {"with", "by", "using", "to", "at", "from", "up", "SubAssemblySet:"}) {
    if (name == reserved) return true;
  }
  if (name.empty()) return true;
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f || c == ' ' || c == '"' || c == '\\' || c == '#' || c == '(' ||
        c == ')' || c == ',') {
      return true;
    }
  }
  return false;
}

std::string JoinNames(std::span<const std::string> names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : " ") + QuoteName(name);
  return out;
}

std::string QuoteName(std::string_view name) {
  if (!NameNeedsQuotes(name)) return std::string(name);
  std::string out = "\"";
  for (const char c : name) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  out += '"';
  return out;
}

LineWords SplitWords(std::string_view line, std::string_view punctuation) {
  LineWords out;
  const auto fail = [&](std::size_t at, std::string message) {
    out.error = std::move(message);
    out.error_column = static_cast<int>(at) + 1;
    return out;
  };
  // A UTF-8 byte-order mark at the start of a file's first line is not a character of it.
  std::size_t i = line.starts_with("\xEF\xBB\xBF") ? 3 : 0;
  while (i < line.size()) {
    while (i < line.size() && IsSpace(line[i])) ++i;
    if (i >= line.size() || line[i] == '#') break;
    if (punctuation.find(line[i]) != std::string_view::npos) {
      out.words.emplace_back(1, line[i++]);
      out.quoted.push_back(false);
      continue;
    }
    if (line[i] == '"') {
      const std::size_t open = i++;
      std::string word;
      bool closed = false;
      while (i < line.size()) {
        const char c = line[i++];
        if (c == '"') {
          closed = true;
          break;
        }
        if (c == '\\') {
          if (i >= line.size()) break;
          const char next = line[i++];
          if (next != '"' && next != '\\') {
            return fail(i - 2, fmt::format("unknown escape '\\{}' in a quoted name (only \\\" and "
                                           "\\\\ are escapes)",
                                           next));
          }
          word += next;
          continue;
        }
        word += c;
      }
      if (!closed) return fail(open, "a quoted name is not closed with '\"'");
      if (i < line.size() && !IsSpace(line[i]) && line[i] != '#' &&
          punctuation.find(line[i]) == std::string_view::npos) {
        return fail(i, "text right after a closing quote: put a space after the name");
      }
      out.words.push_back(std::move(word));
      out.quoted.push_back(true);
      continue;
    }
    const std::size_t start = i;
    while (i < line.size() && !IsSpace(line[i]) && line[i] != '#' &&
           punctuation.find(line[i]) == std::string_view::npos) {
      if (line[i] == '"') {
        return fail(i, "a '\"' inside a word: quote the whole name, e.g. \"my \\\"part\\\"\"");
      }
      ++i;
    }
    out.words.emplace_back(line.substr(start, i - start));
    out.quoted.push_back(false);
  }
  return out;
}

LineWords SplitWordsOrThrow(std::string_view line, const std::string& file, int number,
                            std::string_view punctuation) {
  LineWords words = SplitWords(line, punctuation);
  if (words.error) {
    throw InputError(file, number, fmt::format("column {}: {}", words.error_column, *words.error));
  }
  return words;
}

}  // namespace archimedes
