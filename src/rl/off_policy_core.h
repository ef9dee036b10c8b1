#pragma once
#include <torch/serialize/archive.h>
#include <torch/types.h>

#include <Eigen/Dense>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "rl/replay_buffer.h"
#include "rl/rl_config.h"
#include "rl/tensor_net.h"

namespace plcbc::rl {

/// A learner's action box in its own coordinates (the env's for MLP actors, the MPC's for PLCBC)
/// and the exploration noise scale on it.
struct ActionBox {
  Eigen::VectorXd low, high;    // finite, low < high
  torch::Tensor low_t, high_t;  // the same, float64 [m]
  Eigen::VectorXd noise_scale;  // exploration std per component: noise_std * half range
  Eigen::VectorXd half() const { return 0.5 * (high - low); }
};
/// InputError naming `who` unless the box is finite and non-empty.
ActionBox make_action_box(const Eigen::VectorXd& low, const Eigen::VectorXd& high,
                          double noise_std, const std::string& who);
/// The one clip rule of the learners: componentwise into [low, high] (batched, and for one
/// action).
torch::Tensor clip_box(const ActionBox& box, const torch::Tensor& u);
Eigen::VectorXd clip_box(const ActionBox& box, const Eigen::VectorXd& u);
/// The same value as clip_box, with a gradient that also crosses a saturated component when a
/// descent step would move it back into the box (the gradient pushes it inward); a saturated
/// component pushed further out gets none, so it does not run away from the box.
torch::Tensor clip_box_inward(const ActionBox& box, const torch::Tensor& u);

/// What one step of a learner sees: the observation (the critic's input), the actor's own input
/// x when it has one (PLCBC: the MPC parameter; empty otherwise) and x's region (0 without PLCBC).
struct Observation {
  Eigen::VectorXd obs, x;
  int64_t region = 0;
};

/// The part of the off-policy core that both actor kinds share: the critic(s) (one for DDPG, two
/// for TD3's clipped double Q) with their targets and Adam states, the replay buffer(s), the
/// random stream (minibatches, exploration, target smoothing) and the counters.
struct OffPolicyCore {
  OffPolicyConfig cfg;
  int64_t m = 0;  // action size
  ActionBox box;
  std::vector<FlatMlp> critics, critic_targets;
  std::vector<AdamState> critic_opts;
  ReplayBuffer buffer;
  std::mt19937_64 rng;
  int64_t env_steps = 0;  // transitions collected so far
  int64_t critic_updates = 0, actor_updates = 0;
};

/// Seeds the rng from `seed` (the caller seeds torch before building its networks); critics on
/// [critic_in | m], drawn from torch's generator; one buffer per region, with an actor block of
/// n_x entries (0 = none).
OffPolicyCore make_core(const OffPolicyConfig& cfg, ActionBox box, int64_t critic_in,
                        int64_t n_x, int64_t n_regions, std::uint64_t seed);

/// Exploration around the deterministic action u: uniform in the box for the first
/// random_steps transitions, then u + N(0, diag(noise_scale^2)), clipped.
Eigen::VectorXd explore(OffPolicyCore& c, const Eigen::VectorXd& u);

/// Critic target y = r + gamma (1 - d) min_j Qbar_j(s', u2), where u2 are the target policy's
/// actions at s' (already clipped); TD3's target smoothing noise is added when target_noise > 0.
torch::Tensor critic_target(OffPolicyCore& c, const Batch& b, const torch::Tensor& u2);
/// One Adam step of every critic on mean (y - Q_j(s, u))^2; counts it. Returns critic 0's loss.
double critic_step(OffPolicyCore& c, const Batch& b, const torch::Tensor& y);
/// After critic_step: true when an actor update is due (every policy_delay critic updates).
bool actor_due(const OffPolicyCore& c);
/// -mean Q_0(s, u): the actor's loss term from the critic, whose parameters are held fixed (the
/// gradient reaches u only). u float64 or float32 [B, m].
torch::Tensor actor_q_loss(const OffPolicyCore& c, const Batch& b, const torch::Tensor& u);
/// Counts the actor update and soft-updates the critics' targets (after the actor's step).
void finish_actor_update(OffPolicyCore& c);

void save_core(torch::serialize::OutputArchive& ar, const OffPolicyCore& c);
void load_core(torch::serialize::InputArchive& ar, OffPolicyCore& c);

/// Eigen <-> torch (float64 row vector [1, k] and back).
torch::Tensor to_row(const Eigen::VectorXd& v);
Eigen::VectorXd to_eigen(const torch::Tensor& t);

}  // namespace plcbc::rl
