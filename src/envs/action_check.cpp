#include "envs/action_check.h"

#include <cmath>

#include "common/errors.h"

namespace plcbc {

Eigen::VectorXd checked_clipped_action(const std::string& env_name, const Eigen::VectorXd& action,
                                       const Eigen::VectorXd& low, const Eigen::VectorXd& high) {
  if (action.size() != low.size()) {
    throw InputError(env_name + ": action has " + std::to_string(action.size()) +
                     " entries, expected " + std::to_string(low.size()));
  }
  Eigen::VectorXd a(action.size());
  for (Eigen::Index i = 0; i < action.size(); ++i) {
    if (std::isnan(action[i])) {
      throw InputError(env_name + ": action[" + std::to_string(i) + "] is NaN");
    }
    a[i] = std::min(std::max(action[i], low[i]), high[i]);
  }
  return a;
}

void check_state(const std::string& env_name, const Eigen::VectorXd& state, int expected_size) {
  if (state.size() != expected_size) {
    throw InputError(env_name + ": initial state has " + std::to_string(state.size()) +
                     " entries, expected " + std::to_string(expected_size));
  }
  for (Eigen::Index i = 0; i < state.size(); ++i) {
    if (!std::isfinite(state[i])) {
      throw InputError(env_name + ": initial state[" + std::to_string(i) + "] is not finite");
    }
  }
}

}  // namespace plcbc
