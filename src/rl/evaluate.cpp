#include "rl/evaluate.h"

namespace plcbc::rl {

EvalResult evaluate(Agent& agent, const Env& proto, const TrainConfig& cfg) {
  EvalResult out;
  for (int i = 0; i < cfg.eval_episodes; ++i) {
    auto env = proto.clone();
    Eigen::VectorXd obs = env->reset(cfg.eval_seed + static_cast<std::uint64_t>(i));
    for (int t = 0; t < env->max_steps(); ++t) {
      const StepResult r = env->step(agent.act(*env, obs));
      out.mean_return += r.reward;
      out.mean_violations += env->last_step_violations();
      obs = r.observation;
      if (r.terminated || r.truncated) break;
    }
  }
  out.mean_return /= cfg.eval_episodes;
  out.mean_violations /= cfg.eval_episodes;
  return out;
}

}  // namespace plcbc::rl
