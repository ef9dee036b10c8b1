#include "common/tolerances.h"
#include "envs/quadcopter_env.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/errors.h"
#include "envs/action_check.h"

namespace plcbc {

namespace {
Eigen::MatrixXd tracking_weight() {
  Eigen::VectorXd q(12);
  q << 0, 0, 10, 10, 10, 10, 0, 0, 0, 5, 5, 5;  // reference/quadcopter.md (OSQP example)
  return q.asDiagonal();
}
}  // namespace

QuadcopterEnv::QuadcopterEnv(QuadcopterParams params)
    : params_(std::move(params)),
      model_(quadcopter_model()),
      plant_(quadcopter_plant(model_, params_.mass_error)),
      Q_(tracking_weight()),
      R_(0.1 * Eigen::MatrixXd::Identity(4, 4)),
      x_(Eigen::VectorXd::Zero(12)) {
  if (params_.waypoints.empty()) throw InputError("quadcopter: the reference needs a waypoint");
  if (params_.segment_steps < 1) throw InputError("quadcopter: segment_steps must be >= 1");
}

Eigen::VectorXd QuadcopterEnv::reference(int k) const {
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(k / params_.segment_steps),
                                              params_.waypoints.size() - 1);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(12);
  r[quad::kX] = params_.waypoints[i][0];
  r[quad::kY] = params_.waypoints[i][1];
  r[quad::kZ] = params_.waypoints[i][2];
  return r;
}

Eigen::VectorXd QuadcopterEnv::reset(std::uint64_t seed) {
  rng_.seed(seed);
  x_ = Eigen::VectorXd::Zero(12);
  const double p = params_.initial_position_spread, a = params_.initial_angle_spread;
  for (int i : {quad::kTheta, quad::kPhi, quad::kPsi}) x_[i] = rng_.uniform(-a, a);
  for (int i : {quad::kX, quad::kY, quad::kZ}) x_[i] = rng_.uniform(-p, p);
  steps_ = 0;
  last_violations_ = 0;
  return mpc_parameter();
}

Eigen::VectorXd QuadcopterEnv::reset_to(const Eigen::VectorXd& state) {
  check_state(name(), state, 12);
  x_ = state;
  steps_ = 0;
  last_violations_ = 0;
  return mpc_parameter();
}

bool QuadcopterEnv::crashed(const Eigen::VectorXd& error) const {
  const bool tilted = params_.crash_tilt > 0 && (std::fabs(x_[quad::kTheta]) > params_.crash_tilt ||
                                                 std::fabs(x_[quad::kPhi]) > params_.crash_tilt);
  bool lost = false;
  if (params_.crash_error > 0)
    for (int i : {quad::kX, quad::kY, quad::kZ})
      lost = lost || std::fabs(error[i]) > params_.crash_error;
  return tilted || lost || !x_.allFinite();
}

StepResult QuadcopterEnv::step(const Eigen::VectorXd& action) {
  const Eigen::VectorXd u = checked_clipped_action(name(), action, action_low(), action_high());
  const Eigen::VectorXd e = mpc_parameter();
  const double cost = e.dot(Q_ * e) + u.dot(R_ * u);
  x_ = plant_.A * x_ + plant_.B * u + plant_.c;
  ++steps_;
  last_violations_ = 0;
  for (int i : {quad::kTheta, quad::kPhi}) {
    if (std::fabs(x_[i]) > params_.max_tilt + tol::kViolation) ++last_violations_;
  }
  StepResult r;
  r.observation = mpc_parameter();
  r.reward = -cost;
  r.terminated = crashed(r.observation);
  if (r.terminated) r.reward -= params_.crash_step_cost * (params_.max_steps - steps_);
  r.truncated = !r.terminated && steps_ >= params_.max_steps;
  return r;
}

Eigen::VectorXd QuadcopterEnv::observation_low() const {
  return Eigen::VectorXd::Constant(12, -std::numeric_limits<double>::infinity());
}
Eigen::VectorXd QuadcopterEnv::observation_high() const {
  return Eigen::VectorXd::Constant(12, std::numeric_limits<double>::infinity());
}
Eigen::VectorXd QuadcopterEnv::action_low() const {
  return Eigen::VectorXd::Constant(4, model_.u_min);
}
Eigen::VectorXd QuadcopterEnv::action_high() const {
  return Eigen::VectorXd::Constant(4, model_.u_max);
}

std::vector<std::string> QuadcopterEnv::state_names() const {
  return {"theta", "phi", "psi", "x", "y", "z", "dtheta", "dphi", "dpsi", "dx", "dy", "dz"};
}

Eigen::VectorXd QuadcopterEnv::info() const {
  const Eigen::VectorXd r = reference(steps_);
  return Eigen::Vector3d(r[quad::kX], r[quad::kY], r[quad::kZ]);
}

MpcProblem QuadcopterEnv::mpc_problem() const {
  // Error coordinates: e = x - r with r a hover point, so e+ = A e + B u (nominal model, m0).
  const double inf = std::numeric_limits<double>::infinity();
  MpcProblem p;
  p.name = "quadcopter_n3";
  p.A = model_.A;
  p.B = model_.B;
  p.c = Eigen::VectorXd::Zero(12);
  p.Q = Q_;
  p.R = R_;
  p.horizon = 3;
  p.terminal = TerminalKind::Matrix;
  p.P = Q_;
  // The reference attitude is 0, so the attitude bounds are bounds on the error states.
  p.x_min = Eigen::VectorXd::Constant(12, -inf);
  p.x_max = Eigen::VectorXd::Constant(12, inf);
  for (int i : {quad::kTheta, quad::kPhi}) {
    p.x_min[i] = -params_.max_tilt;
    p.x_max[i] = params_.max_tilt;
  }
  p.u_min = action_low();
  p.u_max = action_high();
  p.theta_max = Eigen::VectorXd::Constant(12, 1.0);
  p.theta_max[quad::kTheta] = p.theta_max[quad::kPhi] = params_.max_tilt;
  p.theta_max[quad::kPsi] = 0.5;
  p.theta_min = -p.theta_max;
  return p;
}

}  // namespace plcbc
