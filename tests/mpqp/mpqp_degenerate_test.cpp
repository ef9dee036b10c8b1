// Degenerate mpQPs: LICQ failures, weakly active constraints, lower-dimensional regions.
#include <gtest/gtest.h>

#include "cross_check.h"
#include "shared_facet_problem.h"
#include "mpqp/mpqp_solver.h"
#include "mpqp/region_builder.h"
#include "mpqp/scaled_mpqp.h"
#include "sampling_check.h"

namespace plcbc {
namespace {

void expect_exact_cover(const MpQp& qp, const MpqpSolution& sol, unsigned seed) {
  const testing::SampleReport rep = testing::sample_check(qp, sol, 2000, seed);
  EXPECT_GT(rep.feasible, 0);
  EXPECT_EQ(rep.holes, 0);
  EXPECT_EQ(rep.overlaps, 0);
  EXPECT_EQ(rep.outside, 0);
  EXPECT_LT(rep.max_law_error, 1e-8);
}

TEST(MpqpDegenerate, DuplicateRowsAreOneConstraint) {
  // u <= 1 three times (once scaled by 2) and -u <= 1: every active set holding two copies
  // violates LICQ. The saturated region lists all copies as active.
  MpQp qp;
  qp.H = Eigen::MatrixXd::Identity(1, 1);
  qp.F = Eigen::MatrixXd::Ones(1, 1);
  qp.G.resize(4, 1);
  qp.G << 1, 1, -1, 2;
  qp.W = Eigen::Vector4d(1, 1, 1, 2);
  qp.E = Eigen::MatrixXd::Zero(4, 1);
  qp.theta_min = Eigen::VectorXd::Constant(1, -2.0);
  qp.theta_max = Eigen::VectorXd::Constant(1, 2.0);
  const MpqpSolution sol = testing::solve_cross_checked(qp);
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  ASSERT_EQ(sol.regions.size(), 3u);
  EXPECT_EQ(sol.regions[0].active_set, std::vector<int>{});
  EXPECT_EQ(sol.regions[1].active_set, (std::vector<int>{0, 1, 3}));  // u = 1 for x <= -1
  EXPECT_EQ(sol.regions[2].active_set, std::vector<int>{2});
  expect_exact_cover(qp, sol, 11);
}

TEST(MpqpDegenerate, MoreActiveRowsThanVariablesOnASharedFacet) {
  // One variable, two parameters: min 1/2 u^2 - 3u s.t. u <= 1 + x1, u <= 1 + x2, -u <= 5.
  // Both upper bounds are active on the line x1 = x2 (LICQ fails there); the neighbour across
  // it is found by the QP fallback.
  const MpQp qp = testing::two_upper_bounds_on_one_line();
  const ScaledMpqp sp = scale_mpqp(qp);
  EXPECT_EQ(build_region(sp, {0, 1}).status, BuildStatus::Dependent);
  const MpqpSolution sol = testing::solve_cross_checked(qp);
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  ASSERT_EQ(sol.regions.size(), 2u);
  EXPECT_EQ(sol.regions[0].active_set, std::vector<int>{0});
  EXPECT_EQ(sol.regions[1].active_set, std::vector<int>{1});
  expect_exact_cover(qp, sol, 12);
}

TEST(MpqpDegenerate, WeaklyActiveConstraintIsNotPartOfAnyActiveSet) {
  // u2 <= 0 holds with equality and a zero multiplier everywhere (u2* = 0): weakly active on
  // full-dimensional sets. {2} names the same region as {} and is redirected there.
  MpQp qp;
  qp.H = Eigen::MatrixXd::Identity(2, 2);
  qp.F = Eigen::MatrixXd(1, 2);
  qp.F << 1, 0;
  qp.G.resize(3, 2);
  qp.G << 1, 0, -1, 0, 0, 1;
  qp.W = Eigen::Vector3d(1, 1, 0);
  qp.E = Eigen::MatrixXd::Zero(3, 1);
  qp.theta_min = Eigen::VectorXd::Constant(1, -2.0);
  qp.theta_max = Eigen::VectorXd::Constant(1, 2.0);
  const ScaledMpqp sp = scale_mpqp(qp);
  const BuildResult weak = build_region(sp, {2});
  ASSERT_EQ(weak.status, BuildStatus::Redirect);
  EXPECT_TRUE(weak.redirect.empty());
  EXPECT_EQ(build_region(sp, {0, 2}).redirect, std::vector<int>{0});

  const MpqpSolution sol = testing::solve_cross_checked(qp);
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  ASSERT_EQ(sol.regions.size(), 3u);
  for (const CriticalRegion& r : sol.regions) {
    EXPECT_EQ(std::count(r.active_set.begin(), r.active_set.end(), 2), 0);
  }
  expect_exact_cover(qp, sol, 13);
}

TEST(MpqpDegenerate, LowerDimensionalRegionsAreDropped) {
  // The clip law on the box [-1, 1]: the saturated regions shrink to the points x = +-1.
  MpQp qp;
  qp.H = Eigen::MatrixXd::Identity(1, 1);
  qp.F = Eigen::MatrixXd::Ones(1, 1);
  qp.G.resize(2, 1);
  qp.G << 1, -1;
  qp.W = Eigen::Vector2d(1, 1);
  qp.E = Eigen::MatrixXd::Zero(2, 1);
  qp.theta_min = Eigen::VectorXd::Constant(1, -1.0);
  qp.theta_max = Eigen::VectorXd::Constant(1, 1.0);
  const ScaledMpqp sp = scale_mpqp(qp);
  EXPECT_EQ(build_region(sp, {0}).status, BuildStatus::LowerDimensional);
  const MpqpSolution sol = testing::solve_cross_checked(qp);
  ASSERT_EQ(sol.regions.size(), 1u);
  EXPECT_TRUE(sol.regions[0].active_set.empty());
  EXPECT_EQ(sol.regions[0].n_constraints(), 2);  // both rows are box facets
  expect_exact_cover(qp, sol, 14);
}

TEST(MpqpDegenerate, PrimalDegenerateVertexInTwoParameters) {
  // Three constraints through one point in (u, x) space: at x = 0 all three are active with
  // one variable. Regions meet at that vertex; exploration must go around it.
  MpQp qp;
  qp.H = Eigen::MatrixXd::Identity(1, 1);
  qp.F = Eigen::MatrixXd::Zero(2, 1);
  qp.f = Eigen::VectorXd::Constant(1, -2.0);  // wants u = 2
  qp.G.resize(3, 1);
  qp.G << 1, 1, 1;
  qp.W = Eigen::Vector3d(1, 1, 1);
  qp.E.resize(3, 2);
  qp.E << 1, 0, 0, 1, -0.5, -0.5;  // u <= 1 + x1, u <= 1 + x2, u <= 1 - (x1 + x2) / 2
  qp.theta_min = -Eigen::Vector2d::Ones() * 0.9;
  qp.theta_max = Eigen::Vector2d::Ones() * 0.9;
  const MpqpSolution sol = testing::solve_cross_checked(qp);
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  EXPECT_EQ(sol.regions.size(), 3u);
  expect_exact_cover(qp, sol, 15);
}

}  // namespace
}  // namespace plcbc
