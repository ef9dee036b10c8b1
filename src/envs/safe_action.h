#pragma once
#include <Eigen/Dense>

#include "control/safety_filter.h"
#include "envs/env.h"

namespace plcbc {

/// An env action passed through the MPC safety filter at the env's current state: mapped into
/// the MPC's coordinates (env.action_to_mpc), filtered at env.mpc_parameter(), mapped back.
/// `outcome` (optional) receives what the filter did. The filter must be built from
/// env.mpc_problem().
Eigen::VectorXd filtered_action(const SafetyFilter& filter, const Env& env,
                                const Eigen::VectorXd& action, FilterOutcome* outcome = nullptr);

}  // namespace plcbc
