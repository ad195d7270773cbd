// Helpers shared by the line-oriented readers (.asm, .anf, workcell). Private to io.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace archimedes::io {

// The whole file; InputError naming it if it is missing, a directory or unreadable.
std::string ReadTextFile(const std::filesystem::path& path);

// Throws InputError unless `path` names a readable regular file.
void RequireReadableFile(const std::filesystem::path& path);

struct TextLine {
  int number = 0;                        // 1-based
  std::vector<std::string_view> tokens;  // whitespace separated, '#' comment removed
};

// Non-empty lines after comment removal. Views point into `text`.
std::vector<TextLine> SplitLines(std::string_view text);

// A number spelled in full by the token (leading '+' allowed); nullopt if it is not one.
// NaN and infinities parse (as such) so callers can say the value is not finite.
std::optional<double> ParseNumber(std::string_view token);

std::string DisplayPath(const std::filesystem::path& path);

}  // namespace archimedes::io
