#pragma once
#include "envs/env.h"
#include "rl/agent.h"
#include "rl/rl_config.h"
#include "rl/train.h"

namespace plcbc::rl {

/// cfg.eval_episodes deterministic episodes (env seeds cfg.eval_seed + i, agent.act()).
EvalResult evaluate(Agent& agent, const Env& env, const TrainConfig& cfg);

}  // namespace plcbc::rl
