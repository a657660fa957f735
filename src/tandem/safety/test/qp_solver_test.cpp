#include "tandem/safety/qp_solver.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <gtest/gtest.h>
#include <optimization.h>  // ALGLIB (GPL): the independent oracle, tests only

#include "tandem/core/malloc_guard.hpp"

namespace tandem::safety {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Problem {
  MatrixXd H, C;
  VectorXd g, d;
  VectorXd x_known;  // the minimiser when known by construction (else empty)
};

// ------------------------------------------------------------------------------------------
// Seeded generators.

// Random symmetric positive definite matrix with condition number `cond` (eigenvalues
// log-uniform in [scale, scale·cond], one at each end).
MatrixXd random_pd(int n, double cond, double scale, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = gauss(rng);
  const MatrixXd q = Eigen::HouseholderQR<MatrixXd>(a).householderQ();
  VectorXd ev(n);
  for (int i = 0; i < n; ++i) ev(i) = scale * std::pow(cond, n == 1 ? 0.0 : uni(rng));
  ev(0) = scale;
  if (n > 1) ev(n - 1) = scale * cond;
  MatrixXd h = q * ev.asDiagonal() * q.transpose();
  return 0.5 * (h + h.transpose());
}

// A general feasible problem: x0 is feasible by construction (d = C x0 + slack, slack ≥ 0,
// a fraction of the slacks exactly 0); g is random and large enough that many rows bind.
// Degenerate variants duplicate rows (same or looser bound) and scale rows.
Problem random_problem(int n, int m, double cond, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::exponential_distribution<double> expo(2.0);
  Problem pr;
  pr.H = random_pd(n, cond, std::pow(10.0, 2.0 * uni(rng) - 1.0), rng);
  pr.C.resize(m, n);
  pr.d.resize(m);
  VectorXd x0(n);
  for (int i = 0; i < n; ++i) x0(i) = gauss(rng);
  for (int i = 0; i < m; ++i) {
    const double kind = uni(rng);
    if (i > 0 && kind < 0.1) {  // duplicate of an earlier row, same bound
      const int k = static_cast<int>(uni(rng) * i);
      pr.C.row(i) = pr.C.row(k);
      pr.d(i) = pr.d(k);
      continue;
    }
    if (i > 0 && kind < 0.15) {  // a scaled copy of an earlier row, looser bound
      const int k = static_cast<int>(uni(rng) * i);
      const double s = 0.1 + 10.0 * uni(rng);
      pr.C.row(i) = s * pr.C.row(k);
      pr.d(i) = s * (pr.d(k) + 0.1 * uni(rng));
      continue;
    }
    for (int j = 0; j < n; ++j) pr.C(i, j) = gauss(rng);
    if (uni(rng) < 0.2) pr.C.row(i) *= std::pow(10.0, 4.0 * uni(rng) - 2.0);  // row scales
    const double slack = uni(rng) < 0.3 ? 0.0 : expo(rng);
    pr.d(i) = pr.C.row(i).dot(x0) + slack * pr.C.row(i).norm();
  }
  pr.g.resize(n);
  for (int i = 0; i < n; ++i) pr.g(i) = 3.0 * gauss(rng);
  pr.g = pr.H * pr.g;  // unconstrained minimum ~3 away: outside many rows
  return pr;
}

// A problem with a known minimiser x*: rows in a random active set (≤ n, independent) hold
// with equality at x* with multipliers λ > 0 (some exactly 0: weakly active, degenerate),
// the others have positive slack; g = −H x* − C_Aᵀ λ_A, so KKT holds at x* by construction.
Problem known_problem(int n, int m, double cond, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::exponential_distribution<double> expo(1.0);
  Problem pr;
  pr.H = random_pd(n, cond, 1.0, rng);
  pr.C.resize(m, n);
  pr.d.resize(m);
  VectorXd xs(n), lambda = VectorXd::Zero(m);
  for (int i = 0; i < n; ++i) xs(i) = gauss(rng);
  const int n_active = std::min({n, m, static_cast<int>(uni(rng) * (n + 1))});
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) pr.C(i, j) = gauss(rng);
    if (i < n_active) {
      pr.d(i) = pr.C.row(i).dot(xs);
      lambda(i) = uni(rng) < 0.15 ? 0.0 : 0.1 + expo(rng);
    } else {
      pr.d(i) = pr.C.row(i).dot(xs) + (0.05 + expo(rng)) * pr.C.row(i).norm();
    }
  }
  pr.g = -pr.H * xs - pr.C.transpose() * lambda;
  pr.x_known = xs;
  return pr;
}

// The QP of the safety filter (eq. 6.17, 6 joints): H = JᵀJ + w I (3 Cartesian rows and a
// joint-acceleration regularisation w), 6 barrier rows S_i q̈ ≤ rhs_i where barrier i acts on
// the first i joints, and 24 bound rows |q̈| ≤ α, |q̇ + q̈ Δt| ≤ β. Feasible by construction
// (a q̈₀ within all bounds; barrier rows pass through or above it).
Problem safety_problem(std::mt19937_64& rng) {
  constexpr int n = 6;
  constexpr double alpha = 1.4, beta = 8.0, dt = 1e-3, w = 1e-2;
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::exponential_distribution<double> expo(1.0);
  Problem pr;
  MatrixXd jac(3, n);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < n; ++j) jac(i, j) = 0.5 * gauss(rng);
  pr.H = jac.transpose() * jac + w * MatrixXd::Identity(n, n);
  VectorXd xdd_des(3);
  for (int i = 0; i < 3; ++i) xdd_des(i) = 2.0 * gauss(rng);
  pr.g = -jac.transpose() * xdd_des;
  VectorXd qd(n), q0(n);
  for (int j = 0; j < n; ++j) {
    q0(j) = alpha * (2.0 * uni(rng) - 1.0);
    qd(j) = uni(rng) < 0.2 ? std::copysign(beta - dt * alpha * uni(rng), gauss(rng))  // at β
                           : beta * (2.0 * uni(rng) - 1.0);
    // Keep q̈₀ within the velocity bound as well.
    q0(j) = std::clamp(q0(j), (-beta - qd(j)) / dt, (beta - qd(j)) / dt);
  }
  pr.C = MatrixXd::Zero(6 + 4 * n, n);
  pr.d.resize(6 + 4 * n);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j <= i; ++j) pr.C(i, j) = gauss(rng);
    const double slack = uni(rng) < 0.5 ? 0.3 * expo(rng) : 3.0 * expo(rng);
    pr.d(i) = pr.C.row(i).dot(q0) + slack;
  }
  for (int j = 0; j < n; ++j) {
    pr.C(6 + j, j) = 1.0;
    pr.d(6 + j) = alpha;
    pr.C(6 + n + j, j) = -1.0;
    pr.d(6 + n + j) = alpha;
    pr.C(6 + 2 * n + j, j) = dt;
    pr.d(6 + 2 * n + j) = beta - qd(j);
    pr.C(6 + 3 * n + j, j) = -dt;
    pr.d(6 + 3 * n + j) = beta + qd(j);
  }
  return pr;
}

// ------------------------------------------------------------------------------------------
// Checks.

double objective(const Problem& pr, const VectorXd& x) {
  return 0.5 * x.dot(pr.H * x) + pr.g.dot(x);
}

// KKT conditions of min ½xᵀHx + gᵀx s.t. Cx ≤ d at (x, λ), with tolerances relative to the
// magnitudes of the terms. Returns the largest violation ratio (≤ 1 passes).
double kkt_violation(const Problem& pr, const VectorXd& x, const VectorXd& lambda) {
  const int m = static_cast<int>(pr.C.rows());
  EXPECT_EQ(lambda.size(), m);
  if (lambda.size() != m) return 1e9;
  constexpr double tol = 1e-8;
  double worst = 0.0;
  // Stationarity: ‖Hx + g + Cᵀλ‖∞ relative to the terms.
  const VectorXd hx = pr.H * x;
  VectorXd ctl = VectorXd::Zero(pr.H.rows());
  if (m > 0) ctl = pr.C.transpose() * lambda;
  VectorXd mag = hx.cwiseAbs() + pr.g.cwiseAbs() + VectorXd::Ones(x.size());
  for (int i = 0; i < m; ++i) mag += lambda(i) * pr.C.row(i).transpose().cwiseAbs();
  worst = std::max(worst, ((hx + pr.g + ctl).cwiseAbs().cwiseQuotient(mag)).maxCoeff() / tol);
  for (int i = 0; i < m; ++i) {
    const double scale = pr.C.row(i).norm() * (1.0 + x.lpNorm<Eigen::Infinity>()) +
                         std::abs(pr.d(i)) + 1.0;
    const double viol = pr.C.row(i).dot(x) - pr.d(i);
    worst = std::max(worst, viol / (tol * scale));  // primal feasibility
    if (lambda(i) < 0.0) worst = std::max(worst, 1e9);  // dual feasibility
    // Complementary slackness: a row with λ > 0 is active.
    if (lambda(i) > 0.0) worst = std::max(worst, std::abs(viol) / (tol * scale));
  }
  return worst;
}

// ALGLIB DENSE-AUL (automatic tolerance: the tightest). Returns false if it did not report success.
bool alglib_solve(const Problem& pr, VectorXd& x) {
  const int n = static_cast<int>(pr.H.rows());
  const int m = static_cast<int>(pr.C.rows());
  alglib::minqpstate state;
  alglib::minqpcreate(n, state);
  alglib::real_2d_array a;
  a.setlength(n, n);
  alglib::real_1d_array b, s;
  b.setlength(n);
  s.setlength(n);
  for (int i = 0; i < n; ++i) {
    b[i] = pr.g(i);
    s[i] = 1.0;
    for (int j = 0; j < n; ++j) a[i][j] = pr.H(i, j);
  }
  alglib::minqpsetquadraticterm(state, a, false);
  alglib::minqpsetlinearterm(state, b);
  if (m > 0) {
    alglib::real_2d_array c;
    c.setlength(m, n + 1);
    alglib::integer_1d_array ct;
    ct.setlength(m);
    for (int i = 0; i < m; ++i) {
      const double nrm = pr.C.row(i).norm();  // normalised rows: IPM's eps is per row
      for (int j = 0; j < n; ++j) c[i][j] = pr.C(i, j) / nrm;
      c[i][n] = pr.d(i) / nrm;
      ct[i] = -1;
    }
    alglib::minqpsetlc(state, c, ct);
  }
  alglib::minqpsetscale(state, s);
  // DENSE-AUL with a moderate penalty: on these problems it is the most accurate of ALGLIB's
  // dense solvers (DENSE-IPM at eps 1e-13 and BLEIC leave errors up to 1e-4 at cond 1e6).
  alglib::minqpsetalgodenseaul(state, 0.0, 1e3, 20);
  alglib::minqpoptimize(state);
  alglib::real_1d_array xs;
  alglib::minqpreport rep;
  alglib::minqpresults(state, xs, rep);
  if (rep.terminationtype <= 0) return false;
  x.resize(n);
  for (int i = 0; i < n; ++i) x(i) = xs[i];
  return true;
}

struct Comparison {
  int solved = 0;
  double max_dx = 0.0;      // ‖x − x_alglib‖∞ / (1 + ‖x‖∞)
  double max_df = 0.0;      // |f − f_alglib| / (1 + |f|)
  double max_known = 0.0;   // ‖x − x*‖∞ / (1 + ‖x*‖∞), when x* is known
  double max_kkt = 0.0;     // largest KKT violation ratio
};

// Solves with ours (checking KKT on every ok solve) and ALGLIB, and records the differences.
void compare(QpSolver& qp, const Problem& pr, Comparison& cmp) {
  VectorXd x = VectorXd::Zero(pr.H.rows());
  const QpResult res = qp.solve(pr.H, pr.g, pr.C, pr.d, x);
  ASSERT_EQ(res.status, Status::ok) << "n=" << pr.H.rows() << " m=" << pr.C.rows();
  ASSERT_NEAR(res.objective, objective(pr, x), 1e-9 * (1.0 + std::abs(res.objective)));
  const double kkt = kkt_violation(pr, x, qp.multipliers());
  EXPECT_LE(kkt, 1.0) << "n=" << pr.H.rows() << " m=" << pr.C.rows();
  cmp.max_kkt = std::max(cmp.max_kkt, kkt);
  VectorXd xa;
  ASSERT_TRUE(alglib_solve(pr, xa));
  const double scale = 1.0 + x.lpNorm<Eigen::Infinity>();
  cmp.max_dx = std::max(cmp.max_dx, (x - xa).lpNorm<Eigen::Infinity>() / scale);
  const double f = objective(pr, x), fa = objective(pr, xa);
  cmp.max_df = std::max(cmp.max_df, std::abs(f - fa) / (1.0 + std::abs(f)));
  if (pr.x_known.size() > 0)
    cmp.max_known = std::max(cmp.max_known, (x - pr.x_known).lpNorm<Eigen::Infinity>() /
                                                (1.0 + pr.x_known.lpNorm<Eigen::Infinity>()));
  ++cmp.solved;
}

void print(const char* what, const Comparison& c) {
  std::cout << what << ": " << c.solved << " problems, max |dx|/(1+|x|) = " << c.max_dx
            << ", max |df|/(1+|f|) = " << c.max_df << ", max vs known x* = " << c.max_known
            << ", max KKT ratio = " << c.max_kkt << "\n";
}

// ------------------------------------------------------------------------------------------
// Against ALGLIB on random problems.

// 6000 problems of the safety filter's shape (n = 6, m = 30).
TEST(QpSolver, MatchesAlglibOnSafetyFilterProblems) {
  std::mt19937_64 rng(61);
  QpSolver qp;
  Comparison cmp;
  double active = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const Problem pr = safety_problem(rng);
    compare(qp, pr, cmp);
    if (HasFatalFailure()) return;
    active += static_cast<double>(qp.active_set().size());
  }
  print("safety n=6 m=30", cmp);
  std::cout << "  average active rows: " << active / cmp.solved << "\n";
  EXPECT_LE(cmp.max_dx, 1e-6);
  EXPECT_LE(cmp.max_df, 1e-9);
  EXPECT_GT(active / cmp.solved, 0.5);  // the problems do exercise the constraints
}

// 6000 problems of other shapes, n 1–8, m 0–40, cond(H) up to 1e6, degenerate rows (duplicates,
// rows active at the optimum with λ = 0). Half have a known minimiser x* (KKT by
// construction), an exact truth independent of ALGLIB. ALGLIB's own accuracy degrades with
// cond(H) (measured: ≤ 2e-8 up to cond 1e4, ~3e-6 at 1e6, while ours stays within 3e-11 of x*),
// so its comparison tolerance is 1e-6 up to cond 1e4 and 1e-5 beyond.
TEST(QpSolver, MatchesAlglibOnRandomShapesAndConditioning) {
  std::mt19937_64 rng(62);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  QpSolver qp;
  Comparison general[2], known[2];  // [0]: cond ≤ 1e4, [1]: cond in (1e4, 1e6]
  for (int k = 0; k < 6000; ++k) {
    const int n = 1 + static_cast<int>(uni(rng) * 8);
    const int m = static_cast<int>(uni(rng) * 41);
    const double cond = std::pow(10.0, 6.0 * uni(rng));
    const int bin = cond > 1e4 ? 1 : 0;
    if (k % 2 == 0)
      compare(qp, random_problem(n, m, cond, rng), general[bin]);
    else
      compare(qp, known_problem(n, std::max(m, 1), cond, rng), known[bin]);
    if (HasFatalFailure()) return;
  }
  print("random shapes, cond <= 1e4", general[0]);
  print("random shapes, cond > 1e4", general[1]);
  print("known optimum, cond <= 1e4", known[0]);
  print("known optimum, cond > 1e4", known[1]);
  for (int bin = 0; bin < 2; ++bin) {
    const double tol = bin == 0 ? 1e-6 : 1e-5;
    EXPECT_LE(general[bin].max_dx, tol);
    EXPECT_LE(known[bin].max_dx, tol);
    EXPECT_LE(known[bin].max_known, 1e-9);  // against the exact minimiser
    EXPECT_LE(general[bin].max_df, 1e-8);
    EXPECT_LE(known[bin].max_df, 1e-8);
    EXPECT_GT(general[bin].solved, 900);
    EXPECT_GT(known[bin].solved, 900);
  }
}

// ------------------------------------------------------------------------------------------
// Closed forms and small exact cases.

TEST(QpSolver, UnconstrainedIsTheClosedForm) {
  std::mt19937_64 rng(63);
  QpSolver qp;
  for (int n = 1; n <= 8; ++n) {
    const MatrixXd h = random_pd(n, 1e4, 1.0, rng);
    const VectorXd g = VectorXd::Random(n);
    const VectorXd expected = -h.llt().solve(g);
    VectorXd x = VectorXd::Zero(n);
    // No rows at all (0×0 and 0×n), and only far-away rows.
    const MatrixXd c_far = MatrixXd::Identity(n, n);
    const VectorXd d_far = VectorXd::Constant(n, 1e6);
    for (int variant = 0; variant < 3; ++variant) {
      const MatrixXd c = variant == 0 ? MatrixXd(0, 0) : variant == 1 ? MatrixXd(0, n) : c_far;
      const VectorXd d = variant == 2 ? d_far : VectorXd(0);
      const QpResult res = qp.solve(h, g, c, d, x);
      ASSERT_EQ(res.status, Status::ok);
      EXPECT_LE((x - expected).norm(), 1e-9 * (1.0 + expected.norm()));
      EXPECT_EQ(res.active_constraints, 0);
      EXPECT_NEAR(res.objective, 0.5 * g.dot(expected), 1e-9 * (1.0 + std::abs(g.dot(expected))));
      EXPECT_EQ(qp.multipliers().size(), c.rows());
    }
  }
}

// Nocedal & Wright, Numerical Optimization (2006), example 16.4: min (x1−1)² + (x2−2.5)²
// subject to five linear rows; solution (1.4, 1.7) with the first row active, λ = 0.8.
TEST(QpSolver, TextbookExample2D) {
  MatrixXd h = 2.0 * MatrixXd::Identity(2, 2);
  VectorXd g(2);
  g << -2.0, -5.0;
  MatrixXd c(5, 2);
  c << -1, 2, 1, 2, 1, -2, -1, 0, 0, -1;
  VectorXd d(5);
  d << 2, 6, 2, 0, 0;
  QpSolver qp;
  for (const bool warm : {false, true}) {
    qp.set_warm_start(warm);
    qp.reset();
    for (int repeat = 0; repeat < 2; ++repeat) {  // the second repeat reuses the active set
      VectorXd x = VectorXd::Zero(2);
      const QpResult res = qp.solve(h, g, c, d, x);
      ASSERT_EQ(res.status, Status::ok);
      EXPECT_NEAR(x(0), 1.4, 1e-12);
      EXPECT_NEAR(x(1), 1.7, 1e-12);
      EXPECT_NEAR(res.objective, 0.8 - 7.25, 1e-12);  // f − (1 + 2.5²)
      EXPECT_EQ(res.active_constraints, 1);
      VectorXd expected_lambda = VectorXd::Zero(5);
      expected_lambda(0) = 0.8;
      EXPECT_LE((qp.multipliers() - expected_lambda).norm(), 1e-12);
      if (warm && repeat == 1) {
        EXPECT_EQ(res.warm_start_constraints, 1);
        EXPECT_EQ(res.iterations, 0);
      }
    }
  }
}

// Box bounds only (diagonal H): the solution is the clamped unconstrained minimum.
TEST(QpSolver, DiagonalWithBoxIsClamping) {
  std::mt19937_64 rng(64);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  QpSolver qp;
  for (int k = 0; k < 200; ++k) {
    const int n = 1 + k % 8;
    VectorXd hd(n), g(n), lo(n), hi(n);
    for (int i = 0; i < n; ++i) {
      hd(i) = 0.1 + 10.0 * (uni(rng) + 1.0);
      g(i) = 5.0 * uni(rng);
      lo(i) = -0.5 + 0.4 * uni(rng);
      hi(i) = 0.5 + 0.4 * uni(rng);
    }
    MatrixXd c(2 * n, n);
    c << MatrixXd::Identity(n, n), -MatrixXd::Identity(n, n);
    VectorXd d(2 * n);
    d << hi, -lo;
    VectorXd x = VectorXd::Zero(n);
    const MatrixXd h = hd.asDiagonal();
    ASSERT_EQ(qp.solve(h, g, c, d, x).status, Status::ok);
    const VectorXd expected = (-g.cwiseQuotient(hd)).cwiseMax(lo).cwiseMin(hi);
    EXPECT_LE((x - expected).lpNorm<Eigen::Infinity>(), 1e-12);
  }
}

// Fully degenerate vertex: 3n rows through x0 whose normals positively span Rⁿ (the last is
// minus the sum of the others), so the feasible set is the single point x0 — far more rows
// meet there than the n an active set can hold. Whatever H and g, the solution is x0.
TEST(QpSolver, DegenerateVertexWithMoreRowsThanVariables) {
  std::mt19937_64 rng(72);
  std::normal_distribution<double> gauss;
  QpSolver qp;
  for (int k = 0; k < 400; ++k) {
    const int n = 1 + k % 8;
    const int m = 3 * n;
    Problem pr;
    pr.H = random_pd(n, 1e3, 1.0, rng);
    pr.g = VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) pr.g(i) = 5.0 * gauss(rng);
    VectorXd x0(n);
    for (int i = 0; i < n; ++i) x0(i) = gauss(rng);
    pr.C.resize(m, n);
    for (int i = 0; i < m - 1; ++i)
      for (int j = 0; j < n; ++j) pr.C(i, j) = gauss(rng);
    pr.C.row(m - 1) = -pr.C.topRows(m - 1).colwise().sum();
    pr.d = pr.C * x0;
    VectorXd x = VectorXd::Zero(n);
    const QpResult res = qp.solve(pr.H, pr.g, pr.C, pr.d, x);
    ASSERT_EQ(res.status, Status::ok) << "k=" << k;
    EXPECT_LE((x - x0).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + x0.lpNorm<Eigen::Infinity>()));
    EXPECT_LE(kkt_violation(pr, x, qp.multipliers()), 1.0);
    EXPECT_LE(res.active_constraints, n);
  }
}

// Zero rows: 0·x ≤ d is ignored when d ≥ 0 and infeasible when d < 0.
TEST(QpSolver, ZeroRows) {
  QpSolver qp;
  const MatrixXd h = MatrixXd::Identity(2, 2);
  VectorXd g(2);
  g << -1.0, -1.0;
  MatrixXd c(2, 2);
  c << 0, 0, 1, 0;
  VectorXd d(2);
  d << 1.0, 0.5;
  VectorXd x = VectorXd::Zero(2);
  ASSERT_EQ(qp.solve(h, g, c, d, x).status, Status::ok);
  EXPECT_NEAR(x(0), 0.5, 1e-14);
  EXPECT_NEAR(x(1), 1.0, 1e-14);
  EXPECT_EQ(qp.multipliers()(0), 0.0);
  d(0) = -1.0;
  EXPECT_EQ(qp.solve(h, g, c, d, x).status, Status::infeasible);
}

// ------------------------------------------------------------------------------------------
// Infeasible problems.

TEST(QpSolver, ContradictoryRowsAreInfeasible) {
  QpSolver qp;
  MatrixXd h(1, 1);
  h << 2.0;
  VectorXd g(1);
  g << 0.3;
  MatrixXd c(2, 1);
  c << 1.0, -1.0;  // x ≤ −1 and −x ≤ −1 (x ≥ 1)
  VectorXd d(2);
  d << -1.0, -1.0;
  VectorXd x(1);
  x << 42.0;
  const QpResult res = qp.solve(h, g, c, d, x);
  EXPECT_EQ(res.status, Status::infeasible);
  EXPECT_EQ(x(0), 42.0);  // untouched
}

// Random infeasible problems with a Farkas certificate: the last row is −Σ μᵢcᵢ x ≤ dₗ with
// dₗ < −Σ μᵢdᵢ (μ ≥ 0), so adding the rows with weights μ and 1 gives 0 ≤ (negative).
TEST(QpSolver, RandomInfeasibleProblems) {
  std::mt19937_64 rng(65);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss;
  QpSolver qp;
  int infeasible = 0;
  for (int k = 0; k < 2000; ++k) {
    const int n = 1 + static_cast<int>(uni(rng) * 8);
    const int m = 2 + static_cast<int>(uni(rng) * 38);
    Problem pr = random_problem(n, m, std::pow(10.0, 4.0 * uni(rng)), rng);
    // Certificate over a random subset of up to n + 1 rows.
    VectorXd mu = VectorXd::Zero(m);
    const int used = 1 + static_cast<int>(uni(rng) * std::min(n + 1, m - 1));
    for (int i = 0; i < used; ++i) mu(static_cast<int>(uni(rng) * (m - 1))) = 0.1 + uni(rng);
    mu(m - 1) = 0.0;
    pr.C.row(m - 1) = -(mu.transpose() * pr.C);
    pr.d(m - 1) = -mu.dot(pr.d) - (1e-3 + uni(rng)) * (1.0 + pr.C.row(m - 1).norm());
    if (pr.C.row(m - 1).norm() < 1e-9) continue;  // (μ with a single duplicated row pair)
    VectorXd x = VectorXd::Constant(n, 7.0);
    const QpResult res = qp.solve(pr.H, pr.g, pr.C, pr.d, x);
    EXPECT_EQ(res.status, Status::infeasible) << "k=" << k;
    EXPECT_TRUE((x.array() == 7.0).all());
    infeasible += res.status == Status::infeasible;
  }
  EXPECT_GT(infeasible, 1900);
}

// ------------------------------------------------------------------------------------------
// Warm start.

// Warm start must never change the result: on unrelated random problems (the previous
// active set is then mostly wrong) and on drifting sequences, warm and cold agree to 1e-9.
TEST(QpSolver, WarmStartGivesTheColdStartSolution) {
  std::mt19937_64 rng(66);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  QpSolver warm, cold;
  cold.set_warm_start(false);
  double max_diff = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const Problem pr = k % 3 == 0 ? safety_problem(rng)
                                  : random_problem(1 + k % 8, static_cast<int>(uni(rng) * 41),
                                                   std::pow(10.0, 6.0 * uni(rng)), rng);
    VectorXd xw = VectorXd::Zero(pr.H.rows()), xc = xw;
    const QpResult rw = warm.solve(pr.H, pr.g, pr.C, pr.d, xw);
    const QpResult rc = cold.solve(pr.H, pr.g, pr.C, pr.d, xc);
    ASSERT_EQ(rw.status, Status::ok);
    ASSERT_EQ(rc.status, Status::ok);
    EXPECT_LE(kkt_violation(pr, xw, warm.multipliers()), 1.0);
    max_diff = std::max(max_diff, (xw - xc).lpNorm<Eigen::Infinity>() /
                                      (1.0 + xc.lpNorm<Eigen::Infinity>()));
  }
  std::cout << "warm vs cold, unrelated problems: max rel. difference " << max_diff << "\n";
  EXPECT_LE(max_diff, 1e-9);
}

// A slowly drifting safety-filter problem (1 kHz: q̇, ẍ_des and the barrier margins change a
// little per cycle): the warm start reuses the active set and needs fewer iterations.
TEST(QpSolver, WarmStartCutsIterationsOnADriftingSequence) {
  std::mt19937_64 rng(67);
  Problem base = safety_problem(rng);
  QpSolver warm, cold;
  cold.set_warm_start(false);
  long it_warm = 0, it_cold = 0, reused = 0;
  double max_diff = 0.0, active = 0.0;
  constexpr int kCycles = 5000;
  for (int k = 0; k < kCycles; ++k) {
    const double t = 1e-3 * k;
    Problem pr = base;
    pr.g = base.g * (1.0 + 0.3 * std::sin(2.0 * t)) +
           0.2 * VectorXd::Ones(6) * std::cos(3.0 * t);
    for (int i = 0; i < 6; ++i) pr.d(i) = base.d(i) + 0.3 * std::sin(0.7 * t + i);
    VectorXd xw = VectorXd::Zero(6), xc = xw;
    const QpResult rw = warm.solve(pr.H, pr.g, pr.C, pr.d, xw);
    const QpResult rc = cold.solve(pr.H, pr.g, pr.C, pr.d, xc);
    ASSERT_EQ(rw.status, Status::ok);
    ASSERT_EQ(rc.status, Status::ok);
    EXPECT_LE(kkt_violation(pr, xw, warm.multipliers()), 1.0);
    max_diff = std::max(max_diff, (xw - xc).lpNorm<Eigen::Infinity>() /
                                      (1.0 + xc.lpNorm<Eigen::Infinity>()));
    it_warm += rw.iterations;
    it_cold += rc.iterations;
    reused += rw.warm_start_constraints;
    active += rc.active_constraints;
  }
  std::cout << "drifting sequence of " << kCycles << " cycles: average iterations cold "
            << static_cast<double>(it_cold) / kCycles << ", warm "
            << static_cast<double>(it_warm) / kCycles << " (reused "
            << static_cast<double>(reused) / kCycles << " rows, active "
            << active / kCycles << "), max rel. difference " << max_diff << "\n";
  EXPECT_LE(max_diff, 1e-9);
  EXPECT_GT(active / kCycles, 1.0);
  // Measured 16 warm iterations against 32 040 cold (0.05 %): the drift per cycle rarely
  // changes the active set. Under 1 % of the cold iterations.
  EXPECT_LT(100 * it_warm, it_cold);
}

TEST(QpSolver, ResetForgetsTheActiveSet) {
  std::mt19937_64 rng(68);
  const Problem pr = safety_problem(rng);
  QpSolver qp;
  VectorXd x = VectorXd::Zero(6);
  ASSERT_EQ(qp.solve(pr.H, pr.g, pr.C, pr.d, x).status, Status::ok);
  const QpResult again = qp.solve(pr.H, pr.g, pr.C, pr.d, x);
  EXPECT_EQ(again.warm_start_constraints, again.active_constraints);
  qp.reset();
  EXPECT_EQ(qp.multipliers().size(), 0);
  EXPECT_TRUE(qp.active_set().empty());
  EXPECT_EQ(qp.solve(pr.H, pr.g, pr.C, pr.d, x).warm_start_constraints, 0);
}

// ------------------------------------------------------------------------------------------
// Real-time behaviour and bad input.

TEST(QpSolver, NoAllocationInSolve) {
  std::mt19937_64 rng(69);
  std::vector<Problem> problems;
  for (int k = 0; k < 50; ++k) problems.push_back(safety_problem(rng));
  for (int k = 0; k < 50; ++k) problems.push_back(random_problem(1 + k % 8, k % 41, 1e3, rng));
  Problem infeasible = problems[0];
  infeasible.d(6) = -2.0;  // q̈₀ ≤ −2 < −α
  QpSolver qp;
  VectorXd x6 = VectorXd::Zero(6), x8 = VectorXd::Zero(8);
  std::vector<VectorXd> xs;
  for (const auto& pr : problems) xs.push_back(VectorXd::Zero(pr.H.rows()));
  MatrixXd bad_h = problems[0].H;
  bad_h(0, 0) = std::numeric_limits<double>::quiet_NaN();
  long allocations = 0;
  int not_ok = 0;
  Status s_infeasible = Status::ok, s_nan = Status::ok, s_size = Status::ok;
  {
    MallocGuard guard;
    for (int rep = 0; rep < 3; ++rep)  // rep 0 cold-ish, then warm from the previous problem
      for (std::size_t k = 0; k < problems.size(); ++k) {
        const Problem& pr = problems[k];
        not_ok += qp.solve(pr.H, pr.g, pr.C, pr.d, xs[k]).status != Status::ok;
        (void)qp.multipliers();
      }
    s_infeasible = qp.solve(infeasible.H, infeasible.g, infeasible.C, infeasible.d, x6).status;
    s_nan = qp.solve(bad_h, problems[0].g, problems[0].C, problems[0].d, x6).status;
    s_size = qp.solve(problems[0].H, problems[0].g, problems[0].C, problems[0].d, x8).status;
    qp.reset();
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(not_ok, 0);
  EXPECT_EQ(s_infeasible, Status::infeasible);
  EXPECT_EQ(s_nan, Status::invalid_input);
  EXPECT_EQ(s_size, Status::invalid_input);
}

TEST(QpSolver, BadInputIsRejectedAndXUntouched) {
  std::mt19937_64 rng(70);
  const Problem pr = safety_problem(rng);
  QpSolver qp;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const VectorXd sentinel = VectorXd::Constant(6, 3.25);
  auto expect_invalid = [&](const MatrixXd& h, const VectorXd& g, const MatrixXd& c,
                            const VectorXd& d, const char* what) {
    VectorXd x = sentinel;
    if (h.rows() != 6) x = VectorXd::Constant(h.rows(), 3.25);
    const QpResult res = qp.solve(h, g, c, d, x);
    EXPECT_EQ(res.status, Status::invalid_input) << what;
    EXPECT_TRUE((x.array() == 3.25).all()) << what;
  };
  MatrixXd h = pr.H;
  h(2, 1) = nan;
  expect_invalid(h, pr.g, pr.C, pr.d, "NaN in H");
  VectorXd g = pr.g;
  g(3) = inf;
  expect_invalid(pr.H, g, pr.C, pr.d, "Inf in g");
  MatrixXd c = pr.C;
  c(10, 4) = nan;
  expect_invalid(pr.H, pr.g, c, pr.d, "NaN in C");
  VectorXd d = pr.d;
  d(0) = -inf;
  expect_invalid(pr.H, pr.g, pr.C, d, "-Inf in d");
  expect_invalid(pr.H, pr.g, pr.C.leftCols(5), pr.d, "C cols != n");
  expect_invalid(pr.H, pr.g, pr.C, pr.d.head(29), "d rows != m");
  expect_invalid(pr.H, pr.g.head(5), pr.C, pr.d, "g rows != n");
  expect_invalid(pr.H.leftCols(5), pr.g, pr.C, pr.d, "H not square");
  expect_invalid(MatrixXd(0, 0), VectorXd(0), MatrixXd(0, 0), VectorXd(0), "n = 0");
  {
    VectorXd x = VectorXd::Constant(5, 3.25);
    EXPECT_EQ(qp.solve(pr.H, pr.g, pr.C, pr.d, x).status, Status::invalid_input) << "x size";
  }
  // n > max_variables, m > max_constraints.
  const MatrixXd h9 = MatrixXd::Identity(9, 9);
  expect_invalid(h9, VectorXd::Zero(9), MatrixXd(0, 9), VectorXd(0), "n > max");
  const MatrixXd c65 = MatrixXd::Identity(65, 6);
  expect_invalid(pr.H, pr.g, c65, VectorXd::Ones(65), "m > max");
  // H not positive definite: indefinite, singular (rank 3 JᵀJ without regularisation).
  MatrixXd indefinite = pr.H;
  indefinite(0, 0) = -1.0;
  expect_invalid(indefinite, pr.g, pr.C, pr.d, "indefinite H");
  const MatrixXd jac = MatrixXd::Random(3, 6);
  expect_invalid(jac.transpose() * jac, pr.g, pr.C, pr.d, "singular H");
  // The solver still works afterwards, and the multipliers of the last ok solve survive.
  VectorXd x = VectorXd::Zero(6);
  ASSERT_EQ(qp.solve(pr.H, pr.g, pr.C, pr.d, x).status, Status::ok);
  const VectorXd lambda = qp.multipliers();
  expect_invalid(h, pr.g, pr.C, pr.d, "NaN in H again");
  EXPECT_EQ(qp.multipliers(), lambda);
}

TEST(QpSolver, IterationLimitGivesNotConverged) {
  std::mt19937_64 rng(71);
  QpSolverParams p;
  p.max_iterations = 1;
  QpSolver qp(p);
  qp.set_warm_start(false);
  int limited = 0;
  for (int k = 0; k < 50; ++k) {
    const Problem pr = safety_problem(rng);
    VectorXd x = VectorXd::Constant(6, 9.0);
    const QpResult res = qp.solve(pr.H, pr.g, pr.C, pr.d, x);
    if (res.status == Status::not_converged) {
      ++limited;
      EXPECT_TRUE((x.array() == 9.0).all());
    } else {
      EXPECT_EQ(res.status, Status::ok);
      EXPECT_LE(res.iterations, 1);
    }
  }
  EXPECT_GT(limited, 5);
}

TEST(QpSolver, BadParamsThrow) {
  QpSolverParams p;
  p.max_variables = 0;
  EXPECT_THROW(QpSolver{p}, ConfigError);
  p = {};
  p.tolerance = 0.0;
  EXPECT_THROW(QpSolver{p}, ConfigError);
  p = {};
  p.max_constraints = -1;
  EXPECT_THROW(QpSolver{p}, ConfigError);
  p = {};
  p.max_iterations = 0;
  EXPECT_THROW(QpSolver{p}, ConfigError);
}

}  // namespace
}  // namespace tandem::safety
