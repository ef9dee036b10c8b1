#pragma once
#include <torch/serialize/archive.h>
#include <torch/types.h>

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <optional>

#include "clone/plcbc_network.h"
#include "envs/env.h"
#include "pwa/locate.h"
#include "rl/mlp_learner.h"
#include "rl/off_policy_core.h"
#include "rl/plcbc_actor.h"
#include "rl/residual.h"

namespace plcbc::rl {

/// PLCBC-DDPG (the paper's Algorithms 1 and 2): the PLCBC actor kind of the off-policy core.
/// The actor acts on the MPC parameter x in the MPC's coordinates, one affine policy per region
/// (location frozen), optionally plus the shared residual h (rl/residual.h); one replay buffer
/// per region; the critic sees cfg.critic_input; the actor loss adds
/// lambda * KL(pi_old || pi) with each policy read as N(mu(x), diag(sigma^2)).
struct PlcbcLearner {
  OffPolicyCore core;
  PlcbcActor actor;
  std::optional<Residual> residual;  // cfg.residual_hidden > 0
  torch::Tensor kl_inv_two_sigma2;   // float64 [m]: 1 / (2 sigma_j^2), sigma = kl_sigma * half
};

/// From the clone of the explicit law. `locator` (of the clone's law, optional) makes locating
/// one state cheap at any N_p. Seeds torch and the core's rng from `seed`.
PlcbcLearner make_plcbc_learner(const OffPolicyConfig& cfg, const Env& env, PlcbcNetwork clone,
                                std::uint64_t seed,
                                std::shared_ptr<const PointLocator> locator = nullptr);

Observation observe(PlcbcLearner& l, const Env& env, const Eigen::VectorXd& obs);
/// Deterministic action in the MPC's coordinates, clipped to the box (the law's input bounds).
Eigen::VectorXd actor_action(PlcbcLearner& l, const Observation& o);
inline Eigen::VectorXd to_env_action(const PlcbcLearner&, const Env& env,
                                     const Eigen::VectorXd& u) {
  return env.action_from_mpc(u);
}
inline Eigen::VectorXd from_env_action(const PlcbcLearner&, const Env& env,
                                       const Eigen::VectorXd& a) {
  return env.action_to_mpc(a);
}

/// One gradient update: critic on a minibatch from the union of the buffers (target with the
/// target policy of x''s own region), then every policy_delay the actor step of the regions in
/// the batch (per-region Adam), h's step, and the soft target updates.
UpdateInfo update(PlcbcLearner& l);

/// pi_old <- the current policy (kl_reference previous): region policies and h.
void snapshot_reference(PlcbcLearner& l);

void save_learner(torch::serialize::OutputArchive& ar, const PlcbcLearner& l);
void load_learner(torch::serialize::InputArchive& ar, PlcbcLearner& l);

}  // namespace plcbc::rl
