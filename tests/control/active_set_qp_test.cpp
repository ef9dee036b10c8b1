#include "control/active_set_qp.h"

#include <gtest/gtest.h>

#include <random>

namespace plcbc {
namespace {

// Independent oracle: enumerate every active set of a tiny QP, solve its equality-constrained
// KKT system, keep the one that is primal and dual feasible. Exponential, so only for n_c <= 10.
struct BruteForce {
  bool feasible = false;
  Eigen::VectorXd z;
};

BruteForce brute_force(const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::MatrixXd& A,
                       const Eigen::VectorXd& b) {
  const int n = static_cast<int>(H.rows()), nc = static_cast<int>(A.rows());
  BruteForce best;
  double best_obj = std::numeric_limits<double>::infinity();
  for (int mask = 0; mask < (1 << nc); ++mask) {
    std::vector<int> act;
    for (int i = 0; i < nc; ++i)
      if (mask & (1 << i)) act.push_back(i);
    const int q = static_cast<int>(act.size());
    if (q > n) continue;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + q, n + q);
    Eigen::VectorXd rhs(n + q);
    K.topLeftCorner(n, n) = H;
    rhs.head(n) = -f;
    for (int j = 0; j < q; ++j) {
      K.block(0, n + j, n, 1) = A.row(act[j]).transpose();
      K.block(n + j, 0, 1, n) = A.row(act[j]);
      rhs[n + j] = b[act[j]];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    if (lu.rank() < n + q) continue;
    const Eigen::VectorXd sol = lu.solve(rhs);
    const Eigen::VectorXd z = sol.head(n);
    if (((A * z - b).array() > 1e-9).any()) continue;
    if ((sol.tail(q).array() < -1e-9).any()) continue;
    const double obj = 0.5 * z.dot(H * z) + f.dot(z);
    if (obj < best_obj) {
      best_obj = obj;
      best.feasible = true;
      best.z = z;
    }
  }
  return best;
}

Eigen::MatrixXd random_pd(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < M.size(); ++i) M.data()[i] = g(rng);
  return M * M.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
}

TEST(ActiveSetQp, UnconstrainedMinimiser) {
  Eigen::MatrixXd H(2, 2);
  H << 2, 0, 0, 4;
  Eigen::VectorXd f(2);
  f << -2, -4;
  const QpSolution s = solve_qp(H, f, Eigen::MatrixXd(0, 2), Eigen::VectorXd(0));
  ASSERT_EQ(s.status, QpStatus::Optimal);
  EXPECT_NEAR(s.z[0], 1.0, 1e-14);
  EXPECT_NEAR(s.z[1], 1.0, 1e-14);
  EXPECT_TRUE(s.active.empty());
}

TEST(ActiveSetQp, BoxConstrainedScalarIsAClip) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Constant(1, 1, 1.0);
  Eigen::MatrixXd A(2, 1);
  A << 1, -1;
  Eigen::VectorXd b(2);
  b << 1, 1;
  for (double x : {-3.0, -1.0, -0.2, 0.0, 0.7, 1.0, 2.5}) {
    const QpSolution s = solve_qp(H, Eigen::VectorXd::Constant(1, x), A, b);
    ASSERT_EQ(s.status, QpStatus::Optimal);
    EXPECT_NEAR(s.z[0], std::clamp(-x, -1.0, 1.0), 1e-14) << "x=" << x;
  }
}

TEST(ActiveSetQp, DetectsInfeasibility) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd A(2, 2);
  A << 1, 1, -1, -1;  // z1 + z2 <= -1 and z1 + z2 >= 1
  Eigen::VectorXd b(2);
  b << -1, -1;
  EXPECT_EQ(solve_qp(H, Eigen::VectorXd::Zero(2), A, b).status, QpStatus::Infeasible);
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(1, 2);  // 0 <= -1
  EXPECT_EQ(solve_qp(H, Eigen::VectorXd::Zero(2), Z, Eigen::VectorXd::Constant(1, -1)).status,
            QpStatus::Infeasible);
}

TEST(ActiveSetQp, MatchesBruteForceKktOnRandomProblems) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 4, nc = 2 + trial % 7;
    const Eigen::MatrixXd H = random_pd(n, rng);
    Eigen::VectorXd f(n), b(nc);
    Eigen::MatrixXd A(nc, n);
    for (int i = 0; i < n; ++i) f[i] = 3 * g(rng);
    for (int i = 0; i < A.size(); ++i) A.data()[i] = g(rng);
    for (int i = 0; i < nc; ++i) b[i] = g(rng) + (trial % 3 == 0 ? -1.0 : 0.5);
    const QpSolution s = solve_qp(H, f, A, b);
    const BruteForce o = brute_force(H, f, A, b);
    if (!o.feasible) {
      EXPECT_EQ(s.status, QpStatus::Infeasible) << "trial " << trial;
      ++infeasible;
      continue;
    }
    ++feasible;
    ASSERT_EQ(s.status, QpStatus::Optimal) << "trial " << trial;
    EXPECT_LT((s.z - o.z).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
    // KKT: stationarity, primal and dual feasibility, complementarity.
    const Eigen::VectorXd grad = H * s.z + f + A.transpose() * s.lambda;
    EXPECT_LT(grad.cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LE((A * s.z - b).maxCoeff(), 1e-9);
    EXPECT_GE(s.lambda.minCoeff(), 0.0);
    EXPECT_LT((s.lambda.array() * (A * s.z - b).array()).abs().maxCoeff(), 1e-8);
  }
  EXPECT_GT(feasible, 100);  // the generator exercises both outcomes
  EXPECT_GT(infeasible, 5);
}

TEST(ActiveSetQp, DegenerateDuplicateConstraints) {
  // The same active constraint twice (LICQ fails): the solution is still exact.
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd A(3, 2);
  A << 1, 0, 1, 0, 2, 0;
  Eigen::VectorXd b(3);
  b << -1, -1, -2;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(2);
  const QpSolution s = solve_qp(H, f, A, b);
  ASSERT_EQ(s.status, QpStatus::Optimal);
  EXPECT_NEAR(s.z[0], -1.0, 1e-12);
  EXPECT_NEAR(s.z[1], 0.0, 1e-12);
  EXPECT_LT((H * s.z + f + A.transpose() * s.lambda).norm(), 1e-10);
}

}  // namespace
}  // namespace plcbc
