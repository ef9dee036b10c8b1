#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"
#include "control/dare.h"
#include "envs/pendulum_env.h"

namespace plcbc {
namespace {

// One transition as Gymnasium's pendulum.py computes it, evaluated in Python/numpy 1.24 and
// printed as hex floats:
//   u = np.clip(u, -2, 2); costs = angle_normalize(th)**2 + .1*thdot**2 + .001*u**2
//   newthdot = np.clip(thdot + (3*g/(2*l)*sin(th) + 3./(m*l**2)*u)*dt, -8, 8)
//   newth = th + newthdot*dt; obs = np.array([cos(newth), sin(newth), newthdot], np.float32)
// sin and cos are libm's (math.sin/math.cos): numpy's np.sin can use its own SIMD kernels on
// AVX-512 machines, which differ from libm by up to 1 ulp, so bit equality is with libm.
struct Golden {
  double reward, theta, thetadot, cos_th, sin_th, obs_thdot;
};

void expect_golden(double th0, double thdot0, const std::vector<double>& actions,
                   const std::vector<Golden>& golden) {
  PendulumEnv env;
  env.reset_to(Eigen::Vector2d(th0, thdot0));
  for (std::size_t k = 0; k < actions.size(); ++k) {
    const StepResult r = env.step(Eigen::VectorXd::Constant(1, actions[k]));
    SCOPED_TRACE("step " + std::to_string(k));
    EXPECT_EQ(r.reward, golden[k].reward);
    EXPECT_EQ(env.state()[0], golden[k].theta);
    EXPECT_EQ(env.state()[1], golden[k].thetadot);
    EXPECT_EQ(r.observation[0], golden[k].cos_th);
    EXPECT_EQ(r.observation[1], golden[k].sin_th);
    EXPECT_EQ(r.observation[2], golden[k].obs_thdot);
  }
}

TEST(Pendulum, MatchesNumpyGoldenBitForBit) {
  // From (2.5, -1.25) with torques 1.5, -3 (clipped to -2), 0.25, 2, -0.75.
  expect_golden(2.5, -1.25, {1.5, -3.0, 0.25, 2.0, -0.75},
                {{-0x1.9a24dd2f1a9fcp+2, 0x1.3c500ae5e968ap+1, -0x1.26fc98270f4c8p-1,
                  -0x1.9130840000000p-1, 0x1.3e1af60000000p-1, -0x1.26fc980000000p-1},
                 {-0x1.89371896d6c0bp+2, 0x1.39b0049379c6fp+1, -0x1.a403f385c5096p-2,
                  -0x1.8a94ea0000000p-1, 0x1.4644020000000p-1, -0x1.a403f40000000p-2},
                 {-0x1.81748f8b6da57p+2, 0x1.3a5c788334015p+1, 0x1.af21d75191e80p-4,
                  -0x1.8c4b160000000p-1, 0x1.442f3c0000000p-1, 0x1.af21d80000000p-4},
                 {-0x1.825aa91fc7ee6p+2, 0x1.3ffe7c8a67449p+1, 0x1.c2a1424005050p-1,
                  -0x1.9a2be00000000p-1, 0x1.326fca0000000p-1, 0x1.c2a1420000000p-1},
                 {-0x1.94fa9a5f42654p+2, 0x1.47c7a158d87e7p+1, 0x1.376dc041b10a1p+0,
                  -0x1.ac0a680000000p-1, 0x1.18efb20000000p-1, 0x1.376dc00000000p+0}});
}

TEST(Pendulum, GoldenSpeedClip) {
  // From (0.3, 7.9): the speed clip at 8 acts every step.
  expect_golden(0.3, 7.9, {2.0, 2.0, -0.5},
                {{-0x1.9570a3d70a3d7p+2, 0x1.6666666666666p-1, 0x1.0000000000000p+3,
                  0x1.8799660000000p-1, 0x1.49d6e60000000p-1, 0x1.0000000000000p+3},
                 {-0x1.b9374bc6a7efap+2, 0x1.199999999999ap+0, 0x1.0000000000000p+3,
                  0x1.d07b800000000p-2, 0x1.c84c540000000p-1, 0x1.0000000000000p+3},
                 {-0x1.e70e560418937p+2, 0x1.8000000000000p+0, 0x1.0000000000000p+3,
                  0x1.21bd540000000p-4, 0x1.feb7aa0000000p-1, 0x1.0000000000000p+3}});
}

TEST(Pendulum, GoldenUnnormalisedAngle) {
  // From (-7, 0): the reward normalises the angle, the state keeps it unwrapped.
  expect_golden(-7.0, 0.0, {0.0, 1.0},
                {{-0x1.0713d91bdbcfbp-1, -0x1.c193a70e94fa6p+2, -0x1.f890d23a38f0dp-2,
                  0x1.7998260000000p-1, -0x1.59c8b00000000p-1, -0x1.f890d20000000p-2},
                 {-0x1.266a50d482daap-1, -0x1.c44b5da7d94d4p+2, -0x1.b2d21fcab3c92p-1,
                  0x1.6a934a0000000p-1, -0x1.69804e0000000p-1, -0x1.b2d2200000000p-1}});
}

TEST(Pendulum, StepFollowsTheFormulasInOrder) {
  // The same transition written out here from reference/pendulum-v1.md.
  PendulumEnv env;
  const double th = 1.0, thdot = -0.5, u = 0.7;
  env.reset_to(Eigen::Vector2d(th, thdot));
  const StepResult r = env.step(Eigen::VectorXd::Constant(1, u));
  const double an = std::fmod(th + M_PI, 2 * M_PI) - M_PI;  // positive operand: fmod = floored mod
  const double cost = an * an + 0.1 * (thdot * thdot) + 0.001 * (u * u);
  const double newthdot =
      thdot + (3 * 10.0 / (2 * 1.0) * std::sin(th) + 3.0 / (1.0 * 1.0) * u) * 0.05;
  EXPECT_EQ(r.reward, -cost);
  EXPECT_EQ(env.state()[1], newthdot);
  EXPECT_EQ(env.state()[0], th + newthdot * 0.05);
  EXPECT_EQ(r.observation[0],
            static_cast<double>(static_cast<float>(std::cos(th + newthdot * 0.05))));
}

TEST(Pendulum, AngleNormalisation) {
  EXPECT_EQ(gym_angle_normalize(M_PI), -M_PI);  // (2 pi mod 2 pi) - pi
  EXPECT_EQ(gym_angle_normalize(-M_PI), -M_PI);
  EXPECT_EQ(gym_angle_normalize(0.0), 0.0);
  EXPECT_NEAR(gym_angle_normalize(3 * M_PI / 2), -M_PI / 2, 1e-15);
  EXPECT_NEAR(gym_angle_normalize(-3 * M_PI / 2), M_PI / 2, 1e-15);
  EXPECT_NEAR(gym_angle_normalize(7.0), 7.0 - 2 * M_PI, 1e-15);
  // A hair below -pi: x + pi is a tiny negative number, the floored mod rounds to 2 pi, so
  // Gymnasium's formula returns +pi; the MPC parameter folds it into [-pi, pi).
  const double below = std::nextafter(-M_PI, -4.0);
  EXPECT_EQ(gym_angle_normalize(below), M_PI);
  EXPECT_EQ(angle_normalize_half_open(below), -M_PI);
  for (double x = -20.0; x <= 20.0; x += 0.37) {
    const double a = angle_normalize_half_open(x);
    EXPECT_GE(a, -M_PI);
    EXPECT_LT(a, M_PI);
    EXPECT_NEAR(std::remainder(a - x, 2 * M_PI), 0.0, 1e-12);
  }
  PendulumEnv env;
  env.reset_to(Eigen::Vector2d(M_PI, 1.0));
  EXPECT_EQ(env.mpc_parameter()[0], -M_PI);
  EXPECT_EQ(env.mpc_parameter()[1], 1.0);
  EXPECT_EQ(env.state()[0], M_PI);  // the true state is not normalised
}

TEST(Pendulum, ClipsTorqueAndRejectsBadActions) {
  PendulumEnv a, b;
  a.reset_to(Eigen::Vector2d(0.4, 0.1));
  b.reset_to(Eigen::Vector2d(0.4, 0.1));
  const StepResult ra = a.step(Eigen::VectorXd::Constant(1, 50.0));
  const StepResult rb = b.step(Eigen::VectorXd::Constant(1, 2.0));
  EXPECT_EQ(ra.reward, rb.reward);
  EXPECT_EQ(a.state(), b.state());
  a.step(Eigen::VectorXd::Constant(1, -INFINITY));  // infinite values are clipped too
  EXPECT_THROW(a.step(Eigen::VectorXd::Constant(1, NAN)), InputError);
  EXPECT_THROW(a.step(Eigen::VectorXd::Zero(2)), InputError);
  EXPECT_THROW(a.step(Eigen::VectorXd(0)), InputError);
  EXPECT_THROW(a.reset_to(Eigen::Vector3d(0, 0, 0)), InputError);
  EXPECT_THROW(a.reset_to(Eigen::Vector2d(NAN, 0)), InputError);
}

TEST(Pendulum, SeedingAndTruncation) {
  PendulumEnv a, b;
  const Eigen::VectorXd oa = a.reset(42), ob = b.reset(42);
  EXPECT_EQ(oa, ob);
  EXPECT_GE(a.state()[0], -M_PI);
  EXPECT_LT(a.state()[0], M_PI);
  EXPECT_LE(std::fabs(a.state()[1]), 1.0);
  EXPECT_NE(PendulumEnv().reset(43), oa);
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, std::sin(0.1 * k) * 2.5);
    const StepResult ra = a.step(u), rb = b.step(u);
    ASSERT_EQ(ra.observation, rb.observation);
    ASSERT_EQ(ra.reward, rb.reward);
    EXPECT_FALSE(ra.terminated);
    EXPECT_EQ(ra.truncated, k == 199);
    EXPECT_LE(ra.reward, 0.0);
    EXPECT_GE(ra.reward, -16.2736044);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(ra.observation[i], a.observation_high()[i]);
      EXPECT_GE(ra.observation[i], a.observation_low()[i]);
      EXPECT_EQ(ra.observation[i], static_cast<double>(static_cast<float>(ra.observation[i])));
    }
  }
  // A reset restarts the same episode.
  EXPECT_EQ(a.reset(42), oa);
}

TEST(Pendulum, MpcModelIsTheLinearisedStep) {
  PendulumEnv env;
  const MpcProblem p = env.mpc_problem();
  EXPECT_NO_THROW(validate(p));
  const double dt = 0.05;
  EXPECT_DOUBLE_EQ(p.A(0, 0), 1 + 15 * dt * dt);
  EXPECT_DOUBLE_EQ(p.A(0, 1), dt);
  EXPECT_DOUBLE_EQ(p.A(1, 0), 15 * dt);
  EXPECT_DOUBLE_EQ(p.A(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(p.B(0, 0), 3 * dt * dt);
  EXPECT_DOUBLE_EQ(p.B(1, 0), 3 * dt);
  // Near the upright the exact step agrees with the model to second order.
  const double h = 1e-4;
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(h, 0, 0), Eigen::Vector3d(0, h, 0),
                                   Eigen::Vector3d(0, 0, h), Eigen::Vector3d(h, -h, h)}) {
    env.reset_to(d.head<2>());
    env.step(Eigen::VectorXd::Constant(1, d[2]));
    const Eigen::Vector2d lin = p.A * d.head<2>() + p.B * d[2];
    EXPECT_LT((env.state() - lin).norm(), 1e-10);
  }
  // Stage cost = reward cost; LQR terminal = the DARE solution.
  EXPECT_EQ(p.Q(0, 0), 1.0);
  EXPECT_EQ(p.Q(1, 1), 0.1);
  EXPECT_EQ(p.R(0, 0), 0.001);
  EXPECT_EQ(p.horizon, 3);
  EXPECT_EQ(p.terminal, TerminalKind::Lqr);
  EXPECT_LT((p.P - solve_dare(p.A, p.B, p.Q, p.R).P).norm(), 1e-9);
  EXPECT_EQ(p.u_max[0], 2.0);
  EXPECT_EQ(p.x_max[1], 8.0);
  EXPECT_EQ(p.theta_max[0], M_PI);
}

}  // namespace
}  // namespace plcbc
