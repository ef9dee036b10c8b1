#pragma once
#include <torch/serialize/archive.h>
#include <torch/types.h>

#include <Eigen/Dense>
#include <cstdint>

#include "envs/env.h"
#include "rl/off_policy_core.h"
#include "rl/rl_config.h"
#include "rl/tensor_net.h"

namespace plcbc::rl {

/// DDPG, TD3 and SP+DDPG: an MLP actor on the observation, squashed into the env's action box by
/// mid + half * tanh(z) (float32), with one target copy and one Adam state.
struct MlpLearner {
  OffPolicyCore core;
  FlatMlp actor, actor_target;
  AdamState actor_opt;
  torch::Tensor mid_f, half_f;  // box centre and half width, float32 [m]
};

/// Seeds torch and the core's rng from `seed`.
MlpLearner make_mlp_learner(const OffPolicyConfig& cfg, const Env& env, std::uint64_t seed);

/// The actor's output on a float32 batch of observations [B, n] -> [B, m], inside the box.
torch::Tensor mlp_policy(const MlpLearner& l, const FlatMlp& net, const torch::Tensor& obs_f);

Observation observe(const MlpLearner& l, const Env& env, const Eigen::VectorXd& obs);
/// Deterministic action (env coordinates).
Eigen::VectorXd actor_action(MlpLearner& l, const Observation& o);
/// The learner's action coordinates are the env's.
inline Eigen::VectorXd to_env_action(const MlpLearner&, const Env&, const Eigen::VectorXd& u) {
  return u;
}
inline Eigen::VectorXd from_env_action(const MlpLearner&, const Env&, const Eigen::VectorXd& a) {
  return a;
}

struct UpdateInfo {
  double critic_loss = 0.0;
  bool actor_updated = false;
};
/// One gradient update (docs/rl.md): critic(s) on a minibatch, then every policy_delay the actor
/// (minimise -mean Q_0(s, pi(s))) and the soft target updates.
UpdateInfo update(MlpLearner& l);

void save_learner(torch::serialize::OutputArchive& ar, const MlpLearner& l);
void load_learner(torch::serialize::InputArchive& ar, MlpLearner& l);

}  // namespace plcbc::rl
