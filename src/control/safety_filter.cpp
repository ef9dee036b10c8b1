#include "control/safety_filter.h"

#include <cmath>
#include <string>

#include "common/errors.h"
#include "control/active_set_qp.h"
#include "common/tolerances.h"

namespace plcbc {

namespace {
MpcProblem with_bounds(MpcProblem p, FilterBounds bounds) {
  if (bounds == FilterBounds::AndBox) {
    p.x_min = p.x_min.cwiseMax(p.theta_min);
    p.x_max = p.x_max.cwiseMin(p.theta_max);
  }
  return p;
}
}  // namespace

SafetyFilter::SafetyFilter(const MpcProblem& problem, FilterBounds bounds) {
  validate(problem);
  qp_ = condense(with_bounds(problem, bounds));
  const int m = qp_.nu, nv = qp_.n_vars();
  u_min_ = problem.u_min;
  u_max_ = problem.u_max;
  scale_ = Eigen::VectorXd::Ones(m);
  for (int j = 0; j < m; ++j)
    if (std::isfinite(u_min_[j]) && std::isfinite(u_max_[j]))
      scale_[j] = 0.5 * (u_max_[j] - u_min_[j]);
  H_ = Eigen::MatrixXd::Identity(nv, nv) * tol::kFilterTailWeight;
  for (int j = 0; j < m; ++j) H_(j, j) = 1.0 / (scale_[j] * scale_[j]);
}

FilterResult SafetyFilter::filter(const Eigen::VectorXd& x, const Eigen::VectorXd& u) const {
  if (x.size() != qp_.nx || u.size() != qp_.nu)
    throw InputError("safety filter: expected a state of size " + std::to_string(qp_.nx) +
                     " and an input of size " + std::to_string(qp_.nu));
  if (!x.allFinite() || !u.allFinite())
    throw InputError("safety filter: the state or the proposed input is not finite");
  FilterResult out;
  const Eigen::VectorXd clipped = u.cwiseMax(u_min_).cwiseMin(u_max_);
  const Eigen::VectorXd rhs = qp_.W + qp_.E * x;
  if (feasible_with_first_input(rhs, clipped)) {
    out.u0 = clipped;
    out.outcome = FilterOutcome::Accepted;
    return out;
  }
  // The nearest first input that keeps the horizon feasible.
  Eigen::VectorXd lin = Eigen::VectorXd::Zero(qp_.n_vars());
  lin.head(qp_.nu) = -(H_.diagonal().head(qp_.nu).array() * clipped.array()).matrix();
  const QpSolution s = solve_qp(H_, lin, qp_.G, rhs);
  if (s.status != QpStatus::Optimal) {
    out.u0 = clipped;
    out.outcome = FilterOutcome::Outside;
    return out;
  }
  out.u0 = s.z.head(qp_.nu).cwiseMax(u_min_).cwiseMin(u_max_);
  out.outcome = FilterOutcome::Projected;
  return out;
}

bool SafetyFilter::in_feasible_set(const Eigen::VectorXd& x) const {
  if (x.size() != qp_.nx || !x.allFinite())
    throw InputError("safety filter: expected a finite state of size " + std::to_string(qp_.nx));
  const int nv = qp_.n_vars();
  return solve_qp(Eigen::MatrixXd::Identity(nv, nv), Eigen::VectorXd::Zero(nv), qp_.G,
                  qp_.W + qp_.E * x)
             .status == QpStatus::Optimal;
}

bool SafetyFilter::feasible_with_first_input(const Eigen::VectorXd& rhs,
                                             const Eigen::VectorXd& u0) const {
  const int m = qp_.nu, rest = qp_.n_vars() - m;
  const Eigen::VectorXd slack = rhs - qp_.G.leftCols(m) * u0;
  if (rest == 0) return (slack.array() >= -tol::kPrimalFeas).all();
  // Feasibility of G_rest U_rest <= slack: a strictly convex QP with any PD Hessian answers it.
  const QpSolution s = solve_qp(Eigen::MatrixXd::Identity(rest, rest), Eigen::VectorXd::Zero(rest),
                                qp_.G.rightCols(rest), slack);
  return s.status == QpStatus::Optimal;
}

}  // namespace plcbc
