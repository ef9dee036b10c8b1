// The agents of `plcbc train`: off-policy (ddpg, sp-ddpg, plcbc), explicit MPC, and DPPO.
#include <torch/torch.h>

#include "clone/build_clone.h"
#include "common/errors.h"
#include "pwa/locate.h"
#include "rl/agent.h"
#include "rl/off_policy.h"
#include "rl/ppo.h"
#include "rl/rl_random.h"
#include "rl/supervised.h"
#include "rl/tensor_net.h"

namespace plcbc::rl {

bool needs_law(Algo algo) {
  return algo == Algo::Plcbc || algo == Algo::SpDdpg || algo == Algo::Mpc;
}

Eigen::VectorXd mpc_u0(const PwaLaw& law, const PointLocator& locator, const Eigen::VectorXd& x) {
  return safe_action(law, locator, x, Clip::Always);
}

namespace {

/// DDPG, SP+DDPG and PLCBC-DDPG: one environment step, one update (Algorithm 1's inner loop).
class OffPolicyAgent : public Agent {
 public:
  OffPolicyAgent(OffPolicyState s, std::uint64_t seed, std::optional<PwaLaw> law,
                 std::optional<SupervisedConfig> sp)
      : s_(std::move(s)), seed_(seed), law_(std::move(law)), sp_(sp) {}

  void prepare(const Env& env) override {
    if (sp_) pretrain_actor(s_, env, *law_, *sp_, seed_);
  }

  std::vector<EpisodeStats> train(const Env& proto, int64_t episode, int64_t) override {
    auto env = proto.clone();
    EpisodeStats st;
    if (s_.plcbc && s_.cfg.kl_reference == "previous") snapshot_reference(s_);
    Eigen::VectorXd obs = env->reset(episode_seed(seed_, episode));
    Eigen::VectorXd x = actor_input(s_, *env, obs);
    int64_t region = region_of(s_, x);
    for (int t = 0; t < env->max_steps(); ++t) {
      // Act with exploration, store in the buffer of x_t's region (Algorithm 1, lines 8-11),
      // then learn (lines 12-13).
      const StepResult res = explore_step(s_, *env, x, region);
      if (s_.buffer.size() >= s_.cfg.learning_starts)
        for (int k = 0; k < s_.cfg.updates_per_step; ++k) update(s_);
      st.ret += res.reward;
      st.violations += env->last_step_violations();
      ++st.steps;
      if (res.terminated || res.truncated) break;
    }
    return {st};
  }

  Eigen::VectorXd act(const Env& env, const Eigen::VectorXd& obs) override {
    const Eigen::VectorXd x = actor_input(s_, env, obs);
    return env_action(s_, env, actor_action(s_, x, region_of(s_, x)));
  }

  int64_t updates() const override { return s_.critic_updates; }
  void save(torch::serialize::OutputArchive& ar) const override { save_off_policy(ar, s_); }
  void load(torch::serialize::InputArchive& ar) override { load_off_policy(ar, s_); }

 private:
  OffPolicyState s_;
  std::uint64_t seed_;
  std::optional<PwaLaw> law_;
  std::optional<SupervisedConfig> sp_;
};

/// The explicit law as a policy (the paper's MPC baseline); it does not learn.
class MpcAgent : public Agent {
 public:
  MpcAgent(PwaLaw law, std::uint64_t seed) : law_(std::move(law)), locator_(law_), seed_(seed) {}

  std::vector<EpisodeStats> train(const Env& proto, int64_t episode, int64_t) override {
    auto env = proto.clone();
    EpisodeStats st;
    Eigen::VectorXd obs = env->reset(episode_seed(seed_, episode));
    for (int t = 0; t < env->max_steps(); ++t) {
      const StepResult res = env->step(act(*env, obs));
      st.ret += res.reward;
      st.violations += env->last_step_violations();
      ++st.steps;
      obs = res.observation;
      if (res.terminated || res.truncated) break;
    }
    return {st};
  }

  Eigen::VectorXd act(const Env& env, const Eigen::VectorXd&) override {
    return env.action_from_mpc(mpc_u0(law_, locator_, env.mpc_parameter()));
  }

  int64_t updates() const override { return 0; }
  void save(torch::serialize::OutputArchive& ar) const override { save_int(ar, "mpc", 1); }
  void load(torch::serialize::InputArchive&) override {}

 private:
  PwaLaw law_;
  PointLocator locator_;
  std::uint64_t seed_;
};

}  // namespace

std::unique_ptr<Agent> make_agent(const TrainConfig& cfg, const Env& env,
                                  const std::optional<PwaLaw>& law, std::uint64_t seed) {
  if (needs_law(cfg.algo) && !law)
    throw InputError(std::string("algorithm ") + to_string(cfg.algo) + " needs the explicit law");
  switch (cfg.algo) {
    case Algo::Ddpg:
      return std::make_unique<OffPolicyAgent>(make_off_policy(cfg.off_policy, env, seed), seed,
                                              std::nullopt, std::nullopt);
    case Algo::SpDdpg:
      return std::make_unique<OffPolicyAgent>(make_off_policy(cfg.off_policy, env, seed), seed, law,
                                              cfg.supervised);
    case Algo::Plcbc: {
      auto locator = std::make_shared<const PointLocator>(*law);  // cheap per-step location
      return std::make_unique<OffPolicyAgent>(
          make_plcbc_off_policy(cfg.off_policy, env, build_clone(*law), seed, std::move(locator)),
          seed, std::nullopt, std::nullopt);
    }
    case Algo::Mpc:
      return std::make_unique<MpcAgent>(*law, seed);
    case Algo::Dppo:
      return make_ppo_agent(cfg.ppo, env, seed);
  }
  throw InputError("unknown algorithm");
}

}  // namespace plcbc::rl
