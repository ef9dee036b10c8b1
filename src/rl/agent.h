#pragma once
#include <torch/serialize/archive.h>

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "control/safety_filter.h"
#include "envs/env.h"
#include "pwa/locate.h"
#include "pwa/pwa_law.h"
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

/// A learner behind `plcbc train`. The caller (train.cpp) owns the loop: it asks for training
/// episodes, evaluates with act(), and checkpoints with save()/load().
class Agent {
 public:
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
  /// Every action the agent applies (training and evaluation) goes through this filter; built
  /// from env.mpc_problem(). nullptr = none.
  void set_safety_filter(std::shared_ptr<const SafetyFilter> f) { filter_ = std::move(f); }
  /// train.violation_cost: the price per constraint violation in the reward the agent learns
  /// from (rl/learning_reward.h).
  void set_violation_cost(double cost) { violation_cost_ = cost; }
  /// The MPC's feasible set, to tell where violations happen (nullptr = not told).
  void set_monitor(std::shared_ptr<const SafetyFilter> m) { monitor_ = std::move(m); }
  /// Gradient updates so far (actor and critic steps of one update count once).
  virtual int64_t updates() const = 0;
  virtual void save(torch::serialize::OutputArchive& ar) const = 0;
  virtual void load(torch::serialize::InputArchive& ar) = 0;

 protected:
  /// The policy's own deterministic env action (before the filter).
  virtual Eigen::VectorXd policy_action(const Env& env, const Eigen::VectorXd& observation) = 0;
  /// `action` through the safety filter at env's state (unchanged without a filter), counting
  /// interventions and fallbacks in `stats` (optional).
  Eigen::VectorXd guard(const Env& env, const Eigen::VectorXd& action, EpisodeStats* stats) const;
  const SafetyFilter* safety_filter() const { return filter_.get(); }
  double violation_cost() const { return violation_cost_; }
  /// Adds the step's violations to `stats`; x_before is the MPC parameter before the step.
  void count_violations(EpisodeStats& stats, const Env& env, const Eigen::VectorXd& x_before) const;

 private:
  std::shared_ptr<const SafetyFilter> filter_;
  double violation_cost_ = 0.0;
  std::shared_ptr<const SafetyFilter> monitor_;  // the MPC's bounds, for violations_infeasible
};

/// The agent of cfg.algo. `law` is needed by plcbc, sp-ddpg and mpc (InputError otherwise).
std::unique_ptr<Agent> make_agent(const TrainConfig& cfg, const Env& env,
                                  const std::optional<PwaLaw>& law, std::uint64_t seed);

/// Counts one filter outcome in an episode's stats.
void count_filter(EpisodeStats& stats, FilterOutcome what);

/// Explicit-MPC action at parameter x: u0 of the law's region of x (pwa's rule: lowest
/// containing index, least violation outside the domain), clipped to the law's input bounds; in
/// the MPC's coordinates. `locator` must be built from `law`.
Eigen::VectorXd mpc_u0(const PwaLaw& law, const PointLocator& locator, const Eigen::VectorXd& x);

}  // namespace plcbc::rl
