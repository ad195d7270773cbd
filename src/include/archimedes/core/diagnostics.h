// Warnings gathered while a run goes on. Items of a parallel batch record into their own
// Diagnostics and are merged in item order, so the list does not depend on the thread count.
#pragma once

#include <string>
#include <vector>

namespace archimedes {

struct Warning {
  std::string code;     // stable identifier, e.g. "degenerate-triangles"
  std::string message;  // one line a user can act on; names parts and files
  long long count = 1;  // how many instances this warning stands for
};

class Diagnostics {
 public:
  void Warn(std::string code, std::string message, long long count = 1);
  void Merge(const Diagnostics& other);

  const std::vector<Warning>& warnings() const { return warnings_; }
  bool empty() const { return warnings_.empty(); }
  // Number of warnings with this code.
  int CountOf(const std::string& code) const;

 private:
  std::vector<Warning> warnings_;
};

}  // namespace archimedes
