#pragma once
#include <array>
#include <vector>

#include "envs/env.h"
#include "envs/quadcopter_model.h"
#include "envs/seeded_rng.h"

namespace plcbc {

/// Settings of the quadcopter tracking task.
struct QuadcopterParams {
  /// Mass error eps: the true mass is (1 - eps) m0; changes the plant, not the MPC model.
  double mass_error = 0.0;
  int max_steps = 200;  // 200 steps of 0.1 s = 20 s
  /// Reference: hover waypoints (x, y, z) in m, each held for `segment_steps` steps (the last is
  /// held to the end). Default: climb to 0.5 m, then a 0.8 m square at that altitude and back.
  std::vector<std::array<double, 3>> waypoints = {
      {0.0, 0.0, 0.5}, {0.8, 0.0, 0.5}, {0.8, 0.8, 0.5}, {0.0, 0.8, 0.5}, {0.0, 0.0, 0.5}};
  int segment_steps = 40;
  /// reset(seed): x, y, z ~ U(-p, p) m, theta, phi, psi ~ U(-a, a) rad, rates and speeds 0.
  double initial_position_spread = 0.2;
  double initial_angle_spread = 0.05;
  /// Attitude limit |theta|, |phi| <= this (rad): an MPC state bound and the safety count.
  double max_tilt = M_PI / 6;
  /// Crash: |theta| or |phi| beyond crash_tilt (the linear model means nothing there), or a
  /// position error component beyond crash_error (m). The episode terminates and the reward of
  /// that step also carries crash_step_cost for each step left, so crashing is never cheaper
  /// than flying on: without it one diverged episode returns ~-1e14 and wrecks every critic,
  /// and without the penalty termination would reward crashing early. <= 0 disables a test.
  double crash_tilt = M_PI / 2;
  double crash_error = 5.0;
  double crash_step_cost = 100.0;  // the MPC's stage cost averages ~2.7
};

/// The linearised quadcopter (reference/quadcopter.md) as the plant, tracking a piecewise-
/// constant hover reference r_k (zero attitude, zero speeds, a waypoint position). Hover points
/// are equilibria of the model (A r = r with u = 0), so the reference needs no feedforward and
/// the tracking error e = x - r_k obeys e+ = A e + B u exactly between waypoint switches (at a
/// switch e jumps by the waypoint step). Observation and MPC parameter: e. Action: the 4 rotor
/// deviations, clipped to [-0.9916, 2.4084]. Reward: -(e'Qe + u'Ru) on the error before the step
/// (the MPC's stage cost). Terminates on a crash (see QuadcopterParams); truncated after
/// max_steps.
class QuadcopterEnv : public Env {
 public:
  explicit QuadcopterEnv(QuadcopterParams params = {});

  std::string name() const override { return "quadcopter"; }
  Eigen::VectorXd reset(std::uint64_t seed) override;
  Eigen::VectorXd reset_to(const Eigen::VectorXd& state) override;
  StepResult step(const Eigen::VectorXd& action) override;

  Eigen::VectorXd observation_low() const override;
  Eigen::VectorXd observation_high() const override;
  Eigen::VectorXd action_low() const override;
  Eigen::VectorXd action_high() const override;
  int max_steps() const override { return params_.max_steps; }

  Eigen::VectorXd state() const override { return x_; }
  Eigen::VectorXd mpc_parameter() const override { return x_ - reference(steps_); }
  Eigen::VectorXd action_from_mpc(const Eigen::VectorXd& u0) const override { return u0; }
  Eigen::VectorXd action_to_mpc(const Eigen::VectorXd& a) const override { return a; }
  MpcProblem mpc_problem() const override;
  int last_step_violations() const override { return last_violations_; }
  std::unique_ptr<Env> clone() const override { return std::make_unique<QuadcopterEnv>(*this); }

  std::vector<std::string> state_names() const override;
  std::vector<std::string> action_names() const override { return {"u1", "u2", "u3", "u4"}; }
  std::vector<std::string> info_names() const override { return {"ref_x", "ref_y", "ref_z"}; }
  Eigen::VectorXd info() const override;

  /// The reference state r_k at step k (12 entries).
  Eigen::VectorXd reference(int k) const;
  const QuadcopterParams& params() const { return params_; }

 private:
  /// Crash test on the state after a step (error = its tracking error).
  bool crashed(const Eigen::VectorXd& error) const;

  QuadcopterParams params_;
  QuadcopterModel model_;
  QuadcopterPlant plant_;
  Eigen::MatrixXd Q_, R_;
  SeededRng rng_;
  Eigen::VectorXd x_;
  int steps_ = 0;
  int last_violations_ = 0;
};

}  // namespace plcbc
