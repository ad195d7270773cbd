// JSON input files parsed with errors that name the file and the line (nlohmann keeps no line
// numbers: they come from the parser's byte offset, or from the literal it names).
#pragma once

#include <algorithm>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "archimedes/core/error.h"

namespace archimedes {

// 1-based line of a byte offset (clamped to the text).
inline int LineOfByte(std::string_view text, std::size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + static_cast<int>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(byte), '\n'));
}

// Parses `text`, the contents of `file`; InputError with file and line if it is not valid JSON
// (a syntax error, or a number too large for a double, which nlohmann reports apart).
template <class Json = nlohmann::json>
Json ParseJsonInput(const std::string& text, const std::string& file) {
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file, LineOfByte(text, e.byte > 0 ? e.byte - 1 : 0),
                     std::string("not valid JSON: ") + e.what());
  } catch (const nlohmann::json::exception& e) {
    // "... number overflow parsing '1e999'": the line of the literal it quotes.
    const std::string what = e.what();
    const std::size_t open = what.find('\''), close = what.rfind('\'');
    int line = 0;
    if (open != std::string::npos && close > open + 1) {
      const std::size_t at = text.find(what.substr(open + 1, close - open - 1));
      if (at != std::string::npos) line = LineOfByte(text, at);
    }
    throw InputError(file, line, "not valid JSON: " + what);
  }
}

}  // namespace archimedes
