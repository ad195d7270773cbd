// Helpers shared by the line-oriented readers (.asm, .anf, workcell). Private to io.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "archimedes/core/error.h"

namespace archimedes::io {

// The whole file; InputError naming it if it is missing, a directory or unreadable.
std::string ReadTextFile(const std::filesystem::path& path);

// Whether `path` exists; InputError at `where` if the system cannot tell (a name too long, a
// directory it may not search), naming the path and the reason.
bool PathExists(const std::filesystem::path& path, const SourceLocation& where);

// InputError at `where`: "cannot look up 'path': <the system's reason>".
[[noreturn]] void ThrowLookupError(const SourceLocation& where, const std::filesystem::path& path,
                                   std::error_code ec);

// Throws InputError unless `path` names a readable regular file.
void RequireReadableFile(const std::filesystem::path& path);

struct TextLine {
  int number = 0;                        // 1-based
  std::vector<std::string_view> tokens;  // whitespace separated, '#' comment removed
};

// Non-empty lines after comment removal. Views point into `text`. For the mesh formats.
std::vector<TextLine> SplitLines(std::string_view text);

struct WordLine {
  int number = 0;                   // 1-based
  std::vector<std::string> tokens;  // bare words and quoted names (SplitWords), no comment
};

// The non-empty lines of a declaration-style file (.asm, .anf, workcell), names quoted where
// they need it; InputError naming the file, line and column for a malformed quote.
std::vector<WordLine> SplitWordLines(std::string_view text, const std::string& file_name);

// A number spelled in full by the token (leading '+' allowed); nullopt if it is not one.
// NaN and infinities parse (as such) so callers can say the value is not finite.
std::optional<double> ParseNumber(std::string_view token);

std::string DisplayPath(const std::filesystem::path& path);

}  // namespace archimedes::io
