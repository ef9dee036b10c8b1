#include "envs/mpc_policy.h"

#include <sstream>

#include "common/errors.h"
#include "control/active_set_qp.h"

namespace plcbc {

MpcPolicy::MpcPolicy(const MpcProblem& problem) : problem_(problem) {
  validate(problem_);
  qp_ = condense(problem_);
}

Eigen::VectorXd MpcPolicy::sequence(const Eigen::VectorXd& x) const {
  if (x.size() != qp_.nx) {
    throw InputError("MPC policy '" + problem_.name + "': state has " + std::to_string(x.size()) +
                     " entries, expected " + std::to_string(qp_.nx));
  }
  if (!x.allFinite()) throw InputError("MPC policy '" + problem_.name + "': state is not finite");
  const Eigen::VectorXd linear = qp_.F.transpose() * x + qp_.f;
  const Eigen::VectorXd rhs = qp_.W + qp_.E * x;
  const QpSolution s = solve_qp(qp_.H, linear, qp_.G, rhs);
  if (s.status != QpStatus::Optimal) {
    std::ostringstream msg;
    msg << "MPC policy '" << problem_.name << "': the QP is "
        << (s.status == QpStatus::Infeasible ? "infeasible" : "not solved (iteration limit)")
        << " at state [" << x.transpose() << "]";
    throw InputError(msg.str());
  }
  return s.z;
}

Eigen::VectorXd MpcPolicy::u0(const Eigen::VectorXd& x) const { return sequence(x).head(qp_.nu); }

}  // namespace plcbc
