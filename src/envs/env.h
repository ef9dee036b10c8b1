#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "control/mpc_problem.h"

namespace plcbc {

/// One transition, in the Gymnasium manner.
struct StepResult {
  Eigen::VectorXd observation;
  double reward = 0.0;
  bool terminated = false;  // the task ended (failure or goal)
  bool truncated = false;   // the time limit was reached
};

/// A continuous-control environment with a linear MPC model of itself: the interface the
/// trainer (rl/train.h) and the rollouts (envs/rollout.h) drive. The built-in envs implement it
/// (make_env.h); a library user trains on their own system by implementing it too
/// (examples/cpp/own_env.cpp is a complete program). What each method must do:
///  - reset(seed): start an episode and return its first observation; the same seed gives the
///    same episode (the trainer seeds every training and evaluation episode).
///  - step(action): apply one action, return the next observation, the reward and whether the
///    episode terminated (task over) or was truncated (time limit). A NaN or wrong-sized action
///    is an InputError and out-of-range components are clipped to [action_low, action_high]
///    (envs/action_check.h does both, as Gymnasium's Box wrappers do).
///  - observation_low/high, action_low/high: the boxes of observations and actions (an
///    unbounded observation component is +-inf); the learners size their networks from them.
///  - max_steps(): the longest episode (the rollout stops there even without truncation).
///  - state(): the true (simulator) state, readable at every step (paper, Remark 1);
///    mpc_parameter(): the MPC's state x of the current state, in the MPC problem's
///    coordinates (e.g. the pendulum's angle normalised into [-pi, pi), the quadcopter's
///    tracking error). The explicit law, the PLCBC network and the safety filter act on it.
///    Both are read before the first reset too (the learners take their sizes from them).
///  - action_from_mpc(u0) maps the MPC's first input to this env's action; action_to_mpc is its
///    inverse (identity when the env's action is the MPC's input).
///  - mpc_problem(): the linear MPC problem of the env's model (x+ = A x + B u + c, box bounds);
///    its input size must be that of action_to_mpc's result.
///  - last_step_violations(): the safety count of the last step (0 after reset): one per
///    constrained state component that left its bound by more than tol::kViolation (the
///    pendulum's speed, the quadcopter's tilts; traffic counts links beyond the jam density).
///  - clone(): an independent copy in the same state; the trainer clones the env it is given
///    for every episode and evaluation (DPPO's workers run their copies in parallel threads).
/// reset_to, the column names and info() (below) have defaults.
class Env {
 public:
  virtual ~Env() = default;
  virtual std::string name() const = 0;

  virtual Eigen::VectorXd reset(std::uint64_t seed) = 0;
  virtual StepResult step(const Eigen::VectorXd& action) = 0;

  virtual Eigen::VectorXd observation_low() const = 0;
  virtual Eigen::VectorXd observation_high() const = 0;
  virtual Eigen::VectorXd action_low() const = 0;
  virtual Eigen::VectorXd action_high() const = 0;
  virtual int max_steps() const = 0;

  /// The true (simulator) state and the MPC parameter built from it (e.g. the pendulum's
  /// angle normalised into [-pi, pi), the quadcopter's tracking error).
  virtual Eigen::VectorXd state() const = 0;
  virtual Eigen::VectorXd mpc_parameter() const = 0;
  /// Maps the MPC's first input u0 (in the MPC's coordinates) to this env's action.
  virtual Eigen::VectorXd action_from_mpc(const Eigen::VectorXd& u0) const = 0;
  /// The inverse of action_from_mpc: an env action in the MPC's coordinates (the safety filter
  /// works there for every learner).
  virtual Eigen::VectorXd action_to_mpc(const Eigen::VectorXd& action) const = 0;
  /// The MPC problem built from this env's model (the engine's problem form).
  virtual MpcProblem mpc_problem() const = 0;
  /// Number of constraint violations of the state in the last step (the safety count).
  virtual int last_step_violations() const = 0;

  virtual std::unique_ptr<Env> clone() const = 0;

  // --- Additive refinements (defaults keep older implementations valid) ---

  /// Starts an episode from a given true state (e.g. `rollout --init`). Throws InputError if
  /// the env does not support it or the state has the wrong size / is not finite.
  virtual Eigen::VectorXd reset_to(const Eigen::VectorXd& state);
  /// Column names of state() and of the action (CSV headers). Defaults: x0.., a0...
  virtual std::vector<std::string> state_names() const;
  virtual std::vector<std::string> action_names() const;
  /// Extra per-step diagnostics (e.g. traffic occupancy x / x_max), named by info_names().
  virtual std::vector<std::string> info_names() const { return {}; }
  virtual Eigen::VectorXd info() const { return Eigen::VectorXd(0); }
};

}  // namespace plcbc
