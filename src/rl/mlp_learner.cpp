// DDPG / TD3 / SP+DDPG (Lillicrap et al. 2016; Fujimoto et al. 2018): the MLP actor kind of the
// off-policy core. Read top to bottom: construction, acting, one update, checkpointing.
#include "rl/mlp_learner.h"

#include <torch/torch.h>

namespace plcbc::rl {

MlpLearner make_mlp_learner(const OffPolicyConfig& cfg, const Env& env, std::uint64_t seed) {
  const int64_t n = env.observation_low().size();
  auto box = make_action_box(env.action_low(), env.action_high(), cfg.noise_std, env.name());
  torch::manual_seed(seed);
  MlpLearner l;
  l.mid_f = ((box.high_t + box.low_t) * 0.5).to(torch::kFloat);
  l.half_f = ((box.high_t - box.low_t) * 0.5).to(torch::kFloat);
  l.actor = make_mlp({n, cfg.hidden, cfg.hidden, box.low.size()});  // actor first, then critics
  l.actor_target = detached_copy(l.actor);
  l.actor_opt = make_adam({l.actor.flat}, cfg.actor_lr);
  l.core = make_core(cfg, std::move(box), n, /*n_x=*/0, /*n_regions=*/1, seed);
  return l;
}

torch::Tensor mlp_policy(const MlpLearner& l, const FlatMlp& net, const torch::Tensor& obs_f) {
  return torch::addcmul(l.mid_f, l.half_f, torch::tanh(mlp_forward(net, obs_f)));
}

Observation observe(const MlpLearner&, const Env&, const Eigen::VectorXd& obs) {
  return {obs, Eigen::VectorXd(0), 0};
}

Eigen::VectorXd actor_action(MlpLearner& l, const Observation& o) {
  torch::NoGradGuard no_grad;
  const auto u = mlp_policy(l, l.actor, to_row(o.obs).to(torch::kFloat));
  return to_eigen(clip_box(l.core.box, u));
}

UpdateInfo update(MlpLearner& l) {
  auto& c = l.core;
  UpdateInfo info;
  const Batch b = sample(c.buffer, c.cfg.batch_size, c.rng);
  torch::Tensor u2;
  {
    torch::NoGradGuard no_grad;
    u2 = mlp_policy(l, l.actor_target, b.next_state_f);
  }
  info.critic_loss = critic_step(c, b, critic_target(c, b, u2));
  if (!actor_due(c)) return info;

  const auto loss = actor_q_loss(c, b, mlp_policy(l, l.actor, b.state_f));
  const auto grads = torch::autograd::grad({loss}, {l.actor.flat});
  adam_step(l.actor_opt, {l.actor.flat}, grads);
  soft_update(l.actor_target.flat, l.actor.flat, c.cfg.tau);
  finish_actor_update(c);
  info.actor_updated = true;
  return info;
}

void save_learner(torch::serialize::OutputArchive& ar, const MlpLearner& l) {
  save_mlp(ar, "actor", l.actor);
  save_mlp(ar, "actor_target", l.actor_target);
  save_adam(ar, "actor_opt", l.actor_opt);
  save_core(ar, l.core);
}

void load_learner(torch::serialize::InputArchive& ar, MlpLearner& l) {
  load_mlp(ar, "actor", l.actor);
  load_mlp(ar, "actor_target", l.actor_target);
  load_adam(ar, "actor_opt", l.actor_opt);
  load_core(ar, l.core);
}

}  // namespace plcbc::rl
