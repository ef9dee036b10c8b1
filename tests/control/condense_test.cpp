#include "control/condense.h"

#include <gtest/gtest.h>

#include <random>

#include "control/active_set_qp.h"
#include "control/problem_yaml.h"

namespace plcbc {
namespace {

MpcProblem double_integrator(int N, TerminalKind t) {
  return parse_problem(R"(
name: di
A: [[1, 1], [0, 1]]
B: [[1], [0.5]]
Q: [1, 1]
R: 1
horizon: )" + std::to_string(N) +
                       R"(
terminal: )" + (t == TerminalKind::Lqr ? "lqr" : "none") +
                       R"(
x_min: [-5, -5]
x_max: [5, 5]
u_min: [-1]
u_max: [1]
)");
}

// The condensed cost must equal the simulated cost for any x, U.
TEST(Condense, CostMatchesSimulation) {
  for (auto t : {TerminalKind::None, TerminalKind::Lqr}) {
    MpcProblem p = double_integrator(4, t);
    p.c = Eigen::Vector2d(0.1, -0.2);  // exercise the drift term too
    const MpQp qp = condense(p);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd x(2), U(4);
      for (int i = 0; i < 2; ++i) x[i] = 3 * u(rng);
      for (int i = 0; i < 4; ++i) U[i] = u(rng);
      double J = 0;
      Eigen::VectorXd xk = x;
      for (int k = 0; k < 4; ++k) {
        J += xk.dot(p.Q * xk) + U[k] * p.R(0, 0) * U[k];
        xk = p.A * xk + p.B * U.segment(k, 1) + p.c;
      }
      if (t == TerminalKind::Lqr) J += xk.dot(p.P * xk);
      // Terms that depend on x alone cancel in a difference between two input sequences.
      const double Jc = 0.5 * U.dot(qp.H * U) + x.dot(qp.F * U) + qp.f.dot(U);
      Eigen::VectorXd U2 = U * 0.5;
      double J2 = 0;
      xk = x;
      for (int k = 0; k < 4; ++k) {
        J2 += xk.dot(p.Q * xk) + U2[k] * p.R(0, 0) * U2[k];
        xk = p.A * xk + p.B * U2.segment(k, 1) + p.c;
      }
      if (t == TerminalKind::Lqr) J2 += xk.dot(p.P * xk);
      const double Jc2 = 0.5 * U2.dot(qp.H * U2) + x.dot(qp.F * U2) + qp.f.dot(U2);
      EXPECT_NEAR(J - J2, Jc - Jc2, 1e-9);
    }
  }
}

TEST(Condense, YIsTheCostOfZeroInputWithoutDrift) {
  const MpcProblem p = double_integrator(3, TerminalKind::Lqr);
  const MpQp qp = condense(p);
  const Eigen::Vector2d x(1.5, -0.5);
  double J = 0;
  Eigen::VectorXd xk = x;
  for (int k = 0; k < 3; ++k) {
    J += xk.dot(p.Q * xk);
    xk = p.A * xk;
  }
  J += xk.dot(p.P * xk);
  EXPECT_NEAR(0.5 * x.dot(qp.Y * x), J, 1e-9);
}

TEST(Condense, ConstraintsMatchSimulatedBounds) {
  MpcProblem p = double_integrator(3, TerminalKind::None);
  p.c = Eigen::Vector2d(0.05, 0.0);
  const MpQp qp = condense(p);
  ASSERT_EQ(qp.n_constraints(), 2 * 3 + 4 * 3);  // u bounds + x bounds on x_1..x_3
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd x(2), U(3);
    for (int i = 0; i < 2; ++i) x[i] = 5 * u(rng);
    for (int i = 0; i < 3; ++i) U[i] = 1.5 * u(rng);
    const Eigen::VectorXd slack = qp.W + qp.E * x - qp.G * U;  // >= 0 iff constraint holds
    Eigen::VectorXd xk = x;
    for (int r = 0; r < qp.n_constraints(); ++r) {
      const auto o = qp.row_origin[r];
      Eigen::VectorXd s = x;
      for (int k = 0; k < o.step; ++k) s = p.A * s + p.B * U.segment(k, 1) + p.c;
      double expected = 0;
      switch (o.kind) {
        case 0:
          expected = p.u_max[o.component] - U[o.step];
          break;
        case 1:
          expected = U[o.step] - p.u_min[o.component];
          break;
        case 2:
          expected = p.x_max[o.component] - s[o.component];
          break;
        case 3:
          expected = s[o.component] - p.x_min[o.component];
          break;
      }
      EXPECT_NEAR(slack[r], expected, 1e-10) << "row " << r;
    }
  }
}

TEST(Condense, InfiniteBoundsEmitNoRows) {
  MpcProblem p = double_integrator(2, TerminalKind::None);
  p.x_min.setConstant(-std::numeric_limits<double>::infinity());
  p.x_max.setConstant(std::numeric_limits<double>::infinity());
  EXPECT_EQ(condense(p).n_constraints(), 4);
}

// The online MPC drives the double integrator to the origin within the bounds.
TEST(Condense, ClosedLoopOnlineMpcStabilises) {
  const MpcProblem p = double_integrator(5, TerminalKind::Lqr);
  const MpQp qp = condense(p);
  Eigen::VectorXd x(2);
  x << 4, -1;
  for (int t = 0; t < 60; ++t) {
    const QpSolution s = solve_qp(qp.H, qp.F.transpose() * x + qp.f, qp.G, qp.W + qp.E * x);
    ASSERT_EQ(s.status, QpStatus::Optimal) << "t=" << t;
    ASSERT_LE(std::abs(s.z[0]), 1.0 + 1e-9);
    x = p.A * x + p.B * s.z.head(1);
  }
  EXPECT_LT(x.norm(), 1e-3);
}

}  // namespace
}  // namespace plcbc
