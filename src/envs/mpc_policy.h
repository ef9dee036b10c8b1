#pragma once
#include <Eigen/Dense>

#include "control/condense.h"
#include "control/mpc_problem.h"

namespace plcbc {

/// The implicit MPC controller: condenses the problem once, then per state x solves
///   min 1/2 U'HU + (F'x + f)'U  s.t.  G U <= W + E x
/// with the online QP (Goldfarb-Idnani) and returns u0, the first nu entries of U. On the
/// parameter box this equals the explicit law (that is what certification checks).
class MpcPolicy {
 public:
  explicit MpcPolicy(const MpcProblem& problem);

  /// First input of the optimal sequence at parameter x. Throws InputError if x has the wrong
  /// size or is not finite, or the QP is infeasible at x (the message gives x).
  Eigen::VectorXd u0(const Eigen::VectorXd& x) const;
  /// The whole optimal sequence U (N * nu).
  Eigen::VectorXd sequence(const Eigen::VectorXd& x) const;

  const MpQp& mpqp() const { return qp_; }
  const MpcProblem& problem() const { return problem_; }

 private:
  MpcProblem problem_;
  MpQp qp_;
};

}  // namespace plcbc
