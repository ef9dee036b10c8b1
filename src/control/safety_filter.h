#pragma once
#include <Eigen/Dense>
#include <optional>

#include "control/condense.h"
#include "control/mpc_problem.h"
#include "control/mpqp_problem.h"

namespace plcbc {

/// What the MPC safety filter did with one proposed input.
enum class FilterOutcome {
  Accepted,   // the MPC's constraints stay satisfiable over the horizon with u0 as proposed
  Projected,  // they do not; u0 was replaced by the nearest u0 with which they do
  Outside,    // x is outside the MPC's feasible set (no U satisfies them): the fallback applies
};

/// Which bounds the filter keeps over the horizon.
enum class FilterBounds {
  Constraints,  // the MPC's own input and state bounds
  AndBox,       // and the explicit law's parameter box on the predicted states x_1..x_N: the
                // states stay where the law (and its clone) is defined and certified
};

/// What the filter applies at a state outside the MPC's feasible set (no input sequence keeps
/// every bound over the horizon).
enum class FilterOutside {
  Pass,            // the proposal unchanged (clipped to the input box)
  LeastViolation,  // the input that keeps the predicted state bounds violated least: the
                   // smallest uniform relaxation t* of the state bounds (each row in units of
                   // its bound's half range) that makes the horizon feasible, then the input
                   // nearest the proposal among those feasible with that relaxation
};

struct FilterResult {
  Eigen::VectorXd u0;  // the input to apply, in the MPC's coordinates
  FilterOutcome outcome = FilterOutcome::Accepted;
};

/// A safety filter from the MPC itself (a predictive safety filter in the sense of Wabersich &
/// Zeilinger 2021, with the MPC's own model and constraints): at parameter x it solves
///   min_U  1/2 sum_j ((U_j - u_j) / s_j)^2 + 1/2 rho ||U_{m:}||^2   s.t.  G U <= W + E x
/// over the condensed constraints of the MPC (input bounds on every step of the horizon and the
/// state bounds of the predictions x_1..x_N), where u is the proposed first input and s_j the
/// half range of input j (so the distance is scale free). The first input of the minimiser is
/// the nearest u0 for which the rest of the horizon can still satisfy every constraint. The
/// proposal is accepted unchanged when the constraints with u0 fixed to it are feasible (checked
/// first, exactly, by a QP over U_{m:} alone); only otherwise is the projection solved. If the QP
/// is infeasible, x is outside the MPC's feasible set and `FilterOutside` says what is applied:
/// the proposal unchanged, or the least-violation input (a soft-constrained recovery, as
/// predictive safety filters do when the hard problem has no solution). rho
/// (tol::kFilterTailWeight) only makes the QP strictly convex; it does not change which u0 are
/// feasible.
class SafetyFilter {
 public:
  explicit SafetyFilter(const MpcProblem& problem,
                        FilterBounds bounds = FilterBounds::Constraints,
                        FilterOutside outside = FilterOutside::Pass);

  /// x: the MPC parameter; u: the proposed first input (MPC coordinates, size nu).
  /// InputError for wrong sizes or non-finite values.
  FilterResult filter(const Eigen::VectorXd& x, const Eigen::VectorXd& u) const;

  /// True if some input sequence keeps the bounds over the horizon from x (x is in the MPC's
  /// feasible set). InputError as filter().
  bool in_feasible_set(const Eigen::VectorXd& x) const;

  /// True if an input with this outcome replaced the proposal (the caller must store what was
  /// applied): a projection, or an Outside step under FilterOutside::LeastViolation. Under Pass
  /// an Outside step applies the proposal itself.
  bool replaces(FilterOutcome o) const {
    return o == FilterOutcome::Projected ||
           (o == FilterOutcome::Outside && outside_ == FilterOutside::LeastViolation);
  }
  int n_inputs() const { return qp_.nu; }
  int n_states() const { return qp_.nx; }
  FilterOutside outside() const { return outside_; }
  /// The condensed constraints G U <= W + E x the filter keeps, and its Hessian.
  const MpQp& condensed() const { return qp_; }
  const Eigen::MatrixXd& hessian() const { return H_; }
  const Eigen::VectorXd& u_min() const { return u_min_; }
  const Eigen::VectorXd& u_max() const { return u_max_; }

  /// The filter's two QPs as general mpQPs in theta = (x, u), u the proposal clipped to the
  /// input bounds (what filter() works with); the parameter box is the MPC's box for x and the
  /// input bounds for u. Their explicit laws give filter() without an online QP
  /// (pwa/explicit_filter.h):
  ///  accept: the acceptance test, min 1/2 |U_{m:}|^2 s.t. G_{:,m:} U_{m:} <= W + E x - G_{:,:m} u
  ///    (the same QP as the online test); only its regions are used: their union is the set of
  ///    (x, u) where the proposal is accepted. Output: U_m (unused).
  ///  projection: the projection QP with its Hessian (rho included), min 1/2 U'HU - u'H_00 U_{:m}
  ///    s.t. G U <= W + E x. Output: u0.
  /// InputError when an input bound is infinite (no finite box for u) or for the accept QP
  /// when the horizon is 1 (the test has no variables).
  MpqpProblem accept_problem() const;
  MpqpProblem projection_problem() const;

 private:
  /// True if G U <= rhs has a solution with U's first input fixed to u0.
  bool feasible_with_first_input(const Eigen::VectorXd& rhs, const Eigen::VectorXd& u0) const;
  /// FilterOutside::LeastViolation's input (in the input box), or nullopt if even the relaxed
  /// problem fails (then the proposal passes).
  std::optional<Eigen::VectorXd> least_violation_input(const Eigen::VectorXd& rhs,
                                                       const Eigen::VectorXd& lin) const;

  MpQp qp_;
  Eigen::VectorXd scale_;  // half range of each input (1 where a bound is infinite)
  Eigen::VectorXd u_min_, u_max_;
  Eigen::MatrixXd H_;      // the filter's Hessian (constant)
  FilterOutside outside_ = FilterOutside::Pass;
  Eigen::VectorXd row_scale_;  // per row of G: half range of its state bound, 0 for input rows
  Eigen::MatrixXd relax_H_, relax_A_;  // the least-violation QP (LeastViolation only)
  Eigen::VectorXd relax_f_;
};

}  // namespace plcbc
