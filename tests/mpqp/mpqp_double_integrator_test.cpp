// The double integrator N = 5 (the classic explicit-MPC example) against the online QP.
#include <gtest/gtest.h>

#include "control/condense.h"
#include "control/mpc_problem.h"
#include "cross_check.h"
#include "mpqp/mpqp_solver.h"
#include "sampling_check.h"

namespace plcbc {
namespace {

MpcProblem double_integrator(int horizon) {
  MpcProblem p;
  p.name = "double_integrator";
  p.A.resize(2, 2);
  p.A << 1, 1, 0, 1;
  p.B.resize(2, 1);
  p.B << 1, 0.5;
  p.c = Eigen::VectorXd::Zero(2);
  p.Q = Eigen::MatrixXd::Identity(2, 2);
  p.R = Eigen::MatrixXd::Identity(1, 1);
  p.horizon = horizon;
  p.terminal = TerminalKind::None;
  p.x_min = -5 * Eigen::VectorXd::Ones(2);
  p.x_max = 5 * Eigen::VectorXd::Ones(2);
  p.u_min = -Eigen::VectorXd::Ones(1);
  p.u_max = Eigen::VectorXd::Ones(1);
  p.theta_min = p.x_min;
  p.theta_max = p.x_max;
  validate(p);
  return p;
}

TEST(MpqpDoubleIntegrator, HorizonFiveMatchesTheOnlineQp) {
  const MpQp qp = condense(double_integrator(5));
  MpqpSettings s;
  s.threads = 1;
  const MpqpSolution sol = testing::solve_cross_checked(qp, s);
  ASSERT_EQ(sol.info.status, MpqpStatus::Solved);
  const testing::SampleReport rep = testing::sample_check(qp, sol, 40000, 5);
  EXPECT_EQ(rep.holes, 0);
  EXPECT_EQ(rep.overlaps, 0);
  EXPECT_EQ(rep.outside, 0);
  EXPECT_LT(rep.max_law_error, 1e-8);
  // Independent count: every optimal active set the online QP meets is a region.
  EXPECT_EQ(testing::missing_active_sets(sol, rep).size(), 0u);
  EXPECT_EQ(sol.regions.size(), rep.qp_active_sets.size())
      << "regions never hit by 40000 samples (or sampled sets missing)";
  std::printf("double integrator N=5: %zu regions, %zu sampled active sets, %zu LPs\n",
              sol.regions.size(), rep.qp_active_sets.size(), sol.info.n_lps);
}

}  // namespace
}  // namespace plcbc
