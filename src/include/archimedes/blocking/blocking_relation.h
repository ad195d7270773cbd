// The D x N x N blocking relation of DESIGN.md section 4, as bitsets: bit b of row (d, a) is
// set iff part a, translated along direction d, is blocked by part b.
#pragma once

#include <bit>
#include <cstdint>
#include <span>
#include <vector>

namespace archimedes {

class BlockingRelation {
 public:
  BlockingRelation() = default;
  BlockingRelation(int directions, int parts);

  int directions() const { return directions_; }
  int parts() const { return parts_; }
  int words_per_row() const { return words_; }

  bool Get(int d, int a, int b) const {
    return (bits_[Offset(d, a) + (b >> 6)] >> (b & 63)) & 1u;
  }
  void Set(int d, int a, int b, bool value = true) {
    std::uint64_t& w = bits_[Offset(d, a) + (b >> 6)];
    const std::uint64_t mask = std::uint64_t{1} << (b & 63);
    w = value ? (w | mask) : (w & ~mask);
  }
  // The parts blocking a along d, as a bitset of words_per_row() words.
  std::span<const std::uint64_t> Row(int d, int a) const {
    return {bits_.data() + Offset(d, a), static_cast<std::size_t>(words_)};
  }
  // fn(b) for each part b blocking a along d, in increasing order.
  template <typename Fn>
  void ForEachBlocker(int d, int a, Fn&& fn) const {
    const std::span<const std::uint64_t> row = Row(d, a);
    for (std::size_t w = 0; w < row.size(); ++w) {
      for (std::uint64_t bits = row[w]; bits != 0; bits &= bits - 1) {
        fn(static_cast<int>(64 * w + std::countr_zero(bits)));
      }
    }
  }
  // Number of set bits over the whole relation, and in direction d.
  std::size_t Count() const;
  std::size_t Count(int d) const;
  // Rows [first, first + out.size() / N) of direction d as bytes (0/1), a-major then b: a
  // slab of the HDF5 layout, so that it is written a piece at a time.
  void DenseRows(int d, int first, std::span<std::uint8_t> out) const;

  bool operator==(const BlockingRelation&) const = default;

 private:
  std::size_t Offset(int d, int a) const {
    return (static_cast<std::size_t>(d) * parts_ + a) * words_;
  }
  int directions_ = 0, parts_ = 0, words_ = 0;
  std::vector<std::uint64_t> bits_;
};

}  // namespace archimedes
