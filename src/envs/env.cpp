#include "envs/env.h"

#include "common/errors.h"

namespace plcbc {

Eigen::VectorXd Env::reset_to(const Eigen::VectorXd&) {
  throw InputError(name() + ": starting from a given state is not supported");
}

std::vector<std::string> Env::state_names() const {
  std::vector<std::string> names;
  for (Eigen::Index i = 0; i < state().size(); ++i) names.push_back("x" + std::to_string(i));
  return names;
}

std::vector<std::string> Env::action_names() const {
  std::vector<std::string> names;
  for (Eigen::Index i = 0; i < action_low().size(); ++i) names.push_back("a" + std::to_string(i));
  return names;
}

}  // namespace plcbc
