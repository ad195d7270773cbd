// Pairs of parts placed alike up to a translation of both (a pattern of fasteners, a row of
// pins, a grid): what is worked out for one pair from its two meshes holds for the others,
// moved, so each stage that works per pair does it once per placement.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "archimedes/model/assembly.h"

namespace archimedes {

class TranslatedPairs {
 public:
  // Shapes equal up to a translation, and pairs placed alike, on grids of 2^-24 of a part's
  // and of the model's size: far below any tolerance the stages work to.
  static constexpr int kGridBits = 24;

  struct Key {
    int class_a = 0, class_b = 0;
    long long dx = 0, dy = 0, dz = 0;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const;
  };

  // Parts are of one class when they are one shape up to a translation (FindTranslatedShapes)
  // and `traits` gives them equal values: whatever else a stage's answer for a pair depends on
  // (tolerances, raster levels, exact surfaces placed on the shape (OnGrid), ...). Without
  // parts, or with `enabled` false, no two pairs are alike.
  using Traits = std::function<std::vector<double>(int part, const TranslatedPairs& self)>;
  TranslatedPairs(const std::vector<Part>& parts, bool enabled, const Traits& traits);

  bool enabled() const { return !class_.empty(); }
  // Equal for two pairs placed alike (a with a', b with b').
  Key Of(int a, int b) const;
  // How far `copy` lies from `part` (of one class).
  Vec3 Shift(int part, int copy) const { return anchor_[copy] - anchor_[part]; }
  // A point of part p relative to its anchor, on the model's grid (for traits of its placement).
  Vec3 OnGrid(int p, const Vec3& point) const;

 private:
  std::vector<int> class_;
  std::vector<Vec3> anchor_;
  double step_ = 1;
};

// For each pair, the first pair placed alike (itself when none came before it): keys are
// TranslatedPairs::Of(pair), or none shared when `pairs` is disabled.
std::vector<std::size_t> FirstAlike(const TranslatedPairs& pairs, std::size_t count,
                                    const std::function<std::pair<int, int>(std::size_t)>& pair_at);

}  // namespace archimedes
