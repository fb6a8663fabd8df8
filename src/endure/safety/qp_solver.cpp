// Design note: Goldfarb-Idnani dual active-set method (Goldfarb & Idnani, Math. Prog. 27, 1983).
//
// Why GI: the barrier QP is tiny (2 variables per robot), strictly convex (H = 2I), and at the
// unconstrained optimum u = u_hat almost every row is slack. A dual method starts exactly there,
// so the common "nothing active" call costs one pass over the rows, and each further step adds
// the most violated row. It needs no feasible starting point, detects infeasibility, and returns
// the exact optimum (to rounding), unlike cvxopt's loose interior-point answer (model doc §11.4).
//
// Internally rows are in GI's form n_j'x >= c_j with n_j = -a_j, c_j = -b_j, slack
// s_j = b_j - a_j'x. Invariants, with N the active normals (q columns) and H = L L':
//   * J J' = H^-1 and J'N = [R; 0] with R upper triangular (q x q): J = L^-T, rotated by Givens;
//   * x minimises the objective subject to the active rows held as equalities, and
//     H x + g = N u with u >= 0 (dual feasible); rows only enter when violated.
// Each step takes the most violated row p: z = J2 J2' n_p is the primal direction (it keeps the
// active rows tight), r = R^-1 J1' n_p the dual one. The step is the shorter of the full step
// (row p becomes tight, it is added) and the partial step (some active multiplier hits zero, that
// row is dropped). No step in either space means the rows are inconsistent: infeasible.
// When H = c I, L = sqrt(c) I, so J starts diagonal and the Cholesky is skipped.
#include "endure/safety/qp_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace endure {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A new row whose normal has less than this fraction outside span(N) (in the J metric) is
// treated as linearly dependent on the active rows.
constexpr double kDependenceTol = 1e-11;
// Dual direction entries below this fraction of the largest one are rounding noise.
constexpr double kDualDirectionTol = 1e-13;

double dot(const double* a, const double* b, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

// Rotates column pair (a, b) of length n by the Givens rotation (c, s).
void rotate_columns(double* a, double* b, int n, double c, double s) {
  for (int k = 0; k < n; ++k) {
    const double ta = a[k];
    const double tb = b[k];
    a[k] = c * ta + s * tb;
    b[k] = c * tb - s * ta;
  }
}

}  // namespace

void QpSolver::reserve(int n, int m) {
  size_for(n, m);
}

void QpSolver::size_for(int n, int m) {
  const auto nn = static_cast<size_t>(n) * static_cast<size_t>(n);
  if (j_.size() < nn) {
    j_.resize(nn);
    r_.resize(nn);
  }
  if (d_.size() < static_cast<size_t>(n)) {
    d_.resize(n);
    z_.resize(n);
    rdual_.resize(n);
    np_.resize(n);
    u_.resize(n);
    active_.resize(n);
  }
  if (is_active_.size() < static_cast<size_t>(m)) is_active_.resize(m);
  if (row_start_.size() < static_cast<size_t>(m) + 1) row_start_.resize(static_cast<size_t>(m) + 1);
  if (row_cols_.size() < static_cast<size_t>(m) * static_cast<size_t>(n))
    row_cols_.resize(static_cast<size_t>(m) * static_cast<size_t>(n));
}

void QpSolver::index_rows(const DenseQp& qp) {
  int nnz = 0;
  for (int j = 0; j < qp.m; ++j) {
    row_start_[j] = nnz;
    const double* a = &qp.a[j * qp.n];
    for (int i = 0; i < qp.n; ++i)
      if (a[i] != 0.0) row_cols_[nnz++] = i;
  }
  row_start_[qp.m] = nnz;
}

// a_j'x over row j's nonzeros, in column order: the same sum as the dense dot (which adds
// only exact zeros besides, and x is finite).
double QpSolver::row_dot(const DenseQp& qp, int j, const double* x) const {
  const double* a = &qp.a[j * qp.n];
  double s = 0.0;
  for (int k = row_start_[j]; k < row_start_[j + 1]; ++k) s += a[row_cols_[k]] * x[row_cols_[k]];
  return s;
}

QpResult QpSolver::solve(const DenseQp& qp, std::span<double> x) {
  size_for(qp.n, qp.m);
  n_ = qp.n;
  q_ = 0;
  scaled_identity_ = false;
  j_ready_ = true;
  if (!factor_hessian(qp)) return QpResult{QpStatus::kNotConvex, 0, 0.0};
  // Unconstrained optimum x = -H^-1 g = -J (J' g).
  const int n = qp.n;
  for (int i = 0; i < n; ++i) d_[i] = dot(&j_[i * n], qp.g.data(), n);
  for (int k = 0; k < n; ++k) x[k] = 0.0;
  for (int i = 0; i < n; ++i) {
    const double* col = &j_[i * n];
    for (int k = 0; k < n; ++k) x[k] -= col[k] * d_[i];
  }
  return iterate(qp, x);
}

QpResult QpSolver::solve_scaled_identity(double c, const DenseQp& qp, std::span<double> x) {
  size_for(qp.n, qp.m);
  n_ = qp.n;
  q_ = 0;
  if (!(c > 0.0)) return QpResult{QpStatus::kNotConvex, 0, 0.0};
  scaled_identity_ = true;
  identity_scale_ = c;
  j_ready_ = false;
  for (int k = 0; k < qp.n; ++k) x[k] = -qp.g[k] / c;
  return iterate(qp, x);
}

void QpSolver::init_scaled_identity(int n, double c) {
  std::fill(j_.begin(), j_.begin() + n * n, 0.0);
  const double diag = 1.0 / std::sqrt(c);
  for (int i = 0; i < n; ++i) j_[i * n + i] = diag;
}

bool QpSolver::factor_hessian(const DenseQp& qp) {
  const int n = qp.n;
  // Cholesky H = L L' into r_ (row-major lower triangle), used as scratch before the solve.
  double* l = r_.data();
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k <= i; ++k) {
      double sum = qp.h[i * n + k] - dot(&l[i * n], &l[k * n], k);
      if (i == k) {
        // Relative pivot test: a semidefinite H would give a pivot of rounding size.
        if (!(sum > 1e-14 * std::abs(qp.h[i * n + i]))) return false;
        l[i * n + i] = std::sqrt(sum);
      } else {
        l[i * n + k] = sum / l[k * n + k];
      }
    }
  }
  // J = L^-T: column i of J is row i of L^-1. Solve L y = e_k column by column.
  std::fill(j_.begin(), j_.begin() + n * n, 0.0);
  double* y = d_.data();
  for (int k = 0; k < n; ++k) {
    y[k] = 1.0 / l[k * n + k];
    for (int i = k + 1; i < n; ++i) {
      double s = 0.0;
      for (int p = k; p < i; ++p) s += l[i * n + p] * y[p];
      y[i] = -s / l[i * n + i];
    }
    for (int i = k; i < n; ++i) j_[i * n + k] = y[i];
  }
  return true;
}

int QpSolver::most_violated(const DenseQp& qp, std::span<const double> x) const {
  const int n = qp.n;
  const double x_norm = std::sqrt(dot(x.data(), x.data(), n));
  int best = -1;
  double worst = 0.0;
  for (int j = 0; j < qp.m; ++j) {
    const double s = qp.b[j] - row_dot(qp, j, x.data());
    // Most rows are slack: the row norm is only needed for the few that are not.
    if (s >= 0.0 || is_active_[j]) continue;
    const double row_norm = std::sqrt(row_dot(qp, j, &qp.a[j * n]));
    // Tolerance scaled like the rounding error of b_j - a_j'x.
    const double tol = settings_.feasibility_tol * (std::abs(qp.b[j]) + row_norm * x_norm);
    if (!(s < -tol)) continue;
    // Scale-invariant choice: largest violation in distance, not in raw units.
    const double score = row_norm > 0.0 ? -s / row_norm : kInf;
    if (score > worst || best < 0) {
      worst = score;
      best = j;
    }
  }
  return best;
}

QpResult QpSolver::iterate(const DenseQp& qp, std::span<double> x) {
  const int n = qp.n;
  const int m = qp.m;
  std::fill(is_active_.begin(), is_active_.begin() + m, 0);
  index_rows(qp);
  const int max_iterations =
      settings_.max_iterations > 0 ? settings_.max_iterations : 3 * (n + m) + 20;
  QpResult res;
  for (;;) {
    const int p = most_violated(qp, x);
    if (p < 0) break;
    if (!j_ready_) {
      // Deferred so that the common all-slack call never touches the n*n workspace.
      init_scaled_identity(n, identity_scale_);
      j_ready_ = true;
    }
    const double* ap = &qp.a[p * n];
    for (int i = 0; i < n; ++i) np_[i] = -ap[i];
    double slack = qp.b[p] - row_dot(qp, p, x.data());
    const int* p_cols = &row_cols_[row_start_[p]];
    const int p_nnz = row_start_[p + 1] - row_start_[p];
    double u_p = 0.0;
    for (;;) {
      if (res.iterations >= max_iterations) {
        res.status = QpStatus::kIterationLimit;
        res.objective = objective(qp, x);
        return res;
      }
      ++res.iterations;
      // d = J' n_p, split at q into d1 (active part) and d2.
      double d1_sq = 0.0;
      double d2_sq = 0.0;
      for (int i = 0; i < n; ++i) {  // over n_p's nonzeros, as row_dot
        const double* col = &j_[i * n];
        double s = 0.0;
        for (int k = 0; k < p_nnz; ++k) s += col[p_cols[k]] * np_[p_cols[k]];
        d_[i] = s;
      }
      for (int i = 0; i < q_; ++i) d1_sq += d_[i] * d_[i];
      std::fill(z_.begin(), z_.begin() + n, 0.0);
      for (int i = q_; i < n; ++i) {
        d2_sq += d_[i] * d_[i];
        const double* col = &j_[i * n];
        for (int k = 0; k < n; ++k) z_[k] += col[k] * d_[i];
      }
      // r = R^-1 d1 by back substitution; then the partial step length t1.
      double r_max = 0.0;
      for (int i = q_ - 1; i >= 0; --i) {
        double s = d_[i];
        for (int k = i + 1; k < q_; ++k) s -= r_[k * n + i] * rdual_[k];
        rdual_[i] = s / r_[i * n + i];
        r_max = std::max(r_max, std::abs(rdual_[i]));
      }
      double t1 = kInf;
      int drop = -1;
      for (int i = 0; i < q_; ++i) {
        if (rdual_[i] > kDualDirectionTol * r_max && u_[i] / rdual_[i] < t1) {
          t1 = u_[i] / rdual_[i];
          drop = i;
        }
      }
      // Full step length t2; z'n_p = |d2|^2.
      const bool dependent = d2_sq <= kDependenceTol * kDependenceTol * (d1_sq + d2_sq);
      const double t2 = dependent ? kInf : -slack / d2_sq;
      if (t1 == kInf && t2 == kInf) {
        res.status = QpStatus::kInfeasible;
        res.objective = objective(qp, x);
        return res;
      }
      const double t = std::min(t1, t2);
      // Near-dependent rows can make the step NaN (0/0) or ask for a drop with nothing to
      // drop; report a numerical failure rather than corrupt the factors.
      if (std::isnan(t) || (!(t2 <= t1) && drop < 0)) {
        res.status = QpStatus::kInfeasible;
        res.objective = objective(qp, x);
        return res;
      }
      for (int i = 0; i < q_; ++i) u_[i] -= t * rdual_[i];
      u_p += t;
      if (!dependent) {
        for (int k = 0; k < n; ++k) x[k] += t * z_[k];
        slack += t * d2_sq;
      }
      if (t2 <= t1) {
        add_constraint(p, u_p);
        break;
      }
      drop_constraint(drop);
    }
  }
  res.status = QpStatus::kOptimal;
  res.objective = objective(qp, x);
  return res;
}

void QpSolver::add_constraint(int p, double u_p) {
  const int n = n_;
  // Rotate d2 onto its first entry so that J'N stays [R; 0] with the new column appended.
  for (int i = n - 1; i > q_; --i) {
    const double a = d_[i - 1];
    const double b = d_[i];
    if (b == 0.0) continue;
    const double h = std::sqrt(a * a + b * b);
    const double c = a / h;
    const double s = b / h;
    d_[i - 1] = h;
    d_[i] = 0.0;
    rotate_columns(&j_[(i - 1) * n], &j_[i * n], n, c, s);
  }
  double* col = &r_[q_ * n];
  for (int i = 0; i <= q_; ++i) col[i] = d_[i];
  active_[q_] = p;
  u_[q_] = u_p;
  is_active_[p] = 1;
  ++q_;
}

void QpSolver::drop_constraint(int k) {
  const int n = n_;
  is_active_[active_[k]] = 0;
  // Delete column k of R; the columns after it become upper Hessenberg.
  for (int j = k; j + 1 < q_; ++j) {
    std::copy_n(&r_[(j + 1) * n], j + 2, &r_[j * n]);
    active_[j] = active_[j + 1];
    u_[j] = u_[j + 1];
  }
  --q_;
  // Restore triangularity with Givens rotations on rows (j, j+1), mirrored on J's columns.
  for (int j = k; j < q_; ++j) {
    const double a = r_[j * n + j];
    const double b = r_[j * n + j + 1];
    if (b == 0.0) continue;
    const double h = std::sqrt(a * a + b * b);
    const double c = a / h;
    const double s = b / h;
    for (int l = j; l < q_; ++l) {
      const double ta = r_[l * n + j];
      const double tb = r_[l * n + j + 1];
      r_[l * n + j] = c * ta + s * tb;
      r_[l * n + j + 1] = c * tb - s * ta;
    }
    r_[j * n + j + 1] = 0.0;
    rotate_columns(&j_[j * n], &j_[(j + 1) * n], n, c, s);
  }
}

double QpSolver::objective(const DenseQp& qp, std::span<const double> x) const {
  const int n = qp.n;
  double quad = 0.0;
  if (scaled_identity_) {
    quad = identity_scale_ * dot(x.data(), x.data(), n);
  } else {
    for (int i = 0; i < n; ++i) quad += x[i] * dot(&qp.h[i * n], x.data(), n);
  }
  return 0.5 * quad + dot(qp.g.data(), x.data(), n);
}

}  // namespace endure
