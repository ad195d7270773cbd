#include "io/text_lines.h"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>

#include "archimedes/core/error.h"
#include "archimedes/core/names.h"

namespace archimedes::io {

std::string DisplayPath(const std::filesystem::path& path) {
  return path.lexically_normal().string();
}

void ThrowLookupError(const SourceLocation& where, const std::filesystem::path& path,
                      std::error_code ec) {
  throw InputError(where, fmt::format("cannot look up '{}': {}", DisplayPath(path), ec.message()));
}

namespace {

// The path's status; a lookup error other than "not there" is an InputError at `where`.
std::filesystem::file_status StatusOf(const std::filesystem::path& path,
                                      const SourceLocation& where) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory) {
    ThrowLookupError(where, path, ec);
  }
  return status;
}

}  // namespace

bool PathExists(const std::filesystem::path& path, const SourceLocation& where) {
  return std::filesystem::exists(StatusOf(path, where));
}

void RequireReadableFile(const std::filesystem::path& path) {
  const auto status = StatusOf(path, SourceLocation{DisplayPath(path), 0});
  if (!std::filesystem::exists(status)) throw InputError(DisplayPath(path), 0, "no such file");
  if (std::filesystem::is_directory(status)) {
    throw InputError(DisplayPath(path), 0, "is a directory, expected a file");
  }
  std::ifstream probe(path, std::ios::binary);
  if (!probe) {
    throw InputError(DisplayPath(path), 0, fmt::format("cannot be read: {}", std::strerror(errno)));
  }
}

std::string ReadTextFile(const std::filesystem::path& path) {
  RequireReadableFile(path);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(DisplayPath(path), 0, "read error");
  return std::move(buffer).str();
}

namespace {

// Calls visit(line, number) for every line of `text` (1-based numbers, no '\n').
template <typename Visit>
void ForEachLine(std::string_view text, Visit visit) {
  int number = 0;
  // A UTF-8 byte-order mark (editors on Windows write one) is not part of the first line.
  std::size_t pos = text.starts_with("\xEF\xBB\xBF") ? 3 : 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    visit(text.substr(pos, end - pos), ++number);
    if (end == text.size()) break;
    pos = end + 1;
  }
}

}  // namespace

std::vector<TextLine> SplitLines(std::string_view text) {
  std::vector<TextLine> lines;
  ForEachLine(text, [&](std::string_view line, int number) {
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    TextLine parsed{number, {}};
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      std::size_t j = i;
      while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
      if (j > i) parsed.tokens.push_back(line.substr(i, j - i));
      i = j;
    }
    if (!parsed.tokens.empty()) lines.push_back(std::move(parsed));
  });
  return lines;
}

std::vector<WordLine> SplitWordLines(std::string_view text, const std::string& file_name) {
  std::vector<WordLine> lines;
  ForEachLine(text, [&](std::string_view line, int number) {
    LineWords words = SplitWordsOrThrow(line, file_name, number);
    if (!words.words.empty()) lines.push_back(WordLine{number, std::move(words.words)});
  });
  return lines;
}

std::optional<double> ParseNumber(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return std::nullopt;
  double value = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || ptr != token.data() + token.size()) return std::nullopt;
  return value;
}

}  // namespace archimedes::io
