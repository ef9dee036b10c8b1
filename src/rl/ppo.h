#pragma once
#include <memory>

#include "envs/env.h"
#include "rl/agent.h"
#include "rl/rl_config.h"

namespace plcbc::rl {

/// DPPO (Heess et al. 2017, synchronous variant): cfg.workers threads each collect one episode
/// with the current Gaussian policy (own env copy, own noise stream seeded from the episode
/// index), then one PPO update (clipped surrogate, GAE, value loss) on all of it.
std::unique_ptr<Agent> make_ppo_agent(const PpoConfig& cfg, const Env& env, std::uint64_t seed,
                                      StepRules rules);

}  // namespace plcbc::rl
