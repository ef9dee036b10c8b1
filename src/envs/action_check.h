#pragma once
#include <Eigen/Dense>
#include <string>

namespace plcbc {

/// The common action contract of every env: the action must have `low.size()` entries and no
/// NaN (InputError naming the env and the component otherwise); each component is then clipped
/// into [low_i, high_i], as Gymnasium's Pendulum does with np.clip. +-inf is clipped, not
/// rejected (it is an out-of-range value, not a missing one).
Eigen::VectorXd checked_clipped_action(const std::string& env_name, const Eigen::VectorXd& action,
                                       const Eigen::VectorXd& low, const Eigen::VectorXd& high);

/// Checks a state given to reset_to(): the right size and finite.
void check_state(const std::string& env_name, const Eigen::VectorXd& state, int expected_size);

}  // namespace plcbc
