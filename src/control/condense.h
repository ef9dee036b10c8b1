#pragma once
#include <Eigen/Dense>
#include <vector>

#include "control/mpc_problem.h"

namespace plcbc {

/// The condensed multi-parametric QP of the paper's eq. (2):
///   J*(x) = 1/2 x'Y x + y'x + const + min_U { 1/2 U' H U + x' F U + f' U }  s.t.  G U <= W + E x,
/// with U = [u_0; ...; u_{N-1}] and the parameter x in [theta_min, theta_max].
/// Paper names: H is the paper's Q, F is the paper's R (we rename them to keep Q, R for the
/// stage weights). f is zero unless the dynamics have a drift c (not in the paper). Rows of G with
/// no finite bound are not emitted. Each row records which bound it came from so laws and
/// diagnostics can name constraints.
struct MpQp {
  Eigen::MatrixXd H;                     // Nm x Nm, symmetric PD
  Eigen::MatrixXd F;                     // n x Nm
  Eigen::VectorXd f;                     // Nm, linear term from the drift c (zero if c = 0)
  Eigen::MatrixXd Y;                     // n x n
  Eigen::MatrixXd G;                     // nc x Nm
  Eigen::VectorXd W;                     // nc
  Eigen::MatrixXd E;                     // nc x n
  Eigen::VectorXd theta_min, theta_max;  // n
  int nx = 0, nu = 0, horizon = 0;

  /// Origin of constraint row i: kind (0 u_max, 1 u_min, 2 x_max, 3 x_min), step k, component j.
  struct RowOrigin {
    int kind, step, component;
  };
  std::vector<RowOrigin> row_origin;

  int n_vars() const { return static_cast<int>(H.rows()); }
  int n_constraints() const { return static_cast<int>(G.rows()); }
};

/// Eliminates the states: x_k = A^k x + sum_j A^{k-1-j} B u_j. Costs are multiplied by 2 so that
/// 1/2 U'HU + x'FU + 1/2 x'Yx equals the problem's cost exactly.
MpQp condense(const MpcProblem& p);

}  // namespace plcbc
