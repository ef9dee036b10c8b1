#pragma once
#include <memory>

#include "envs/env.h"
#include "rl/agent.h"
#include "rl/nn.h"
#include "rl/rl_config.h"

namespace plcbc::rl {

/// DPPO (Heess et al. 2017, synchronous variant): cfg.workers threads each collect one episode
/// with the current Gaussian policy (own env copy, own noise stream seeded from the episode
/// index), then one PPO update (clipped surrogate, GAE, value loss) on all of it.
std::unique_ptr<Agent> make_ppo_agent(const PpoConfig& cfg, const Env& env, std::uint64_t seed,
                                      StepRules rules);

/// The gradient of PPO's minibatch loss, before the global norm clip.
template <class T>
struct PpoGradient {
  nn::Vec<T> policy, value, log_std;
};
/// PPO's loss on a minibatch (columns: observations o, raw Gaussian actions a, their old
/// log-likelihoods, normalised advantages, returns) and its gradient, written out:
///   L = pg + value_coef * mean (V - R)^2 / 2 - entropy_coef * sum_j (log std_j + log(2 pi e) / 2),
///   pg = mean_k max(-A_k ratio_k, -A_k clip(ratio_k, 1 - clip, 1 + clip)),
///   ratio = exp(logp - logp_old), logp = sum_j (-z_j^2 / 2 - log std_j) - m log(2 pi) / 2,
///   z = (a - mu(o)) / std.
/// dpg/dlogp_k = -A_k ratio_k / B where the unclipped term is the larger (0 where the clipped one
/// is, the clip being flat there); dlogp/dmu = z / std, dlogp/dlog std = z^2 - 1.
/// tests/rl/loss_gradient_test.cpp checks it against libtorch's autograd. Returns L.
template <class T>
double ppo_loss_gradient(const PpoConfig& cfg, const nn::Mlp<T>& policy, const nn::Mlp<T>& value,
                         const nn::Vec<T>& log_std, const nn::Mat<T>& o, const nn::Mat<T>& a,
                         const nn::Vec<T>& old_logp, const nn::Vec<T>& adv, const nn::Vec<T>& ret,
                         nn::Tape<T>& policy_tape, nn::Tape<T>& value_tape, PpoGradient<T>& g);

}  // namespace plcbc::rl
