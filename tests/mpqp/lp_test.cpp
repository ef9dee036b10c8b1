#include "mpqp/lp.h"

#include <gtest/gtest.h>

#include <limits>

#include "mpqp/polytope.h"

namespace plcbc::lp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Lp, SolvesKnownLp) {
  // min -x - 2y s.t. x + y <= 4, x + 3y <= 6, x, y >= 0: optimum (3, 1), value -5.
  Eigen::MatrixXd A(2, 2);
  A << 1, 1, 1, 3;
  const LpResult r = solve_lp(Eigen::Vector2d(-1, -2), A, Eigen::Vector2d(4, 6),
                              Eigen::Vector2d::Zero(), Eigen::Vector2d::Constant(kInf));
  ASSERT_EQ(r.status, LpStatus::Optimal);
  EXPECT_NEAR(r.x[0], 3.0, 1e-9);
  EXPECT_NEAR(r.x[1], 1.0, 1e-9);
  EXPECT_NEAR(r.objective, -5.0, 1e-9);
}

TEST(Lp, FreeVariableAndInfeasibleAndUnbounded) {
  Eigen::MatrixXd A(1, 1);
  A << -1;  // -x <= 2, x free: min x -> -2
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(1, -kInf);
  const Eigen::VectorXd hi = Eigen::VectorXd::Constant(1, kInf);
  LpResult r = solve_lp(Eigen::VectorXd::Ones(1), A, Eigen::VectorXd::Constant(1, 2.0), lo, hi);
  ASSERT_EQ(r.status, LpStatus::Optimal);
  EXPECT_NEAR(r.x[0], -2.0, 1e-9);

  // -x <= -1 (x >= 1) with x <= 0.
  r = solve_lp(Eigen::VectorXd::Ones(1), A, Eigen::VectorXd::Constant(1, -1.0), lo,
               Eigen::VectorXd::Zero(1));
  EXPECT_EQ(r.status, LpStatus::Infeasible);

  // min -x s.t. -x <= 2: unbounded.
  r = solve_lp(-Eigen::VectorXd::Ones(1), A, Eigen::VectorXd::Constant(1, 2.0), lo, hi);
  EXPECT_EQ(r.status, LpStatus::Unbounded);
}

TEST(Lp, PolytopeLpReusesModelAcrossObjectives) {
  Eigen::MatrixXd H(4, 2);
  H << 1, 0, -1, 0, 0, 1, 0, -1;
  PolytopeLp lp(H, Eigen::Vector4d(1, 2, 3, 4));  // -2 <= x <= 1, -4 <= y <= 3
  EXPECT_NEAR(lp.maximise(Eigen::Vector2d(1, 1)).objective, 4.0, 1e-9);
  EXPECT_NEAR(lp.maximise(Eigen::Vector2d(-1, -1)).objective, 6.0, 1e-9);
  lp.set_rhs(0, 5.0);
  EXPECT_NEAR(lp.maximise(Eigen::Vector2d(1, 0)).objective, 5.0, 1e-9);
}

TEST(Polytope, ChebyshevBallOfSquareAndTriangle) {
  std::size_t n_lps = 0;
  const Eigen::MatrixXd none(0, 2);
  ChebyshevBall b = chebyshev_ball(none, Eigen::VectorXd(0), Eigen::Vector2d::Zero(),
                                   Eigen::Vector2d::Ones(), n_lps);
  ASSERT_TRUE(b.feasible);
  EXPECT_NEAR(b.radius, 0.5, 1e-9);
  EXPECT_NEAR(b.center[0], 0.5, 1e-9);
  EXPECT_NEAR(b.center[1], 0.5, 1e-9);

  Eigen::MatrixXd H(1, 2);
  H << 2, 2;  // x + y <= 1, unnormalised on purpose
  b = chebyshev_ball(H, Eigen::VectorXd::Constant(1, 2.0), Eigen::Vector2d::Zero(),
                     Eigen::Vector2d::Constant(kInf), n_lps);
  ASSERT_TRUE(b.feasible);
  EXPECT_NEAR(b.radius, 1.0 / (2.0 + std::sqrt(2.0)), 1e-9);
  EXPECT_EQ(n_lps, 2u);

  b = chebyshev_ball(H, Eigen::VectorXd::Constant(1, -2.0), Eigen::Vector2d::Zero(),
                     Eigen::Vector2d::Constant(kInf), n_lps);
  EXPECT_FALSE(b.feasible);
}

TEST(Polytope, RedundancyRemovalKeepsOnlyFacets) {
  // Unit square as rows 0-3, plus x + y <= 3 (redundant), a duplicate of row 0 scaled by 2,
  // x + y <= 1.5 (a facet cutting a corner), and a row touching only the corner (1, 1).
  Eigen::MatrixXd H(8, 2);
  H << 1, 0, -1, 0, 0, 1, 0, -1, 1, 1, 2, 0, 1, 1, 1, 1;
  Eigen::VectorXd k(8);
  k << 1, 0, 1, 0, 3, 2, 1.5, 2.0;
  const Eigen::Vector2d inf = Eigen::Vector2d::Constant(kInf);
  std::size_t n_lps = 0;
  const std::vector<int> rows = nonredundant_rows(H, k, -inf, inf, n_lps);
  const std::vector<int> expected{0, 1, 2, 3, 6};
  EXPECT_EQ(rows, expected);
  EXPECT_GE(n_lps, 1u);

  // With a box that cuts the square, rows 1 and 3 become redundant.
  const std::vector<int> boxed =
      nonredundant_rows(H, k, Eigen::Vector2d(0.25, 0.25), Eigen::Vector2d(2, 2), n_lps);
  const std::vector<int> expected_boxed{0, 2, 6};
  EXPECT_EQ(boxed, expected_boxed);
}

TEST(Polytope, FacetPointsLieOnTheirFacets) {
  Eigen::MatrixXd H(5, 2);
  H << 1, 0, -1, 0, 0, 1, 0, -1, 1, 1;
  H.row(4).normalize();
  Eigen::VectorXd k(5);
  k << 1, 1, 1, 1, 1.0;
  std::size_t n_lps = 0;
  const Facets f = find_facets(H, k, Eigen::Vector2d(-0.2, -0.2), n_lps);
  ASSERT_EQ(f.rows.size(), 5u);
  for (std::size_t i = 0; i < f.rows.size(); ++i) {
    const Eigen::VectorXd slack = k - H * f.points[i];
    for (Eigen::Index j = 0; j < 5; ++j) {
      if (j == f.rows[i]) {
        EXPECT_NEAR(slack[j], 0.0, 1e-12);
      } else {
        EXPECT_GT(slack[j], 1e-9) << "facet point of row " << f.rows[i] << " is on row " << j;
      }
    }
  }
}

TEST(Polytope, SlidingRayCertifiesAFacetShadowedAlongItsNormal) {
  // Row 4 (normal (1, 0.5)) cuts the corner at x = 1 for y > 0.683 and makes row 3 (normal
  // (-0.3, 1)) redundant. From the origin the ray along row 4's normal meets x <= 1 first, and
  // no other row's normal ray meets row 4 first; the ray along its normal without the x
  // component (straight up) does: a facet certified with no LDP, its point on row 4 and
  // strictly inside the others. Only the redundant row 3 takes an LDP (without the sliding
  // ray, row 4 took two more).
  Eigen::MatrixXd H(5, 2);
  H << 1, 0, -1, 0, 0, -1, -0.3, 1, 1, 0.5;
  H.row(3).normalize();
  H.row(4).normalize();
  Eigen::VectorXd k(5);
  k << 1, 1, 1, 5, 1.2;
  std::size_t n_lps = 0;
  const Facets f =
      find_facets(H, k, Eigen::Vector2d::Zero(), n_lps, tol::kRedundancy, RedundancyTest::Ldp);
  ASSERT_EQ(f.rows, (std::vector<int>{0, 1, 2, 4}));
  EXPECT_EQ(f.n_ldps, 1u);
  const Eigen::VectorXd slack = k - H * f.points[3];
  EXPECT_NEAR(slack[4], 0.0, 1e-12);
  EXPECT_GT(slack.head(3).minCoeff(), 1e-3);
}

}  // namespace
}  // namespace plcbc::lp
