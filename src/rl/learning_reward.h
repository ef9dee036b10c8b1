#pragma once

namespace plcbc::rl {

/// The reward a learner learns from: the env's reward minus a fixed price per violated MPC
/// constraint of the step (train.violation_cost; 0 = the env's reward). The MPC's constraints
/// are known to every learner, so pricing them is the constant-multiplier form of a constrained
/// MDP (a Lagrangian with a fixed multiplier). Returns and reports always use the env's reward.
inline double learning_reward(double env_reward, int violations, double violation_cost) {
  return env_reward - violation_cost * violations;
}

}  // namespace plcbc::rl
