#pragma once
#include <torch/serialize/archive.h>

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "control/safety_filter.h"
#include "envs/env.h"
#include "envs/rollout.h"
#include "pwa/locate.h"
#include "pwa/pwa_law.h"
#include "rl/off_policy.h"
#include "rl/rl_config.h"

namespace plcbc::rl {

/// What one training episode produced.
struct EpisodeStats {
  int64_t steps = 0;
  double ret = 0.0;           // undiscounted return
  int64_t violations = 0;     // sum of env.last_step_violations() over the episode
  int64_t interventions = 0;  // steps whose action the safety filter replaced (Projected)
  int64_t outside = 0;        // steps from states outside the MPC's feasible set (fallback)
  // Of the violations, those of steps that started outside the MPC's feasible set (no input
  // sequence keeps the MPC's bounds over its horizon from there): where the MPC has no plan.
  int64_t violations_infeasible = 0;
};

/// The rules every agent applies to every step, in training and evaluation alike.
struct StepRules {
  std::shared_ptr<const SafetyFilter> filter;   // every applied action goes through it (or none)
  std::shared_ptr<const SafetyFilter> monitor;  // the MPC's feasible set, to tell where
                                                // violations happen (or none)
  double violation_cost = 0.0;  // train.violation_cost: rl/learning_reward.h
};

/// A learner behind `plcbc train`. The caller (train.cpp) owns the loop: it asks for training
/// episodes, evaluates with act(), and checkpoints with save()/load().
class Agent {
 public:
  explicit Agent(StepRules rules) : rules_(std::move(rules)) {}
  virtual ~Agent() = default;
  /// Once, before episode 0 of a fresh run (SP+DDPG's supervised pre-training).
  virtual void prepare(const Env& /*env*/) {}
  /// Runs training episodes first_episode, first_episode + 1, ... (at least one, at most
  /// `max_episodes`; DPPO runs one per worker) with env seeds episode_seed(seed, episode).
  virtual std::vector<EpisodeStats> train(const Env& env, int64_t first_episode,
                                          int64_t max_episodes) = 0;
  /// The deterministic policy, for evaluation: env action for the env's current state, through
  /// the safety filter when one is set.
  Eigen::VectorXd act(const Env& env, const Eigen::VectorXd& observation) {
    return guard(env, policy_action(env, observation), nullptr);
  }
  /// Gradient updates so far (actor and critic steps of one update count once).
  virtual int64_t updates() const = 0;
  virtual void save(torch::serialize::OutputArchive& ar) const = 0;
  virtual void load(torch::serialize::InputArchive& ar) = 0;
  /// The off-policy learner behind act() (ddpg, td3, sp-ddpg, plcbc), else nullptr: what
  /// `plcbc deploy` reads the trained actor from.
  virtual OffPolicy* off_policy() { return nullptr; }
  /// The safety filter act() applies, or nullptr (what `plcbc deploy` exports).
  const SafetyFilter* safety_filter() const { return rules_.filter.get(); }

 protected:
  /// The policy's own deterministic env action (before the filter).
  virtual Eigen::VectorXd policy_action(const Env& env, const Eigen::VectorXd& observation) = 0;
  /// `action` through the safety filter at env's state (unchanged without a filter), counting
  /// interventions and fallbacks in `stats` (optional); `outcome` receives what the filter did.
  Eigen::VectorXd guard(const Env& env, const Eigen::VectorXd& action, EpisodeStats* stats,
                        FilterOutcome* outcome = nullptr) const;
  /// One training episode by the shared runner (envs/rollout.h) from env seed `seed`: `policy`
  /// gives each env action, `after_step` sees each step; the stats count returns and
  /// violations. Filter outcomes are counted by guard().
  void run_training_episode(Env& env, std::uint64_t seed, EpisodeStats& stats,
                            const StepPolicy& policy, const StepHook& after_step = {}) const;
  double violation_cost() const { return rules_.violation_cost; }

 private:
  StepRules rules_;
};

/// The agent of cfg.algo. `law` is needed by plcbc, sp-ddpg and mpc (InputError otherwise).
std::unique_ptr<Agent> make_agent(const TrainConfig& cfg, const Env& env,
                                  const std::optional<PwaLaw>& law, std::uint64_t seed);

/// The off-policy learner of cfg.algo (ddpg, td3, plcbc; sp-ddpg before its pre-training),
/// networks initialised from `seed`; what the off-policy agent trains (for the bench and tests).
OffPolicy make_off_policy_learner(const TrainConfig& cfg, const Env& env,
                                  const std::optional<PwaLaw>& law, std::uint64_t seed);

/// Explicit-MPC action at parameter x: u0 of the law's region of x (pwa's rule: lowest
/// containing index, least violation outside the domain), clipped to the law's input bounds; in
/// the MPC's coordinates. `locator` must be built from `law`.
Eigen::VectorXd mpc_u0(const PwaLaw& law, const PointLocator& locator, const Eigen::VectorXd& x);

}  // namespace plcbc::rl
