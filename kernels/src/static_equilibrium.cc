#include "archimedes/kernels/static_equilibrium.h"

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <numeric>

#include "archimedes/kernels/directions.h"

namespace archimedes::kernels {

namespace {

// The equations of a set of bodies: one column per cone edge of each contact, six rows per
// free body (force, then moment about its centre of mass), in weights of the free bodies'
// total and lengths over length_scale. Each body's rows are in units of its own weight, so
// that a light part's balance is judged as closely as a heavy one's. A column's entries are
// made when it enters a program (most never do); its price comes from its contact's duals.
struct Equations {
  int rows = 0;
  std::vector<int> row_of_body;  // first row, or -1 for a body with no equations
  std::vector<double> weight;    // per body: its share of the free bodies' weight
  std::vector<Vec3> edge;        // per column: the force direction
  std::vector<int> contact_of_column;
  std::vector<bool> axis;  // per column: the cone's axis (not an edge)
  // Per contact: each side's first row (-1: none), arm from its centre of mass (over
  // length_scale) and scale (its sign over its weight).
  struct Side {
    int row = -1;
    Vec3 arm = Vec3::Zero();
    double scale = 0.0;
  };
  std::vector<std::array<Side, 2>> sides;

  explicit Equations(const EquilibriumRequest& r) {
    double total = 0.0;
    row_of_body.assign(r.bodies.size(), -1);
    for (std::size_t b = 0; b < r.bodies.size(); ++b) {
      if (r.bodies[b].fixed) continue;
      row_of_body[b] = rows;
      rows += 6;
      total += std::max(r.bodies[b].mass, 0.0);
    }
    weight.assign(r.bodies.size(), 0.0);
    for (std::size_t b = 0; b < r.bodies.size(); ++b) {
      if (row_of_body[b] >= 0)
        weight[b] = total > 0 ? std::max(r.bodies[b].mass, 0.0) / total : 0.0;
    }
    const double length = r.length_scale > 0 ? r.length_scale : 1.0;
    const int k = std::max(3, r.cone_edges);
    std::vector<double> cosines(k), sines(k);
    for (int e = 0; e < k; ++e) {
      cosines[e] = std::cos(2.0 * std::numbers::pi * e / k);
      sines[e] = std::sin(2.0 * std::numbers::pi * e / k);
    }
    const std::size_t columns = r.contacts.size() * (k + 1);
    contact_of_column.reserve(columns);
    edge.reserve(columns);
    axis.reserve(columns);
    sides.assign(r.contacts.size(), {});
    for (std::size_t c = 0; c < r.contacts.size(); ++c) {
      const EquilibriumContact& contact = r.contacts[c];
      // The force acts on body b along the normal (from a into b), on body a against it.
      const int bodies[2] = {contact.body_b, contact.body_a};
      for (int s = 0; s < 2; ++s) {
        const int body = bodies[s];
        if (body < 0 || body >= static_cast<int>(r.bodies.size()) || row_of_body[body] < 0)
          continue;
        sides[c][s] = {row_of_body[body], (contact.point - r.bodies[body].center) / length,
                       (s == 0 ? 1.0 : -1.0) / std::max(weight[body], 1e-12)};
      }
      if (sides[c][0].row < 0 && sides[c][1].row < 0) continue;
      const Vec3 n = contact.normal.normalized();
      Vec3 t1, t2;
      OrthonormalFrame(n, t1, t2);
      // The cone's axis (a normal force alone), then its edges.
      for (int e = -1; e < k; ++e) {
        edge.push_back(e < 0 ? n : Vec3(n + r.friction * (cosines[e] * t1 + sines[e] * t2)));
        contact_of_column.push_back(static_cast<int>(c));
        axis.push_back(e < 0);
      }
    }
  }

  // Appends column c's entries (row, value).
  void Entries(int c, std::vector<double>& elements, std::vector<int>& indices) const {
    const Vec3& f = edge[c];
    for (const Side& side : sides[contact_of_column[c]]) {
      if (side.row < 0) continue;
      const Vec3 m = side.arm.cross(f);
      // Rounding leaves entries of 1e-17 where there are none; they spoil Clp's scaling.
      const auto put = [&](int at, double value) {
        if (std::abs(side.scale * value) < 1e-12) return;
        elements.push_back(side.scale * value);
        indices.push_back(at);
      };
      for (int i = 0; i < 3; ++i) put(side.row + i, f[i]);
      for (int i = 0; i < 3; ++i) put(side.row + 3 + i, m[i]);
    }
  }

  // y.a for every column of a contact is edge . w: w = sum over its sides of scale (y_force +
  // y_moment x arm), as y_moment . (arm x f) = f . (y_moment x arm).
  Vec3 PriceVector(int contact, const double* y) const {
    Vec3 w = Vec3::Zero();
    for (const Side& side : sides[contact]) {
      if (side.row < 0) continue;
      const Vec3 force(y[side.row], y[side.row + 1], y[side.row + 2]);
      const Vec3 moment(y[side.row + 3], y[side.row + 4], y[side.row + 5]);
      w += side.scale * (force + moment.cross(side.arm));
    }
    return w;
  }

  int columns() const { return static_cast<int>(edge.size()); }

  // The right-hand side: gravity's load moved over (moments about the centre of mass are 0).
  std::vector<double> Rhs(const EquilibriumRequest& r) const {
    std::vector<double> rhs(rows, 0.0);
    for (std::size_t b = 0; b < r.bodies.size(); ++b) {
      if (row_of_body[b] < 0) continue;
      for (int i = 0; i < 3; ++i) rhs[row_of_body[b] + i] = -r.gravity[i];
    }
    return rhs;
  }
};

ClpSimplex MakeModel() {
  ClpSimplex model;
  model.setLogLevel(0);
  return model;
}

// The dual simplex first: it takes half the pivots of the primal on these programs.
void Solve(ClpSimplex& model) {
  model.dual();
  if (!model.isProvenOptimal()) model.primal();
}

}  // namespace

namespace {

// A column-ordered matrix under construction: the model's first columns (slacks, a load),
// then force columns of `eq`, named in `in_model`.
struct ColumnSet {
  std::vector<double> elements;
  std::vector<int> indices;
  std::vector<CoinBigIndex> starts;

  void Append(const Equations& eq, int c) {
    starts.push_back(static_cast<CoinBigIndex>(elements.size()));
    eq.Entries(c, elements, indices);
  }
  void Load(ClpSimplex& model, int rows, const std::vector<double>& lower,
            const std::vector<double>& upper, const std::vector<double>& cost,
            const std::vector<double>& rhs) {
    const int columns = static_cast<int>(starts.size());
    starts.push_back(static_cast<CoinBigIndex>(elements.size()));
    std::vector<int> lengths(columns);
    for (int c = 0; c < columns; ++c) lengths[c] = static_cast<int>(starts[c + 1] - starts[c]);
    const CoinPackedMatrix matrix(true, rows, columns, static_cast<CoinBigIndex>(elements.size()),
                                  elements.data(), indices.data(), starts.data(), lengths.data());
    model.loadProblem(matrix, lower.data(), upper.data(), cost.data(), rhs.data(), rhs.data());
  }
};

// Column generation: adds the force columns (cost 0) that the duals price in, re-solving,
// until none does or `good_enough` holds. `in_model` and `taken` name the columns in the model
// (in order, after its first ones).
void PriceIn(const Equations& eq, ClpSimplex& model, std::vector<int>& in_model,
             std::vector<bool>& taken, const std::function<bool()>& good_enough) {
  constexpr double kPricingTolerance = 1e-9;
  for (int round = 0; model.isProvenOptimal() && !good_enough(); ++round) {
    // Reduced cost of a force column: 0 - y.a; price in every column below zero (every one
    // left after 64 rounds).
    const double* y = model.dualRowSolution();
    ColumnSet add;
    std::vector<int> added;
    int priced_contact = -1;
    Vec3 w = Vec3::Zero();
    for (int c = 0; c < eq.columns(); ++c) {
      if (taken[c]) continue;
      if (eq.contact_of_column[c] != priced_contact) {
        priced_contact = eq.contact_of_column[c];
        w = eq.PriceVector(priced_contact, y);
      }
      const double price = eq.edge[c].dot(w);
      if (-price >= -kPricingTolerance && round < 64) continue;
      added.push_back(c);
      add.Append(eq, c);
    }
    if (added.empty()) break;  // optimal over every column
    add.starts.push_back(static_cast<CoinBigIndex>(add.elements.size()));
    const std::vector<double> lower(added.size(), 0.0), upper(added.size(), COIN_DBL_MAX),
        cost(added.size(), 0.0);
    model.addColumns(static_cast<int>(added.size()), lower.data(), upper.data(), cost.data(),
                     add.starts.data(), add.indices.data(), add.elements.data());
    for (int c : added) {
      taken[c] = true;
      in_model.push_back(c);
    }
    model.primal(1);
    if (!model.isProvenOptimal()) Solve(model);
  }
}

// Minimises the slacks (two per row: +1 and -1) over the contact forces, by column generation:
// first the normal forces alone, then the cone edges that the duals price in, until none does
// (a few rounds; the full set is ten times larger). `in_model`: the force columns it ends
// with, after the slacks.
EquilibriumResult Equilibrium(const EquilibriumRequest& request, const Equations& eq,
                              std::vector<int>& in_model) {
  EquilibriumResult result;
  result.forces.assign(request.contacts.size(), Vec3::Zero());
  if (eq.rows == 0) {
    result.stands = result.solved = true;
    return result;
  }
  ColumnSet columns;
  for (int row = 0; row < eq.rows; ++row) {
    for (double sign : {1.0, -1.0}) {
      columns.starts.push_back(static_cast<CoinBigIndex>(columns.elements.size()));
      columns.elements.push_back(sign);
      columns.indices.push_back(row);
    }
  }
  const int slacks = 2 * eq.rows;
  std::vector<bool> taken(eq.columns(), false);
  for (int c = 0; c < eq.columns(); ++c) {
    if (!eq.axis[c]) continue;
    in_model.push_back(c);
    taken[c] = true;
    columns.Append(eq, c);
  }
  const int count = slacks + static_cast<int>(in_model.size());
  std::vector<double> lower(count, 0.0), upper(count, COIN_DBL_MAX), cost(count, 0.0);
  std::fill(cost.begin(), cost.begin() + slacks, 1.0);
  ClpSimplex model = MakeModel();
  columns.Load(model, eq.rows, lower, upper, cost, eq.Rhs(request));
  Solve(model);
  PriceIn(eq, model, in_model, taken,
          [&] { return model.objectiveValue() <= 0.1 * request.tolerance; });
  result.solved = model.isProvenOptimal();
  if (!result.solved) return result;
  const double* x = model.getColSolution();
  for (std::size_t j = 0; j < in_model.size(); ++j) {
    const int c = in_model[j];
    result.forces[eq.contact_of_column[c]] += x[slacks + j] * eq.edge[c];
  }
  double worst = 0.0;
  for (std::size_t b = 0; b < request.bodies.size(); ++b) {
    const int row = eq.row_of_body[b];
    if (row < 0) continue;
    Vec3 force, moment;
    for (int i = 0; i < 3; ++i) {
      force[i] = x[2 * (row + i)] - x[2 * (row + i) + 1];
      moment[i] = x[2 * (row + 3 + i)] - x[2 * (row + 3 + i) + 1];
    }
    // In units of the body's own weight: a light part falling counts as much as a heavy one.
    const double load = std::max(force.norm(), moment.norm());
    if (load > worst) {
      worst = load;
      result.worst_body = static_cast<int>(b);
      // The slacks stand in for the missing force: the net load on the body is its opposite.
      result.net_force = -force;
      result.net_moment = -moment;
    }
  }
  result.stands = worst <= request.tolerance;
  if (result.stands) {
    result.worst_body = -1;
    result.net_force = result.net_moment = Vec3::Zero();
  }
  return result;
}

// The sideways margin of bodies that stand on the force columns `standing` (their
// equilibrium's): every program starts feasible (no load) on them and prices in the rest.
double Margin(const EquilibriumRequest& request, const Equations& eq,
              const std::vector<int>& standing, double cap) {
  if (eq.rows == 0) return cap;
  const Vec3 g = request.gravity.normalized();
  Vec3 h1, h2;
  OrthonormalFrame(g, h1, h2);
  // The frame axes normal to gravity where gravity is along one (the cell's x and y).
  for (int i = 0; i < 3; ++i) {
    if (std::abs(std::abs(g[i]) - 1.0) < 1e-9) {
      h1 = Vec3::Unit((i + 1) % 3);
      h2 = Vec3::Unit((i + 2) % 3);
    }
  }
  const std::vector<double> rhs = eq.Rhs(request);
  std::vector<int> every(eq.columns());
  std::iota(every.begin(), every.end(), 0);
  double margin = cap;
  for (const Vec3& h : {h1, Vec3(-h1), h2, Vec3(-h2)}) {
    // First column: a load on every free body proportional to its weight, along h.
    ColumnSet columns;
    columns.starts.push_back(0);
    for (std::size_t b = 0; b < request.bodies.size(); ++b) {
      if (eq.row_of_body[b] < 0) continue;
      for (int i = 0; i < 3; ++i) {
        if (std::abs(h[i]) < 1e-12) continue;
        columns.elements.push_back(h[i]);
        columns.indices.push_back(eq.row_of_body[b] + i);
      }
    }
    const ColumnSet load = columns;
    ClpSimplex model = MakeModel();
    // The equilibrium stands within its tolerance, which these exact rows may not meet on its
    // columns: then every column from the start.
    for (const bool all : {false, true}) {
      columns = load;
      std::vector<int> in_model;
      std::vector<bool> taken(eq.columns(), false);
      for (int c : all ? every : standing) {
        in_model.push_back(c);
        taken[c] = true;
        columns.Append(eq, c);
      }
      const int count = 1 + static_cast<int>(in_model.size());
      std::vector<double> lower(count, 0.0), upper(count, COIN_DBL_MAX), cost(count, 0.0);
      upper[0] = cap;
      cost[0] = -1.0;  // maximise the sideways load
      model = MakeModel();
      columns.Load(model, eq.rows, lower, upper, cost, rhs);
      Solve(model);
      if (!model.isProvenOptimal()) continue;
      PriceIn(eq, model, in_model, taken, [] { return false; });
      break;
    }
    if (!model.isProvenOptimal()) return 0.0;  // infeasible: it does not stand at all
    margin = std::min(margin, std::max(0.0, model.getColSolution()[0]));
  }
  return margin;
}

}  // namespace

EquilibriumResult SolveEquilibrium(const EquilibriumRequest& request) {
  const Equations eq(request);
  std::vector<int> standing;
  EquilibriumResult result = Equilibrium(request, eq, standing);
  if (request.margin_cap > 0 && result.solved && result.stands) {
    result.margin = Margin(request, eq, standing, request.margin_cap);
  }
  return result;
}

double SidewaysMargin(const EquilibriumRequest& request, double cap) {
  EquilibriumRequest with_margin = request;
  with_margin.margin_cap = cap;
  return SolveEquilibrium(with_margin).margin;
}

}  // namespace archimedes::kernels
