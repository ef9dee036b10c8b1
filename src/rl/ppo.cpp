// DPPO: PPO-clip (Schulman et al. 2017) with GAE, data from parallel worker threads, synchronous
// updates (Heess et al. 2017). Read top to bottom: networks, collection, advantages, update.
#include "rl/ppo.h"

#include <torch/torch.h>

#include <cmath>
#include <exception>
#include <thread>

#include "rl/learning_reward.h"
#include "rl/rl_random.h"
#include "rl/tensor_net.h"

namespace plcbc::rl {

namespace {

/// One worker's episode.
struct Rollout {
  std::vector<Eigen::VectorXd> obs, act;  // act: the raw Gaussian sample (normalised units)
  std::vector<double> logp, value, reward;
  double last_value = 0.0;  // V(final obs) if truncated, 0 if terminated
  bool terminated = false;
  EpisodeStats stats;
};

class PpoAgent : public Agent {
 public:
  PpoAgent(const PpoConfig& cfg, const Env& env, std::uint64_t seed, StepRules rules)
      : Agent(std::move(rules)), cfg_(cfg), seed_(seed) {
    torch::manual_seed(seed);
    rng_.seed(mix_seed(seed, 0, 11));
    n_ = env.observation_low().size();
    m_ = env.action_low().size();
    mid_ = 0.5 * (env.action_high() + env.action_low());
    half_ = 0.5 * (env.action_high() - env.action_low());
    policy_ = make_mlp({n_, cfg.hidden, cfg.hidden, m_});
    value_ = make_mlp({n_, cfg.hidden, cfg.hidden, 1});
    log_std_ = torch::full({m_}, cfg.init_log_std, torch::kFloat).set_requires_grad(true);
    opt_ = make_adam(params(), cfg.lr);
  }

  std::vector<EpisodeStats> train(const Env& env, int64_t first, int64_t max_episodes) override {
    // 1. Collection: one episode per worker thread, merged in worker order (deterministic).
    const int64_t k = std::min<int64_t>(cfg_.workers, max_episodes);
    std::vector<Rollout> rollouts(static_cast<std::size_t>(k));
    std::vector<std::thread> threads;
    std::vector<std::exception_ptr> failed(static_cast<std::size_t>(k));  // a worker's exception
    for (int64_t w = 0; w < k; ++w)
      threads.emplace_back([&, w] {
        try {
          rollouts[w] = collect(env, first + w);
        } catch (...) {
          failed[w] = std::current_exception();
        }
      });
    for (auto& t : threads) t.join();
    for (const auto& e : failed)  // the first worker's, once all have stopped
      if (e) std::rethrow_exception(e);
    // 2. Advantages (GAE) and the update.
    learn(rollouts);
    std::vector<EpisodeStats> out;
    for (const auto& r : rollouts) out.push_back(r.stats);
    return out;
  }

  Eigen::VectorXd policy_action(const Env&, const Eigen::VectorXd& obs) override {
    torch::InferenceMode inference;
    const Eigen::VectorXd mean = forward_mean(obs);
    return to_env(mean);
  }

  int64_t updates() const override { return updates_; }

  void save(torch::serialize::OutputArchive& ar) const override {
    save_mlp(ar, "policy", policy_);
    save_mlp(ar, "value", value_);
    ar.write("log_std", log_std_.detach());
    save_adam(ar, "opt", opt_);
    save_string(ar, "rng", rng_to_string(rng_));
    save_int(ar, "updates", updates_);
  }

  void load(torch::serialize::InputArchive& ar) override {
    load_mlp(ar, "policy", policy_);
    load_mlp(ar, "value", value_);
    torch::Tensor t;
    ar.read("log_std", t);
    assign(log_std_, t, "log_std");
    load_adam(ar, "opt", opt_);
    rng_from_string(rng_, load_string(ar, "rng"));
    updates_ = load_int(ar, "updates");
  }

 private:
  std::vector<torch::Tensor> params() const { return {policy_.flat, value_.flat, log_std_}; }

  torch::Tensor row(const Eigen::VectorXd& v) const {
    return torch::from_blob(const_cast<double*>(v.data()), {1, v.size()}, torch::kDouble)
        .to(torch::kFloat);
  }
  Eigen::VectorXd forward_mean(const Eigen::VectorXd& obs) const {
    const auto mu = mlp_forward(policy_, row(obs)).to(torch::kDouble).contiguous();
    return Eigen::Map<const Eigen::VectorXd>(mu.data_ptr<double>(), m_);
  }
  double forward_value(const Eigen::VectorXd& obs) const {
    return mlp_forward(value_, row(obs)).item<double>();
  }
  /// Normalised action -> env action (the env clips; we clip too, so the box is explicit).
  Eigen::VectorXd to_env(const Eigen::VectorXd& a) const {
    return (mid_.array() + half_.array() * a.array().max(-1.0).min(1.0)).matrix();
  }

  Rollout collect(const Env& proto, int64_t episode) const {
    torch::InferenceMode inference;
    auto env = proto.clone();
    std::mt19937_64 noise(mix_seed(seed_, static_cast<std::uint64_t>(episode), 3));
    const auto log_std = log_std_.detach().to(torch::kDouble).contiguous();
    const Eigen::VectorXd sd =
        Eigen::Map<const Eigen::VectorXd>(log_std.data_ptr<double>(), m_).array().exp();
    Rollout r;
    const auto policy = [&](const Env& e, const Eigen::VectorXd& obs) {
      const Eigen::VectorXd mean = forward_mean(obs);
      Eigen::VectorXd a(m_);
      double logp = 0.0;
      for (int64_t j = 0; j < m_; ++j) {
        const double z = gaussian(noise);
        a[j] = mean[j] + sd[j] * z;
        logp += -0.5 * z * z - std::log(sd[j]) - 0.5 * std::log(2 * M_PI);
      }
      r.obs.push_back(obs);
      r.act.push_back(a);
      r.logp.push_back(logp);
      r.value.push_back(forward_value(obs));
      // The env gets the filtered action; the likelihood ratio stays the policy's own sample's.
      return guard(e, to_env(a), &r.stats);
    };
    Eigen::VectorXd last_obs;
    const auto after_step = [&](const RolloutRow& row, const StepResult& res) {
      r.reward.push_back(learning_reward(res.reward, row.violations, violation_cost()));
      r.terminated = res.terminated;
      last_obs = res.observation;
    };
    run_training_episode(*env, episode_seed(seed_, episode), r.stats, policy, after_step);
    // Bootstrap from the last state unless the episode truly terminated.
    if (!r.reward.empty() && !r.terminated) r.last_value = forward_value(last_obs);
    return r;
  }

  void learn(const std::vector<Rollout>& rollouts) {
    // GAE: A_t = sum_l (gamma lambda)^l delta_{t+l}, delta_t = r_t + gamma V_{t+1} - V_t.
    std::vector<double> adv, ret;
    std::vector<float> obs, act, logp;
    for (const auto& r : rollouts) {
      const std::size_t T = r.reward.size();
      std::vector<double> a(T);
      double next_adv = 0.0, next_value = r.last_value;
      for (std::size_t t = T; t-- > 0;) {
        const double delta = r.reward[t] + cfg_.gamma * next_value - r.value[t];
        next_adv = delta + cfg_.gamma * cfg_.gae_lambda * next_adv;
        a[t] = next_adv;
        next_value = r.value[t];
      }
      for (std::size_t t = 0; t < T; ++t) {
        adv.push_back(a[t]);
        ret.push_back(a[t] + r.value[t]);
        for (int64_t j = 0; j < n_; ++j) obs.push_back(static_cast<float>(r.obs[t][j]));
        for (int64_t j = 0; j < m_; ++j) act.push_back(static_cast<float>(r.act[t][j]));
        logp.push_back(static_cast<float>(r.logp[t]));
      }
    }
    const int64_t N = static_cast<int64_t>(adv.size());
    const auto O = torch::tensor(obs).view({N, n_}), A = torch::tensor(act).view({N, m_});
    const auto LP = torch::tensor(logp), R = torch::tensor(ret).to(torch::kFloat);
    auto ADV = torch::tensor(adv).to(torch::kFloat);
    ADV = (ADV - ADV.mean()) / (ADV.std() + 1e-8);

    std::vector<int64_t> perm(static_cast<std::size_t>(N));
    for (int e = 0; e < cfg_.epochs; ++e) {
      for (int64_t i = 0; i < N; ++i) perm[i] = i;
      for (int64_t i = N - 1; i > 0; --i)  // Fisher-Yates with the agent's generator
        std::swap(perm[i], perm[static_cast<int64_t>(rng_() % static_cast<uint64_t>(i + 1))]);
      for (int64_t start = 0; start < N; start += cfg_.minibatch) {
        const int64_t B = std::min<int64_t>(cfg_.minibatch, N - start);
        const auto idx = torch::from_blob(perm.data() + start, {B}, torch::kLong).clone();
        minibatch_step(O.index_select(0, idx), A.index_select(0, idx), LP.index_select(0, idx),
                       ADV.index_select(0, idx), R.index_select(0, idx));
      }
    }
  }

  void minibatch_step(const torch::Tensor& o, const torch::Tensor& a, const torch::Tensor& old_logp,
                      const torch::Tensor& adv, const torch::Tensor& ret) {
    const auto mean = mlp_forward(policy_, o);
    const auto logp =
        (-0.5 * ((a - mean) * torch::exp(-log_std_)).square() - log_std_ - 0.5 * std::log(2 * M_PI))
            .sum(1);
    const auto ratio = torch::exp(logp - old_logp);
    const auto pg =
        torch::max(-adv * ratio, -adv * torch::clamp(ratio, 1 - cfg_.clip, 1 + cfg_.clip)).mean();
    const auto v = mlp_forward(value_, o).squeeze(1);
    const auto v_loss = 0.5 * (v - ret).square().mean();
    const auto entropy = (log_std_ + 0.5 * std::log(2 * M_PI * M_E)).sum();
    const auto loss = pg + cfg_.value_coef * v_loss - cfg_.entropy_coef * entropy;
    auto grads = torch::autograd::grad({loss}, params());
    if (cfg_.max_grad_norm > 0) {
      torch::NoGradGuard ng;
      double sq = 0.0;
      for (const auto& g : grads) sq += g.square().sum().item<double>();
      const double norm = std::sqrt(sq);
      if (norm > cfg_.max_grad_norm)
        for (auto& g : grads) g.mul_(cfg_.max_grad_norm / (norm + 1e-6));
    }
    adam_step(opt_, params(), grads);
    ++updates_;
  }

  PpoConfig cfg_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  int64_t n_ = 0, m_ = 0;
  Eigen::VectorXd mid_, half_;
  FlatMlp policy_, value_;
  torch::Tensor log_std_;
  AdamState opt_;
  int64_t updates_ = 0;
};

}  // namespace

std::unique_ptr<Agent> make_ppo_agent(const PpoConfig& cfg, const Env& env, std::uint64_t seed,
                                      StepRules rules) {
  return std::make_unique<PpoAgent>(cfg, env, seed, std::move(rules));
}

}  // namespace plcbc::rl
