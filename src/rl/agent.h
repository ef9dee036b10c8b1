#pragma once
#include <torch/serialize/archive.h>

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "envs/env.h"
#include "pwa/locate.h"
#include "pwa/pwa_law.h"
#include "rl/rl_config.h"

namespace plcbc::rl {

/// What one training episode produced.
struct EpisodeStats {
  int64_t steps = 0;
  double ret = 0.0;        // undiscounted return
  int64_t violations = 0;  // sum of env.last_step_violations() over the episode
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
  /// The deterministic policy, for evaluation: env action for the env's current state.
  virtual Eigen::VectorXd act(const Env& env, const Eigen::VectorXd& observation) = 0;
  /// Gradient updates so far (actor and critic steps of one update count once).
  virtual int64_t updates() const = 0;
  virtual void save(torch::serialize::OutputArchive& ar) const = 0;
  virtual void load(torch::serialize::InputArchive& ar) = 0;
};

/// The agent of cfg.algo. `law` is needed by plcbc, sp-ddpg and mpc (InputError otherwise).
std::unique_ptr<Agent> make_agent(const TrainConfig& cfg, const Env& env,
                                  const std::optional<PwaLaw>& law, std::uint64_t seed);

/// True for the algorithms that need the explicit law.
bool needs_law(Algo algo);

/// Explicit-MPC action at parameter x: u0 of the law's region of x (pwa's rule: lowest
/// containing index, least violation outside the domain), clipped to the law's input bounds; in
/// the MPC's coordinates. `locator` must be built from `law`.
Eigen::VectorXd mpc_u0(const PwaLaw& law, const PointLocator& locator, const Eigen::VectorXd& x);

}  // namespace plcbc::rl
