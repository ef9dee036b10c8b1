// Regression: round-off entries (1e-17 next to 0.5) in the condensed quadcopter problem made
// CLP return a wrong optimal basis (Chebyshev radius 0) for the first region, so the solve
// ended `Infeasible` with no region. The quadcopter of configs/quadcopter_n3.yaml with N = 1
// shows it (232 regions).
#include <gtest/gtest.h>

#include <string>

#include "control/condense.h"
#include "control/problem_yaml.h"
#include "cross_check.h"
#include "mpqp/mpqp_solver.h"
#include "mpqp/region_builder.h"
#include "mpqp/scaled_mpqp.h"
#include "sampling_check.h"

namespace plcbc {
namespace {

TEST(MpqpRoundOff, QuadcopterHorizonOneIsSolvedCompletely) {
  MpcProblem p = load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/quadcopter_n3.yaml");
  p.horizon = 1;
  const MpQp qp = condense(p);
  MpqpSettings s;
  s.threads = 1;
  const MpqpSolution sol = testing::solve_cross_checked(qp, s);
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  ASSERT_GT(sol.regions.size(), 1u);
  const testing::SampleReport rep = testing::sample_check(qp, sol, 3000, 11);
  EXPECT_GT(rep.feasible, 0);
  EXPECT_EQ(rep.holes, 0);
  EXPECT_EQ(rep.overlaps, 0);
  EXPECT_EQ(rep.outside, 0);
  EXPECT_LT(rep.max_law_error, 1e-6);
  EXPECT_EQ(testing::missing_active_sets(sol, rep).size(), 0u);
}

// Regression: CLP's initialSolve called the Chebyshev LP of this region (radius 0.038)
// infeasible, so the region was dropped and left a hole (3 of 20,000 samples).
TEST(MpqpRoundOff, ChebyshevLpThatInitialSolveCalledInfeasible) {
  const MpcProblem p =
      load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/mass_spring_2m_n5.yaml");
  const ScaledMpqp sp = scale_mpqp(condense(p));
  const BuildResult b = build_region(sp, {1, 7});
  ASSERT_EQ(b.status, BuildStatus::Ok);
  EXPECT_NEAR(b.region.radius, 0.0382148, 1e-6);
}

}  // namespace
}  // namespace plcbc
