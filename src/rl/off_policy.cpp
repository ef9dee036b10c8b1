// TD3 / DDPG / PLCBC-DDPG: one update, read top to bottom (the header says which is which).
#include "rl/off_policy.h"

#include <algorithm>

#include "common/errors.h"
#include "rl/archive.h"
#include "rl/rl_random.h"

namespace plcbc::rl {

ActionBox make_action_box(const Eigen::VectorXd& low, const Eigen::VectorXd& high,
                          double noise_std, const std::string& who) {
  if (low.size() != high.size() || !low.allFinite() || !high.allFinite() ||
      (high.array() <= low.array()).any())
    throw InputError(who + ": the action box must be finite and non-empty");
  return {low, high, noise_std * 0.5 * (high - low)};
}

void clip_columns(const ActionBox& box, nn::Mat<double>& u) {
  u = u.cwiseMin(box.high.replicate(1, u.cols())).cwiseMax(box.low.replicate(1, u.cols()));
}

void clip_backward(const ActionBox& box, ClipGradient how, const nn::Mat<double>& mu,
                   nn::Mat<double>& g) {
  for (Eigen::Index k = 0; k < mu.cols(); ++k)
    for (Eigen::Index j = 0; j < mu.rows(); ++j) {
      const double v = mu(j, k), lo = box.low[j], hi = box.high[j];
      const bool inside = v >= lo && v <= hi;
      // A descent step moves mu by -g: back into the box from above when g > 0, from below
      // when g < 0.
      const bool inward = (v > hi && g(j, k) > 0) || (v < lo && g(j, k) < 0);
      if (!(inside || (how == ClipGradient::Inward && inward))) g(j, k) = 0.0;
    }
}

OffPolicy make_off_policy(const OffPolicyConfig& cfg, ActionBox box, std::unique_ptr<Actor> actor,
                          int64_t critic_state_size, int64_t n_x, int64_t n_regions,
                          std::uint64_t seed, std::mt19937_64& init) {
  OffPolicy a;
  a.cfg = cfg;
  const int64_t m = box.low.size();
  a.box = std::move(box);
  a.actor = std::move(actor);
  a.rng.seed(mix_seed(seed, 0, 7));
  const int in = static_cast<int>(critic_state_size + m);
  for (int j = 0; j < cfg.n_critics; ++j) {
    a.critics.push_back(nn::make_mlp<float>({in, cfg.hidden, cfg.hidden, 1}, init));
    a.critic_targets.push_back(a.critics.back());
    a.critic_opts.push_back(nn::make_adam<float>(a.critics.back().params.size(), cfg.critic_lr));
  }
  a.buffer = make_replay_buffer(critic_state_size, m, n_regions, cfg.buffer_size, n_x);
  const Eigen::VectorXd sigma = cfg.kl_sigma * a.box.half();
  a.kl_inv_sigma2 = sigma.array().square().inverse();
  return a;
}

Eigen::VectorXd explore(OffPolicy& a, const Eigen::VectorXd& u) {
  const ActionBox& b = a.box;
  Eigen::VectorXd e(u.size());
  if (a.env_steps < a.cfg.random_steps) {
    for (Eigen::Index j = 0; j < e.size(); ++j)
      e[j] = b.low[j] + (b.high[j] - b.low[j]) * uniform01(a.rng);
    return e;
  }
  for (Eigen::Index j = 0; j < e.size(); ++j) e[j] = u[j] + b.noise_scale[j] * gaussian(a.rng);
  return b.clip(e);
}

void store(OffPolicy& a, const Observation& o, const Eigen::VectorXd& u, double reward,
           const Observation& o2, bool terminal) {
  add(a.buffer, {o.obs, u, reward, o2.obs, terminal, o.region, o2.region, o.x, o2.x});
  ++a.env_steps;
}

Observation explore_step(OffPolicy& a, Env& env, const Observation& o, std::uint64_t next_seed) {
  const Eigen::VectorXd u = explore(a, a.actor->act(o));
  const StepResult res = env.step(a.actor->to_env(env, u));
  const Observation o2 = a.actor->observe(env, res.observation);
  store(a, o, u, res.reward, o2, res.terminated);
  if (res.terminated || res.truncated) return a.actor->observe(env, env.reset(next_seed));
  return o2;
}

namespace {

/// [s; u] with s from `state` (float, [n, B]) and u [m, B] into `out` (the critics' input).
template <class State>
void stack(const State& state, const nn::Mat<double>& u, nn::Mat<float>& out) {
  out.resize(state.rows() + u.rows(), state.cols());
  out.topRows(state.rows()) = state;
  out.bottomRows(u.rows()) = u.cast<float>();
}

}  // namespace

template <class T>
double critic_loss_gradient(const nn::Mlp<T>& critic, const nn::Mat<T>& sa, const nn::Mat<T>& y,
                            nn::Tape<T>& tape, nn::Vec<T>& grad) {
  const nn::Mat<T> err = nn::forward(critic, sa, tape) - y;
  const T B = static_cast<T>(sa.cols());
  nn::backward(critic, tape, (err * (T(2) / B)).eval(), &grad, nullptr);
  return static_cast<double>(err.squaredNorm() / B);
}

template <class T>
void q_term_gradient(const nn::Mlp<T>& critic, const nn::Mat<T>& sa, Eigen::Index m,
                     nn::Tape<T>& tape, nn::Mat<T>& du) {
  nn::forward(critic, sa, tape);
  const nn::Mat<T> dq = nn::Mat<T>::Constant(1, sa.cols(), T(-1) / static_cast<T>(sa.cols()));
  nn::Mat<T> dsa;
  nn::backward(critic, tape, dq, nullptr, &dsa);
  du = dsa.bottomRows(m);
}

void add_kl_gradient(double lambda, const Eigen::VectorXd& inv_sigma2, const nn::Mat<double>& mu,
                     const nn::Mat<double>& mu_old, nn::Mat<double>& dmu) {
  dmu += (lambda / static_cast<double>(mu.cols())) * (inv_sigma2.asDiagonal() * (mu - mu_old));
}

template double critic_loss_gradient<float>(const nn::Mlp<float>&, const nn::Mat<float>&,
                                            const nn::Mat<float>&, nn::Tape<float>&,
                                            nn::Vec<float>&);
template double critic_loss_gradient<double>(const nn::Mlp<double>&, const nn::Mat<double>&,
                                             const nn::Mat<double>&, nn::Tape<double>&,
                                             nn::Vec<double>&);
template void q_term_gradient<float>(const nn::Mlp<float>&, const nn::Mat<float>&, Eigen::Index,
                                     nn::Tape<float>&, nn::Mat<float>&);
template void q_term_gradient<double>(const nn::Mlp<double>&, const nn::Mat<double>&,
                                      Eigen::Index, nn::Tape<double>&, nn::Mat<double>&);

UpdateInfo update(OffPolicy& a) {
  const OffPolicyConfig& cfg = a.cfg;
  UpdateWork& w = a.work;
  sample(a.buffer, cfg.batch_size, a.rng, w.batch);
  const Batch& b = w.batch;
  const Eigen::Index B = b.size(), n = a.buffer.n, m = a.buffer.m;
  const auto state = b.state_action.topRows(n);
  UpdateInfo info;

  // 1. Critic target: y = r + gamma (1 - d) min_j Qbar_j(s', u2), u2 = the target policy at s'
  //    (TD3: plus clipped Gaussian smoothing noise, in units of the half range).
  a.actor->target_actions(b, w.u2);
  if (cfg.target_noise > 0) {
    const Eigen::VectorXd half = a.box.half();
    for (Eigen::Index k = 0; k < B; ++k)
      for (Eigen::Index j = 0; j < m; ++j)
        w.u2(j, k) += std::clamp(gaussian(a.rng) * cfg.target_noise, -cfg.target_noise_clip,
                                 cfg.target_noise_clip) * half[j];
    clip_columns(a.box, w.u2);
  }
  stack(b.next_state, w.u2, w.next_sa);
  w.q2 = nn::forward(a.critic_targets[0], w.next_sa, w.tape);
  for (std::size_t j = 1; j < a.critic_targets.size(); ++j)
    w.q2 = w.q2.cwiseMin(nn::forward(a.critic_targets[j], w.next_sa, w.tape));
  w.y = (b.reward + static_cast<float>(cfg.gamma) * b.not_done.cwiseProduct(w.q2.row(0).transpose()))
            .transpose();

  // 2. Critic step: one Adam step of each critic on mean_k (Q_j(s_k, u_k) - y_k)^2.
  for (std::size_t j = 0; j < a.critics.size(); ++j) {
    const double loss = critic_loss_gradient(a.critics[j], b.state_action, w.y, w.tape, w.grad);
    if (j == 0) info.critic_loss = loss;
    nn::adam_step(a.critic_opts[j], a.critics[j].params, w.grad);
  }
  ++a.critic_updates;
  if (a.critic_updates % cfg.policy_delay != 0) return info;

  // 3. Delayed actor step: minimise -mean_k Q_0(s_k, clip(mu(s_k))), and for PLCBC
  //    + kl_lambda * mean_k KL(pi_old || pi) with both read as N(mu, diag(sigma^2)):
  //    KL = sum_j (mu_j - mu_old_j)^2 / (2 sigma_j^2), exactly.
  const nn::Mat<double>& mu = a.actor->mean(b);
  w.u = mu;
  clip_columns(a.box, w.u);
  stack(state, w.u, w.sa);
  q_term_gradient(a.critics[0], w.sa, m, w.tape, w.du);
  w.dmu = w.du.cast<double>();
  clip_backward(a.box, cfg.clip_gradient, mu, w.dmu);
  if (const nn::Mat<double>* mu_old = a.actor->reference_mean(b); mu_old && cfg.kl_lambda > 0)
    add_kl_gradient(cfg.kl_lambda, a.kl_inv_sigma2, mu, *mu_old, w.dmu);
  a.actor->learn(w.dmu);  // its Adam step and its targets' soft update

  // 4. Target update of the critics.
  for (std::size_t j = 0; j < a.critics.size(); ++j)
    nn::soft_update(a.critic_targets[j].params, a.critics[j].params, cfg.tau);
  ++a.actor_updates;
  info.actor_updated = true;
  return info;
}

void save(torch::serialize::OutputArchive& ar, const OffPolicy& a) {
  a.actor->save(ar);
  for (std::size_t j = 0; j < a.critics.size(); ++j) {
    const std::string i = std::to_string(j);
    save_net(ar, "critic" + i, a.critics[j]);
    save_net(ar, "critic_target" + i, a.critic_targets[j]);
    save_adam(ar, "critic_opt" + i, a.critic_opts[j]);
  }
  save_buffer(ar, "buffer", a.buffer);
  save_string(ar, "rng", rng_to_string(a.rng));
  save_int(ar, "env_steps", a.env_steps);
  save_int(ar, "critic_updates", a.critic_updates);
  save_int(ar, "actor_updates", a.actor_updates);
}

void load(torch::serialize::InputArchive& ar, OffPolicy& a) {
  a.actor->load(ar);
  for (std::size_t j = 0; j < a.critics.size(); ++j) {
    const std::string i = std::to_string(j);
    load_net(ar, "critic" + i, a.critics[j]);
    load_net(ar, "critic_target" + i, a.critic_targets[j]);
    load_adam(ar, "critic_opt" + i, a.critic_opts[j]);
  }
  load_buffer(ar, "buffer", a.buffer);
  rng_from_string(a.rng, load_string(ar, "rng"));
  a.env_steps = load_int(ar, "env_steps");
  a.critic_updates = load_int(ar, "critic_updates");
  a.actor_updates = load_int(ar, "actor_updates");
  if (a.env_steps < 0 || a.critic_updates < 0 || a.actor_updates < 0)
    throw InputError("checkpoint: a step or update count is negative");
}

}  // namespace plcbc::rl
