#include "envs/safe_action.h"

namespace plcbc {

Eigen::VectorXd filtered_action(const SafetyFilter& filter, const Env& env,
                                const Eigen::VectorXd& action, FilterOutcome* outcome) {
  const FilterResult r = filter.filter(env.mpc_parameter(), env.action_to_mpc(action));
  if (outcome) *outcome = r.outcome;
  return r.outcome == FilterOutcome::Accepted ? action : env.action_from_mpc(r.u0);
}

}  // namespace plcbc
