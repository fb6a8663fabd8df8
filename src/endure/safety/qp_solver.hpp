// A small dense strictly convex QP solver (Goldfarb-Idnani dual active set), used by the barrier
// certificate in place of the Robotarium's cvxopt coneqp (robotarium-model.md §5.1, §11.4).
#pragma once

#include <span>
#include <vector>

namespace endure {

/// How a QP solve ended.
enum class QpStatus {
  kOptimal,         ///< KKT conditions hold to working precision
  kInfeasible,      ///< A x <= b has no solution; x is the solver's last primal iterate
  kIterationLimit,  ///< stopped after QpSettings::max_iterations steps; x is the last iterate
  kNotConvex,       ///< H is not numerically positive definite; x is left untouched
};

/// Summary of one solve. The active set and multipliers are read from the solver afterwards.
struct QpResult {
  QpStatus status = QpStatus::kOptimal;
  int iterations = 0;      ///< active-set steps: each constraint added or dropped counts one
  double objective = 0.0;  ///< 0.5 x'Hx + g'x at the returned x
  bool optimal() const { return status == QpStatus::kOptimal; }
};

/// A dense QP: minimise 0.5 x'Hx + g'x subject to A x <= b. Views, not owned. Row-major:
/// h is n*n (symmetric positive definite), a is m*n, g has n entries, b has m.
struct DenseQp {
  int n = 0;
  int m = 0;
  std::span<const double> h;
  std::span<const double> g;
  std::span<const double> a;
  std::span<const double> b;
};

/// Solver settings.
struct QpSettings {
  int max_iterations = 0;          ///< active-set steps allowed; 0 means 3 (n + m) + 20
  double feasibility_tol = 1e-12;  ///< accepted violation of a row, relative to its scale
};

/// Goldfarb-Idnani solver with a reusable workspace: once sized (reserve() or a first solve of
/// that size) a solve performs no heap allocation.
class QpSolver {
 public:
  explicit QpSolver(QpSettings settings = {}) : settings_(settings) {}

  /// Sizes the workspace for up to n variables and m rows.
  void reserve(int n, int m);

  /// Solves the general problem (Cholesky of qp.h). x (size n) receives the answer.
  QpResult solve(const DenseQp& qp, std::span<double> x);

  /// Solves with H = c I, c > 0 (the barrier's ||u - u_hat||^2): the Cholesky factor is sqrt(c) I,
  /// so it is skipped and qp.h is ignored.
  QpResult solve_scaled_identity(double c, const DenseQp& qp, std::span<double> x);

  /// Rows active at the returned x (indices into A), in the order they were added.
  std::span<const int> active_set() const { return {active_.data(), static_cast<size_t>(q_)}; }
  /// Lagrange multipliers (>= 0) of active_set(): H x + g + A_act' lambda = 0.
  std::span<const double> multipliers() const { return {u_.data(), static_cast<size_t>(q_)}; }

  const QpSettings& settings() const { return settings_; }

 private:
  void size_for(int n, int m);
  bool factor_hessian(const DenseQp& qp);
  void init_scaled_identity(int n, double c);
  QpResult iterate(const DenseQp& qp, std::span<double> x);
  void index_rows(const DenseQp& qp);
  double row_dot(const DenseQp& qp, int j, const double* x) const;
  int most_violated(const DenseQp& qp, std::span<const double> x) const;
  void add_constraint(int p, double u_p);
  void drop_constraint(int k);
  double objective(const DenseQp& qp, std::span<const double> x) const;

  QpSettings settings_;
  int n_ = 0;  // problem size of the current solve
  int q_ = 0;  // number of active constraints
  bool scaled_identity_ = false;
  bool j_ready_ = false;  // J initialised for this solve
  double identity_scale_ = 1.0;
  std::vector<double> j_;      // J = L^-T, column-major n*n: J'N_act = [R; 0]
  std::vector<double> r_;      // R, column-major n*n, upper triangular in its first q columns
  std::vector<double> d_;      // J' n_p
  std::vector<double> z_;      // primal step direction
  std::vector<double> rdual_;  // dual step direction R^-1 d1
  std::vector<double> np_;     // normal of the constraint being added, in ">=" form
  std::vector<double> u_;      // multipliers of the active rows
  std::vector<int> active_;    // active row indices
  std::vector<unsigned char> is_active_;  // 1 for rows in the active set
  // A's nonzero columns, row by row (row j: row_cols_[row_start_[j] .. row_start_[j + 1])):
  // a barrier row touches 2 or 4 of the 2 N variables, so products with rows skip the zeros.
  std::vector<int> row_start_;
  std::vector<int> row_cols_;
};

}  // namespace endure
