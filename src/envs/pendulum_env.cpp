#include "common/tolerances.h"
#include "envs/pendulum_env.h"

#include <cmath>
#include <limits>

#include "control/dare.h"
#include "envs/action_check.h"

namespace plcbc {

namespace {
// numpy's float remainder (npy_divmod): fmod, then shift a non-zero result to the divisor's
// sign; a zero result takes the divisor's sign.
double floored_mod(double a, double b) {
  double mod = std::fmod(a, b);
  if (mod != 0.0) {
    if ((b < 0) != (mod < 0)) mod += b;
  } else {
    mod = std::copysign(0.0, b);
  }
  return mod;
}
// float32 rounding, forced through memory: GCC 12 at -O2/-O3 fuses cos and sin into sincos
// and then stores the double results without the float conversion (seen in the generated
// code of `v << static_cast<float>(std::cos(t)), static_cast<float>(std::sin(t))`).
double to_float32(double v) {
  volatile float f = static_cast<float>(v);
  return f;
}
}  // namespace

double gym_angle_normalize(double x) { return floored_mod(x + M_PI, 2 * M_PI) - M_PI; }

double angle_normalize_half_open(double x) {
  const double a = gym_angle_normalize(x);
  return a >= M_PI ? a - 2 * M_PI : a;
}

PendulumEnv::PendulumEnv(PendulumParams params) : params_(params) {}

Eigen::VectorXd PendulumEnv::reset(std::uint64_t seed) {
  rng_.seed(seed);
  theta_ = rng_.uniform(-M_PI, M_PI);
  thetadot_ = rng_.uniform(-1.0, 1.0);
  steps_ = 0;
  last_violations_ = 0;
  return observation();
}

Eigen::VectorXd PendulumEnv::reset_to(const Eigen::VectorXd& state) {
  check_state(name(), state, 2);
  theta_ = state[0];
  thetadot_ = state[1];
  steps_ = 0;
  last_violations_ = 0;
  return observation();
}

StepResult PendulumEnv::step(const Eigen::VectorXd& action) {
  const double u = checked_clipped_action(name(), action, action_low(), action_high())[0];
  const double th = theta_, thdot = thetadot_;
  const double g = params_.g, m = params_.m, l = params_.l, dt = params_.dt;
  // Same expressions, same order as pendulum.py (every operand float64).
  // x**2 is x*x in numpy (and correctly rounded pow in CPython): one rounding either way.
  const double an = gym_angle_normalize(th);
  const double costs = an * an + 0.1 * (thdot * thdot) + 0.001 * (u * u);
  double newthdot = thdot + (3 * g / (2 * l) * std::sin(th) + 3.0 / (m * (l * l)) * u) * dt;
  // The MPC's |thetadot| <= max_speed holds by the clip; count when the clip had to act.
  last_violations_ = std::fabs(newthdot) > params_.max_speed + tol::kViolation ? 1 : 0;
  newthdot = std::min(std::max(newthdot, -params_.max_speed), params_.max_speed);
  const double newth = th + newthdot * dt;
  theta_ = newth;
  thetadot_ = newthdot;
  ++steps_;
  StepResult r;
  r.observation = observation();
  r.reward = -costs;
  r.terminated = false;
  r.truncated = steps_ >= params_.max_steps;
  return r;
}

Eigen::VectorXd PendulumEnv::observation() const {
  Eigen::VectorXd o(3);
  o << to_float32(std::cos(theta_)), to_float32(std::sin(theta_)), to_float32(thetadot_);
  return o;
}

Eigen::VectorXd PendulumEnv::observation_low() const { return -observation_high(); }
Eigen::VectorXd PendulumEnv::observation_high() const {
  Eigen::VectorXd h(3);
  h << 1.0, 1.0, to_float32(params_.max_speed);
  return h;
}
Eigen::VectorXd PendulumEnv::action_low() const {
  return Eigen::VectorXd::Constant(1, -params_.max_torque);
}
Eigen::VectorXd PendulumEnv::action_high() const {
  return Eigen::VectorXd::Constant(1, params_.max_torque);
}

Eigen::VectorXd PendulumEnv::state() const { return Eigen::Vector2d(theta_, thetadot_); }

Eigen::VectorXd PendulumEnv::mpc_parameter() const {
  return Eigen::Vector2d(angle_normalize_half_open(theta_), thetadot_);
}

MpcProblem PendulumEnv::mpc_problem() const {
  // The semi-implicit Euler step linearised at theta = 0 (sin th ~ th), with
  // a = 3g/(2l) and b = 3/(m l^2):
  //   thdot+ = thdot + (a th + b u) dt,   th+ = th + thdot+ dt
  // => A = [[1 + a dt^2, dt], [a dt, 1]], B = [[b dt^2], [b dt]]  (a = 15, b = 3 by default).
  const double dt = params_.dt;
  const double a = 3 * params_.g / (2 * params_.l);
  const double b = 3.0 / (params_.m * params_.l * params_.l);
  MpcProblem p;
  p.name = "pendulum_n3";
  p.A.resize(2, 2);
  p.A << 1 + a * dt * dt, dt, a * dt, 1;
  p.B.resize(2, 1);
  p.B << b * dt * dt, b * dt;
  p.c = Eigen::VectorXd::Zero(2);
  // The engine's stage cost x'Qx + u'Ru is exactly the reward's cost (without the minus).
  p.Q = Eigen::Vector2d(1.0, 0.1).asDiagonal();
  p.R = Eigen::MatrixXd::Constant(1, 1, 0.001);
  p.horizon = 3;
  p.terminal = TerminalKind::Lqr;
  p.P = solve_dare(p.A, p.B, p.Q, p.R).P;
  const double inf = std::numeric_limits<double>::infinity();
  // The angle is not bounded in the predictions (it is normalised before the law); the speed is.
  p.x_min = Eigen::Vector2d(-inf, -params_.max_speed);
  p.x_max = Eigen::Vector2d(inf, params_.max_speed);
  p.u_min = action_low();
  p.u_max = action_high();
  p.theta_min = Eigen::Vector2d(-M_PI, -params_.max_speed);
  p.theta_max = Eigen::Vector2d(M_PI, params_.max_speed);
  return p;
}

}  // namespace plcbc
