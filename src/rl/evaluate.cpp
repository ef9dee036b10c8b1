#include "rl/evaluate.h"

namespace plcbc::rl {

RolloutResult evaluation_episode(Agent& agent, const Env& proto, std::uint64_t seed) {
  auto env = proto.clone();
  const Eigen::VectorXd first = env->reset(seed);
  return run_episode(*env, first, [&](const Env& e, const Eigen::VectorXd& obs) {
    return agent.act(e, obs);
  });
}

EvalResult evaluate(Agent& agent, const Env& env, const TrainConfig& cfg) {
  EvalResult out;
  for (int i = 0; i < cfg.eval_episodes; ++i) {
    const RolloutResult ep =
        evaluation_episode(agent, env, cfg.eval_seed + static_cast<std::uint64_t>(i));
    out.mean_return += ep.total_reward;
    out.mean_violations += ep.total_violations;
  }
  out.mean_return /= cfg.eval_episodes;
  out.mean_violations /= cfg.eval_episodes;
  return out;
}

}  // namespace plcbc::rl
