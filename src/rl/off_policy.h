#pragma once
// The off-policy algorithm of `plcbc train`: TD3 (Fujimoto et al. 2018). DDPG is TD3 configured
// with one critic, no policy delay and no target smoothing (as Stable-Baselines3 writes it),
// SP+DDPG is DDPG from a pre-trained actor, and PLCBC-DDPG is the same update with the region
// actor (rl/region_actor.h: per-region buffers, the KL term, the optional residual h).
// The caller owns the loop: observe, explore, store, update (rl/agents.cpp).
#include <torch/serialize/archive.h>

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "envs/env.h"
#include "rl/nn.h"
#include "rl/replay_buffer.h"
#include "rl/rl_config.h"

namespace plcbc::rl {

/// A learner's action box in its own coordinates (the env's for the MLP actor, the MPC's for
/// PLCBC) and the exploration noise scale on it.
struct ActionBox {
  Eigen::VectorXd low, high;    // finite, low < high
  Eigen::VectorXd noise_scale;  // exploration std per component: noise_std * half range
  Eigen::VectorXd half() const { return 0.5 * (high - low); }
  Eigen::VectorXd clip(const Eigen::VectorXd& u) const { return u.cwiseMin(high).cwiseMax(low); }
};
/// InputError naming `who` unless the box is finite and non-empty.
ActionBox make_action_box(const Eigen::VectorXd& low, const Eigen::VectorXd& high,
                          double noise_std, const std::string& who);
/// Each column of u into the box.
void clip_columns(const ActionBox& box, nn::Mat<double>& u);
/// dL/dmu from g = dL/du through u = clip(mu) (columns), by the rule `how`: the clip's own
/// derivative (Zero), or (Inward) also where mu is saturated and a descent step (-g) would move
/// it back into the box, so a saturated action still learns the way back.
void clip_backward(const ActionBox& box, ClipGradient how, const nn::Mat<double>& mu,
                   nn::Mat<double>& g);

/// What the algorithm sees of one step: the critic's state s, the actor's own input x when it
/// has one (PLCBC: the MPC parameter; empty otherwise) and x's region (0 without PLCBC).
struct Observation {
  Eigen::VectorXd obs, x;
  int64_t region = 0;
};

/// A deterministic policy into the action box, with its target copy and its optimiser.
class Actor {
 public:
  virtual ~Actor() = default;
  virtual Observation observe(const Env& env, const Eigen::VectorXd& env_observation) = 0;
  /// The learner's action coordinates to the env's and back (the identity for the MLP actor).
  virtual Eigen::VectorXd to_env(const Env&, const Eigen::VectorXd& u) const { return u; }
  virtual Eigen::VectorXd from_env(const Env&, const Eigen::VectorXd& a) const { return a; }
  /// Deterministic action for one observation, in the box.
  virtual Eigen::VectorXd act(const Observation& o) = 0;
  /// The target policy's actions at the batch's next states, in the box [m, B].
  virtual void target_actions(const Batch& b, nn::Mat<double>& u2) = 0;
  /// The policy's mean at the batch's states before the box clip [m, B]; keeps what learn needs.
  virtual const nn::Mat<double>& mean(const Batch& b) = 0;
  /// PLCBC's KL reference pi_old at the same states [m, B], or nullptr (no KL term).
  virtual const nn::Mat<double>* reference_mean(const Batch&) { return nullptr; }
  /// One optimiser step from dL/dmu of the last mean(), then its targets' soft update.
  virtual void learn(const nn::Mat<double>& dmu) = 0;
  /// At the start of every training episode (PLCBC's kl_reference previous).
  virtual void begin_episode() {}
  virtual void save(torch::serialize::OutputArchive& ar) const = 0;
  virtual void load(torch::serialize::InputArchive& ar) = 0;
};

/// Buffers of one update, sized once and reused (what is left per update are a few small
/// temporaries inside the loss gradients).
struct UpdateWork {
  Batch batch;
  nn::Mat<double> u2, u, dmu;
  nn::Mat<float> next_sa, sa, y, q2, du;
  nn::Tape<float> tape;
  nn::Vec<float> grad;
};

/// The state of the algorithm: actor, critic(s) with targets and Adam states, replay buffer(s),
/// the random stream (minibatches, exploration, target smoothing) and the counters.
struct OffPolicy {
  OffPolicyConfig cfg;
  ActionBox box;
  std::unique_ptr<Actor> actor;
  std::vector<nn::Mlp<float>> critics, critic_targets;
  std::vector<nn::Adam<float>> critic_opts;
  ReplayBuffer buffer;
  std::mt19937_64 rng;
  Eigen::VectorXd kl_inv_sigma2;  // 1 / sigma_j^2 of the KL term, sigma = kl_sigma * half
  int64_t env_steps = 0;          // transitions stored so far
  int64_t critic_updates = 0, actor_updates = 0;
  UpdateWork work;
};

/// Critics on [critic_state_size | m] initialised from `init` (after the actor's networks);
/// one buffer per region, with an actor block of n_x entries (0 = none); the random stream
/// seeded from `seed`.
OffPolicy make_off_policy(const OffPolicyConfig& cfg, ActionBox box, std::unique_ptr<Actor> actor,
                          int64_t critic_state_size, int64_t n_x, int64_t n_regions,
                          std::uint64_t seed, std::mt19937_64& init);

/// Exploration around the deterministic action u: uniform in the box for the first
/// random_steps transitions, then u + N(0, diag(noise_scale^2)), clipped.
Eigen::VectorXd explore(OffPolicy& a, const Eigen::VectorXd& u);

/// Stores (o, u, r, o2) in the buffer of o's region and counts it; `terminal` is a true
/// termination (no bootstrap), not a time limit.
void store(OffPolicy& a, const Observation& o, const Eigen::VectorXd& u, double reward,
           const Observation& o2, bool terminal);

// The losses of one update and their gradients, written out (tests/rl/loss_gradient_test.cpp
// checks each against libtorch's autograd).

/// The critic loss mean_k (Q(sa_k) - y_k)^2, sa [n + m, B], y [1, B]: dL/dparams into `grad`;
/// returns the loss.
template <class T>
double critic_loss_gradient(const nn::Mlp<T>& critic, const nn::Mat<T>& sa, const nn::Mat<T>& y,
                            nn::Tape<T>& tape, nn::Vec<T>& grad);
/// The actor's Q term -mean_k Q(s_k, u_k) with the critic held fixed: dL/du [m, B] at
/// sa = [s; u] (u its last m rows).
template <class T>
void q_term_gradient(const nn::Mlp<T>& critic, const nn::Mat<T>& sa, Eigen::Index m,
                     nn::Tape<T>& tape, nn::Mat<T>& du);
/// PLCBC's KL term lambda * mean_k sum_j (mu_jk - mu_old_jk)^2 / (2 sigma_j^2) (the KL between
/// N(mu_old, S) and N(mu, S), S = diag(sigma^2)): adds dL/dmu to `dmu`.
void add_kl_gradient(double lambda, const Eigen::VectorXd& inv_sigma2, const nn::Mat<double>& mu,
                     const nn::Mat<double>& mu_old, nn::Mat<double>& dmu);

/// One exploring step on env from o without a safety filter, stored in the buffer of o's region
/// (no update): the collection half of the loop, for the bench and tests (the agents add the
/// filter and the price, rl/agents.cpp). Returns the next observation, or the first of a fresh
/// episode (reset to `next_seed`) when the episode ended.
Observation explore_step(OffPolicy& a, Env& env, const Observation& o, std::uint64_t next_seed);

struct UpdateInfo {
  double critic_loss = 0.0;  // critic 0's mean squared TD error on the minibatch
  bool actor_updated = false;
};
/// One gradient update (docs/rl.md): critic target, critic step, every policy_delay the actor
/// step (with PLCBC's KL term) and the target updates.
UpdateInfo update(OffPolicy& a);

void save(torch::serialize::OutputArchive& ar, const OffPolicy& a);
void load(torch::serialize::InputArchive& ar, OffPolicy& a);

}  // namespace plcbc::rl
