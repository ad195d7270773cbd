#include "archimedes/blocking/blocking_relation.h"

#include <bit>

namespace archimedes {

BlockingRelation::BlockingRelation(int directions, int parts)
    : directions_(directions), parts_(parts), words_((parts + 63) / 64) {
  bits_.assign(static_cast<std::size_t>(directions) * parts * words_, 0);
}

std::size_t BlockingRelation::Count() const {
  std::size_t n = 0;
  for (std::uint64_t w : bits_) n += static_cast<std::size_t>(std::popcount(w));
  return n;
}

std::vector<std::uint8_t> BlockingRelation::Dense() const {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(directions_) * parts_ * parts_);
  std::size_t i = 0;
  for (int d = 0; d < directions_; ++d) {
    for (int a = 0; a < parts_; ++a) {
      for (int b = 0; b < parts_; ++b) out[i++] = Get(d, a, b) ? 1 : 0;
    }
  }
  return out;
}

}  // namespace archimedes
