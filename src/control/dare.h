#pragma once
#include <Eigen/Dense>

namespace plcbc {

/// Stabilising solution P of the discrete algebraic Riccati equation
///   P = A'PA - A'PB (R + B'PB)^{-1} B'PA + Q,
/// and the LQR gain K = (R + B'PB)^{-1} B'PA (u = -Kx).
struct DareSolution {
  Eigen::MatrixXd P;
  Eigen::MatrixXd K;
};

/// Throws InputError if (A, B) is not stabilisable or the iteration does not converge.
DareSolution solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

}  // namespace plcbc
