// Random small mpQPs (seeded) checked by sampling against the online QP.
#include <gtest/gtest.h>

#include "cross_check.h"
#include "mpqp/mpqp_solver.h"
#include "random_mpqp_problem.h"
#include "sampling_check.h"

namespace plcbc {
namespace {

MpQp random_mpqp(unsigned seed, int nv, int n, int nc) {
  testing::NormalMatrices randn(seed);
  MpQp qp;
  const Eigen::MatrixXd M = randn(nv, nv);
  qp.H = M.transpose() * M + Eigen::MatrixXd::Identity(nv, nv);
  qp.F = randn(n, nv);
  qp.f = 0.1 * randn(nv, 1);
  qp.G = randn(nc, nv);
  qp.E = randn(nc, n);
  qp.W = Eigen::VectorXd::Ones(nc) + 0.5 * randn(nc, 1).cwiseAbs();
  qp.theta_min = -Eigen::VectorXd::Ones(n) * 1.5;
  qp.theta_max = Eigen::VectorXd::Ones(n) * 2.0;
  return qp;
}

class RandomMpqp : public ::testing::TestWithParam<unsigned> {};

TEST_P(RandomMpqp, NoHolesNoOverlapsExactLaw) {
  const unsigned seed = GetParam();
  const MpQp qp = random_mpqp(seed, 3 + static_cast<int>(seed % 2), 2, 10);
  const MpqpSolution sol = testing::solve_cross_checked(qp);
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  ASSERT_GT(sol.regions.size(), 1u);
  const testing::SampleReport rep = testing::sample_check(qp, sol, 3000, 1000 + seed);
  EXPECT_GT(rep.feasible, 0);
  EXPECT_EQ(rep.holes, 0);
  EXPECT_EQ(rep.overlaps, 0);
  EXPECT_EQ(rep.outside, 0);
  EXPECT_LT(rep.max_law_error, 1e-8);
  for (const auto& r : sol.regions) {
    EXPECT_GT(r.chebyshev_radius, 0.0);
    EXPECT_LE(testing::violation(r, r.chebyshev_center), -r.chebyshev_radius + 1e-9);
  }
  // Regions come sorted by active set, each active set once.
  for (std::size_t i = 1; i < sol.regions.size(); ++i) {
    EXPECT_LT(sol.regions[i - 1].active_set, sol.regions[i].active_set);
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomMpqp, ::testing::Range(1u, 9u));

TEST(RandomMpqp, ThreeParameters) {
  const MpQp qp = random_mpqp(42, 4, 3, 12);
  const MpqpSolution sol = testing::solve_cross_checked(qp);
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  const testing::SampleReport rep = testing::sample_check(qp, sol, 3000, 7);
  EXPECT_EQ(rep.holes, 0);
  EXPECT_EQ(rep.overlaps, 0);
  EXPECT_LT(rep.max_law_error, 1e-8);
}

TEST(RandomMpqp, SameRegionsForAnyThreadCount) {
  const MpQp qp = random_mpqp(5, 4, 3, 12);
  MpqpSettings one, two;
  one.threads = 1;
  two.threads = 2;
  const MpqpSolution a = testing::solve_cross_checked(qp, one), b = testing::solve_cross_checked(qp, two), c = testing::solve_cross_checked(qp, two);
  EXPECT_EQ(a.info.threads, 1);
  EXPECT_EQ(b.info.threads, 2);
  ASSERT_EQ(a.regions.size(), b.regions.size());
  ASSERT_EQ(a.regions.size(), c.regions.size());
  for (std::size_t i = 0; i < a.regions.size(); ++i) {
    EXPECT_EQ(a.regions[i].active_set, b.regions[i].active_set);
    EXPECT_EQ(a.regions[i].H, b.regions[i].H);  // bit-identical
    EXPECT_EQ(a.regions[i].k, b.regions[i].k);
    EXPECT_EQ(a.regions[i].F, b.regions[i].F);
    EXPECT_EQ(b.regions[i].H, c.regions[i].H);
  }
  EXPECT_EQ(a.info.n_lps, b.info.n_lps);
  EXPECT_EQ(a.info.n_explored, b.info.n_explored);
}

}  // namespace
}  // namespace plcbc
