#include "control/safety_filter.h"

#include <algorithm>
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

SafetyFilter::SafetyFilter(const MpcProblem& problem, FilterBounds bounds, FilterOutside outside)
    : outside_(outside) {
  validate(problem);
  const MpcProblem bounded = with_bounds(problem, bounds);
  qp_ = condense(bounded);
  const int m = qp_.nu, nv = qp_.n_vars();
  u_min_ = problem.u_min;
  u_max_ = problem.u_max;
  scale_ = Eigen::VectorXd::Ones(m);
  for (int j = 0; j < m; ++j)
    if (std::isfinite(u_min_[j]) && std::isfinite(u_max_[j]))
      scale_[j] = 0.5 * (u_max_[j] - u_min_[j]);
  H_ = Eigen::MatrixXd::Identity(nv, nv) * tol::kFilterTailWeight;
  for (int j = 0; j < m; ++j) H_(j, j) = 1.0 / (scale_[j] * scale_[j]);
  // A state row's relaxation is measured in its bound's half range (a one-sided bound: its
  // magnitude, at least 1), so one t relaxes every bound by the same fraction.
  row_scale_ = Eigen::VectorXd::Zero(qp_.n_constraints());
  for (int i = 0; i < qp_.n_constraints(); ++i) {
    const MpQp::RowOrigin& o = qp_.row_origin[i];
    if (o.kind < 2) continue;
    const double lo = bounded.x_min[o.component], hi = bounded.x_max[o.component];
    row_scale_[i] = std::isfinite(lo) && std::isfinite(hi)
                        ? std::max(0.5 * (hi - lo), tol::kPrimalFeas)
                        : std::max(1.0, std::fabs(o.kind == 2 ? hi : lo));
  }
  if (outside_ != FilterOutside::LeastViolation) return;
  // The least-violation QP's constant parts, built once: variables (U, t), rows
  // G U - row_scale t <= rhs and -t <= 0.
  const int nc = qp_.n_constraints();
  relax_H_ = Eigen::MatrixXd::Identity(nv + 1, nv + 1) * tol::kFilterTailWeight;
  relax_H_(nv, nv) = 1.0;
  relax_f_ = Eigen::VectorXd::Zero(nv + 1);
  relax_f_[nv] = 1.0;
  relax_A_ = Eigen::MatrixXd::Zero(nc + 1, nv + 1);
  relax_A_.topLeftCorner(nc, nv) = qp_.G;
  relax_A_.col(nv).head(nc) = -row_scale_;
  relax_A_(nc, nv) = -1.0;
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
    out.outcome = FilterOutcome::Outside;
    out.u0 = clipped;
    if (outside_ == FilterOutside::LeastViolation)
      if (auto u0 = least_violation_input(rhs, lin)) out.u0 = *u0;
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

std::optional<Eigen::VectorXd> SafetyFilter::least_violation_input(
    const Eigen::VectorXd& rhs, const Eigen::VectorXd& lin) const {
  // Stage 1: min t (+ 1/2 t^2, and rho/2 ||U||^2 to make the QP strictly convex) over
  // G U - row_scale t <= rhs, t >= 0. t + t^2/2 increases for t >= 0, so t is the least
  // uniform relaxation up to the rho term.
  const int nv = qp_.n_vars(), nc = qp_.n_constraints();
  Eigen::VectorXd b1(nc + 1);
  b1 << rhs, 0.0;
  const QpSolution relax = solve_qp(relax_H_, relax_f_, relax_A_, b1);
  if (relax.status != QpStatus::Optimal) return std::nullopt;
  // Stage 2: the input nearest the proposal with the bounds relaxed by stage 1's t (which
  // stage 1's own U satisfies, so this is feasible up to round-off: kPrimalFeas covers it).
  const Eigen::VectorXd relaxed =
      rhs + (row_scale_.array() * relax.z[nv] +
             (row_scale_.array() > 0).cast<double>() * tol::kPrimalFeas).matrix();
  const QpSolution s = solve_qp(H_, lin, qp_.G, relaxed);
  const Eigen::VectorXd u0 =
      s.status == QpStatus::Optimal ? s.z.head(qp_.nu) : relax.z.head(qp_.nu);
  return u0.cwiseMax(u_min_).cwiseMin(u_max_);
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

namespace {
/// The box of theta = (x, u): the MPC's box for x, the input bounds for u.
void filter_box(const MpQp& qp, const Eigen::VectorXd& u_min, const Eigen::VectorXd& u_max,
                MpqpProblem& p) {
  if (!u_min.allFinite() || !u_max.allFinite())
    throw InputError("safety filter: an input bound is infinite; the explicit filter needs a "
                     "finite box for the proposal");
  p.theta_min.resize(qp.nx + qp.nu);
  p.theta_max.resize(qp.nx + qp.nu);
  p.theta_min << qp.theta_min, u_min;
  p.theta_max << qp.theta_max, u_max;
}
}  // namespace

MpqpProblem SafetyFilter::accept_problem() const {
  const int m = qp_.nu, rest = qp_.n_vars() - m, nt = qp_.nx + m;
  if (rest == 0)
    throw InputError("safety filter: horizon 1: the acceptance test has no variables");
  MpqpProblem p;
  p.name = "safety_filter_accept";
  filter_box(qp_, u_min_, u_max_, p);
  p.H = Eigen::MatrixXd::Identity(rest, rest);  // as feasible_with_first_input
  p.f = Eigen::VectorXd::Zero(rest);
  p.F = Eigen::MatrixXd::Zero(rest, nt);
  p.A = qp_.G.rightCols(rest);
  p.b = qp_.W;
  p.B.resize(qp_.n_constraints(), nt);
  p.B << qp_.E, -qp_.G.leftCols(m);
  p.output = 1;
  return p;
}

MpqpProblem SafetyFilter::projection_problem() const {
  const int m = qp_.nu, nv = qp_.n_vars(), nt = qp_.nx + m;
  MpqpProblem p;
  p.name = "safety_filter_projection";
  filter_box(qp_, u_min_, u_max_, p);
  p.H = H_;
  p.f = Eigen::VectorXd::Zero(nv);
  // The linear term -H_00 u on U_{:m}, as filter()'s `lin`.
  p.F = Eigen::MatrixXd::Zero(nv, nt);
  p.F.block(0, qp_.nx, m, m) = -H_.diagonal().head(m).asDiagonal().toDenseMatrix();
  p.A = qp_.G;
  p.b = qp_.W;
  p.B = Eigen::MatrixXd::Zero(qp_.n_constraints(), nt);
  p.B.leftCols(qp_.nx) = qp_.E;
  p.output = m;
  return p;
}

}  // namespace plcbc
