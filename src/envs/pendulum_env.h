#pragma once
#include "envs/env.h"
#include "envs/seeded_rng.h"

namespace plcbc {

/// Constants of Gymnasium Pendulum-v1 (gymnasium/envs/classic_control/pendulum.py).
struct PendulumParams {
  double max_speed = 8.0;   // |thetadot| clip, rad/s
  double max_torque = 2.0;  // |u| clip, N m
  double dt = 0.05;         // s
  double g = 10.0;          // m/s^2
  double m = 1.0;           // kg
  double l = 1.0;           // m
  int max_steps = 200;      // TimeLimit truncation
};

/// Gymnasium's angle_normalize: ((x + pi) mod 2 pi) - pi with numpy's floored modulo. The result
/// is in [-pi, pi], and can be exactly +pi when x + pi is a tiny negative number (rounding).
double gym_angle_normalize(double x);
/// The same, folded into [-pi, pi) (the MPC parameter: +pi maps to -pi).
double angle_normalize_half_open(double x);

/// Gymnasium Pendulum-v1, exactly: float64 state (theta, thetadot), float32 observation
/// [cos, sin, thetadot] (stored as doubles holding float32 values), the same order of
/// operations in step(), reward = -(angle_normalize(th)^2 + 0.1 thdot^2 + 0.001 u^2) on the
/// state before the update. Out-of-range torques are clipped to [-2, 2]; NaN is rejected.
/// Never terminates; truncated after 200 steps. reset(seed): th ~ U(-pi, pi), thdot ~ U(-1, 1)
/// from SeededRng (not numpy's generator: same dynamics, different draws).
/// MPC: the step linearised at the upright (see mpc_problem()).
class PendulumEnv : public Env {
 public:
  explicit PendulumEnv(PendulumParams params = {});

  std::string name() const override { return "pendulum"; }
  Eigen::VectorXd reset(std::uint64_t seed) override;
  Eigen::VectorXd reset_to(const Eigen::VectorXd& state) override;
  StepResult step(const Eigen::VectorXd& action) override;

  Eigen::VectorXd observation_low() const override;
  Eigen::VectorXd observation_high() const override;
  Eigen::VectorXd action_low() const override;
  Eigen::VectorXd action_high() const override;
  int max_steps() const override { return params_.max_steps; }

  Eigen::VectorXd state() const override;
  Eigen::VectorXd mpc_parameter() const override;
  Eigen::VectorXd action_from_mpc(const Eigen::VectorXd& u0) const override { return u0; }
  Eigen::VectorXd action_to_mpc(const Eigen::VectorXd& a) const override { return a; }
  MpcProblem mpc_problem() const override;
  int last_step_violations() const override { return last_violations_; }
  std::unique_ptr<Env> clone() const override { return std::make_unique<PendulumEnv>(*this); }

  std::vector<std::string> state_names() const override { return {"theta", "thetadot"}; }
  std::vector<std::string> action_names() const override { return {"action"}; }

  const PendulumParams& params() const { return params_; }

 private:
  Eigen::VectorXd observation() const;

  PendulumParams params_;
  SeededRng rng_;
  double theta_ = 0.0, thetadot_ = 0.0;
  int steps_ = 0;
  int last_violations_ = 0;
};

}  // namespace plcbc
