// The shared half of the off-policy core (DDPG, TD3 and PLCBC-DDPG): critics, replay, exploration.
#include "rl/off_policy_core.h"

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

ActionBox make_action_box(const Eigen::VectorXd& low, const Eigen::VectorXd& high,
                          double noise_std, const std::string& who) {
  if (low.size() != high.size() || !low.allFinite() || !high.allFinite() ||
      (high.array() <= low.array()).any())
    throw InputError(who + ": the action box must be finite and non-empty");
  ActionBox b;
  b.low = low;
  b.high = high;
  b.low_t = to_row(low).squeeze(0);
  b.high_t = to_row(high).squeeze(0);
  b.noise_scale = noise_std * b.half();
  return b;
}

torch::Tensor clip_box(const ActionBox& box, const torch::Tensor& u) {
  return torch::max(torch::min(u.to(torch::kDouble), box.high_t), box.low_t);
}

Eigen::VectorXd clip_box(const ActionBox& box, const Eigen::VectorXd& u) {
  return u.cwiseMin(box.high).cwiseMax(box.low);
}

namespace {
struct InwardClip : torch::autograd::Function<InwardClip> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& u,
                               const torch::Tensor& low, const torch::Tensor& high) {
    ctx->save_for_backward({u, low, high});
    return torch::max(torch::min(u, high), low);
  }
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad_out) {
    const auto saved = ctx->get_saved_variables();
    const auto &u = saved[0], &low = saved[1], &high = saved[2];
    const auto& g = grad_out[0];
    // A descent step moves u by -g: inward from above the box when g > 0, from below when g < 0.
    const auto pass = ((u >= low) & (u <= high)) | ((u > high) & (g > 0)) | ((u < low) & (g < 0));
    return {g * pass.to(g.scalar_type()), torch::Tensor(), torch::Tensor()};
  }
};
}  // namespace

torch::Tensor clip_box_inward(const ActionBox& box, const torch::Tensor& u) {
  return InwardClip::apply(u.to(torch::kDouble), box.low_t, box.high_t);
}

OffPolicyCore make_core(const OffPolicyConfig& cfg, ActionBox box, int64_t critic_in,
                        int64_t n_x, int64_t n_regions, std::uint64_t seed) {
  OffPolicyCore c;
  c.cfg = cfg;
  c.m = box.low.size();
  c.box = std::move(box);
  c.rng.seed(mix_seed(seed, 0, 7));
  for (int j = 0; j < cfg.n_critics; ++j) {
    c.critics.push_back(make_mlp({critic_in + c.m, cfg.hidden, cfg.hidden, 1}));
    c.critic_targets.push_back(detached_copy(c.critics.back()));
    c.critic_opts.push_back(make_adam({c.critics.back().flat}, cfg.critic_lr));
  }
  c.buffer = make_replay_buffer(critic_in, c.m, n_regions, cfg.buffer_size, n_x);
  return c;
}

Eigen::VectorXd explore(OffPolicyCore& c, const Eigen::VectorXd& u) {
  const auto& b = c.box;
  Eigen::VectorXd e(c.m);
  if (c.env_steps < c.cfg.random_steps) {
    for (int64_t j = 0; j < c.m; ++j) e[j] = b.low[j] + (b.high[j] - b.low[j]) * uniform01(c.rng);
    return e;
  }
  for (int64_t j = 0; j < c.m; ++j) e[j] = u[j] + b.noise_scale[j] * gaussian(c.rng);
  return clip_box(b, e);
}

torch::Tensor critic_target(OffPolicyCore& c, const Batch& b, const torch::Tensor& u2_in) {
  torch::NoGradGuard no_grad;
  const auto& cfg = c.cfg;
  torch::Tensor u2 = u2_in;
  if (cfg.target_noise > 0) {  // TD3 target-policy smoothing, in units of the half range
    const int64_t rows = u2.size(0);
    std::vector<double> eps(static_cast<std::size_t>(rows * c.m));
    for (auto& e : eps) e = gaussian(c.rng);
    const auto half = (c.box.high_t - c.box.low_t) * 0.5;
    const auto noise = (torch::tensor(eps, torch::kDouble).view({rows, c.m}) * cfg.target_noise)
                           .clamp(-cfg.target_noise_clip, cfg.target_noise_clip) *
                       half;
    u2 = clip_box(c.box, u2.to(torch::kDouble) + noise);
  }
  const auto in2 = torch::cat({b.next_state_f, u2.to(torch::kFloat)}, 1);
  auto q2 = mlp_forward(c.critic_targets[0], in2);
  for (std::size_t j = 1; j < c.critic_targets.size(); ++j)
    q2 = torch::min(q2, mlp_forward(c.critic_targets[j], in2));
  return torch::addcmul(b.reward_f, b.not_done_f, q2, cfg.gamma);
}

double critic_step(OffPolicyCore& c, const Batch& b, const torch::Tensor& y) {
  double loss0 = 0.0;
  for (std::size_t j = 0; j < c.critics.size(); ++j) {
    const auto loss = torch::mse_loss(mlp_forward(c.critics[j], b.state_action_f), y);
    const auto grads = torch::autograd::grad({loss}, {c.critics[j].flat});
    adam_step(c.critic_opts[j], {c.critics[j].flat}, grads);
    if (j == 0) loss0 = loss.item<double>();
  }
  ++c.critic_updates;
  return loss0;
}

bool actor_due(const OffPolicyCore& c) { return c.critic_updates % c.cfg.policy_delay == 0; }

torch::Tensor actor_q_loss(const OffPolicyCore& c, const Batch& b, const torch::Tensor& u) {
  const auto& q = c.critics[0];
  const auto in = torch::cat({b.state_f, u.to(torch::kFloat)}, 1);
  return -mlp_forward(q, q.flat.detach(), in).mean();
}

void finish_actor_update(OffPolicyCore& c) {
  ++c.actor_updates;
  for (std::size_t j = 0; j < c.critics.size(); ++j)
    soft_update(c.critic_targets[j].flat, c.critics[j].flat, c.cfg.tau);
}

void save_core(torch::serialize::OutputArchive& ar, const OffPolicyCore& c) {
  for (std::size_t j = 0; j < c.critics.size(); ++j) {
    save_mlp(ar, "critic" + std::to_string(j), c.critics[j]);
    save_mlp(ar, "critic_target" + std::to_string(j), c.critic_targets[j]);
    save_adam(ar, "critic_opt" + std::to_string(j), c.critic_opts[j]);
  }
  save_buffer(ar, "buffer", c.buffer);
  save_string(ar, "rng", rng_to_string(c.rng));
  save_int(ar, "env_steps", c.env_steps);
  save_int(ar, "critic_updates", c.critic_updates);
  save_int(ar, "actor_updates", c.actor_updates);
}

void load_core(torch::serialize::InputArchive& ar, OffPolicyCore& c) {
  for (std::size_t j = 0; j < c.critics.size(); ++j) {
    load_mlp(ar, "critic" + std::to_string(j), c.critics[j]);
    load_mlp(ar, "critic_target" + std::to_string(j), c.critic_targets[j]);
    load_adam(ar, "critic_opt" + std::to_string(j), c.critic_opts[j]);
  }
  load_buffer(ar, "buffer", c.buffer);
  rng_from_string(c.rng, load_string(ar, "rng"));
  c.env_steps = load_int(ar, "env_steps");
  c.critic_updates = load_int(ar, "critic_updates");
  c.actor_updates = load_int(ar, "actor_updates");
}

}  // namespace plcbc::rl
