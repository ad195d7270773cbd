// Typed errors crossing module borders. An InputError is the user's to fix (exit code 1);
// anything else escaping a stage is an internal error (exit code 2).
#pragma once

#include <stdexcept>
#include <string>

namespace archimedes {

// Where a declaration or value came from, for messages of the form "file:line: ...".
struct SourceLocation {
  std::string file;
  int line = 0;  // 1-based; 0 when the input has no lines (binary files, whole files)

  std::string ToString() const;
};

class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, const std::string& message);
  InputError(const std::string& file, int line, const std::string& message)
      : InputError(SourceLocation{file, line}, message) {}

  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// A stage ran out of memory (the model is too large for the bound). The libraries may be left
// unusable by the failed allocation (Embree's device then hangs on release), so a batch worker
// that meets one hands its place to a fresh process.
class OutOfMemoryError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace archimedes
