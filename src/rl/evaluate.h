#pragma once
#include <cstdint>

#include "envs/env.h"
#include "envs/rollout.h"
#include "rl/agent.h"
#include "rl/rl_config.h"
#include "rl/train.h"

namespace plcbc::rl {

/// One deterministic episode of agent.act() from env seed `seed`, every step recorded by the
/// shared runner's rule (envs/rollout.h), as `plcbc rollout` records it.
RolloutResult evaluation_episode(Agent& agent, const Env& env, std::uint64_t seed);

/// cfg.eval_episodes deterministic episodes (env seeds cfg.eval_seed + i, agent.act()).
EvalResult evaluate(Agent& agent, const Env& env, const TrainConfig& cfg);

}  // namespace plcbc::rl
