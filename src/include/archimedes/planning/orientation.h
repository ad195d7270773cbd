// The orientations a cell can hold the product in (seed 2.4.6). The seed's inverter has two:
// upright and inverted (turned 180 degrees about x). A cell with a positioner
// (`inverter orientations = 6` in the workcell file) can also put the product's +x, -x, +y or
// -y axis up, turned 90 degrees about the cell's y or x axis. Every orientation is one turn
// about one cell axis from the product as modelled.
#pragma once

#include <array>
#include <string>

#include "archimedes/kernels/geometry_types.h"

namespace archimedes::planning {

inline constexpr int kUpright = 0;
inline constexpr int kInverted = 1;
inline constexpr int kOrientationCount = 6;

struct OrientationTurn {
  double about_x = 0, about_y = 0;  // degrees, from the product as modelled
};

// 0: +z up, 1: -z up (180 about x), 2: +x up (-90 about y), 3: -x up (90 about y),
// 4: +y up (90 about x), 5: -y up (-90 about x).
inline OrientationTurn TurnOf(int orientation) {
  static constexpr std::array<OrientationTurn, kOrientationCount> kTurns = {
      {{0, 0}, {180, 0}, {0, -90}, {0, 90}, {90, 0}, {-90, 0}}};
  return kTurns[orientation];
}

// A product-frame vector as the cell sees it with the product in `orientation`.
inline Vec3 InOrientation(const Vec3& v, int orientation) {
  switch (orientation) {
    case 1: return Vec3(v.x(), -v.y(), -v.z());
    case 2: return Vec3(-v.z(), v.y(), v.x());
    case 3: return Vec3(v.z(), v.y(), -v.x());
    case 4: return Vec3(v.x(), -v.z(), v.y());
    case 5: return Vec3(v.x(), v.z(), -v.y());
    default: return v;
  }
}

// The product axis that points up (cell +z) in `orientation`.
inline Vec3 UpAxis(int orientation) {
  static const std::array<Vec3, kOrientationCount> kUp = {Vec3(0, 0, 1),  Vec3(0, 0, -1),
                                                          Vec3(1, 0, 0),  Vec3(-1, 0, 0),
                                                          Vec3(0, 1, 0),  Vec3(0, -1, 0)};
  return kUp[orientation];
}

// The orientation whose up axis is `up` (a unit axis vector), or -1.
inline int OrientationWithUp(const Vec3& up) {
  for (int o = 0; o < kOrientationCount; ++o) {
    if ((UpAxis(o) - up).norm() < 1e-3) return o;
  }
  return -1;
}

// Upright for inverted and inverted for upright: what an inversion turns the product to.
inline int InversionOf(int orientation) { return orientation == kUpright ? kInverted : kUpright; }

// An inversion is the seed's turn between upright and inverted; any other change of
// orientation is a turn on the positioner.
inline bool IsInversion(int from, int to) {
  return (from == kUpright && to == kInverted) || (from == kInverted && to == kUpright);
}

}  // namespace archimedes::planning
