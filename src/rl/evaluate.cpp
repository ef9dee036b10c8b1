#include "rl/evaluate.h"

namespace plcbc::rl {

RolloutResult evaluation_episode(Agent& agent, const Env& proto, std::uint64_t seed) {
  auto env = proto.clone();
  RolloutResult out;
  Eigen::VectorXd obs = env->reset(seed);
  for (int t = 0; t < env->max_steps(); ++t) {
    RolloutRow row;
    row.state = env->state();
    row.info = env->info();
    row.action = agent.act(*env, obs);
    const StepResult r = env->step(row.action);
    row.reward = r.reward;
    row.terminated = r.terminated;
    row.truncated = r.truncated;
    row.violations = env->last_step_violations();
    out.total_reward += r.reward;
    out.total_violations += row.violations;
    out.rows.push_back(std::move(row));
    obs = r.observation;
    if (r.terminated || r.truncated) break;
  }
  return out;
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
