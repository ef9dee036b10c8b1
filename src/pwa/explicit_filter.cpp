#include "pwa/explicit_filter.h"

#include <string>

#include "common/errors.h"

namespace plcbc {

namespace {
const MpqpProblem& general_problem(const PwaLaw& law, const char* expected) {
  const MpqpProblem* p = law.problem.general();
  if (!p || p->name != expected)
    throw InputError(std::string("explicit filter: expected the law of ") + expected + ", got " +
                     law.problem.name());
  return *p;
}
}  // namespace

ExplicitFilter::ExplicitFilter(PwaLaw accept, PwaLaw projection)
    : accept_(std::move(accept)), projection_(std::move(projection)) {
  const MpqpProblem& a = general_problem(accept_, "safety_filter_accept");
  const MpqpProblem& p = general_problem(projection_, "safety_filter_projection");
  if (a.theta_min != p.theta_min || a.theta_max != p.theta_max)
    throw InputError("explicit filter: the accept and projection laws have different boxes");
  u_min_ = p.theta_min.tail(p.output);  // theta = (x, u): the input bounds are u's box
  u_max_ = p.theta_max.tail(p.output);
  accept_locator_ = std::make_unique<PointLocator>(accept_);
  projection_locator_ = std::make_unique<PointLocator>(projection_);
}

FilterResult ExplicitFilter::filter(const Eigen::VectorXd& x, const Eigen::VectorXd& u) const {
  const int m = static_cast<int>(u_min_.size()), n = projection_.nx() - m;
  if (x.size() != n || u.size() != m)
    throw InputError("explicit filter: expected a state of size " + std::to_string(n) +
                     " and an input of size " + std::to_string(m));
  if (!x.allFinite() || !u.allFinite())
    throw InputError("explicit filter: the state or the proposed input is not finite");
  FilterResult out;
  out.u0 = u.cwiseMax(u_min_).cwiseMin(u_max_);
  Eigen::VectorXd theta(n + m);
  theta << x, out.u0;
  if (accept_locator_->locate(theta) != kOutside) {
    out.outcome = FilterOutcome::Accepted;
    return out;
  }
  const int r = projection_locator_->locate(theta);
  if (r == kOutside) {
    out.outcome = FilterOutcome::Outside;
    return out;
  }
  out.u0 = region_u0(projection_, r, theta).cwiseMax(u_min_).cwiseMin(u_max_);
  out.outcome = FilterOutcome::Projected;
  return out;
}

ExplicitFilterLaws solve_explicit_filter(const SafetyFilter& filter,
                                         const MpqpSettings& settings) {
  if (filter.outside() != FilterOutside::Pass)
    throw InputError("explicit filter: only a filter that passes the proposal outside the "
                     "feasible set has an explicit form (least_violation solves a QP of its own)");
  return {solve_law(filter.accept_problem(), settings),
          solve_law(filter.projection_problem(), settings)};
}

}  // namespace plcbc
