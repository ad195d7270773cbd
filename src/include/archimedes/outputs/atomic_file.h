// Writing an output file so that it appears complete or not at all.
#pragma once

#include <filesystem>
#include <string>

namespace archimedes {

// Writes `text` to a temporary name next to `path` (".NAME.PID.tmp"), then renames it to
// `path`. Throws std::runtime_error, leaving nothing behind, when the write fails.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

// Creates `dir` if needed and checks that a file can be written in it (before any work is
// done); otherwise raises InputError naming the directory and why.
void EnsureWritableDirectory(const std::filesystem::path& dir);

}  // namespace archimedes
