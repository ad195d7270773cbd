// Sets of parts as bitsets (the planner's states), and a flat table that interns them.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <vector>

namespace archimedes::planning {

inline int WordsFor(int parts) { return (parts + 63) / 64; }

// Whether every bit of `inner` is in `outer` (two bitsets of the same width).
inline bool HoldsAll(std::span<const std::uint64_t> outer, std::span<const std::uint64_t> inner) {
  for (std::size_t w = 0; w < inner.size(); ++w)
    if (inner[w] & ~outer[w]) return false;
  return true;
}

// A fixed-width bitset over the parts of one problem. Up to 128 parts live inline (no heap),
// which keeps the hot loops of the planner free of allocation on typical assemblies.
class PartSet {
 public:
  PartSet() = default;
  explicit PartSet(int words) : words_(words) {
    if (words_ > kInline) heap_.assign(words_, 0);
  }
  static PartSet Full(int parts) {
    PartSet s(WordsFor(parts));
    for (int i = 0; i < parts; ++i) s.Set(i);
    return s;
  }
  static PartSet FromWords(std::span<const std::uint64_t> words) {
    PartSet s(static_cast<int>(words.size()));
    std::copy(words.begin(), words.end(), s.data());
    return s;
  }

  int words() const { return words_; }
  std::uint64_t* data() { return words_ > kInline ? heap_.data() : inline_.data(); }
  const std::uint64_t* data() const { return words_ > kInline ? heap_.data() : inline_.data(); }
  std::span<const std::uint64_t> span() const { return {data(), static_cast<std::size_t>(words_)}; }

  bool Test(int i) const { return (data()[i >> 6] >> (i & 63)) & 1u; }
  void Set(int i) { data()[i >> 6] |= std::uint64_t{1} << (i & 63); }
  void Reset(int i) { data()[i >> 6] &= ~(std::uint64_t{1} << (i & 63)); }

  int Count() const {
    int n = 0;
    for (int w = 0; w < words_; ++w) n += std::popcount(data()[w]);
    return n;
  }
  bool Empty() const {
    for (int w = 0; w < words_; ++w)
      if (data()[w]) return false;
    return true;
  }
  int First() const {  // -1 when empty
    for (int w = 0; w < words_; ++w)
      if (data()[w]) return w * 64 + std::countr_zero(data()[w]);
    return -1;
  }
  // Calls fn(i) for every member in ascending order.
  template <typename Fn>
  void ForEach(Fn&& fn) const {
    for (int w = 0; w < words_; ++w) {
      for (std::uint64_t bits = data()[w]; bits; bits &= bits - 1) {
        fn(w * 64 + std::countr_zero(bits));
      }
    }
  }
  std::vector<int> Members() const {
    std::vector<int> out;
    ForEach([&](int i) { out.push_back(i); });
    return out;
  }

  bool Intersects(std::span<const std::uint64_t> other) const {
    for (int w = 0; w < words_; ++w)
      if (data()[w] & other[w]) return true;
    return false;
  }
  bool Intersects(const PartSet& other) const { return Intersects(other.span()); }
  bool Contains(const PartSet& other) const {  // other is a subset of this
    return HoldsAll(span(), other.span());
  }
  PartSet& operator|=(const PartSet& o) {
    for (int w = 0; w < words_; ++w) data()[w] |= o.data()[w];
    return *this;
  }
  PartSet& operator&=(const PartSet& o) {
    for (int w = 0; w < words_; ++w) data()[w] &= o.data()[w];
    return *this;
  }
  PartSet Minus(const PartSet& o) const {
    PartSet r = *this;
    for (int w = 0; w < words_; ++w) r.data()[w] &= ~o.data()[w];
    return r;
  }
  PartSet Without(int i) const {
    PartSet r = *this;
    r.Reset(i);
    return r;
  }
  bool operator==(const PartSet& o) const {
    return words_ == o.words_ && std::equal(data(), data() + words_, o.data());
  }
  // Orders sets by their words from the highest: a total order used for deterministic output.
  bool operator<(const PartSet& o) const {
    for (int w = words_ - 1; w >= 0; --w) {
      if (data()[w] != o.data()[w]) return data()[w] < o.data()[w];
    }
    return false;
  }

  std::uint64_t Hash() const { return HashWords(span()); }
  static std::uint64_t HashWords(std::span<const std::uint64_t> words) {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (std::uint64_t w : words) {
      h ^= w + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
      h *= 0xbf58476d1ce4e5b9ull;
      h ^= h >> 31;
    }
    return h;
  }

 private:
  static constexpr int kInline = 2;
  int words_ = 0;
  std::array<std::uint64_t, kInline> inline_{};
  std::vector<std::uint64_t> heap_;
};

struct PartSetHash {
  std::size_t operator()(const PartSet& s) const { return s.Hash(); }
};

// Interns part sets: each distinct set gets a dense id (0, 1, ...) in order of first insertion.
// Keys live in one flat array and the index is open addressing, so a million states cost a
// few tens of megabytes and no per-state allocation. Each slot keeps the high half of its
// key's hash beside the id, so a probe loads a key (a cache miss in a big table) only when
// the halves agree.
class StateTable {
 public:
  explicit StateTable(int words) : words_(words) { Rehash(1024); }

  int words() const { return words_; }
  std::size_t size() const { return size_; }
  std::size_t bytes() const {
    return keys_.capacity() * sizeof(std::uint64_t) + slots_.capacity() * sizeof(std::uint64_t);
  }

  // Returns {id, inserted}.
  std::pair<int, bool> Insert(const PartSet& set) {
    if ((size_ + 1) * 4 > slots_.size() * 3) Rehash(slots_.size() * 2);
    const std::uint64_t hash = set.Hash();
    std::size_t slot = hash & (slots_.size() - 1);
    while (true) {
      const std::uint64_t entry = slots_[slot];
      if (entry == kEmpty) break;
      if (Tag(entry) == Tag(hash) && Equal(Id(entry), set)) return {Id(entry), false};
      slot = (slot + 1) & (slots_.size() - 1);
    }
    const int id = static_cast<int>(size_++);
    slots_[slot] = Entry(hash, id);
    keys_.insert(keys_.end(), set.data(), set.data() + words_);
    return {id, true};
  }
  int Find(const PartSet& set) const {  // -1 if absent
    const std::uint64_t hash = set.Hash();
    std::size_t slot = hash & (slots_.size() - 1);
    for (std::uint64_t entry; (entry = slots_[slot]) != kEmpty;) {
      if (Tag(entry) == Tag(hash) && Equal(Id(entry), set)) return Id(entry);
      slot = (slot + 1) & (slots_.size() - 1);
    }
    return -1;
  }
  PartSet Get(int id) const {
    return PartSet::FromWords(
        {keys_.data() + static_cast<std::size_t>(id) * words_, static_cast<std::size_t>(words_)});
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static std::uint64_t Tag(std::uint64_t hash_or_entry) { return hash_or_entry >> 32; }
  static int Id(std::uint64_t entry) { return static_cast<int>(entry & 0xffffffffu); }
  static std::uint64_t Entry(std::uint64_t hash, int id) {
    return (Tag(hash) << 32) | static_cast<std::uint32_t>(id);
  }
  // A plain loop: sets are a word or two, where a call to memcmp cost more than the compare.
  bool Equal(int id, const PartSet& set) const {
    const std::uint64_t* key = keys_.data() + static_cast<std::size_t>(id) * words_;
    const std::uint64_t* words = set.data();
    for (int w = 0; w < words_; ++w) {
      if (key[w] != words[w]) return false;
    }
    return true;
  }
  void Rehash(std::size_t capacity) {
    slots_.assign(capacity, kEmpty);
    for (std::size_t id = 0; id < size_; ++id) {
      const std::uint64_t hash =
          PartSet::HashWords({keys_.data() + id * words_, static_cast<std::size_t>(words_)});
      std::size_t slot = hash & (capacity - 1);
      while (slots_[slot] != kEmpty) slot = (slot + 1) & (capacity - 1);
      slots_[slot] = Entry(hash, static_cast<int>(id));
    }
  }
  int words_;
  std::size_t size_ = 0;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint64_t> slots_;
};

}  // namespace archimedes::planning
