#pragma once
#include "control/safety_filter.h"
#include "envs/env.h"
#include "envs/safe_action.h"
#include "rl/learning_reward.h"
#include "rl/off_policy_core.h"

namespace plcbc::rl {

/// One exploring environment step of either off-policy learner kind (Algorithm 1, lines 8-11):
/// act on o with exploration, pass the env action through the safety filter when one is given,
/// step the env, and store the transition with the action actually applied in the buffer of o's
/// region, its reward priced by `violation_cost` (rl/learning_reward.h). Advances o to the next
/// state's observation and counts the step. No learning. Returns the env's own step result.
template <class Learner>
StepResult explore_step(Learner& l, Env& env, Observation& o, const SafetyFilter* filter = nullptr,
                        FilterOutcome* outcome = nullptr, double violation_cost = 0.0) {
  Eigen::VectorXd u = explore(l.core, actor_action(l, o));
  Eigen::VectorXd a = to_env_action(l, env, u);
  if (filter) {
    FilterOutcome what = FilterOutcome::Accepted;
    a = filtered_action(*filter, env, a, &what);
    // The buffer stores the action applied (a proposal passed through is kept bit for bit).
    if (filter->replaces(what)) u = from_env_action(l, env, a);
    if (outcome) *outcome = what;
  }
  StepResult res = env.step(a);
  Observation o2 = observe(l, env, res.observation);
  const double r = learning_reward(res.reward, env.last_step_violations(), violation_cost);
  add(l.core.buffer, {o.obs, u, r, o2.obs, res.terminated, o.region, o2.region, o.x, o2.x});
  ++l.core.env_steps;
  o = std::move(o2);
  return res;
}

}  // namespace plcbc::rl
