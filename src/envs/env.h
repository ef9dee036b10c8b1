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

/// A continuous-control environment with a linear MPC model of itself.
/// Contract: reset(seed) with the same seed gives the same episode; step() rejects a NaN or
/// wrong-sized action with InputError and clips out-of-range components to the action bounds
/// (as Gymnasium's Box does in its wrappers); the true state is readable (paper, Remark 1).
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
