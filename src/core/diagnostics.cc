#include "archimedes/core/diagnostics.h"

#include <algorithm>

namespace archimedes {

void Diagnostics::Warn(std::string code, std::string message, long long count) {
  warnings_.push_back(Warning{std::move(code), std::move(message), count});
}

void Diagnostics::Merge(const Diagnostics& other) {
  warnings_.insert(warnings_.end(), other.warnings_.begin(), other.warnings_.end());
}

int Diagnostics::CountOf(const std::string& code) const {
  return static_cast<int>(std::count_if(warnings_.begin(), warnings_.end(),
                                        [&](const Warning& w) { return w.code == code; }));
}

}  // namespace archimedes
