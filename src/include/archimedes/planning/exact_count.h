// Exact non-negative counts for the enumeration: a 64-bit value that moves into a GMP integer
// only when it overflows, so the common case costs an add and the rare case stays exact.
#pragma once

#include <cstdint>
#include <deque>
#include <string>

#include <gmpxx.h>

namespace archimedes::planning {

struct Count {
  std::uint64_t small = 0;
  std::int32_t big = -1;  // index into the arena when the value does not fit in 64 bits
  bool IsZero() const { return big < 0 && small == 0; }
};

class CountArena {
 public:
  void Add(Count& into, const Count& value);                   // into += value
  void AddProduct(Count& into, const Count& a, const Count& b);  // into += a * b
  mpz_class Value(const Count& c) const;
  std::string Decimal(const Count& c) const { return Value(c).get_str(10); }
  // log10 of the value, -inf for zero.
  double Log10(const Count& c) const;
  std::size_t bytes() const;

 private:
  mpz_class& Promote(Count& c);
  std::deque<mpz_class> big_;  // stable addresses
};

// log10 of an arbitrary-precision value (-inf for zero).
double Log10(const mpz_class& value);

}  // namespace archimedes::planning
