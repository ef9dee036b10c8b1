#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"
#include "common/tolerances.h"
#include "control/safety_filter.h"
#include "envs/quadcopter_env.h"
#include "envs/safe_action.h"

#include <random>

namespace plcbc {
namespace {

Eigen::VectorXd some_state() {
  Eigen::VectorXd x(12);
  x << 0.1, -0.05, 0.2, 0.3, -0.4, 0.5, 0.01, -0.02, 0.03, 0.2, -0.1, 0.05;
  return x;
}

TEST(Quadcopter, NominalPlantIsTheModel) {
  QuadcopterEnv env;
  const MpcProblem p = env.mpc_problem();
  const Eigen::VectorXd x = some_state();
  const Eigen::Vector4d u(0.3, -0.2, 1.0, 0.1);
  env.reset_to(x);
  env.step(u);
  EXPECT_LT((env.state() - (p.A * x + p.B * u)).norm(), 1e-15);
  // Spot values of the reference matrices (1-based A(4,1), A(12,12), b8 in B(12,1)).
  EXPECT_EQ(p.A(3, 0), 0.048796904784020358);
  EXPECT_EQ(p.A(11, 11), 0.98458010745875779);
  EXPECT_EQ(p.B(11, 0), 0.21071389727087173);
  EXPECT_EQ(p.B(0, 1), -0.072557889088606692);
}

TEST(Quadcopter, ErrorDynamicsBetweenWaypointSwitches) {
  QuadcopterParams no_crash;  // these inputs tip it over: test the dynamics, not the crash rule
  no_crash.crash_tilt = 0.0;
  no_crash.crash_error = 0.0;
  QuadcopterEnv env(no_crash);
  const MpcProblem p = env.mpc_problem();
  env.reset(3);
  for (int k = 0; k < 39; ++k) {  // inside the first 40-step segment
    const Eigen::VectorXd e = env.mpc_parameter();
    const Eigen::Vector4d u(0.1 * std::sin(k), 0.2, -0.1, 0.05 * k / 40.0);
    const StepResult r = env.step(u);
    ASSERT_LT((r.observation - (p.A * e + p.B * u)).norm(), 1e-12);
    EXPECT_NEAR(r.reward, -(e.dot(p.Q * e) + u.dot(p.R * u)), 1e-12);
  }
  // Hover references are equilibria: A r = r with u = 0.
  for (int k : {0, 40, 80, 120, 160, 199}) {
    const Eigen::VectorXd r = env.reference(k);
    EXPECT_LT((p.A * r - r).norm(), 1e-15);
  }
}

TEST(Quadcopter, MassErrorChangesOnlyTheVerticalDynamics) {
  const QuadcopterModel m = quadcopter_model();
  const QuadcopterPlant nominal = quadcopter_plant(m, 0.0);
  EXPECT_EQ(nominal.c.norm(), 0.0);
  for (double eps : {0.1, 0.4}) {
    const QuadcopterPlant p = quadcopter_plant(m, eps);
    const double rho = 1.0 / (1.0 - eps);
    EXPECT_EQ(p.A, m.A);
    for (int i = 0; i < 12; ++i) {
      const double scale = (i == quad::kZ || i == quad::kDZ) ? rho : 1.0;
      EXPECT_LT((p.B.row(i) - scale * m.B.row(i)).norm(), 1e-15) << "row " << i;
      if (i != quad::kZ && i != quad::kDZ) EXPECT_EQ(p.c[i], 0.0);
    }
    // The constant acceleration a = g (rho - 1) with drag, integrated finely from rest, gives c.
    const double a = 9.81 * (rho - 1.0);
    const double delta = -std::log(m.A(quad::kDZ, quad::kDZ)) / m.Ts;
    double z = 0, v = 0;
    const int n = 100000;
    const double h = m.Ts / n;
    for (int s = 0; s < n; ++s) {  // midpoint rule on dz = v, dv = a - delta v
      const double vm = v + 0.5 * h * (a - delta * v);
      z += h * vm;
      v += h * (a - delta * vm);
    }
    EXPECT_NEAR(p.c[quad::kDZ], v, 1e-9);
    EXPECT_NEAR(p.c[quad::kZ], z, 1e-9);
    EXPECT_GT(p.c[quad::kDZ], 0.0);  // a lighter craft climbs at hover thrust
  }
  EXPECT_THROW(quadcopter_plant(m, -0.1), InputError);
  EXPECT_THROW(quadcopter_plant(m, 1.0), InputError);
  EXPECT_THROW(quadcopter_plant(m, NAN), InputError);
}

TEST(Quadcopter, MassErrorChangesThePlantNotTheMpc) {
  QuadcopterParams light;
  light.mass_error = 0.4;
  QuadcopterEnv a, b(light);
  const MpcProblem pa = a.mpc_problem(), pb = b.mpc_problem();
  EXPECT_EQ(pa.A, pb.A);
  EXPECT_EQ(pa.B, pb.B);
  const Eigen::VectorXd x = some_state();
  a.reset_to(x);
  b.reset_to(x);
  const Eigen::Vector4d u = Eigen::Vector4d::Constant(0.5);
  a.step(u);
  b.step(u);
  Eigen::VectorXd d = b.state() - a.state();
  EXPECT_GT(d[quad::kDZ], 0.0);
  EXPECT_GT(d[quad::kZ], 0.0);
  d[quad::kZ] = d[quad::kDZ] = 0;
  EXPECT_EQ(d.norm(), 0.0);
}

TEST(Quadcopter, BoundsSeedingAndBadActions) {
  QuadcopterEnv a, b;
  EXPECT_EQ(a.reset(7), b.reset(7));
  EXPECT_NE(QuadcopterEnv().reset(8), a.mpc_parameter());
  EXPECT_EQ(a.action_low(), Eigen::Vector4d::Constant(-0.9916));
  EXPECT_EQ(a.action_high(), Eigen::Vector4d::Constant(2.4084));
  QuadcopterEnv c = a;
  const StepResult big = a.step(Eigen::Vector4d(9, -9, 2.4084, 0));
  const StepResult clipped = c.step(Eigen::Vector4d(2.4084, -0.9916, 2.4084, 0));
  EXPECT_EQ(big.observation, clipped.observation);
  EXPECT_EQ(big.reward, clipped.reward);
  EXPECT_THROW(a.step(Eigen::Vector4d(0, NAN, 0, 0)), InputError);
  EXPECT_THROW(a.step(Eigen::Vector3d(0, 0, 0)), InputError);
  // Open loop (u = 0) the initial tilt drifts it more than 5 m away: lost, terminated. Without
  // the crash rule it runs to the time limit.
  QuadcopterParams no_crash;
  no_crash.crash_tilt = 0.0;
  no_crash.crash_error = 0.0;
  QuadcopterEnv d(no_crash);
  d.reset(7);
  for (int k = 0; k < 200; ++k) {
    const StepResult r = d.step(Eigen::Vector4d::Zero());
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(r.truncated, k == 199);
  }
  bool lost = false;
  for (int k = 0; k < 200 && !lost; ++k) lost = b.step(Eigen::Vector4d::Zero()).terminated;
  EXPECT_TRUE(lost);
}

TEST(Quadcopter, CountsAttitudeViolations) {
  QuadcopterEnv env;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(12);
  x[quad::kTheta] = 0.6;  // > pi/6 = 0.5236
  x[quad::kPhi] = -0.6;
  env.reset_to(x);
  env.step(Eigen::Vector4d::Zero());
  EXPECT_EQ(env.last_step_violations(), 2);
  env.reset_to(Eigen::VectorXd::Zero(12));
  env.step(Eigen::Vector4d::Zero());
  EXPECT_EQ(env.last_step_violations(), 0);
}

TEST(Quadcopter, MpcProblem) {
  const MpcProblem p = QuadcopterEnv().mpc_problem();
  EXPECT_NO_THROW(validate(p));
  EXPECT_EQ(p.horizon, 3);
  EXPECT_EQ(p.terminal, TerminalKind::Matrix);
  EXPECT_EQ(p.P, p.Q);
  EXPECT_EQ(p.Q(2, 2), 10.0);
  EXPECT_EQ(p.Q(9, 9), 5.0);
  EXPECT_EQ(p.Q(0, 0), 0.0);
  EXPECT_EQ(p.R, 0.1 * Eigen::MatrixXd::Identity(4, 4));
  EXPECT_NEAR(p.x_max[quad::kTheta], M_PI / 6, 1e-15);
  EXPECT_TRUE(std::isinf(p.x_max[quad::kZ]));
  EXPECT_EQ(p.theta_max[quad::kPsi], 0.5);
  EXPECT_EQ(p.theta_min[quad::kX], -1.0);
}

}  // namespace
}  // namespace plcbc

namespace plcbc {
namespace {

TEST(Quadcopter, CrashTerminatesWithAPenaltyForTheStepsLeft) {
  QuadcopterParams p;
  QuadcopterEnv env(p);
  env.reset(1);
  // Full thrust on two opposite rotors, none on the others: the attitude runs away.
  Eigen::VectorXd u(4);
  u << 2.4084, -0.9916, 2.4084, -0.9916;
  double ret = 0.0;
  int steps = 0;
  StepResult r;
  do {
    r = env.step(u);
    ret += r.reward;
    ++steps;
  } while (!r.terminated && !r.truncated);
  ASSERT_TRUE(r.terminated) << "the quadcopter should crash within " << p.max_steps << " steps";
  EXPECT_FALSE(r.truncated);
  EXPECT_LT(steps, p.max_steps);
  EXPECT_TRUE(std::isfinite(ret));
  // Crashing costs at least crash_step_cost for every step left.
  EXPECT_LE(r.reward, -p.crash_step_cost * (p.max_steps - steps));

  // Disabled crash tests: the same actions run to the time limit.
  QuadcopterParams off = p;
  off.crash_tilt = 0.0;
  off.crash_error = 0.0;
  QuadcopterEnv free_env(off);
  free_env.reset(1);
  int n = 0;
  do {
    r = free_env.step(u);
    ++n;
  } while (!r.terminated && !r.truncated);
  EXPECT_TRUE(r.truncated);
  EXPECT_EQ(n, p.max_steps);
}

}  // namespace

// The filter's promise on the nominal quadcopter, whose plant is the MPC's model: an action it
// accepts or projects keeps the MPC's attitude bound |theta|, |phi| <= pi/6 at the next state
// (the condensed constraints of step 1 hold). Random actions over the whole input box, from the
// states they lead to.
TEST(Quadcopter, FilteredActionsKeepTheAttitudeBound) {
  QuadcopterParams no_crash;
  no_crash.crash_tilt = 0.0;
  no_crash.crash_error = 0.0;
  QuadcopterEnv env(no_crash);
  const SafetyFilter filter(env.mpc_problem());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::VectorXd lo = env.action_low(), hi = env.action_high();
  int kept = 0, outside = 0;
  for (int episode = 0; episode < 20; ++episode) {
    env.reset(episode);
    for (int t = 0; t < 100; ++t) {
      Eigen::VectorXd a(4);
      for (int j = 0; j < 4; ++j) a[j] = lo[j] + (hi[j] - lo[j]) * unit(rng);
      FilterOutcome what = FilterOutcome::Accepted;
      const Eigen::VectorXd applied = filtered_action(filter, env, a, &what);
      env.step(applied);
      if (what == FilterOutcome::Outside) {
        ++outside;
        continue;
      }
      ++kept;
      // On the bound up to round-off, which the violation count forgives (tol::kViolation).
      EXPECT_LE(std::fabs(env.state()[quad::kTheta]), no_crash.max_tilt + tol::kViolation)
          << "episode " << episode << " step " << t;
      EXPECT_LE(std::fabs(env.state()[quad::kPhi]), no_crash.max_tilt + tol::kViolation)
          << "episode " << episode << " step " << t;
      EXPECT_EQ(env.last_step_violations(), 0) << "episode " << episode << " step " << t;
    }
  }
  EXPECT_GT(kept, 1000);
  EXPECT_EQ(outside, 0) << "the filter keeps the state in the MPC's feasible set";
}

}  // namespace plcbc
