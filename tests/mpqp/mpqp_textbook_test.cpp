// Small mpQPs whose critical regions are known in closed form.
#include <gtest/gtest.h>

#include "common/errors.h"
#include "cross_check.h"
#include "mpqp/mpqp_solver.h"
#include "sampling_check.h"

namespace plcbc {
namespace {

// min 1/2 u^2 + x u  s.t.  u <= 1, -u <= 1, x in [-2, 2]:  u*(x) = clip(-x, -1, 1).
MpQp clip_problem() {
  MpQp qp;
  qp.H = Eigen::MatrixXd::Identity(1, 1);
  qp.F = Eigen::MatrixXd::Ones(1, 1);
  qp.f = Eigen::VectorXd::Zero(1);
  qp.G.resize(2, 1);
  qp.G << 1, -1;
  qp.W = Eigen::Vector2d(1, 1);
  qp.E = Eigen::MatrixXd::Zero(2, 1);
  qp.theta_min = Eigen::VectorXd::Constant(1, -2.0);
  qp.theta_max = Eigen::VectorXd::Constant(1, 2.0);
  return qp;
}

// Each region as an interval [lo, hi] of x, read from its rows.
void interval(const CriticalRegion& r, double& lo, double& hi) {
  lo = -1e300;
  hi = 1e300;
  for (Eigen::Index i = 0; i < r.H.rows(); ++i) {
    if (r.H(i, 0) > 0) hi = std::min(hi, r.k[i] / r.H(i, 0));
    if (r.H(i, 0) < 0) lo = std::max(lo, r.k[i] / r.H(i, 0));
  }
}

TEST(MpqpTextbook, OneDimensionalClipHasThreeKnownRegions) {
  const MpqpSolution sol = testing::solve_cross_checked(clip_problem());
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  ASSERT_EQ(sol.regions.size(), 3u);
  EXPECT_EQ(sol.info.n_regions, 3u);
  EXPECT_GT(sol.info.n_lps, 0u);
  // Sorted by active set: {} (x in [-1,1], u = -x), {0} (x <= -1, u = 1), {1} (x >= 1, u = -1).
  const std::vector<std::vector<int>> sets{{}, {0}, {1}};
  const double lo_expected[] = {-1, -2, 1}, hi_expected[] = {1, -1, 2};
  const double F_expected[] = {-1, 0, 0}, g_expected[] = {0, 1, -1};
  for (int r = 0; r < 3; ++r) {
    const CriticalRegion& reg = sol.regions[static_cast<std::size_t>(r)];
    EXPECT_EQ(reg.active_set, sets[static_cast<std::size_t>(r)]);
    double lo, hi;
    interval(reg, lo, hi);
    EXPECT_NEAR(lo, lo_expected[r], 1e-12);
    EXPECT_NEAR(hi, hi_expected[r], 1e-12);
    EXPECT_NEAR(reg.F(0, 0), F_expected[r], 1e-12);
    EXPECT_NEAR(reg.g[0], g_expected[r], 1e-12);
    EXPECT_EQ(reg.n_constraints(), 2);  // two facets each; no redundant rows kept
    EXPECT_NEAR(reg.chebyshev_radius, 0.5 * (hi - lo), 1e-9);
    EXPECT_NEAR(reg.H.row(0).norm(), 1.0, 1e-12);
  }
}

TEST(MpqpTextbook, RegionsTouchingTheBoxKeepBoxFacetsOnly) {
  // The outer regions end at the box (x = +-2): that box row is a facet and is kept; the
  // middle region never reaches the box, so no box row is kept there.
  const MpqpSolution sol = testing::solve_cross_checked(clip_problem());
  ASSERT_EQ(sol.regions.size(), 3u);
  const CriticalRegion& left = sol.regions[1];
  bool has_box_row = false;
  for (Eigen::Index i = 0; i < left.H.rows(); ++i) {
    has_box_row |= (left.H(i, 0) < 0 && std::abs(left.k[i] - 2.0) < 1e-12);
  }
  EXPECT_TRUE(has_box_row);
}

TEST(MpqpTextbook, ParameterDependentBoundAndDrift) {
  // min 1/2 u^2 + (x + 0.5) u  s.t.  u <= 0.5 + 0.25 x,  x in [-3, 3].
  MpQp qp;
  qp.H = Eigen::MatrixXd::Identity(1, 1);
  qp.F = Eigen::MatrixXd::Ones(1, 1);
  qp.f = Eigen::VectorXd::Constant(1, 0.5);
  qp.G = Eigen::MatrixXd::Ones(1, 1);
  qp.W = Eigen::VectorXd::Constant(1, 0.5);
  qp.E = Eigen::MatrixXd::Constant(1, 1, 0.25);
  qp.theta_min = Eigen::VectorXd::Constant(1, -3.0);
  qp.theta_max = Eigen::VectorXd::Constant(1, 3.0);
  const MpqpSolution sol = testing::solve_cross_checked(qp);
  ASSERT_EQ(sol.regions.size(), 2u);
  // Unconstrained u = -x - 0.5 is feasible iff -x - 0.5 <= 0.5 + 0.25 x iff x >= -0.8.
  double lo, hi;
  interval(sol.regions[0], lo, hi);  // active set {}
  EXPECT_NEAR(lo, -0.8, 1e-12);
  EXPECT_NEAR(hi, 3.0, 1e-12);
  interval(sol.regions[1], lo, hi);  // active set {0}: u = 0.5 + 0.25 x
  EXPECT_NEAR(lo, -3.0, 1e-12);
  EXPECT_NEAR(hi, -0.8, 1e-12);
  EXPECT_NEAR(sol.regions[1].F(0, 0), 0.25, 1e-12);
  EXPECT_NEAR(sol.regions[1].g[0], 0.5, 1e-12);
}

TEST(MpqpTextbook, EmptyParameterSetIsAStatus) {
  // u <= x - 10 and -u <= 1 cannot both hold for x in [-2, 2].
  MpQp qp = clip_problem();
  qp.G << 1, -1;
  qp.W = Eigen::Vector2d(-10, 1);
  qp.E = Eigen::Vector2d(1, 0);
  const MpqpSolution sol = testing::solve_cross_checked(qp);
  EXPECT_EQ(sol.info.status, MpqpStatus::EmptyParameterSet);
  EXPECT_TRUE(sol.regions.empty());
  EXPECT_EQ(sol.info.n_regions, 0u);
  EXPECT_STREQ(to_string(sol.info.status), "empty parameter set");
}

TEST(MpqpTextbook, BadInputIsAnInputError) {
  MpQp qp = clip_problem();
  qp.H(0, 0) = -1.0;
  EXPECT_THROW(testing::solve_cross_checked(qp), InputError);
  qp = clip_problem();
  qp.theta_max[0] = -3.0;
  EXPECT_THROW(testing::solve_cross_checked(qp), InputError);
  qp = clip_problem();
  qp.W.resize(3);
  EXPECT_THROW(testing::solve_cross_checked(qp), InputError);
}

TEST(MpqpTextbook, LimitsAreStatuses) {
  MpqpSettings s;
  s.region_limit = 1;
  MpqpSolution sol = testing::solve_cross_checked(clip_problem(), s);
  EXPECT_EQ(sol.info.status, MpqpStatus::RegionLimit);
  EXPECT_EQ(sol.regions.size(), 1u);
  s = MpqpSettings{};
  s.time_limit_s = 0.0;
  sol = testing::solve_cross_checked(clip_problem(), s);
  EXPECT_EQ(sol.info.status, MpqpStatus::TimeLimit);
}

}  // namespace
}  // namespace plcbc
