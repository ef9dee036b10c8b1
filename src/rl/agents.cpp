// The agents of `plcbc train`: off-policy (ddpg, td3, sp-ddpg, plcbc), explicit MPC, and DPPO.
#include <functional>

#include "clone/build_clone.h"
#include "common/errors.h"
#include "envs/safe_action.h"
#include "pwa/locate.h"
#include "rl/agent.h"
#include "rl/archive.h"
#include "rl/learning_reward.h"
#include "rl/mlp_actor.h"
#include "rl/off_policy.h"
#include "rl/ppo.h"
#include "rl/region_actor.h"
#include "rl/rl_random.h"
#include "rl/supervised.h"

namespace plcbc::rl {

Eigen::VectorXd mpc_u0(const PwaLaw& law, const PointLocator& locator, const Eigen::VectorXd& x) {
  return safe_action(law, locator, x, Clip::Always);
}

Eigen::VectorXd Agent::guard(const Env& env, const Eigen::VectorXd& action, EpisodeStats* stats,
                             FilterOutcome* outcome) const {
  if (!rules_.filter) return action;
  FilterOutcome what = FilterOutcome::Accepted;
  Eigen::VectorXd a = filtered_action(*rules_.filter, env, action, &what);
  if (stats) {
    stats->interventions += what == FilterOutcome::Projected;
    stats->outside += what == FilterOutcome::Outside;
  }
  if (outcome) *outcome = what;
  return a;
}

void Agent::run_training_episode(Env& env, std::uint64_t seed, EpisodeStats& st,
                                 const StepPolicy& policy, const StepHook& after_step) const {
  const Eigen::VectorXd first = env.reset(seed);
  Eigen::VectorXd x_before;
  const auto counting_policy = [&](const Env& e, const Eigen::VectorXd& obs) {
    x_before = e.mpc_parameter();
    return policy(e, obs);
  };
  const auto counting_hook = [&](const RolloutRow& row, const StepResult& res) {
    if (row.violations > 0 && rules_.monitor && !rules_.monitor->in_feasible_set(x_before))
      st.violations_infeasible += row.violations;
    if (after_step) after_step(row, res);
  };
  const RolloutResult ep = run_episode(env, first, counting_policy, counting_hook, false);
  st.steps = ep.steps();
  st.ret = ep.total_reward;
  st.violations = ep.total_violations;
}

namespace {

/// DDPG, TD3, SP+DDPG and PLCBC-DDPG: one environment step, then updates_per_step updates once
/// the buffers hold learning_starts transitions (Algorithm 1's inner loop).
class OffPolicyAgent : public Agent {
 public:
  using Prepare = std::function<void(OffPolicy&, const Env&)>;
  OffPolicyAgent(OffPolicy a, StepRules rules, std::uint64_t seed, Prepare prepare = nullptr)
      : Agent(std::move(rules)), a_(std::move(a)), seed_(seed), prepare_(std::move(prepare)) {}

  void prepare(const Env& env) override {
    if (prepare_) prepare_(a_, env);
  }

  std::vector<EpisodeStats> train(const Env& proto, int64_t episode, int64_t) override {
    auto env = proto.clone();
    Actor& actor = *a_.actor;
    actor.begin_episode();
    EpisodeStats st;
    Observation o;
    Eigen::VectorXd u;  // the action stored: explored, or the filter's when it replaced it
    bool first = true;
    // Act with exploration through the safety filter (Algorithm 1, lines 8-9) ...
    const auto policy = [&](const Env& e, const Eigen::VectorXd& obs) {
      if (first) o = actor.observe(e, obs), first = false;
      u = explore(a_, actor.act(o));
      FilterOutcome what = FilterOutcome::Accepted;
      const Eigen::VectorXd a = guard(e, actor.to_env(e, u), &st, &what);
      if (safety_filter() && safety_filter()->replaces(what)) u = actor.from_env(e, a);
      return a;
    };
    // ... store in the buffer of x_t's region (lines 10-11), learn (lines 12-13).
    const auto after_step = [&](const RolloutRow& row, const StepResult& res) {
      Observation o2 = actor.observe(*env, res.observation);
      const double r = learning_reward(res.reward, row.violations, violation_cost());
      store(a_, o, u, r, o2, res.terminated);
      o = std::move(o2);
      if (a_.buffer.size() >= a_.cfg.learning_starts)
        for (int k = 0; k < a_.cfg.updates_per_step; ++k) update(a_);
    };
    run_training_episode(*env, episode_seed(seed_, episode), st, policy, after_step);
    return {st};
  }

  int64_t updates() const override { return a_.critic_updates; }
  void save(torch::serialize::OutputArchive& ar) const override { rl::save(ar, a_); }
  void load(torch::serialize::InputArchive& ar) override { rl::load(ar, a_); }
  OffPolicy* off_policy() override { return &a_; }

 protected:
  Eigen::VectorXd policy_action(const Env& env, const Eigen::VectorXd& obs) override {
    Actor& actor = *a_.actor;
    return actor.to_env(env, actor.act(actor.observe(env, obs)));
  }

 private:
  OffPolicy a_;
  std::uint64_t seed_;
  Prepare prepare_;
};

/// The explicit law as a policy (the paper's MPC baseline); it does not learn.
class MpcAgent : public Agent {
 public:
  MpcAgent(PwaLaw law, StepRules rules, std::uint64_t seed)
      : Agent(std::move(rules)), law_(std::move(law)), locator_(law_), seed_(seed) {}

  std::vector<EpisodeStats> train(const Env& proto, int64_t episode, int64_t) override {
    auto env = proto.clone();
    EpisodeStats st;
    run_training_episode(*env, episode_seed(seed_, episode), st,
                         [&](const Env& e, const Eigen::VectorXd& obs) {
                           return guard(e, policy_action(e, obs), &st);
                         });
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

/// The PLCBC action box in MPC coordinates: the law's input bounds, or the env's box where
/// unbounded.
ActionBox plcbc_box(const OffPolicyConfig& cfg, const Env& env, const PlcbcNetwork& clone) {
  const auto lo_t = clone->u_min.to(torch::kDouble).contiguous();
  const auto hi_t = clone->u_max.to(torch::kDouble).contiguous();
  const int64_t m = clone->n_outputs();
  Eigen::VectorXd lo = Eigen::Map<const Eigen::VectorXd>(lo_t.data_ptr<double>(), m);
  Eigen::VectorXd hi = Eigen::Map<const Eigen::VectorXd>(hi_t.data_ptr<double>(), m);
  for (int64_t j = 0; j < m; ++j) {
    if (!std::isfinite(lo[j]) && m == env.action_low().size())
      lo[j] = env.action_to_mpc(env.action_low())[j];
    if (!std::isfinite(hi[j]) && m == env.action_high().size())
      hi[j] = env.action_to_mpc(env.action_high())[j];
  }
  return make_action_box(lo, hi, cfg.noise_std, "plcbc (the law's input bounds)");
}

}  // namespace

OffPolicy make_off_policy_learner(const TrainConfig& tc, const Env& env,
                                  const std::optional<PwaLaw>& law, std::uint64_t seed) {
  const OffPolicyConfig& cfg = tc.off_policy;
  std::mt19937_64 init(mix_seed(seed, 0, 5));  // network initialisation: actor, then critics
  const int n_obs = static_cast<int>(env.observation_low().size());
  if (tc.algo != Algo::Plcbc) {
    ActionBox box = make_action_box(env.action_low(), env.action_high(), cfg.noise_std, env.name());
    auto actor = std::make_unique<MlpActor>(cfg, box, n_obs, init);
    return make_off_policy(cfg, std::move(box), std::move(actor), n_obs, 0, 1, seed, init);
  }
  if (!law) throw InputError("plcbc needs the explicit law");
  const PlcbcNetwork clone = build_clone(*law);
  if (env.mpc_parameter().size() != clone->n_inputs())
    throw InputError("plcbc: the law's state size differs from " + env.name() + "'s MPC parameter");
  ActionBox box = plcbc_box(cfg, env, clone);
  const int s_size = static_cast<int>(
      critic_state(cfg.critic_input, env.observation_low(), env.mpc_parameter()).size());
  auto locator = std::make_shared<const PointLocator>(*law);  // cheap per-step location
  auto actor = std::make_unique<RegionActor>(cfg, box, clone, std::move(locator), s_size, init);
  return make_off_policy(cfg, std::move(box), std::move(actor), s_size, clone->n_inputs(),
                         clone->n_regions(), seed, init);
}

std::unique_ptr<Agent> make_agent(const TrainConfig& cfg, const Env& env,
                                  const std::optional<PwaLaw>& law, std::uint64_t seed) {
  if (needs_law(cfg.algo) && !law)
    throw InputError(std::string("algorithm ") + to_string(cfg.algo) + " needs the explicit law");
  // The monitor tells where violations happen by the MPC's own bounds; a filter on exactly
  // those bounds is the same object, so it is condensed once.
  StepRules rules;
  rules.monitor = std::make_shared<const SafetyFilter>(env.mpc_problem());
  if (cfg.safety_filter)
    rules.filter = cfg.filter_box || cfg.filter_outside != FilterOutside::Pass
                       ? std::make_shared<const SafetyFilter>(
                             env.mpc_problem(),
                             cfg.filter_box ? FilterBounds::AndBox : FilterBounds::Constraints,
                             cfg.filter_outside)
                       : rules.monitor;
  rules.violation_cost = cfg.violation_cost;
  switch (cfg.algo) {
    case Algo::Mpc:
      return std::make_unique<MpcAgent>(*law, std::move(rules), seed);
    case Algo::Dppo:
      return make_ppo_agent(cfg.ppo, env, seed, std::move(rules));
    case Algo::Ddpg:
    case Algo::Td3:
    case Algo::Plcbc:
      return std::make_unique<OffPolicyAgent>(make_off_policy_learner(cfg, env, law, seed),
                                              std::move(rules), seed);
    case Algo::SpDdpg: {
      auto prepare = [mpc = *law, sp = cfg.supervised](OffPolicy& p, const Env& e) {
        pretrain_actor(static_cast<MlpActor&>(*p.actor), p.rng, e, mpc, sp);
      };
      return std::make_unique<OffPolicyAgent>(make_off_policy_learner(cfg, env, law, seed),
                                              std::move(rules), seed, prepare);
    }
  }
  throw InputError("unknown algorithm");
}

}  // namespace plcbc::rl
