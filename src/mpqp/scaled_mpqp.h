#pragma once
#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "control/active_set_qp.h"
#include "control/condense.h"
#include "mpqp/solver_tolerances.h"

namespace plcbc {

/// The mpQP in the coordinates the solver works in (internal to mpqp/). With
/// z = U + H^{-1}(F'x + f) and x = center + diag(scale) theta:
///   min_z 1/2 z'Hz   s.t.   G z <= w + S theta,   theta in [-1, 1]^n.
/// Constraint rows that are positive multiples of each other in (G, S, w) are merged into one
/// (duplicates make every active set that holds both linearly dependent).
struct ScaledMpqp {
  Eigen::MatrixXd H;              // nv x nv
  Eigen::MatrixXd G;              // nc' x nv, rows of unit norm (or zero for pure parameter rows)
  Eigen::MatrixXd S;              // nc' x n
  Eigen::VectorXd w;              // nc'
  Eigen::MatrixXd Ghat;           // G L^{-T} with H = L L', so G H^{-1} G' = Ghat Ghat'
  Eigen::MatrixXd L_inv_t;        // L^{-T}: z = L^{-T} y
  Eigen::VectorXd center, scale;  // x = center + scale .* theta
  Eigen::MatrixXd Hinv_Ft;        // H^{-1} F' (nv x n): U = z - Hinv_Ft x - Hinv_f
  Eigen::VectorXd Hinv_f;
  /// Row r stands for these rows of the MpQp's G (ascending; the first is the representative).
  std::vector<std::vector<int>> original_rows;
  MpqpTolerances tol;  // the solver's tolerances (MpqpSettings::tolerances)
  /// max_r |w_r| + |S_r|_1: the largest value a unit row's right-hand side takes on the box,
  /// the magnitude at which the solver's absolute tolerances are applied.
  double max_rhs = 0.0;
  /// solve_qp's factors of (H, G), built once by scale_mpqp for the QPs at step-out points
  /// (active_set_at); null in a ScaledMpqp built by hand (then solve_qp is called).
  std::shared_ptr<const DenseQp> qp;

  int n_params() const { return static_cast<int>(S.cols()); }
  int n_vars() const { return static_cast<int>(H.rows()); }
  int n_rows() const { return static_cast<int>(G.rows()); }
};

/// Checks sizes, finiteness, H positive definite and a finite non-empty box (InputError naming
/// the field otherwise) and builds the scaled problem.
ScaledMpqp scale_mpqp(const MpQp& qp, const MpqpTolerances& tolerances = {});

}  // namespace plcbc
