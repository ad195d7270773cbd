// Static equilibrium of rigid bodies resting on each other and on fixed supports (DESIGN.md
// section 12): can contact forces, each inside its linearised Coulomb friction cone, balance
// gravity on every free body? One linear program (COIN-OR Clp): the forces are non-negative
// combinations of each cone's edges, every free body's force and moment sums are equations,
// and each equation has two non-negative slacks whose sum is minimised. The optimum is zero
// exactly when the bodies stand; otherwise the slacks are the net force and moment left on
// each body, which names the one that falls and how.
#pragma once

#include <span>
#include <vector>

#include "archimedes/kernels/geometry_types.h"

namespace archimedes::kernels {

struct EquilibriumBody {
  double mass = 0.0;           // > 0 for a free body
  Vec3 center = Vec3::Zero();  // of mass
  bool fixed = false;          // held by the fixture or a gripper: needs no balance
};

// A point contact between two bodies (body_b may be -1: a fixed support such as the fixture).
// `normal` is unit, pointing from a into b: the force on b is +normal times the normal force,
// on a its opposite.
struct EquilibriumContact {
  int body_a = -1, body_b = -1;
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::Zero();
};

struct EquilibriumRequest {
  std::span<const EquilibriumBody> bodies;
  std::span<const EquilibriumContact> contacts;
  Vec3 gravity = Vec3(0, 0, -1);  // unit
  double friction = 0.5;          // Coulomb coefficient
  int cone_edges = 8;             // the cone as a pyramid of this many edges (inscribed)
  // Lengths are divided by this (the model's size) so that force and moment rows weigh alike.
  double length_scale = 1.0;
  // Balance is judged to this fraction of the bodies' weight (and weight times length_scale).
  double tolerance = 1e-6;
  // Above 0: when they stand, also their sideways margin (SidewaysMargin), up to this.
  double margin_cap = 0.0;
};

struct EquilibriumResult {
  bool stands = false;
  bool solved = false;  // false: the solver failed (reported, never taken as standing)
  // When it does not stand: the free body with the largest unbalanced load, and the net force
  // and moment (about its centre of mass) left on it, in units of its weight (and weight
  // times length_scale).
  int worst_body = -1;
  Vec3 net_force = Vec3::Zero();
  Vec3 net_moment = Vec3::Zero();
  // Per contact: the force on body_b (in units of the total weight of the free bodies).
  std::vector<Vec3> forces;
  double margin = 0.0;  // when asked for (margin_cap) and they stand
};

EquilibriumResult SolveEquilibrium(const EquilibriumRequest& request);

// The stability margin: the largest sideways acceleration t (as a fraction of gravity, capped
// at `cap`) such that the bodies still stand with gravity + t * h for each h of four
// directions normal to gravity (its two frame axes, both ways); the least over the four.
// 0 when they do not stand under gravity alone.
double SidewaysMargin(const EquilibriumRequest& request, double cap = 1.0);

}  // namespace archimedes::kernels
