// Names as the line-oriented text formats write and read them (.asm, .anf, workcell files,
// plan.txt, locations and grasps): a bare word when it can be one, else in double quotes with
// \" and \\ escapes ("Product 1.1.3.1", "bracket \"A\"").
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace archimedes {

// Whether a name must be quoted to read back as itself: empty, holding whitespace, a
// control character, '"', '\\', '#', '(', ')' or ',', or one of plan.txt's words (with, by,
// using, to, at, from, up, SubAssemblySet:).
bool NameNeedsQuotes(std::string_view name);

// The name as written: bare when it can be, else quoted and escaped.
std::string QuoteName(std::string_view name);

// Names separated by single spaces, each quoted where it needs it (reads back with SplitWords).
std::string JoinNames(std::span<const std::string> names);

// The words of one line: bare words (whitespace separated) and quoted names (their escapes
// undone); a '#' outside quotes starts a comment, and each character of `punctuation`
// outside quotes is a word of its own (plan.txt's "(),"). `error` (with its 1-based column) says
// what is wrong when the line is not well formed (an unclosed quote, an unknown escape, a
// quote inside a bare word or right after a closing quote).
struct LineWords {
  std::vector<std::string> words;
  std::vector<bool> quoted;  // per word: it was written in quotes
  std::optional<std::string> error;
  int error_column = 0;
};
LineWords SplitWords(std::string_view line, std::string_view punctuation = {});

// SplitWords for line `number` of `file`: InputError "file:number: column C: ..." when the
// line is malformed.
LineWords SplitWordsOrThrow(std::string_view line, const std::string& file, int number,
                            std::string_view punctuation = {});

}  // namespace archimedes
