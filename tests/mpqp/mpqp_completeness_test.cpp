// Completeness: slivers are kept whatever the box's scale, every discarded candidate
// is counted, the facet check decides `solved`, and an independent brute-force oracle finds no
// full-dimensional region the law lacks on the held-out mass-spring family.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "brute_force_oracle.h"
#include "common/tolerances.h"
#include "control/condense.h"
#include "control/problem_yaml.h"
#include "cross_check.h"
#include "mpqp/mpqp_solver.h"
#include "mpqp/neighbours.h"
#include "mpqp/polytope.h"
#include "sampling_check.h"
#include "shared_facet_problem.h"

namespace plcbc {
namespace {

// min 1/2 u^2 + x u  s.t.  |u| <= w/2,  x in [-L, L]:  u* = clip(-x, -w/2, w/2). The
// unconstrained region is the sliver |x| <= w/2, of Chebyshev radius w/2 in x.
MpQp sliver_problem(double w, double L) {
  MpQp qp;
  qp.H = Eigen::MatrixXd::Identity(1, 1);
  qp.F = Eigen::MatrixXd::Ones(1, 1);
  qp.G.resize(2, 1);
  qp.G << 1, -1;
  qp.W = Eigen::Vector2d::Constant(w / 2);
  qp.E = Eigen::MatrixXd::Zero(2, 1);
  qp.theta_min = Eigen::VectorXd::Constant(1, -L);
  qp.theta_max = Eigen::VectorXd::Constant(1, L);
  return qp;
}

TEST(MpqpCompleteness, SliverIsKeptWhateverTheBoxScale) {
  // w = 1e-6: in the solver's normalised box the sliver's radius is w / (2L) = 5e-7, 5e-8 and
  // 5e-10; the former absolute rule (1e-7) dropped the last two and left a hole at x = 0.
  for (double L : {1.0, 10.0, 1000.0}) {
    const MpqpSolution sol = testing::solve_cross_checked(sliver_problem(1e-6, L));
    ASSERT_EQ(sol.info.status, MpqpStatus::Solved) << "L = " << L;
    ASSERT_EQ(sol.regions.size(), 3u) << "L = " << L;
    const CriticalRegion& mid = sol.regions[0];  // active set {} sorts first
    EXPECT_TRUE(mid.active_set.empty());
    EXPECT_NEAR(mid.chebyshev_radius, 0.5e-6, 1e-12) << "L = " << L;
    EXPECT_NEAR(mid.F(0, 0), -1.0, 1e-9);
    EXPECT_LE(testing::violation(mid, Eigen::VectorXd::Zero(1)), 0.0);
  }
}

TEST(MpqpCompleteness, LowerDimensionalRuleIsRelativeToTheRowsNotTheBox) {
  // A slab {|x_1| <= h} in the unit box: full-dimensional for h well above the round-off of
  // its rows (1e-10 relative), also when it sits far from the origin; h = 0 (a face) is not.
  const Eigen::MatrixXd A = (Eigen::MatrixXd(4, 2) << 1, 0, -1, 0, 0, 1, 0, -1).finished();
  std::size_t n_lps = 0;
  const Eigen::VectorXd inf = Eigen::VectorXd::Constant(2, std::numeric_limits<double>::infinity());
  auto interior = [&](double h, double offset) {
    const Eigen::Vector4d b(offset + h, -offset + h, 1, 1);
    lp::ChebyshevBall ball = lp::chebyshev_ball(A, b, -inf, inf, n_lps);
    return lp::has_interior(A, b, ball);
  };
  EXPECT_TRUE(interior(1e-8, 0.0));
  EXPECT_TRUE(interior(1e-8, 0.5));
  EXPECT_FALSE(interior(0.0, 0.0));
  EXPECT_FALSE(interior(0.0, 0.5));
}

TEST(MpqpCompleteness, DiscardedCandidatesAreCounted) {
  // Duplicate-free problem with LICQ failures (two upper bounds through one line, see
  // MpqpDegenerate.MoreActiveRowsThanVariablesOnASharedFacet): the dependent candidate is
  // examined and counted; every examined set is a region or a counted discard.
  const MpQp qp = testing::two_upper_bounds_on_one_line();
  const MpqpSolution sol = testing::solve_cross_checked(qp);
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  const MpqpInfo& i = sol.info;
  EXPECT_GE(i.n_dependent, 1u);  // {0, 1}
  EXPECT_EQ(i.n_explored,
            i.n_regions + i.n_dependent + i.n_lower_dimensional + i.n_empty + i.n_redirected);
  EXPECT_EQ(i.facets, i.facets_box + i.facets_infeasible + i.facets_crossed + i.facets_uncovered);
  EXPECT_EQ(i.facets_uncovered, 0u);
  EXPECT_GT(i.facets_crossed, 0u);
}

TEST(MpqpCompleteness, FacetCheckReportsTheHolesOfTheFirstExplorer) {
  // Without the search for thin regions the explorer steps over the held-out case's four thin
  // regions (below); the facet check must see the facets that lead past them.
  const MpQp qp = condense(load_problem(std::string(PLCBC_SOURCE_DIR) +
                                        "/tests/mpqp/fixtures/mass_spring_2m1u_n5.yaml"));
  MpqpSettings s;
  s.threads = 1;
  s.search_thin_regions = false;
  const MpqpSolution sol = testing::solve_cross_checked(qp, s);
  EXPECT_EQ(sol.info.status, MpqpStatus::Incomplete);
  EXPECT_GT(sol.info.facets_uncovered, 0u);
  EXPECT_EQ(sol.info.facets, sol.info.facets_box + sol.info.facets_infeasible +
                                 sol.info.facets_crossed + sol.info.facets_uncovered);
  EXPECT_STREQ(to_string(sol.info.status), "incomplete");
}

TEST(MpqpCompleteness, SolverTolerancesAreSettings) {
  // The sliver of SliverIsKeptWhateverTheBoxScale (L = 1) moved to x = 0.5 (u* = clip(0.5 -
  // x)): its radius is 1e-6 of its rows' data (about 0.5), the saturated regions' about 0.3.
  // A round-off factor of 1e-3 drops the sliver alone as lower-dimensional, and the facet
  // check then reports the hole. The law does not depend on the facet step.
  MpQp qp = sliver_problem(1e-6, 1.0);
  qp.f = Eigen::VectorXd::Constant(1, -0.5);
  MpqpSettings s;
  s.tolerances.radius_round_off = 1e-3;
  const MpqpSolution loose = testing::solve_cross_checked(qp, s);
  EXPECT_LT(loose.regions.size(), 3u);
  EXPECT_GE(loose.info.n_lower_dimensional, 1u);
  EXPECT_EQ(loose.info.status, MpqpStatus::Incomplete);  // the facets around the lost sliver
  s = MpqpSettings{};
  s.tolerances.facet_step = 1e-8;
  const MpqpSolution small_step = testing::solve_cross_checked(qp, s);
  EXPECT_EQ(small_step.info.status, MpqpStatus::Solved);
  EXPECT_EQ(small_step.regions.size(), 3u);
}

TEST(MpqpCompleteness, SegmentAcrossAFacetIsCoveredOnlyWithoutAGap) {
  // The facet rule's segment from q = 0 to p = 1e-6 (the facet step) in one parameter, against
  // intervals [lo, hi] of theta as regions. Each region is widened by the containment
  // tolerance (1e-9), so two regions that meet overlap and a gap must be wider than 2e-9.
  auto interval = [](double lo, double hi) {
    ThetaRegion t;
    t.A = (Eigen::MatrixXd(2, 1) << 1, -1).finished();
    t.b = Eigen::Vector2d(hi, -lo);
    return t;
  };
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(1), p = Eigen::VectorXd::Constant(1, 1e-6);
  const double c = tol::kContainment;
  auto covered = [&](std::initializer_list<std::pair<double, double>> regions) {
    std::vector<SegmentPart> parts;
    for (const auto& [lo, hi] : regions) parts.push_back(segment_part(interval(lo, hi), q, p, c));
    return covers_segment(parts);
  };
  EXPECT_TRUE(covered({{0.0, 1.0}}));                        // one region holds q and p
  EXPECT_TRUE(covered({{0.5e-6, 1.0}, {-1.0, 0.5e-6}}));     // two meet between (any order)
  EXPECT_TRUE(covered({{0.0, 5e-9}, {5e-9 + 1e-9, 1.0}}));   // a gap of round-off
  EXPECT_FALSE(covered({{0.0, 5e-9}, {5e-9 + 1e-8, 1.0}}));  // a gap of 1e-8
  EXPECT_FALSE(covered({{0.0, 0.5e-6}}));                    // p outside
  EXPECT_FALSE(covered({{1e-8, 1.0}}));                      // q outside
  EXPECT_FALSE(covered({{0.0, 0.2e-6}, {0.3e-6, 0.6e-6}, {0.5e-6, 1.0}}));
  EXPECT_TRUE(covered({{0.0, 0.3e-6}, {0.3e-6, 0.6e-6}, {0.5e-6, 1.0}}));
  EXPECT_FALSE(covered({}));
  EXPECT_FALSE(segment_part(interval(2e-6, 3e-6), q, p, c).lo <=
               segment_part(interval(2e-6, 3e-6), q, p, c).hi);  // misses the segment
}

// Regions of the law as a set of active sets.
std::set<std::vector<int>> law_sets(const MpqpSolution& sol) {
  std::set<std::vector<int>> s;
  for (const CriticalRegion& r : sol.regions) s.insert(r.active_set);
  return s;
}

TEST(MpqpCompleteness, HeldOutMassSpringOneInputHasEveryOracleRegion) {
  // The held-out case (2 masses, 4 states, one input, N = 5). A peer solver found 4
  // full-dimensional regions plcbc lacked (thinner than the 1e-6 exploration step); the oracle
  // finds the same four (radius 9.6e-7 and 2.3e-6 in x). No code shared with the solver.
  const MpQp qp = condense(load_problem(std::string(PLCBC_SOURCE_DIR) +
                                        "/tests/mpqp/fixtures/mass_spring_2m1u_n5.yaml"));
  MpqpSettings s;
  s.threads = 1;
  const MpqpSolution sol = testing::solve_cross_checked(qp, s);
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  EXPECT_EQ(sol.info.facets_uncovered, 0u);
  const testing::OracleResult oracle = testing::brute_force_regions(qp, qp.n_vars(), 1e-12);
  const std::set<std::vector<int>> law = law_sets(sol);
  std::set<std::vector<int>> oracle_sets;
  for (const testing::OracleRegion& r : oracle.regions) {
    oracle_sets.insert(r.active_set);
    EXPECT_GT(r.min_lambda, 0.0);
    EXPECT_TRUE(law.count(r.active_set))
        << "oracle region of radius " << r.radius << " missing from the law";
  }
  for (const auto& a : law) EXPECT_TRUE(oracle_sets.count(a)) << "law region not in the oracle";
  EXPECT_EQ(law.size(), oracle_sets.size());
  // The four thin regions of the issue (their active sets in this problem's row order).
  for (const std::vector<int>& a : std::vector<std::vector<int>>{
           {6, 8, 17, 25, 47}, {6, 8, 25, 33, 47}, {7, 9, 16, 24, 46}, {7, 9, 24, 32, 46}}) {
    EXPECT_TRUE(law.count(a));
  }
}

// Shipped laws whose oracle enumeration takes at most a second (pendulum_n3 is the main job's)
// have exactly the oracle's regions: the same active sets, none missing, none extra. The oracle
// shares no code with the solver (tests/mpqp/brute_force_oracle.h). The counts are the README's
// shipped-examples table. (traffic_n3 takes a minute to enumerate and is left out. Before the
// oracle solved each LP two ways, it missed double_integrator_n5's regions {0} and {1}.)
TEST(MpqpCompleteness, ShippedSmallLawsHaveExactlyTheOracleRegions) {
  for (const auto& [config, regions] : std::vector<std::pair<std::string, std::size_t>>{
           {"pendulum_n3", 15}, {"double_integrator_n5", 21}}) {
    SCOPED_TRACE(config);
    const MpQp qp = condense(
        load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/" + config + ".yaml"));
    MpqpSettings s;
    s.threads = 1;
    const MpqpSolution sol = testing::solve_cross_checked(qp, s);
    ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
    const testing::OracleResult oracle = testing::brute_force_regions(qp, qp.n_vars(), 1e-12);
    std::set<std::vector<int>> oracle_sets;
    for (const testing::OracleRegion& r : oracle.regions) oracle_sets.insert(r.active_set);
    EXPECT_EQ(law_sets(sol), oracle_sets);
    EXPECT_EQ(oracle_sets.size(), regions);
  }
}

}  // namespace
}  // namespace plcbc
