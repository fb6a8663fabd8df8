#include "endure/safety/qp_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace endure {
namespace {

// An owned QP: minimise 0.5 x'Hx + g'x s.t. A x <= b (row-major).
struct Problem {
  int n = 0;
  int m = 0;
  std::vector<double> h, g, a, b;
  DenseQp view() const { return DenseQp{n, m, h, g, a, b}; }
  void add_row(std::vector<double> row, double bound) {
    a.insert(a.end(), row.begin(), row.end());
    b.push_back(bound);
    ++m;
  }
};

Problem scaled_identity_problem(int n, double c, std::vector<double> g) {
  Problem p;
  p.n = n;
  p.h.assign(static_cast<size_t>(n * n), 0.0);
  for (int i = 0; i < n; ++i) p.h[i * n + i] = c;
  p.g = std::move(g);
  return p;
}

double objective(const Problem& p, const std::vector<double>& x) {
  double f = 0.0;
  for (int i = 0; i < p.n; ++i) {
    double hx = 0.0;
    for (int k = 0; k < p.n; ++k) hx += p.h[i * p.n + k] * x[k];
    f += 0.5 * x[i] * hx + p.g[i] * x[i];
  }
  return f;
}

// Largest KKT residual of (x, active set, multipliers), each term scaled to O(1) data.
struct Kkt {
  double stationarity = 0.0;
  double primal = 0.0;  // max(A x - b, 0)
  double dual = 0.0;    // max(-lambda, 0)
  double complementarity = 0.0;
};

Kkt kkt_residuals(const Problem& p, const std::vector<double>& x, const QpSolver& solver) {
  Kkt k;
  std::vector<double> grad(p.n, 0.0);
  for (int i = 0; i < p.n; ++i) {
    grad[i] = p.g[i];
    for (int j = 0; j < p.n; ++j) grad[i] += p.h[i * p.n + j] * x[j];
  }
  const auto active = solver.active_set();
  const auto lambda = solver.multipliers();
  for (size_t r = 0; r < active.size(); ++r) {
    const int row = active[r];
    for (int i = 0; i < p.n; ++i) grad[i] += lambda[r] * p.a[row * p.n + i];
    k.dual = std::max(k.dual, -lambda[r]);
    double ax = 0.0;
    for (int i = 0; i < p.n; ++i) ax += p.a[row * p.n + i] * x[i];
    k.complementarity = std::max(k.complementarity, std::abs(lambda[r] * (p.b[row] - ax)));
  }
  for (int i = 0; i < p.n; ++i) k.stationarity = std::max(k.stationarity, std::abs(grad[i]));
  for (int r = 0; r < p.m; ++r) {
    double ax = 0.0;
    for (int i = 0; i < p.n; ++i) ax += p.a[r * p.n + i] * x[i];
    k.primal = std::max(k.primal, ax - p.b[r]);
  }
  return k;
}

void expect_kkt(const Problem& p, const std::vector<double>& x, const QpSolver& solver,
                double tol) {
  const Kkt k = kkt_residuals(p, x, solver);
  EXPECT_LE(k.stationarity, tol);
  EXPECT_LE(k.primal, tol);
  EXPECT_LE(k.dual, tol);
  EXPECT_LE(k.complementarity, tol);
}

TEST(QpSolver, UnconstrainedGivesMinusHInverseG) {
  Problem p;
  p.n = 2;
  p.h = {4.0, 1.0, 1.0, 3.0};
  p.g = {1.0, 2.0};
  // H^-1 = [3 -1; -1 4] / 11, x = -H^-1 g = -(1/11) (1, 7).
  QpSolver solver;
  std::vector<double> x(2);
  const QpResult res = solver.solve(p.view(), x);
  ASSERT_EQ(res.status, QpStatus::kOptimal);
  EXPECT_NEAR(x[0], -1.0 / 11.0, 1e-15);
  EXPECT_NEAR(x[1], -7.0 / 11.0, 1e-15);
  EXPECT_EQ(res.iterations, 0);
  EXPECT_TRUE(solver.active_set().empty());
  EXPECT_NEAR(res.objective, objective(p, x), 1e-15);
}

TEST(QpSolver, InactiveRowsLeaveUnconstrainedOptimum) {
  Problem p = scaled_identity_problem(2, 2.0, {-2.0, -4.0});  // |x - (1, 2)|^2
  p.add_row({1.0, 0.0}, 5.0);
  p.add_row({0.0, -1.0}, 0.0);
  QpSolver solver;
  std::vector<double> x(2);
  ASSERT_TRUE(solver.solve_scaled_identity(2.0, p.view(), x).optimal());
  EXPECT_EQ(x[0], 1.0);
  EXPECT_EQ(x[1], 2.0);
  EXPECT_TRUE(solver.active_set().empty());
}

TEST(QpSolver, OneActiveRowProjectsOntoHalfPlane) {
  // min |x - (1, 1)|^2 s.t. x + y <= 1: x = (0.5, 0.5), lambda = 1 (H = 2I).
  Problem p = scaled_identity_problem(2, 2.0, {-2.0, -2.0});
  p.add_row({1.0, 1.0}, 1.0);
  for (const bool fast : {false, true}) {
    QpSolver solver;
    std::vector<double> x(2);
    const QpResult res =
        fast ? solver.solve_scaled_identity(2.0, p.view(), x) : solver.solve(p.view(), x);
    ASSERT_EQ(res.status, QpStatus::kOptimal);
    EXPECT_NEAR(x[0], 0.5, 1e-15);
    EXPECT_NEAR(x[1], 0.5, 1e-15);
    ASSERT_EQ(solver.active_set().size(), 1u);
    EXPECT_EQ(solver.active_set()[0], 0);
    EXPECT_NEAR(solver.multipliers()[0], 1.0, 1e-14);
    EXPECT_EQ(res.iterations, 1);
  }
}

TEST(QpSolver, SeveralActiveRowsMeetAtCorner) {
  // min |x - (2, 2, 0)|^2 s.t. x <= 1, y <= 1, z <= 3 (slack), x + y <= 2.5 (slack at corner).
  Problem p = scaled_identity_problem(3, 2.0, {-4.0, -4.0, 0.0});
  p.add_row({1.0, 0.0, 0.0}, 1.0);
  p.add_row({0.0, 1.0, 0.0}, 1.0);
  p.add_row({0.0, 0.0, 1.0}, 3.0);
  p.add_row({1.0, 1.0, 0.0}, 2.5);
  QpSolver solver;
  std::vector<double> x(3);
  const QpResult res = solver.solve(p.view(), x);
  ASSERT_EQ(res.status, QpStatus::kOptimal);
  EXPECT_NEAR(x[0], 1.0, 1e-14);
  EXPECT_NEAR(x[1], 1.0, 1e-14);
  EXPECT_NEAR(x[2], 0.0, 1e-14);
  std::vector<int> active(solver.active_set().begin(), solver.active_set().end());
  std::sort(active.begin(), active.end());
  EXPECT_EQ(active, (std::vector<int>{0, 1}));
  for (const double lambda : solver.multipliers()) EXPECT_NEAR(lambda, 2.0, 1e-13);
  expect_kkt(p, x, solver, 1e-13);
}

TEST(QpSolver, DropsRowThatStopsBindingWhenAnotherEnters) {
  // min |x - (2, 0)|^2 s.t. x <= 1 and x - y <= 0.5: first x <= 1 enters, then the second row
  // binds and the first becomes slack, so GI must drop it. Optimum: projection onto x - y = 0.5
  // is (1.25, 0.75) which violates x <= 1; the true optimum is the corner (1, 0.5).
  Problem p = scaled_identity_problem(2, 2.0, {-4.0, 0.0});
  p.add_row({1.0, 0.0}, 1.0);
  p.add_row({1.0, -1.0}, 0.5);
  QpSolver solver;
  std::vector<double> x(2);
  ASSERT_TRUE(solver.solve(p.view(), x).optimal());
  EXPECT_NEAR(x[0], 1.0, 1e-14);
  EXPECT_NEAR(x[1], 0.5, 1e-14);
  expect_kkt(p, x, solver, 1e-13);
}

TEST(QpSolver, RedundantAndDuplicateRowsAreHarmless) {
  Problem p = scaled_identity_problem(2, 2.0, {-4.0, -4.0});  // target (2, 2)
  p.add_row({1.0, 0.0}, 1.0);
  p.add_row({1.0, 0.0}, 1.0);  // duplicate
  p.add_row({2.0, 0.0}, 2.0);  // same half-plane, scaled
  p.add_row({0.0, 1.0}, 1.0);
  p.add_row({1.0, 1.0}, 2.0);  // through the corner: degenerate
  QpSolver solver;
  std::vector<double> x(2);
  const QpResult res = solver.solve(p.view(), x);
  ASSERT_EQ(res.status, QpStatus::kOptimal);
  EXPECT_NEAR(x[0], 1.0, 1e-14);
  EXPECT_NEAR(x[1], 1.0, 1e-14);
  EXPECT_LE(solver.active_set().size(), 2u);  // never more rows than dimensions
  expect_kkt(p, x, solver, 1e-12);
}

TEST(QpSolver, EqualityLikePairHoldsTheRowAsEquality) {
  // a'x <= b and -a'x <= -b pin x + y = 1 from either side.
  for (const double target : {0.0, 2.0}) {
    Problem p = scaled_identity_problem(2, 2.0, {-2.0 * target, -2.0 * target});
    p.add_row({1.0, 1.0}, 1.0);
    p.add_row({-1.0, -1.0}, -1.0);
    QpSolver solver;
    std::vector<double> x(2);
    ASSERT_EQ(solver.solve(p.view(), x).status, QpStatus::kOptimal) << target;
    EXPECT_NEAR(x[0], 0.5, 1e-14);
    EXPECT_NEAR(x[1], 0.5, 1e-14);
    expect_kkt(p, x, solver, 1e-13);
  }
}

TEST(QpSolver, DetectsInfeasibleRowsAndReturnsLastIterate) {
  // x <= 0 and x >= 1.
  Problem p = scaled_identity_problem(2, 2.0, {0.0, 0.0});
  p.add_row({1.0, 0.0}, 0.0);
  p.add_row({-1.0, 0.0}, -1.0);
  QpSolver solver;
  std::vector<double> x(2, std::numeric_limits<double>::quiet_NaN());
  const QpResult res = solver.solve(p.view(), x);
  EXPECT_EQ(res.status, QpStatus::kInfeasible);
  // The last primal iterate: the optimum with x >= 1 active, which breaks x <= 0.
  EXPECT_NEAR(x[0], 1.0, 1e-14);
  EXPECT_NEAR(x[1], 0.0, 1e-14);
}

TEST(QpSolver, DetectsInfeasibleTriangleAndZeroRow) {
  Problem tri = scaled_identity_problem(2, 1.0, {0.3, -0.2});
  tri.add_row({-1.0, 0.0}, -1.0);  // x >= 1
  tri.add_row({0.0, -1.0}, -1.0);  // y >= 1
  tri.add_row({1.0, 1.0}, 1.0);    // x + y <= 1
  QpSolver solver;
  std::vector<double> x(2);
  EXPECT_EQ(solver.solve_scaled_identity(1.0, tri.view(), x).status, QpStatus::kInfeasible);

  Problem zero = scaled_identity_problem(2, 1.0, {0.0, 0.0});
  zero.add_row({0.0, 0.0}, -1.0);  // 0 <= -1
  EXPECT_EQ(solver.solve_scaled_identity(1.0, zero.view(), x).status, QpStatus::kInfeasible);
}

TEST(QpSolver, StopsAtIterationLimit) {
  Problem p = scaled_identity_problem(2, 2.0, {-4.0, -4.0});
  p.add_row({1.0, 0.0}, 1.0);
  p.add_row({0.0, 1.0}, 1.0);
  QpSolver solver(QpSettings{.max_iterations = 1});
  std::vector<double> x(2);
  const QpResult res = solver.solve(p.view(), x);
  EXPECT_EQ(res.status, QpStatus::kIterationLimit);
  EXPECT_EQ(res.iterations, 1);
  EXPECT_TRUE(std::isfinite(x[0]) && std::isfinite(x[1]));
}

TEST(QpSolver, RejectsIndefiniteHessian) {
  Problem p;
  p.n = 2;
  p.h = {1.0, 2.0, 2.0, 1.0};  // eigenvalues 3, -1
  p.g = {0.0, 0.0};
  QpSolver solver;
  std::vector<double> x(2);
  EXPECT_EQ(solver.solve(p.view(), x).status, QpStatus::kNotConvex);
  EXPECT_EQ(solver.solve_scaled_identity(0.0, p.view(), x).status, QpStatus::kNotConvex);
}

// Random problem: H = M M' + n I / 4 (SPD), rows through a known feasible point, a fraction of
// them tight there (degeneracy), and a target outside so that rows bind.
Problem random_problem(std::mt19937_64& rng, int n, int m) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Problem p;
  p.n = n;
  std::vector<double> mm(static_cast<size_t>(n * n));
  for (double& v : mm) v = normal(rng);
  p.h.assign(static_cast<size_t>(n * n), 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) p.h[i * n + j] += mm[i * n + k] * mm[j * n + k];
    }
    p.h[i * n + i] += 0.25 * n;
  }
  p.g.resize(n);
  for (double& v : p.g) v = 3.0 * normal(rng);
  std::vector<double> feasible(n);
  for (double& v : feasible) v = normal(rng);
  for (int r = 0; r < m; ++r) {
    std::vector<double> row(n);
    double ax = 0.0;
    for (int i = 0; i < n; ++i) {
      row[i] = normal(rng);
      ax += row[i] * feasible[i];
    }
    const double slack = unit(rng) < 0.2 ? 0.0 : unit(rng);
    p.add_row(std::move(row), ax + slack);
  }
  return p;
}

// Solves K y = rhs by Gaussian elimination with partial pivoting; false if singular.
bool solve_linear(std::vector<double> k, std::vector<double>& rhs, int size) {
  for (int c = 0; c < size; ++c) {
    int piv = c;
    for (int r = c + 1; r < size; ++r)
      if (std::abs(k[r * size + c]) > std::abs(k[piv * size + c])) piv = r;
    if (std::abs(k[piv * size + c]) < 1e-10) return false;
    for (int j = 0; j < size; ++j) std::swap(k[c * size + j], k[piv * size + j]);
    std::swap(rhs[c], rhs[piv]);
    for (int r = c + 1; r < size; ++r) {
      const double f = k[r * size + c] / k[c * size + c];
      for (int j = c; j < size; ++j) k[r * size + j] -= f * k[c * size + j];
      rhs[r] -= f * rhs[c];
    }
  }
  for (int c = size - 1; c >= 0; --c) {
    for (int j = c + 1; j < size; ++j) rhs[c] -= k[c * size + j] * rhs[j];
    rhs[c] /= k[c * size + c];
  }
  return true;
}

// Brute force: for every row subset S (|S| <= n) solve the equality-constrained KKT system and
// keep the feasible, dual-feasible point of least objective. Returns false if none exists.
bool brute_force(const Problem& p, std::vector<double>& best_x, double& best_f) {
  best_f = std::numeric_limits<double>::infinity();
  for (unsigned mask = 0; mask < (1u << p.m); ++mask) {
    std::vector<int> rows;
    for (int r = 0; r < p.m; ++r)
      if (mask & (1u << r)) rows.push_back(r);
    const int q = static_cast<int>(rows.size());
    if (q > p.n) continue;
    const int size = p.n + q;
    std::vector<double> k(static_cast<size_t>(size * size), 0.0);
    std::vector<double> rhs(size, 0.0);
    for (int i = 0; i < p.n; ++i) {
      for (int j = 0; j < p.n; ++j) k[i * size + j] = p.h[i * p.n + j];
      rhs[i] = -p.g[i];
    }
    for (int s = 0; s < q; ++s) {
      for (int i = 0; i < p.n; ++i) {
        k[i * size + p.n + s] = p.a[rows[s] * p.n + i];
        k[(p.n + s) * size + i] = p.a[rows[s] * p.n + i];
      }
      rhs[p.n + s] = p.b[rows[s]];
    }
    if (!solve_linear(k, rhs, size)) continue;
    std::vector<double> x(rhs.begin(), rhs.begin() + p.n);
    bool ok = true;
    for (int s = 0; s < q; ++s) ok = ok && rhs[p.n + s] >= -1e-9;
    for (int r = 0; r < p.m && ok; ++r) {
      double ax = 0.0;
      for (int i = 0; i < p.n; ++i) ax += p.a[r * p.n + i] * x[i];
      ok = ax - p.b[r] <= 1e-9;
    }
    if (!ok) continue;
    const double f = objective(p, x);
    if (f < best_f) {
      best_f = f;
      best_x = x;
    }
  }
  return std::isfinite(best_f);
}

TEST(QpSolver, RandomFeasibleProblemsSatisfyKkt) {
  std::mt19937_64 rng(20240611);
  QpSolver solver;  // one workspace across sizes: reuse must not leak state between solves
  int with_active = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 12;
    const int m = (trial * 7) % 40;
    const Problem p = random_problem(rng, n, m);
    std::vector<double> x(n);
    const QpResult res = solver.solve(p.view(), x);
    ASSERT_EQ(res.status, QpStatus::kOptimal) << "trial " << trial;
    expect_kkt(p, x, solver, 1e-9);
    EXPECT_NEAR(res.objective, objective(p, x), 1e-9 * (1.0 + std::abs(res.objective)));
    if (!solver.active_set().empty()) ++with_active;
  }
  EXPECT_GT(with_active, 200);  // the set really exercises the active-set logic
}

TEST(QpSolver, RandomScaledIdentityProblemsSatisfyKkt) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  QpSolver solver;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + 2 * (trial % 10);
    Problem p = random_problem(rng, n, 3 * n);
    const double c = 0.5 + static_cast<double>(trial % 4);
    p.h.assign(static_cast<size_t>(n * n), 0.0);
    for (int i = 0; i < n; ++i) p.h[i * n + i] = c;
    std::vector<double> x_fast(n), x_general(n);
    ASSERT_TRUE(solver.solve_scaled_identity(c, p.view(), x_fast).optimal());
    expect_kkt(p, x_fast, solver, 1e-9);
    ASSERT_TRUE(solver.solve(p.view(), x_general).optimal());
    for (int i = 0; i < n; ++i) EXPECT_NEAR(x_fast[i], x_general[i], 1e-10);
  }
}

TEST(QpSolver, MatchesBruteForceOnTinyProblems) {
  std::mt19937_64 rng(99);
  QpSolver solver;
  for (int trial = 0; trial < 250; ++trial) {
    const int n = 1 + trial % 3;
    const int m = 1 + trial % 7;
    const Problem p = random_problem(rng, n, m);
    std::vector<double> expected;
    double expected_f = 0.0;
    ASSERT_TRUE(brute_force(p, expected, expected_f)) << "trial " << trial;
    std::vector<double> x(n);
    const QpResult res = solver.solve(p.view(), x);
    ASSERT_EQ(res.status, QpStatus::kOptimal) << "trial " << trial;
    EXPECT_NEAR(res.objective, expected_f, 1e-12 * (1.0 + std::abs(expected_f))) << trial;
    for (int i = 0; i < n; ++i) EXPECT_NEAR(x[i], expected[i], 1e-9) << "trial " << trial;
  }
}

TEST(QpSolver, RandomInfeasibleProblemsAreDetected) {
  std::mt19937_64 rng(5);
  QpSolver solver;
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 1 + trial % 6;
    Problem p = random_problem(rng, n, 2 + trial % 8);
    // Append a contradictory pair: a'x <= -1 and -a'x <= -1 (a'x >= 1).
    std::vector<double> row(p.a.begin(), p.a.begin() + n);
    std::vector<double> neg(row);
    for (double& v : neg) v = -v;
    p.add_row(row, -1.0);
    p.add_row(neg, -1.0);
    std::vector<double> x(n);
    EXPECT_EQ(solver.solve(p.view(), x).status, QpStatus::kInfeasible) << "trial " << trial;
  }
}

}  // namespace
}  // namespace endure
