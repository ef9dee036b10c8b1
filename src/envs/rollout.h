#pragma once
#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "envs/env.h"

namespace plcbc {

/// A policy maps the env (its observation, or its true state / MPC parameter per Remark 1)
/// to an action in the env's action space.
using EnvPolicy = std::function<Eigen::VectorXd(const Env&)>;

/// One row of a trajectory: the state and info BEFORE the step, the action applied (after the
/// env's clipping) and the step's outcome.
struct RolloutRow {
  Eigen::VectorXd state, action, info;
  double reward = 0.0;
  bool terminated = false, truncated = false;
  int violations = 0;
};

struct RolloutResult {
  std::vector<RolloutRow> rows;  // empty when the episode ran without keeping rows
  double total_reward = 0.0;
  int total_violations = 0;
  int n_steps = 0;
  bool terminated = false;  // the last step terminated (no bootstrap from its state)
  int steps() const { return n_steps; }
};

/// A policy that sees the env and its latest observation.
using StepPolicy = std::function<Eigen::VectorXd(const Env&, const Eigen::VectorXd& observation)>;
/// Called after every step with the step's row and the env's result.
using StepHook = std::function<void(const RolloutRow&, const StepResult&)>;

/// THE episode loop, of training, evaluation and rollout alike: from `observation` (the env just
/// reset) it steps until terminated, truncated or `max_steps` steps (<= 0: the env's own limit).
/// Every step is recorded by one rule: the state and info before the step, the action the env
/// applied (the policy's action clipped into the env's box), the reward, the flags and the
/// violations. Rows are kept when `keep_rows` (training keeps only the totals).
RolloutResult run_episode(Env& env, Eigen::VectorXd observation, const StepPolicy& policy,
                          const StepHook& after_step = {}, bool keep_rows = true,
                          int max_steps = 0);
/// The same for a policy of the env alone (rollout's policies).
RolloutResult rollout_episode(Env& env, const EnvPolicy& policy, int max_steps = 0);

/// Steps the (already reset) env through the given actions (all of them).
RolloutResult run_actions(Env& env, const std::vector<Eigen::VectorXd>& actions);

/// "zero": the MPC input u = 0 (pendulum no torque, quadcopter hover thrust, traffic equal
/// split); "mpc": the implicit MPC (online QP) on the env's own problem.
EnvPolicy zero_policy(const Env& env);
EnvPolicy implicit_mpc_policy(const Env& env);
/// The implicit MPC of another problem on the env's parameter and input (e.g. the env's problem
/// with a longer horizon, from `rollout --write-problem` edited); `origin` names it in the
/// InputError when its state or input size differs from the env's problem.
EnvPolicy implicit_mpc_policy(const Env& env, const MpcProblem& problem, const std::string& origin);
/// The explicit law of a law file (point location, lowest containing region). A state outside
/// every region is an InputError naming the state.
EnvPolicy explicit_law_policy(const std::string& law_path);

/// Trajectory CSV: step, state names, action names, reward, terminated, truncated,
/// violations, info names; 17 significant digits.
std::string rollout_csv(const Env& env, const RolloutResult& result);

/// Actions file: one action per line, entries separated by commas or spaces; blank lines and
/// lines starting with '#' are skipped. Throws InputError naming the path and line.
std::vector<Eigen::VectorXd> read_actions(const std::string& path);
/// A comma-separated list of numbers (e.g. --init "3.14,0"); `what` names it in errors.
Eigen::VectorXd parse_number_list(const std::string& text, const std::string& what);

}  // namespace plcbc
