// PLCBC-DDPG: the PLCBC actor kind of the off-policy core. Read top to bottom: construction,
// acting, one update (Algorithm 2, batched across regions), checkpointing.
#include "rl/plcbc_learner.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>

#include "common/errors.h"

namespace plcbc::rl {

namespace {

/// The box rule of one use: the plain clip (acting, targets, the KL reference) or, in the actor
/// loss with ClipGradient::Inward, the clip whose gradient also brings saturated actions back.
struct BoxClip {
  const ActionBox& box;
  bool inward = false;
  torch::Tensor operator()(const torch::Tensor& v) const {
    return inward ? clip_box_inward(box, v) : clip_box(box, v);
  }
};

/// The policy's mean before the final clip: lin alone without h; with h, lin + h(s, lin)
/// (ResidualBase::Affine) or a + h(s, a) with a = clip(lin) (Applied), h with the parameters
/// `which` (online, target or reference); s in float (the batch's float copy), as h computes.
torch::Tensor policy_mean(const PlcbcLearner& l, const FlatMlp* which, const torch::Tensor& s,
                          const torch::Tensor& lin, const BoxClip& clip) {
  if (!l.residual) return lin;
  const auto base = l.core.cfg.residual_base == ResidualBase::Applied ? clip(lin) : lin;
  return base + residual_forward(l.residual->net, which->flat, s, base);
}

/// The critic's state for an observation and an MPC parameter (cfg.critic_input): one rule,
/// used for its size at construction and for every step.
Eigen::VectorXd critic_state(CriticInput which, const Eigen::VectorXd& obs,
                             const Eigen::VectorXd& x) {
  switch (which) {
    case CriticInput::Observation:
      return obs;
    case CriticInput::MpcParameter:
      break;
  }
  return x;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Construction
// ---------------------------------------------------------------------------------------------

PlcbcLearner make_plcbc_learner(const OffPolicyConfig& cfg, const Env& env, PlcbcNetwork clone,
                                std::uint64_t seed, std::shared_ptr<const PointLocator> locator) {
  const int64_t n = clone->n_inputs(), m = clone->n_outputs();
  if (env.mpc_parameter().size() != n)
    throw InputError("plcbc: the law's state size differs from " + env.name() + "'s MPC parameter");
  clone->freeze_location();  // Algorithm 1: only the policy subnetworks learn
  // Action box in MPC coordinates: the law's input bounds, or the env's box where unbounded.
  Eigen::VectorXd lo = to_eigen(clone->u_min), hi = to_eigen(clone->u_max);
  for (int64_t j = 0; j < m; ++j) {
    if (!std::isfinite(lo[j]) && m == env.action_low().size())
      lo[j] = env.action_to_mpc(env.action_low())[j];
    if (!std::isfinite(hi[j]) && m == env.action_high().size())
      hi[j] = env.action_to_mpc(env.action_high())[j];
  }
  auto box = make_action_box(lo, hi, cfg.noise_std, "plcbc (the law's input bounds)");
  const int64_t critic_in =
      critic_state(cfg.critic_input, env.observation_low(), env.mpc_parameter()).size();

  torch::manual_seed(seed);
  PlcbcLearner l;
  const Eigen::VectorXd sigma = cfg.kl_sigma * box.half();
  l.kl_inv_two_sigma2 = to_row((0.5 / sigma.array().square()).matrix()).squeeze(0);
  l.actor = make_plcbc_actor(clone, std::move(locator));  // its own per-region Adam
  l.core = make_core(cfg, std::move(box), critic_in, /*n_x=*/n, clone->n_regions(), seed);
  if (cfg.residual_hidden > 0)
    l.residual = make_residual(critic_in, m, cfg.residual_hidden, cfg.residual_lr);
  return l;
}

// ---------------------------------------------------------------------------------------------
// Acting
// ---------------------------------------------------------------------------------------------

Observation observe(PlcbcLearner& l, const Env& env, const Eigen::VectorXd& obs) {
  Observation o;
  o.x = env.mpc_parameter();
  o.obs = critic_state(l.core.cfg.critic_input, obs, o.x);
  o.region = plcbc_region(l.actor, o.x);
  return o;
}

Eigen::VectorXd actor_action(PlcbcLearner& l, const Observation& o) {
  Eigen::VectorXd lin;
  {
    torch::NoGradGuard no_grad;
    lin = to_eigen(l.actor.net->action_for_region(to_row(o.x),
                                                  torch::full({1}, o.region, torch::kLong)));
  }
  const ActionBox& box = l.core.box;
  if (!l.residual) return clip_box(box, lin);
  // policy_mean for one state, h in Eigen (acting calls it every env step).
  const Eigen::VectorXd base =
      l.core.cfg.residual_base == ResidualBase::Applied ? clip_box(box, lin) : lin;
  return clip_box(box, base + residual_act(*l.residual, o.obs, base));
}

// ---------------------------------------------------------------------------------------------
// One update
// ---------------------------------------------------------------------------------------------

UpdateInfo update(PlcbcLearner& l) {
  auto& c = l.core;
  const auto& cfg = c.cfg;
  UpdateInfo info;
  const Batch b = sample(c.buffer, cfg.batch_size, c.rng);

  // 1-2. Critic: y = r + gamma (1 - d) Qbar(s', clip(pibar_{r(x')}(x'))), with the target policy
  //      of x''s own region (and h's target copy).
  torch::Tensor u2;
  {
    torch::NoGradGuard no_grad;
    const auto lin2 = target_action(l.actor, b.next_x, b.next_region, cfg.tau);
    const FlatMlp* h = l.residual ? &l.residual->target : nullptr;
    const BoxClip clip{c.box};
    u2 = clip(policy_mean(l, h, b.next_state_f, lin2, clip));
  }
  info.critic_loss = critic_step(c, b, critic_target(c, b, u2));
  if (!actor_due(c)) return info;

  // 3. Actor: minimise -mean Q(s, clip(pi_{r_k}(x_k))) + lambda * mean KL(pi_old || pi). Each
  //    sample uses its own region's policy, so a region learns only from its own buffer; only
  //    the regions present in the batch take part (rl/plcbc_actor.h).
  // Before its start update h keeps its parameters while the critic (and its target) learn the
  // values of the policy that acts.
  const bool h_learns = l.residual && c.actor_updates >= cfg.residual_start;
  auto& a = l.actor;
  const RegionSubset sub = gather_regions(a, b.region);
  const FlatMlp* h = l.residual ? &l.residual->net : nullptr;
  const BoxClip clip{c.box, cfg.clip_gradient == ClipGradient::Inward};
  const auto mu = policy_mean(l, h, b.state_f, subset_action(sub, b.x), clip);
  const auto u = clip(mu);
  auto loss = actor_q_loss(c, b, u);
  if (cfg.kl_lambda > 0) {
    torch::Tensor mu_old;
    {
      torch::NoGradGuard no_grad;
      const FlatMlp* h_ref = l.residual ? &l.residual->reference : nullptr;
      mu_old = policy_mean(l, h_ref, b.state_f, reference_action(a, sub, b.x), BoxClip{c.box});
    }
    // KL(N(mu_old, S) || N(mu, S)) = sum_j (mu_j - mu_old_j)^2 / (2 sigma_j^2), exactly.
    const auto kl = ((mu - mu_old).square() * l.kl_inv_two_sigma2).sum(1).mean();
    loss = loss + cfg.kl_lambda * kl.to(torch::kFloat);
  }
  std::vector<torch::Tensor> params = {sub.weight, sub.bias};
  if (h_learns) params.push_back(l.residual->net.flat);
  const auto grads = torch::autograd::grad({loss}, params);
  AdamHyper hyper;
  hyper.lr = cfg.actor_lr;
  apply_actor_step(a, sub, grads[0], grads[1], hyper, cfg.tau);
  if (h_learns) {
    adam_step(l.residual->opt, {l.residual->net.flat}, {grads.back()});
    soft_update(l.residual->target.flat, l.residual->net.flat, cfg.tau);
  }
  finish_actor_update(c);
  info.actor_updated = true;
  return info;
}

void snapshot_reference(PlcbcLearner& l) {
  snapshot_reference(l.actor);
  if (l.residual) {
    torch::NoGradGuard no_grad;
    l.residual->reference.flat.copy_(l.residual->net.flat);
  }
}

// ---------------------------------------------------------------------------------------------
// Checkpointing
// ---------------------------------------------------------------------------------------------

void save_learner(torch::serialize::OutputArchive& ar, const PlcbcLearner& l) {
  save_plcbc_actor(ar, l.actor);
  if (l.residual) save_residual(ar, *l.residual);
  save_core(ar, l.core);
}

void load_learner(torch::serialize::InputArchive& ar, PlcbcLearner& l) {
  load_plcbc_actor(ar, l.actor);
  if (l.residual) load_residual(ar, *l.residual);
  load_core(ar, l.core);
}

}  // namespace plcbc::rl
