#include "archimedes/blocking/blocking_relation.h"

#include <algorithm>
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

std::size_t BlockingRelation::Count(int d) const {
  std::size_t n = 0;
  const std::size_t begin = Offset(d, 0), end = begin + static_cast<std::size_t>(parts_) * words_;
  for (std::size_t i = begin; i < end; ++i) n += static_cast<std::size_t>(std::popcount(bits_[i]));
  return n;
}

void BlockingRelation::DenseRows(int d, int first, std::span<std::uint8_t> out) const {
  std::fill(out.begin(), out.end(), std::uint8_t{0});
  const std::size_t rows = parts_ > 0 ? out.size() / parts_ : 0;
  for (std::size_t r = 0; r < rows; ++r) {
    std::uint8_t* bytes = out.data() + r * parts_;
    ForEachBlocker(d, first + static_cast<int>(r), [&](int b) { bytes[b] = 1; });
  }
}

}  // namespace archimedes
