// DPPO: PPO-clip (Schulman et al. 2017) with GAE, data from parallel worker threads, synchronous
// updates (Heess et al. 2017). Read top to bottom: networks, collection, advantages, update.
#include "rl/ppo.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <thread>

#include "rl/archive.h"
#include "rl/learning_reward.h"
#include "rl/nn.h"
#include "rl/rl_random.h"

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
    rng_.seed(mix_seed(seed, 0, 11));
    std::mt19937_64 init(mix_seed(seed, 0, 5));  // network initialisation: policy, then value
    n_ = env.observation_low().size();
    m_ = env.action_low().size();
    mid_ = 0.5 * (env.action_high() + env.action_low());
    half_ = 0.5 * (env.action_high() - env.action_low());
    const int n = static_cast<int>(n_), m = static_cast<int>(m_);
    policy_ = nn::make_mlp<float>({n, cfg.hidden, cfg.hidden, m}, init);
    value_ = nn::make_mlp<float>({n, cfg.hidden, cfg.hidden, 1}, init);
    log_std_ = nn::Vec<float>::Constant(m, static_cast<float>(cfg.init_log_std));
    policy_opt_ = nn::make_adam<float>(policy_.params.size(), cfg.lr);
    value_opt_ = nn::make_adam<float>(value_.params.size(), cfg.lr);
    log_std_opt_ = nn::make_adam<float>(m, cfg.lr);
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
    return to_env(forward_mean(obs));
  }

  int64_t updates() const override { return updates_; }

  void save(torch::serialize::OutputArchive& ar) const override {
    save_net(ar, "policy", policy_);
    save_net(ar, "value", value_);
    save_array(ar, "log_std", log_std_);
    save_adam(ar, "policy_opt", policy_opt_);
    save_adam(ar, "value_opt", value_opt_);
    save_adam(ar, "log_std_opt", log_std_opt_);
    save_string(ar, "rng", rng_to_string(rng_));
    save_int(ar, "updates", updates_);
  }

  void load(torch::serialize::InputArchive& ar) override {
    load_net(ar, "policy", policy_);
    load_net(ar, "value", value_);
    load_array(ar, "log_std", log_std_);
    load_adam(ar, "policy_opt", policy_opt_);
    load_adam(ar, "value_opt", value_opt_);
    load_adam(ar, "log_std_opt", log_std_opt_);
    rng_from_string(rng_, load_string(ar, "rng"));
    updates_ = load_int(ar, "updates");
  }

 private:
  Eigen::VectorXd forward_mean(const Eigen::VectorXd& obs) const {
    return nn::forward_one(policy_, nn::Vec<float>(obs.cast<float>())).cast<double>();
  }
  double forward_value(const Eigen::VectorXd& obs) const {
    return nn::forward_one(value_, nn::Vec<float>(obs.cast<float>()))[0];
  }
  /// Normalised action -> env action (the env clips; we clip too, so the box is explicit).
  Eigen::VectorXd to_env(const Eigen::VectorXd& a) const {
    return (mid_.array() + half_.array() * a.array().max(-1.0).min(1.0)).matrix();
  }

  Rollout collect(const Env& proto, int64_t episode) const {
    auto env = proto.clone();
    std::mt19937_64 noise(mix_seed(seed_, static_cast<std::uint64_t>(episode), 3));
    const Eigen::VectorXd sd = log_std_.cast<double>().array().exp();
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
    const auto N = static_cast<Eigen::Index>(adv.size());
    const Eigen::Map<const nn::Mat<float>> O(obs.data(), n_, N), A(act.data(), m_, N);
    const Eigen::Map<const nn::Vec<float>> LP(logp.data(), N);
    const nn::Vec<float> R = Eigen::Map<const Eigen::VectorXd>(ret.data(), N).cast<float>();
    nn::Vec<float> ADV = Eigen::Map<const Eigen::VectorXd>(adv.data(), N).cast<float>();
    const float adv_std = std::sqrt((ADV.array() - ADV.mean()).square().sum() /
                                    static_cast<float>(std::max<Eigen::Index>(N - 1, 1)));
    ADV = (ADV.array() - ADV.mean()) / (adv_std + 1e-8f);

    std::vector<int64_t> perm(static_cast<std::size_t>(N));
    nn::Mat<float> o, a;
    nn::Vec<float> lp, ad, rt;
    for (int e = 0; e < cfg_.epochs; ++e) {
      for (int64_t i = 0; i < N; ++i) perm[i] = i;
      for (int64_t i = N - 1; i > 0; --i)  // Fisher-Yates with the agent's generator
        std::swap(perm[i], perm[static_cast<int64_t>(rng_() % static_cast<uint64_t>(i + 1))]);
      for (int64_t start = 0; start < N; start += cfg_.minibatch) {
        const int64_t B = std::min<int64_t>(cfg_.minibatch, N - start);
        o.resize(n_, B), a.resize(m_, B), lp.resize(B), ad.resize(B), rt.resize(B);
        for (int64_t k = 0; k < B; ++k) {
          const int64_t j = perm[static_cast<std::size_t>(start + k)];
          o.col(k) = O.col(j), a.col(k) = A.col(j);
          lp[k] = LP[j], ad[k] = ADV[j], rt[k] = R[j];
        }
        minibatch_step(o, a, lp, ad, rt);
      }
    }
  }

  /// One Adam step on PPO's minibatch loss (ppo_loss_gradient), the gradient's global norm
  /// clipped to max_grad_norm.
  void minibatch_step(const nn::Mat<float>& o, const nn::Mat<float>& a,
                      const nn::Vec<float>& old_logp, const nn::Vec<float>& adv,
                      const nn::Vec<float>& ret) {
    ppo_loss_gradient(cfg_, policy_, value_, log_std_, o, a, old_logp, adv, ret, policy_tape_,
                      value_tape_, grad_);
    if (cfg_.max_grad_norm > 0) {
      const double norm = std::sqrt(static_cast<double>(
          grad_.policy.squaredNorm() + grad_.value.squaredNorm() + grad_.log_std.squaredNorm()));
      if (norm > cfg_.max_grad_norm) {
        const float scale = static_cast<float>(cfg_.max_grad_norm / (norm + 1e-6));
        grad_.policy *= scale, grad_.value *= scale, grad_.log_std *= scale;
      }
    }
    nn::adam_step(policy_opt_, policy_.params, grad_.policy);
    nn::adam_step(value_opt_, value_.params, grad_.value);
    nn::adam_step(log_std_opt_, log_std_, grad_.log_std);
    ++updates_;
  }

  PpoConfig cfg_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  int64_t n_ = 0, m_ = 0;
  Eigen::VectorXd mid_, half_;
  nn::Mlp<float> policy_, value_;
  nn::Vec<float> log_std_;  // state-independent log std, in units of the half action range
  nn::Adam<float> policy_opt_, value_opt_, log_std_opt_;
  nn::Tape<float> policy_tape_, value_tape_;
  PpoGradient<float> grad_;
  int64_t updates_ = 0;
};

}  // namespace

template <class T>
double ppo_loss_gradient(const PpoConfig& cfg, const nn::Mlp<T>& policy, const nn::Mlp<T>& value,
                         const nn::Vec<T>& log_std, const nn::Mat<T>& o, const nn::Mat<T>& a,
                         const nn::Vec<T>& old_logp, const nn::Vec<T>& adv, const nn::Vec<T>& ret,
                         nn::Tape<T>& policy_tape, nn::Tape<T>& value_tape, PpoGradient<T>& g) {
  const T B = static_cast<T>(o.cols()), eps = static_cast<T>(cfg.clip);
  const Eigen::Index m = a.rows();
  const nn::Mat<T> mu = nn::forward(policy, o, policy_tape);
  const nn::Vec<T> inv_std = (-log_std).array().exp();
  const nn::Mat<T> z = (a - mu).array().colwise() * inv_std.array();
  const T log_norm = log_std.sum() + T(0.5) * static_cast<T>(m) * std::log(T(2) * T(M_PI));
  const nn::Vec<T> logp = (T(-0.5) * z.array().square()).colwise().sum().transpose() - log_norm;
  const nn::Vec<T> ratio = (logp - old_logp).array().exp();
  nn::Vec<T> g_logp(o.cols());
  T pg = 0;
  for (Eigen::Index k = 0; k < o.cols(); ++k) {
    const T unclipped = -adv[k] * ratio[k];
    const T clipped = -adv[k] * std::clamp(ratio[k], T(1) - eps, T(1) + eps);
    pg += std::max(unclipped, clipped) / B;
    g_logp[k] = unclipped >= clipped ? unclipped / B : T(0);
  }
  const nn::Mat<T> d_mu =
      (z.array().colwise() * inv_std.array()).rowwise() * g_logp.transpose().array();
  g.log_std = ((z.array().square() - T(1)).rowwise() * g_logp.transpose().array()).rowwise().sum();
  g.log_std.array() -= static_cast<T>(cfg.entropy_coef);
  const nn::Mat<T> v = nn::forward(value, o, value_tape);
  const nn::Mat<T> err = v - ret.transpose();
  const nn::Mat<T> d_v = err * (static_cast<T>(cfg.value_coef) / B);
  nn::backward(policy, policy_tape, d_mu, &g.policy, nullptr);
  nn::backward(value, value_tape, d_v, &g.value, nullptr);
  const T entropy = log_std.sum() + T(0.5) * static_cast<T>(m) * std::log(T(2) * T(M_PI) * T(M_E));
  return static_cast<double>(pg + static_cast<T>(cfg.value_coef) * T(0.5) * err.squaredNorm() / B -
                             static_cast<T>(cfg.entropy_coef) * entropy);
}

template double ppo_loss_gradient<float>(const PpoConfig&, const nn::Mlp<float>&,
                                         const nn::Mlp<float>&, const nn::Vec<float>&,
                                         const nn::Mat<float>&, const nn::Mat<float>&,
                                         const nn::Vec<float>&, const nn::Vec<float>&,
                                         const nn::Vec<float>&, nn::Tape<float>&,
                                         nn::Tape<float>&, PpoGradient<float>&);
template double ppo_loss_gradient<double>(const PpoConfig&, const nn::Mlp<double>&,
                                          const nn::Mlp<double>&, const nn::Vec<double>&,
                                          const nn::Mat<double>&, const nn::Mat<double>&,
                                          const nn::Vec<double>&, const nn::Vec<double>&,
                                          const nn::Vec<double>&, nn::Tape<double>&,
                                          nn::Tape<double>&, PpoGradient<double>&);

std::unique_ptr<Agent> make_ppo_agent(const PpoConfig& cfg, const Env& env, std::uint64_t seed,
                                      StepRules rules) {
  return std::make_unique<PpoAgent>(cfg, env, seed, std::move(rules));
}

}  // namespace plcbc::rl
