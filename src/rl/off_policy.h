#pragma once
#include <torch/types.h>

#include <Eigen/Dense>
#include <optional>
#include <random>

#include "clone/plcbc_network.h"
#include "envs/env.h"
#include "rl/plcbc_actor.h"
#include "rl/replay_buffer.h"
#include "rl/rl_config.h"
#include "rl/tensor_net.h"

namespace plcbc::rl {

/// Everything the off-policy core (DDPG / TD3 / PLCBC-DDPG) learns and samples with.
/// The actor is an MLP (tanh-squashed to the env's action box) or, when `plcbc` is set, the
/// PLCBC network acting on the MPC parameter in MPC coordinates.
struct OffPolicyState {
  OffPolicyConfig cfg;
  int64_t n = 0, m = 0;               // actor input and action sizes
  Eigen::VectorXd act_low, act_high;  // action box in actor coordinates
  torch::Tensor low_t, high_t;        // the same, float64 [m]
  torch::Tensor mid_f, half_f;        // box centre and half width, float32 [m] (tanh squash)
  Eigen::VectorXd noise_scale;        // exploration std per action component (absolute)
  torch::Tensor kl_inv_two_sigma2;    // float64 [m]: 1 / (2 sigma_j^2)
  std::optional<PlcbcActor> plcbc;    // set for PLCBC-DDPG
  FlatMlp actor, actor_target;        // MLP actor (DDPG, SP+DDPG)
  AdamState actor_opt;                // MLP actor only (the PLCBC actor has per-region Adam)
  std::vector<FlatMlp> critics, critic_targets;
  std::vector<AdamState> critic_opts;
  ReplayBuffer buffer;
  std::mt19937_64 rng;    // minibatches, exploration noise, random actions
  int64_t env_steps = 0;  // transitions collected so far
  int64_t critic_updates = 0, actor_updates = 0;
};

/// MLP actor on the env's observation (DDPG, SP+DDPG). Seeds torch and the state's rng.
OffPolicyState make_off_policy(const OffPolicyConfig& cfg, const Env& env, std::uint64_t seed);
/// PLCBC actor from the clone of the explicit law: acts on env.mpc_parameter(), outputs u0 in
/// the MPC's coordinates (mapped by env.action_from_mpc), one replay buffer per region.
/// `locator` (of the clone's law, optional) makes locating one state cheap at any N_p.
OffPolicyState make_plcbc_off_policy(const OffPolicyConfig& cfg, const Env& env, PlcbcNetwork clone,
                                     std::uint64_t seed,
                                     std::shared_ptr<const PointLocator> locator = nullptr);

/// What the actor and the critic see: the observation, or the MPC parameter for PLCBC.
Eigen::VectorXd actor_input(const OffPolicyState& s, const Env& env, const Eigen::VectorXd& obs);
/// Region of an actor input (0 without PLCBC).
int64_t region_of(OffPolicyState& s, const Eigen::VectorXd& x);
/// Deterministic action in actor coordinates, clipped to the action box.
Eigen::VectorXd actor_action(OffPolicyState& s, const Eigen::VectorXd& x, int64_t region);
/// Exploration: uniform for the first random_steps, then actor + Gaussian noise, clipped.
Eigen::VectorXd explore_action(OffPolicyState& s, const Eigen::VectorXd& x, int64_t region);
/// Actor coordinates -> env action.
Eigen::VectorXd env_action(const OffPolicyState& s, const Env& env, const Eigen::VectorXd& u);

/// One exploring environment step (Algorithm 1, lines 8-11): act on x (in `region`) with
/// exploration, step the env, and store the transition in the buffer of x's region. Advances x
/// and region to the next state's; counts the step. No learning.
StepResult explore_step(OffPolicyState& s, Env& env, Eigen::VectorXd& x, int64_t& region);

/// Sets pi_old of the KL term to the current policy (kl_reference "previous").
void snapshot_reference(OffPolicyState& s);

struct UpdateInfo {
  double critic_loss = 0.0;
  bool actor_updated = false;
};
/// One gradient update: critic(s) on a minibatch from the union of the buffers, then (every
/// policy_delay) the actor and the soft target updates. See docs/rl.md for the losses.
UpdateInfo update(OffPolicyState& s);

void save_off_policy(torch::serialize::OutputArchive& ar, const OffPolicyState& s);
void load_off_policy(torch::serialize::InputArchive& ar, OffPolicyState& s);

/// Eigen <-> torch (float64 row vector [1, k] and back).
torch::Tensor to_row(const Eigen::VectorXd& v);
Eigen::VectorXd to_eigen(const torch::Tensor& t);

}  // namespace plcbc::rl
