// Writing an output file so that it appears complete or not at all.
#pragma once

#include <filesystem>
#include <string>

namespace archimedes {

// The temporary name next to `path` that this process writes it under: ".NAME.PID.tmp".
std::filesystem::path TemporaryPathFor(const std::filesystem::path& path);

// Removes from `dir` the temporaries (named as TemporaryPathFor names them) of processes
// that no longer run: a killed run's (a zombie's too).
void RemoveStaleTemporaries(const std::filesystem::path& dir);

// Writes `text` to TemporaryPathFor(path), then renames it to `path`. Throws
// std::runtime_error, leaving nothing behind, when the write fails.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

// While it lives, a temporary output file that an interruption (InstallInterruptCleanup)
// removes before the process exits.
class ScopedTemporary {
 public:
  explicit ScopedTemporary(const std::filesystem::path& path);
  ~ScopedTemporary();
  ScopedTemporary(const ScopedTemporary&) = delete;
  ScopedTemporary& operator=(const ScopedTemporary&) = delete;

 private:
  int slot_ = -1;  // -1: too many at once, or the path too long to keep
};

// SIGINT and SIGTERM remove the live temporaries, say so on stderr and end the process with
// 130 or 143 (128 + the signal), as a shell reports an interrupted command.
void InstallInterruptCleanup();

// Creates `dir` if needed and checks that a file can be written in it (before any work is
// done); otherwise raises InputError naming the directory and why.
void EnsureWritableDirectory(const std::filesystem::path& dir);

// EnsureWritableDirectory for a run's output directory; the folders it had to create are
// removed again when this goes out of scope holding no file (a run that failed leaves nothing).
class OutputDirectory {
 public:
  explicit OutputDirectory(const std::filesystem::path& dir);
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

 private:
  std::filesystem::path created_;  // the outermost folder this made; empty if none
};

}  // namespace archimedes
