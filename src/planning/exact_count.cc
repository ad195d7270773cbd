#include "archimedes/planning/exact_count.h"

#include <cmath>
#include <limits>

namespace archimedes::planning {

mpz_class& CountArena::Promote(Count& c) {
  if (c.big < 0) {
    mpz_class v;
    mpz_import(v.get_mpz_t(), 1, -1, sizeof(c.small), 0, 0, &c.small);
    big_.push_back(std::move(v));
    c.big = static_cast<std::int32_t>(big_.size() - 1);
    c.small = 0;
  }
  return big_[c.big];
}

mpz_class CountArena::Value(const Count& c) const {
  if (c.big >= 0) return big_[c.big];
  mpz_class v;
  mpz_import(v.get_mpz_t(), 1, -1, sizeof(c.small), 0, 0, &c.small);
  return v;
}

void CountArena::Add(Count& into, const Count& value) {
  if (value.IsZero()) return;
  if (into.big < 0 && value.big < 0) {
    std::uint64_t sum;
    if (!__builtin_add_overflow(into.small, value.small, &sum)) {
      into.small = sum;
      return;
    }
  }
  mpz_class addend = Value(value);
  Promote(into) += addend;
}

void CountArena::AddProduct(Count& into, const Count& a, const Count& b) {
  if (a.IsZero() || b.IsZero()) return;
  if (a.big < 0 && b.big < 0) {
    std::uint64_t product;
    if (!__builtin_mul_overflow(a.small, b.small, &product)) {
      Add(into, Count{product, -1});
      return;
    }
  }
  mpz_class p = Value(a) * Value(b);
  Promote(into) += p;
}

double Log10(const mpz_class& value) {
  if (value == 0) return -std::numeric_limits<double>::infinity();
  long exponent = 0;
  const double mantissa = mpz_get_d_2exp(&exponent, value.get_mpz_t());
  return std::log10(mantissa) + static_cast<double>(exponent) * std::log10(2.0);
}

double CountArena::Log10(const Count& c) const {
  if (c.big < 0) {
    return c.small == 0 ? -std::numeric_limits<double>::infinity()
                        : std::log10(static_cast<double>(c.small));
  }
  return planning::Log10(big_[c.big]);
}

std::size_t CountArena::bytes() const {
  std::size_t total = 0;
  for (const mpz_class& v : big_) total += sizeof(mpz_class) + mpz_size(v.get_mpz_t()) * 8;
  return total;
}

}  // namespace archimedes::planning
