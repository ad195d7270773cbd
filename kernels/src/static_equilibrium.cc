#include "archimedes/kernels/static_equilibrium.h"

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>

namespace archimedes::kernels {

namespace {

// Two unit vectors completing n to an orthonormal frame.
void Tangents(const Vec3& n, Vec3& t1, Vec3& t2) {
  const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  t1 = n.cross(helper).normalized();
  t2 = n.cross(t1);
}

// The equations of a set of bodies: one column per cone edge of each contact, six rows per
// free body (force, then moment about its centre of mass), in weights of the free bodies'
// total and lengths over length_scale.
struct Equations {
  int rows = 0;
  std::vector<int> row_of_body;  // first row, or -1 for a body with no equations
  std::vector<double> weight;    // per body: its share of the free bodies' weight
  std::vector<Vec3> edge;        // per column: the force direction
  std::vector<int> contact_of_column;
  // Column-ordered sparse matrix.
  std::vector<double> elements;
  std::vector<int> indices;
  std::vector<CoinBigIndex> starts;
  std::vector<int> lengths;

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
    const double scale = r.length_scale > 0 ? r.length_scale : 1.0;
    const int k = std::max(3, r.cone_edges);
    for (std::size_t c = 0; c < r.contacts.size(); ++c) {
      const EquilibriumContact& contact = r.contacts[c];
      const auto rows_of = [&](int body) {
        return body >= 0 && body < static_cast<int>(r.bodies.size()) ? row_of_body[body] : -1;
      };
      const int row_a = rows_of(contact.body_a), row_b = rows_of(contact.body_b);
      if (row_a < 0 && row_b < 0) continue;
      const Vec3 n = contact.normal.normalized();
      Vec3 t1, t2;
      Tangents(n, t1, t2);
      for (int e = 0; e < k; ++e) {
        const double angle = 2.0 * std::numbers::pi * e / k;
        const Vec3 f = n + r.friction * (std::cos(angle) * t1 + std::sin(angle) * t2);
        starts.push_back(static_cast<CoinBigIndex>(elements.size()));
        const auto add = [&](int row, int body, double sign) {
          if (row < 0) return;
          const Vec3 arm = (contact.point - r.bodies[body].center) / scale;
          const Vec3 m = arm.cross(f);
          // Rounding leaves entries of 1e-17 where there are none; they spoil Clp's scaling.
          const auto put = [&](int at, double value) {
            if (std::abs(value) < 1e-12) return;
            elements.push_back(sign * value);
            indices.push_back(at);
          };
          for (int i = 0; i < 3; ++i) put(row + i, f[i]);
          for (int i = 0; i < 3; ++i) put(row + 3 + i, m[i]);
        };
        add(row_b, contact.body_b, 1.0);
        add(row_a, contact.body_a, -1.0);
        lengths.push_back(static_cast<int>(elements.size() - starts.back()));
        edge.push_back(f);
        contact_of_column.push_back(static_cast<int>(c));
      }
    }
  }

  int columns() const { return static_cast<int>(edge.size()); }

  // Appends a column (a load on every free body proportional to its weight, along `load`).
  void AddLoadColumn(const EquilibriumRequest& r, const Vec3& load) {
    starts.push_back(static_cast<CoinBigIndex>(elements.size()));
    for (std::size_t b = 0; b < r.bodies.size(); ++b) {
      if (row_of_body[b] < 0) continue;
      for (int i = 0; i < 3; ++i) {
        if (std::abs(weight[b] * load[i]) < 1e-12) continue;
        elements.push_back(weight[b] * load[i]);
        indices.push_back(row_of_body[b] + i);
      }
    }
    lengths.push_back(static_cast<int>(elements.size() - starts.back()));
  }

  // The right-hand side: gravity's load moved over (moments about the centre of mass are 0).
  std::vector<double> Rhs(const EquilibriumRequest& r) const {
    std::vector<double> rhs(rows, 0.0);
    for (std::size_t b = 0; b < r.bodies.size(); ++b) {
      if (row_of_body[b] < 0) continue;
      for (int i = 0; i < 3; ++i) rhs[row_of_body[b] + i] = -weight[b] * r.gravity[i];
    }
    return rhs;
  }
};

ClpSimplex MakeModel() {
  ClpSimplex model;
  model.setLogLevel(std::getenv("ARCHIMEDES_CLP_LOG") ? 3 : 0);
  return model;
}

}  // namespace

EquilibriumResult SolveEquilibrium(const EquilibriumRequest& request) {
  EquilibriumResult result;
  result.forces.assign(request.contacts.size(), Vec3::Zero());
  Equations eq(request);
  if (eq.rows == 0) {
    result.stands = result.solved = true;
    return result;
  }
  const int forces = eq.columns();
  // Two slacks per row: +1 and -1.
  for (int row = 0; row < eq.rows; ++row) {
    for (double sign : {1.0, -1.0}) {
      eq.starts.push_back(static_cast<CoinBigIndex>(eq.elements.size()));
      eq.elements.push_back(sign);
      eq.indices.push_back(row);
      eq.lengths.push_back(1);
    }
  }
  const int columns = static_cast<int>(eq.lengths.size());
  eq.starts.push_back(static_cast<CoinBigIndex>(eq.elements.size()));
  const CoinPackedMatrix matrix(true, eq.rows, columns,
                                static_cast<CoinBigIndex>(eq.elements.size()), eq.elements.data(),
                                eq.indices.data(), eq.starts.data(), eq.lengths.data());
  std::vector<double> lower(columns, 0.0), upper(columns, COIN_DBL_MAX), cost(columns, 1.0);
  // The forces cost a little, so that the ones reported are the least that balance.
  std::fill(cost.begin(), cost.begin() + forces, 1e-6);
  const std::vector<double> rhs = eq.Rhs(request);
  ClpSimplex model = MakeModel();
  model.loadProblem(matrix, lower.data(), upper.data(), cost.data(), rhs.data(), rhs.data());
  model.primal();
  if (!model.isProvenOptimal()) model.dual();
  result.solved = model.isProvenOptimal();
  if (!result.solved) return result;
  const double* x = model.getColSolution();
  for (int c = 0; c < forces; ++c) result.forces[eq.contact_of_column[c]] += x[c] * eq.edge[c];
  double worst = 0.0;
  for (std::size_t b = 0; b < request.bodies.size(); ++b) {
    const int row = eq.row_of_body[b];
    if (row < 0) continue;
    Vec3 force, moment;
    for (int i = 0; i < 3; ++i) {
      force[i] = x[forces + 2 * (row + i)] - x[forces + 2 * (row + i) + 1];
      moment[i] = x[forces + 2 * (row + 3 + i)] - x[forces + 2 * (row + 3 + i) + 1];
    }
    // In units of the body's own weight: a light part falling counts as much as a heavy one.
    const double own = std::max(eq.weight[b], 1e-300);
    const double load = std::max(force.norm(), moment.norm()) / own;
    if (load > worst) {
      worst = load;
      result.worst_body = static_cast<int>(b);
      // The slacks stand in for the missing force: the net load on the body is its opposite.
      result.net_force = -force / own;
      result.net_moment = -moment / own;
    }
  }
  result.stands = worst <= request.tolerance;
  if (result.stands) {
    result.worst_body = -1;
    result.net_force = result.net_moment = Vec3::Zero();
  }
  return result;
}

double SidewaysMargin(const EquilibriumRequest& request, double cap) {
  Equations base(request);
  if (base.rows == 0) return cap;
  const Vec3 g = request.gravity.normalized();
  Vec3 h1, h2;
  Tangents(g, h1, h2);
  // The frame axes normal to gravity where gravity is along one (the cell's x and y).
  for (int i = 0; i < 3; ++i) {
    if (std::abs(std::abs(g[i]) - 1.0) < 1e-9) {
      h1 = Vec3::Unit((i + 1) % 3);
      h2 = Vec3::Unit((i + 2) % 3);
    }
  }
  const std::vector<double> rhs = base.Rhs(request);
  double margin = cap;
  for (const Vec3& h : {h1, Vec3(-h1), h2, Vec3(-h2)}) {
    Equations eq = base;
    eq.AddLoadColumn(request, h);
    const int columns = static_cast<int>(eq.lengths.size());
    eq.starts.push_back(static_cast<CoinBigIndex>(eq.elements.size()));
    const CoinPackedMatrix matrix(true, eq.rows, columns,
                                  static_cast<CoinBigIndex>(eq.elements.size()), eq.elements.data(),
                                  eq.indices.data(), eq.starts.data(), eq.lengths.data());
    std::vector<double> lower(columns, 0.0), upper(columns, COIN_DBL_MAX), cost(columns, 0.0);
    upper.back() = cap;
    cost.back() = -1.0;  // maximise the sideways load
    ClpSimplex model = MakeModel();
    model.loadProblem(matrix, lower.data(), upper.data(), cost.data(), rhs.data(), rhs.data());
    model.primal();
    if (!model.isProvenOptimal()) model.dual();
    if (!model.isProvenOptimal()) return 0.0;  // infeasible: it does not stand at all
    margin = std::min(margin, std::max(0.0, model.getColSolution()[columns - 1]));
  }
  return margin;
}

}  // namespace archimedes::kernels
