// DenseQp::solve_from, the warm start of the mpQP solver's QPs at step-out points.
#include <gtest/gtest.h>

#include <random>

#include "control/active_set_qp.h"

namespace plcbc {
namespace {

// The minimiser of 1/2 z'Hz + f'z with the rows `rows` of A z <= b held as equalities, and
// their multipliers (H z + f + A_S' lambda = 0).
void equality_kkt(const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::MatrixXd& A,
                  const Eigen::VectorXd& b, const std::vector<int>& rows, Eigen::VectorXd& z,
                  Eigen::VectorXd& lambda) {
  const Eigen::Index n = H.rows(), q = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + q, n + q);
  Eigen::VectorXd rhs(n + q);
  K.topLeftCorner(n, n) = H;
  rhs.head(n) = -f;
  for (Eigen::Index j = 0; j < q; ++j) {
    K.block(0, n + j, n, 1) = A.row(rows[static_cast<std::size_t>(j)]).transpose();
    K.block(n + j, 0, 1, n) = A.row(rows[static_cast<std::size_t>(j)]);
    rhs[n + j] = b[rows[static_cast<std::size_t>(j)]];
  }
  const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
  z = sol.head(n);
  lambda = sol.tail(q);
}

// Started from part of the optimal active set (a valid Goldfarb-Idnani iterate), the QP reaches
// the cold start's optimum, in fewer iterations overall (not always: it may drop a row of the
// start and take it back); from a start with a negative multiplier it falls back to the cold
// start.
TEST(DenseQpWarmStart, ReachesTheColdOptimumInFewerIterations) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  int warm_runs = 0, fallbacks = 0, warm_iterations = 0, cold_iterations = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 6, nc = 14;
    Eigen::MatrixXd R = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
    const Eigen::MatrixXd H = R * R.transpose() + Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd f = Eigen::VectorXd::NullaryExpr(n, [&] { return 3.0 * g(rng); });
    const Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(nc, n, [&] { return g(rng); });
    const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(nc, [&] { return 1.0 + g(rng) * 0.3; });
    const DenseQp qp(H, A);
    const QpSolution cold = qp.solve(f, b);
    ASSERT_EQ(cold.status, QpStatus::Optimal);
    if (cold.active.size() < 2) continue;
    for (std::size_t drop = 0; drop < cold.active.size(); ++drop) {
      std::vector<int> start = cold.active;
      start.erase(start.begin() + static_cast<std::ptrdiff_t>(drop));
      Eigen::VectorXd z0, lambda0;
      equality_kkt(H, f, A, b, start, z0, lambda0);
      const QpSolution warm = qp.solve_from(f, b, start, z0, lambda0);
      ASSERT_EQ(warm.status, QpStatus::Optimal);
      EXPECT_EQ(warm.active, cold.active);
      EXPECT_LT((warm.z - cold.z).norm(), 1e-9 * (1.0 + cold.z.norm()));
      if (lambda0.minCoeff() >= 0.0) {
        warm_iterations += warm.iterations;
        cold_iterations += cold.iterations;
        ++warm_runs;
      } else {
        EXPECT_EQ(warm.iterations, cold.iterations);  // solve_from fell back to solve
        ++fallbacks;
      }
    }
  }
  EXPECT_GT(warm_runs, 50);
  EXPECT_LT(warm_iterations, cold_iterations / 2);
  EXPECT_GT(fallbacks, 0);
}

}  // namespace
}  // namespace plcbc
