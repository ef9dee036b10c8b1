#pragma once
// One Householder reflection on a short vector, shared by the NNLS (ldp.cpp) and the dense
// Chebyshev LP (dense_lp.cpp), which both keep a Householder QR updated column by column.
#include <Eigen/Dense>

namespace plcbc::mpqp_detail {

/// x <- (I - tau v v') x for v = [1; essential] (length len), as Eigen's
/// applyHouseholderOnTheLeft computes it for a vector, written out: for vectors of a dozen
/// entries its general (matrix) path cost more than the arithmetic.
inline void reflect(double* x, const double* essential, Eigen::Index len, double tau) {
  if (len == 1) {
    x[0] *= 1.0 - tau;
    return;
  }
  if (tau == 0.0) return;
  Eigen::Map<Eigen::VectorXd> tail(x + 1, len - 1);
  const Eigen::Map<const Eigen::VectorXd> v(essential, len - 1);
  const double s = tau * (x[0] + v.dot(tail));
  x[0] -= s;
  tail -= s * v;
}

}  // namespace plcbc::mpqp_detail
