// The off-policy core: DDPG (Lillicrap et al. 2016), TD3 settings, and PLCBC-DDPG (the paper's
// Algorithms 1 and 2). Read top to bottom: construction, acting, one update, checkpointing.
#include "rl/off_policy.h"

#include <torch/torch.h>

#include "common/errors.h"
#include "rl/rl_random.h"

namespace plcbc::rl {

torch::Tensor to_row(const Eigen::VectorXd& v) {
  return torch::from_blob(const_cast<double*>(v.data()), {1, v.size()}, torch::kDouble).clone();
}

Eigen::VectorXd to_eigen(const torch::Tensor& t) {
  const auto c = t.to(torch::kDouble).contiguous();
  return Eigen::Map<const Eigen::VectorXd>(c.data_ptr<double>(), c.numel());
}

namespace {

torch::Tensor to_tensor(const Eigen::VectorXd& v) { return to_row(v).squeeze(0); }

void require_finite_box(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const char* what) {
  if (!lo.allFinite() || !hi.allFinite() || (hi.array() <= lo.array()).any())
    throw InputError(std::string(what) + ": the action box must be finite and non-empty");
}

/// Critics and their targets, Adam states, the replay buffer: shared by both actor kinds.
void make_critics(OffPolicyState& s, int64_t n_regions) {
  const auto& c = s.cfg;
  for (int j = 0; j < c.n_critics; ++j) {
    s.critics.push_back(make_mlp({s.n + s.m, c.hidden, c.hidden, 1}));
    s.critic_targets.push_back(detached_copy(s.critics.back()));
    s.critic_opts.push_back(make_adam({s.critics.back().flat}, c.critic_lr));
  }
  s.buffer = make_replay_buffer(s.n, s.m, n_regions, c.buffer_size);
}

torch::Tensor clip_box(const OffPolicyState& s, const torch::Tensor& u) {
  return torch::max(torch::min(u, s.high_t), s.low_t);
}

/// MLP actor output squashed into the box: mid + half * tanh(z), float32.
torch::Tensor squash(const OffPolicyState& s, const torch::Tensor& z) {
  return torch::addcmul(s.mid_f, s.half_f, torch::tanh(z));
}

void set_box(OffPolicyState& s) {
  s.low_t = to_tensor(s.act_low);
  s.high_t = to_tensor(s.act_high);
  s.mid_f = ((s.high_t + s.low_t) * 0.5).to(torch::kFloat);
  s.half_f = ((s.high_t - s.low_t) * 0.5).to(torch::kFloat);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Construction
// ---------------------------------------------------------------------------------------------

OffPolicyState make_off_policy(const OffPolicyConfig& cfg, const Env& env, std::uint64_t seed) {
  torch::manual_seed(seed);
  OffPolicyState s;
  s.cfg = cfg;
  s.rng.seed(mix_seed(seed, 0, 7));
  s.n = env.observation_low().size();
  s.m = env.action_low().size();
  s.act_low = env.action_low();
  s.act_high = env.action_high();
  require_finite_box(s.act_low, s.act_high, env.name().c_str());
  set_box(s);
  s.noise_scale = cfg.noise_std * 0.5 * (s.act_high - s.act_low);
  s.actor = make_mlp({s.n, cfg.hidden, cfg.hidden, s.m});
  s.actor_target = detached_copy(s.actor);
  s.actor_opt = make_adam({s.actor.flat}, cfg.actor_lr);
  make_critics(s, 1);
  return s;
}

OffPolicyState make_plcbc_off_policy(const OffPolicyConfig& cfg, const Env& env, PlcbcNetwork clone,
                                     std::uint64_t seed,
                                     std::shared_ptr<const PointLocator> locator) {
  torch::manual_seed(seed);
  OffPolicyState s;
  s.cfg = cfg;
  s.rng.seed(mix_seed(seed, 0, 7));
  s.n = clone->n_inputs();
  s.m = clone->n_outputs();
  if (env.mpc_parameter().size() != s.n)
    throw InputError("plcbc: the law's state size differs from " + env.name() + "'s MPC parameter");
  clone->freeze_location();  // Algorithm 1: only the policy subnetworks learn
  // Action box in MPC coordinates: the law's input bounds, or the env's box where unbounded.
  const auto lo = to_eigen(clone->u_min), hi = to_eigen(clone->u_max);
  s.act_low = lo;
  s.act_high = hi;
  for (int64_t j = 0; j < s.m; ++j) {
    if (!std::isfinite(lo[j]) && s.m == env.action_low().size()) s.act_low[j] = env.action_low()[j];
    if (!std::isfinite(hi[j]) && s.m == env.action_high().size())
      s.act_high[j] = env.action_high()[j];
  }
  set_box(s);
  const Eigen::VectorXd half = 0.5 * (s.act_high - s.act_low);
  s.noise_scale = cfg.noise_std * half;
  if (!s.noise_scale.allFinite())
    throw InputError("plcbc: exploration needs finite input bounds in the law's problem");
  const Eigen::VectorXd sigma =
      cfg.kl_sigma > 0 ? Eigen::VectorXd::Constant(s.m, cfg.kl_sigma * 1.0) : s.noise_scale;
  if ((sigma.array() <= 0).any())
    throw InputError("plcbc: the KL term needs sigma > 0 (set off_policy.kl_sigma or noise_std)");
  s.kl_inv_two_sigma2 = to_tensor((0.5 / sigma.array().square()).matrix());

  s.plcbc = make_plcbc_actor(clone, std::move(locator));  // its own per-region Adam; no actor_opt
  make_critics(s, clone->n_regions());
  return s;
}

// ---------------------------------------------------------------------------------------------
// Acting
// ---------------------------------------------------------------------------------------------

Eigen::VectorXd actor_input(const OffPolicyState& s, const Env& env, const Eigen::VectorXd& obs) {
  return s.plcbc ? env.mpc_parameter() : obs;
}

int64_t region_of(OffPolicyState& s, const Eigen::VectorXd& x) {
  if (!s.plcbc) return 0;
  return plcbc_region(*s.plcbc, x);
}

Eigen::VectorXd actor_action(OffPolicyState& s, const Eigen::VectorXd& x, int64_t region) {
  torch::NoGradGuard no_grad;
  const auto xt = to_row(x);
  torch::Tensor u;
  if (s.plcbc)
    u = s.plcbc->net->action_for_region(xt, torch::full({1}, region, torch::kLong));
  else
    u = squash(s, mlp_forward(s.actor, xt.to(torch::kFloat)));
  return to_eigen(clip_box(s, u.to(torch::kDouble)));
}

Eigen::VectorXd explore_action(OffPolicyState& s, const Eigen::VectorXd& x, int64_t region) {
  Eigen::VectorXd u(s.m);
  if (s.env_steps < s.cfg.random_steps) {
    for (int64_t j = 0; j < s.m; ++j)
      u[j] = s.act_low[j] + (s.act_high[j] - s.act_low[j]) * uniform01(s.rng);
    return u;
  }
  u = actor_action(s, x, region);
  for (int64_t j = 0; j < s.m; ++j) u[j] += s.noise_scale[j] * gaussian(s.rng);
  return u.cwiseMax(s.act_low).cwiseMin(s.act_high);
}

Eigen::VectorXd env_action(const OffPolicyState& s, const Env& env, const Eigen::VectorXd& u) {
  return s.plcbc ? env.action_from_mpc(u) : u;
}

StepResult explore_step(OffPolicyState& s, Env& env, Eigen::VectorXd& x, int64_t& region) {
  const Eigen::VectorXd u = explore_action(s, x, region);
  StepResult res = env.step(env_action(s, env, u));
  Eigen::VectorXd x2 = actor_input(s, env, res.observation);
  const int64_t region2 = region_of(s, x2);
  add(s.buffer, {x, u, res.reward, x2, res.terminated, region, region2});
  ++s.env_steps;
  x = std::move(x2);
  region = region2;
  return res;
}

void snapshot_reference(OffPolicyState& s) {
  if (s.plcbc) snapshot_reference(*s.plcbc);
}

// ---------------------------------------------------------------------------------------------
// One update (Algorithm 2, batched across regions)
// ---------------------------------------------------------------------------------------------

UpdateInfo update(OffPolicyState& s) {
  const auto& c = s.cfg;
  UpdateInfo info;
  const Batch b = sample(s.buffer, c.batch_size, s.rng);

  // 1. Critic target y = r + gamma * not_done * min_j Qbar_j(x', pibar(x')), where for PLCBC
  //    pibar is the target policy of x''s own region.
  torch::Tensor y;
  {
    torch::NoGradGuard no_grad;
    torch::Tensor u2;
    if (s.plcbc)
      u2 = clip_box(s, target_action(*s.plcbc, b.next_state, b.next_region, c.tau));
    else
      u2 = squash(s, mlp_forward(s.actor_target, b.next_state_f));
    if (c.target_noise > 0) {  // TD3 target-policy smoothing
      std::vector<double> eps(static_cast<std::size_t>(c.batch_size * s.m));
      for (auto& e : eps) e = gaussian(s.rng);
      auto noise = torch::tensor(eps, torch::kDouble).view({c.batch_size, s.m});
      const auto half = (s.high_t - s.low_t) * 0.5;
      noise = torch::max(
                  torch::min(noise * c.target_noise, torch::full_like(half, c.target_noise_clip)),
                  torch::full_like(half, -c.target_noise_clip)) *
              half;
      u2 = clip_box(s, u2.to(torch::kDouble) + noise);
    }
    const auto in2 = torch::cat({b.next_state_f, u2.to(torch::kFloat)}, 1);
    auto q2 = mlp_forward(s.critic_targets[0], in2);
    for (std::size_t j = 1; j < s.critic_targets.size(); ++j)
      q2 = torch::min(q2, mlp_forward(s.critic_targets[j], in2));
    y = torch::addcmul(b.reward_f, b.not_done_f, q2, c.gamma);
  }

  // 2. Critic step(s): minimise mean (y - Q_j(x, u))^2.
  const auto& in = b.state_action_f;
  for (std::size_t j = 0; j < s.critics.size(); ++j) {
    const auto loss = torch::mse_loss(mlp_forward(s.critics[j], in), y);
    const auto grads = torch::autograd::grad({loss}, {s.critics[j].flat});
    adam_step(s.critic_opts[j], {s.critics[j].flat}, grads);
    if (j == 0) info.critic_loss = loss.item<double>();
  }
  ++s.critic_updates;
  if (s.critic_updates % c.policy_delay != 0) return info;

  // 3. Actor step: minimise -mean Q_0(x, pi(x)) [+ lambda * mean KL(pi_old || pi) for PLCBC].
  //    PLCBC: each sample uses the policy of its own region only, so a region's parameters get
  //    gradient only from transitions in that region's buffer.
  const auto critic0 = s.critics[0].flat.detach();
  if (s.plcbc) {
    // Only the regions present in the batch take part (see rl/plcbc_actor.h): their parameters
    // as leaf copies, per-region Adam, lazy exact soft target updates.
    auto& a = *s.plcbc;
    const RegionSubset sub = gather_regions(a, b.region);
    const auto mu = subset_action(sub, b.state);  // float64 [B, m]
    const auto in_pi = torch::cat({b.state_f, clip_box(s, mu).to(torch::kFloat)}, 1);
    auto loss = -mlp_forward(s.critics[0], critic0, in_pi).mean();
    if (c.kl_lambda > 0) {
      const auto mu_old = reference_action(a, sub, b.state);
      const auto kl = ((mu - mu_old).square() * s.kl_inv_two_sigma2).sum(1).mean();
      loss = loss + c.kl_lambda * kl.to(torch::kFloat);
    }
    const auto grads = torch::autograd::grad({loss}, {sub.weight, sub.bias});
    apply_actor_step(a, sub, grads[0], grads[1], {c.actor_lr}, c.tau);
  } else {
    const auto mu = squash(s, mlp_forward(s.actor, b.state_f));
    const auto loss = -mlp_forward(s.critics[0], critic0, torch::cat({b.state_f, mu}, 1)).mean();
    const auto grads = torch::autograd::grad({loss}, {s.actor.flat});
    adam_step(s.actor_opt, {s.actor.flat}, grads);
    soft_update(s.actor_target.flat, s.actor.flat, c.tau);
  }
  ++s.actor_updates;
  info.actor_updated = true;

  // 4. Soft target updates of the critics (the actor's are above).
  for (std::size_t j = 0; j < s.critics.size(); ++j)
    soft_update(s.critic_targets[j].flat, s.critics[j].flat, c.tau);
  return info;
}

// ---------------------------------------------------------------------------------------------
// Checkpointing: networks, optimiser states, replay buffers, RNG, counters.
// ---------------------------------------------------------------------------------------------

void save_off_policy(torch::serialize::OutputArchive& ar, const OffPolicyState& s) {
  if (s.plcbc) {
    save_plcbc_actor(ar, *s.plcbc);
  } else {
    save_mlp(ar, "actor", s.actor);
    save_mlp(ar, "actor_target", s.actor_target);
    save_adam(ar, "actor_opt", s.actor_opt);
  }
  for (std::size_t j = 0; j < s.critics.size(); ++j) {
    save_mlp(ar, "critic" + std::to_string(j), s.critics[j]);
    save_mlp(ar, "critic_target" + std::to_string(j), s.critic_targets[j]);
    save_adam(ar, "critic_opt" + std::to_string(j), s.critic_opts[j]);
  }
  save_buffer(ar, "buffer", s.buffer);
  save_string(ar, "rng", rng_to_string(s.rng));
  save_int(ar, "env_steps", s.env_steps);
  save_int(ar, "critic_updates", s.critic_updates);
  save_int(ar, "actor_updates", s.actor_updates);
}

void load_off_policy(torch::serialize::InputArchive& ar, OffPolicyState& s) {
  if (s.plcbc) {
    load_plcbc_actor(ar, *s.plcbc);
  } else {
    load_mlp(ar, "actor", s.actor);
    load_mlp(ar, "actor_target", s.actor_target);
    load_adam(ar, "actor_opt", s.actor_opt);
  }
  for (std::size_t j = 0; j < s.critics.size(); ++j) {
    load_mlp(ar, "critic" + std::to_string(j), s.critics[j]);
    load_mlp(ar, "critic_target" + std::to_string(j), s.critic_targets[j]);
    load_adam(ar, "critic_opt" + std::to_string(j), s.critic_opts[j]);
  }
  load_buffer(ar, "buffer", s.buffer);
  rng_from_string(s.rng, load_string(ar, "rng"));
  s.env_steps = load_int(ar, "env_steps");
  s.critic_updates = load_int(ar, "critic_updates");
  s.actor_updates = load_int(ar, "actor_updates");
}

}  // namespace plcbc::rl
