// The agents of `plcbc train`: off-policy (ddpg, td3, sp-ddpg, plcbc), explicit MPC, and DPPO.
#include <torch/torch.h>

#include <functional>

#include "clone/build_clone.h"
#include "common/errors.h"
#include "pwa/locate.h"
#include "rl/agent.h"
#include "envs/safe_action.h"
#include "rl/explore.h"
#include "rl/mlp_learner.h"
#include "rl/plcbc_learner.h"
#include "rl/ppo.h"
#include "rl/rl_random.h"
#include "rl/supervised.h"
#include "rl/tensor_net.h"

namespace plcbc::rl {

Eigen::VectorXd mpc_u0(const PwaLaw& law, const PointLocator& locator, const Eigen::VectorXd& x) {
  return safe_action(law, locator, x, Clip::Always);
}

Eigen::VectorXd Agent::guard(const Env& env, const Eigen::VectorXd& action,
                             EpisodeStats* stats) const {
  if (!filter_) return action;
  FilterOutcome what = FilterOutcome::Accepted;
  Eigen::VectorXd a = filtered_action(*filter_, env, action, &what);
  if (stats) count_filter(*stats, what);
  return a;
}

void Agent::count_violations(EpisodeStats& st, const Env& env,
                             const Eigen::VectorXd& x_before) const {
  const int v = env.last_step_violations();
  st.violations += v;
  if (v > 0 && monitor_ && !monitor_->in_feasible_set(x_before)) st.violations_infeasible += v;
}

void count_filter(EpisodeStats& st, FilterOutcome what) {
  st.interventions += what == FilterOutcome::Projected;
  st.outside += what == FilterOutcome::Outside;
}

namespace {

void begin_episode(MlpLearner&) {}
void begin_episode(PlcbcLearner& l) {
  if (l.core.cfg.kl_reference == KlReference::Previous) snapshot_reference(l);
}

/// DDPG, TD3, SP+DDPG and PLCBC-DDPG: one environment step, one update (Algorithm 1's inner
/// loop), for either actor kind.
template <class Learner>
class OffPolicyAgent : public Agent {
 public:
  using Prepare = std::function<void(Learner&, const Env&)>;
  OffPolicyAgent(Learner l, std::uint64_t seed, Prepare prepare = nullptr)
      : l_(std::move(l)), seed_(seed), prepare_(std::move(prepare)) {}

  void prepare(const Env& env) override {
    if (prepare_) prepare_(l_, env);
  }

  std::vector<EpisodeStats> train(const Env& proto, int64_t episode, int64_t) override {
    auto env = proto.clone();
    EpisodeStats st;
    begin_episode(l_);
    Observation o = observe(l_, *env, env->reset(episode_seed(seed_, episode)));
    for (int t = 0; t < env->max_steps(); ++t) {
      // Act with exploration (through the safety filter when set), store in the buffer of x_t's
      // region (Algorithm 1, lines 8-11), then learn (lines 12-13).
      FilterOutcome what = FilterOutcome::Accepted;
      const Eigen::VectorXd x_before = env->mpc_parameter();
      const StepResult res = explore_step(l_, *env, o, safety_filter(), &what, violation_cost());
      count_filter(st, what);
      if (l_.core.buffer.size() >= l_.core.cfg.learning_starts)
        for (int k = 0; k < l_.core.cfg.updates_per_step; ++k) update(l_);
      st.ret += res.reward;
      count_violations(st, *env, x_before);
      ++st.steps;
      if (res.terminated || res.truncated) break;
    }
    return {st};
  }

  int64_t updates() const override { return l_.core.critic_updates; }
  void save(torch::serialize::OutputArchive& ar) const override { save_learner(ar, l_); }
  void load(torch::serialize::InputArchive& ar) override { load_learner(ar, l_); }

 protected:
  Eigen::VectorXd policy_action(const Env& env, const Eigen::VectorXd& obs) override {
    return to_env_action(l_, env, actor_action(l_, observe(l_, env, obs)));
  }

 private:
  Learner l_;
  std::uint64_t seed_;
  Prepare prepare_;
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
      const Eigen::VectorXd x_before = env->mpc_parameter();
      const StepResult res = env->step(guard(*env, policy_action(*env, obs), &st));
      st.ret += res.reward;
      count_violations(st, *env, x_before);
      ++st.steps;
      obs = res.observation;
      if (res.terminated || res.truncated) break;
    }
    return {st};
  }

  int64_t updates() const override { return 0; }
  void save(torch::serialize::OutputArchive& ar) const override { save_int(ar, "mpc", 1); }
  void load(torch::serialize::InputArchive&) override {}

 protected:
  Eigen::VectorXd policy_action(const Env& env, const Eigen::VectorXd&) override {
    return env.action_from_mpc(mpc_u0(law_, locator_, env.mpc_parameter()));
  }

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
  std::unique_ptr<Agent> agent;
  switch (cfg.algo) {
    case Algo::Ddpg:
    case Algo::Td3:
      agent = std::make_unique<OffPolicyAgent<MlpLearner>>(
          make_mlp_learner(cfg.off_policy, env, seed), seed);
      break;
    case Algo::SpDdpg: {
      const PwaLaw& mpc = *law;
      const SupervisedConfig sp = cfg.supervised;
      agent = std::make_unique<OffPolicyAgent<MlpLearner>>(
          make_mlp_learner(cfg.off_policy, env, seed), seed,
          [mpc, sp, seed](MlpLearner& l, const Env& e) { pretrain_actor(l, e, mpc, sp, seed); });
      break;
    }
    case Algo::Plcbc: {
      auto locator = std::make_shared<const PointLocator>(*law);  // cheap per-step location
      agent = std::make_unique<OffPolicyAgent<PlcbcLearner>>(
          make_plcbc_learner(cfg.off_policy, env, build_clone(*law), seed, std::move(locator)),
          seed);
      break;
    }
    case Algo::Mpc:
      agent = std::make_unique<MpcAgent>(*law, seed);
      break;
    case Algo::Dppo:
      agent = make_ppo_agent(cfg.ppo, env, seed);
      break;
  }
  if (!agent) throw InputError("unknown algorithm");
  // The monitor tells where violations happen by the MPC's own bounds; a filter on exactly
  // those bounds is the same object, so it is condensed once.
  auto monitor = std::make_shared<const SafetyFilter>(env.mpc_problem());
  if (cfg.safety_filter)
    agent->set_safety_filter(
        cfg.filter_box || cfg.filter_outside != FilterOutside::Pass
            ? std::make_shared<const SafetyFilter>(
                  env.mpc_problem(),
                  cfg.filter_box ? FilterBounds::AndBox : FilterBounds::Constraints,
                  cfg.filter_outside)
            : monitor);
  agent->set_monitor(std::move(monitor));
  agent->set_violation_cost(cfg.violation_cost);
  return agent;
}

}  // namespace plcbc::rl
