// The combinatorial explorer (MpqpAlgorithm::Combinatorial): its least-distance solver against
// closed forms and CLP, its agreement with the reference explorer on the shipped problems, and
// its determinism across thread counts.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "control/condense.h"
#include "control/problem_yaml.h"
#include "cross_check.h"
#include "mpqp/ldp.h"
#include "mpqp/lp.h"
#include "mpqp/polytope.h"
#include "mpqp/mpqp_solver.h"

namespace plcbc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Ldp, OneHalfSpaceIsTheProjectionOfTheOrigin) {
  // min |u| s.t. a'u <= b with b < 0: u = b a / |a|^2 (projection onto the hyperplane).
  Eigen::MatrixXd M(1, 3);
  M << 1.0, -2.0, 2.0;
  Eigen::VectorXd d(1);
  d << -3.0;
  const ldp::LdpResult r = ldp::solve_ldp(M, d, 1e-12);
  ASSERT_EQ(r.status, ldp::LdpStatus::Optimal);
  const Eigen::VectorXd expected = -3.0 / 9.0 * M.row(0).transpose();
  EXPECT_LE((r.u - expected).cwiseAbs().maxCoeff(), 1e-12);
  // b >= 0: the origin itself.
  d << 0.5;
  EXPECT_LE(ldp::solve_ldp(M, d, 1e-12).u.norm(), 1e-15);
}

TEST(Ldp, CornerAndInfeasible) {
  // u1 >= 1, u2 >= 2 (and a slack row u1 + u2 <= 10): u = (1, 2).
  Eigen::MatrixXd M(3, 2);
  M << -1, 0, 0, -1, 1, 1;
  Eigen::VectorXd d(3);
  d << -1, -2, 10;
  ldp::LdpResult r = ldp::solve_ldp(M, d, 1e-12);
  ASSERT_EQ(r.status, ldp::LdpStatus::Optimal);
  EXPECT_NEAR(r.u[0], 1.0, 1e-12);
  EXPECT_NEAR(r.u[1], 2.0, 1e-12);
  // u1 + u2 <= 2 contradicts u1 >= 1, u2 >= 2.
  d << -1, -2, 2;
  EXPECT_EQ(ldp::solve_ldp(M, d, 1e-12).status, ldp::LdpStatus::Infeasible);
}

TEST(Ldp, RandomPolytopesAgreeWithClp) {
  // Feasibility as CLP decides it (a set whose Chebyshev radius is below 1e-7 is borderline for
  // both solvers' tolerances and skipped); optimality by the projection property: u minimises
  // |u| over the convex set iff u'(v - u) >= 0 for every feasible v (checked at CLP's vertices
  // for random objectives).
  std::mt19937 gen(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  int feasible = 0, infeasible = 0, borderline = 0, vertices = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 5, m = 3 + trial % 17;
    Eigen::MatrixXd M(m, n);
    Eigen::VectorXd d(m);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) M(i, j) = normal(gen);
      M.row(i).normalize();
      d[i] = normal(gen) - 0.3;
    }
    const Eigen::VectorXd free = Eigen::VectorXd::Constant(n, kInf);
    const lp::LpResult clp = lp::solve_lp(Eigen::VectorXd::Zero(n), M, d, -free, free);
    const ldp::LdpResult r = ldp::solve_ldp(M, d, 1e-10);
    if (clp.status == lp::LpStatus::Infeasible) {
      ++infeasible;
      EXPECT_EQ(r.status, ldp::LdpStatus::Infeasible) << "trial " << trial;
      continue;
    }
    ASSERT_EQ(clp.status, lp::LpStatus::Optimal);
    std::size_t n_lps = 0;
    const lp::ChebyshevBall ball = lp::chebyshev_ball(M, d, -free, free, n_lps);
    if (ball.feasible && ball.radius < 1e-7) {
      ++borderline;
      continue;
    }
    ++feasible;
    ASSERT_EQ(r.status, ldp::LdpStatus::Optimal) << "trial " << trial;
    EXPECT_LE((M * r.u - d).maxCoeff(), 1e-10);
    for (int k = 0; k < 5; ++k) {
      Eigen::VectorXd c(n);
      for (int j = 0; j < n; ++j) c[j] = normal(gen);
      Eigen::VectorXd lb = -free, ub = free;
      lb.setConstant(-100.0);  // a vertex even for an unbounded polyhedron
      ub.setConstant(100.0);
      const lp::LpResult v = lp::solve_lp(c, M, d, lb, ub);
      ASSERT_NE(v.status, lp::LpStatus::Error) << "trial " << trial;
      if (v.status != lp::LpStatus::Optimal) continue;  // CLP's tolerance on a thin corner
      ++vertices;
      EXPECT_GE(r.u.dot(v.x - r.u), -1e-8 * (1.0 + v.x.norm())) << "trial " << trial;
    }
  }
  EXPECT_GT(feasible, 20);
  EXPECT_GT(infeasible, 20);
  EXPECT_LE(borderline, 5);
  EXPECT_GT(vertices, 4 * feasible);
}

TEST(Ldp, WorkspaceCarriesNoStateBetweenCalls) {
  // solve_ldp keeps its storage per thread: an LDP gives the same bits whatever was solved
  // before it (other sizes in between) and whether M is a block of a larger matrix or a copy.
  std::mt19937 gen(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto random_ldp = [&](int m, int n, Eigen::MatrixXd& M, Eigen::VectorXd& d) {
    // Feasible (holds x0, |x0| = 2) and, for most rows' draws, away from the origin.
    Eigen::VectorXd x0(n);
    for (int j = 0; j < n; ++j) x0[j] = normal(gen);
    x0 *= 2.0 / x0.norm();
    M.resize(m, n);
    d.resize(m);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) M(i, j) = normal(gen);
      M.row(i).normalize();
      d[i] = M.row(i).dot(x0) + std::abs(normal(gen));
    }
  };
  Eigen::MatrixXd M, other_M;
  Eigen::VectorXd d, other_d;
  random_ldp(25, 4, M, d);
  const ldp::LdpResult first = ldp::solve_ldp(M, d, 1e-10);
  ASSERT_EQ(first.status, ldp::LdpStatus::Optimal);
  ASSERT_GT(first.u.norm(), 0.1);  // not the trivial u = 0
  random_ldp(60, 9, other_M, other_d);
  ldp::solve_ldp(other_M, other_d, 1e-10);
  random_ldp(3, 2, other_M, other_d);
  ldp::solve_ldp(other_M, other_d, 1e-10);
  const ldp::LdpResult again = ldp::solve_ldp(M, d, 1e-10);
  Eigen::MatrixXd taller = Eigen::MatrixXd::Constant(40, 4, 7.0);
  taller.topRows(25) = M;
  const ldp::LdpResult block = ldp::solve_ldp(taller.topRows(25), d, 1e-10);
  for (const ldp::LdpResult* r : {&again, &block}) {
    EXPECT_EQ(r->status, first.status);
    EXPECT_EQ(r->iterations, first.iterations);
    ASSERT_EQ(r->u.size(), first.u.size());
    for (Eigen::Index j = 0; j < first.u.size(); ++j) EXPECT_EQ(r->u[j], first.u[j]) << j;
  }
}

MpQp shipped(const std::string& name) {
  return condense(load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/" + name + ".yaml"));
}

class ShippedConfig : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedConfig, SameRegionsAsTheReference) {
  MpqpSettings s;
  s.algorithm = MpqpAlgorithm::Combinatorial;
  const MpqpSolution sol = testing::solve_cross_checked(shipped(GetParam()), s);
  EXPECT_EQ(sol.info.status, MpqpStatus::Solved);
  EXPECT_GT(sol.info.n_ldps, 0u);
  EXPECT_EQ(sol.info.n_regions, sol.regions.size());
}

// mass_spring_2m_n5 (4,817 regions) and the quadcopter (69,776) are in the bench.
INSTANTIATE_TEST_SUITE_P(Configs, ShippedConfig,
                         ::testing::Values("double_integrator_n5", "double_integrator_n10",
                                           "double_integrator_n15", "mass_spring_2m_n4",
                                           "pendulum_n3", "traffic_n3"));

TEST(Combinatorial, SameRegionsForAnyThreadCount) {
  const MpQp qp = shipped("mass_spring_2m_n4");
  MpqpSettings one, two;
  one.algorithm = two.algorithm = MpqpAlgorithm::Combinatorial;
  one.threads = 1;
  two.threads = 2;
  const MpqpSolution a = solve_mpqp(qp, one), b = solve_mpqp(qp, two);
  ASSERT_EQ(a.regions.size(), b.regions.size());
  for (std::size_t i = 0; i < a.regions.size(); ++i) {
    EXPECT_EQ(a.regions[i].active_set, b.regions[i].active_set);
    EXPECT_EQ(a.regions[i].H, b.regions[i].H);  // bit-identical
    EXPECT_EQ(a.regions[i].F, b.regions[i].F);
  }
  EXPECT_EQ(a.info.n_ldps, b.info.n_ldps);
  EXPECT_EQ(a.info.n_explored, b.info.n_explored);
}

TEST(Combinatorial, AlgorithmNames) {
  EXPECT_EQ(parse_mpqp_algorithm("combinatorial"), MpqpAlgorithm::Combinatorial);
  EXPECT_EQ(parse_mpqp_algorithm("reference"), MpqpAlgorithm::Reference);
  EXPECT_FALSE(parse_mpqp_algorithm("daqp").has_value());
  EXPECT_STREQ(to_string(MpqpAlgorithm::Combinatorial), "combinatorial");
}

}  // namespace
}  // namespace plcbc
