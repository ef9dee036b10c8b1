#include "control/dare.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "common/errors.h"
#include "common/tolerances.h"

namespace plcbc {

// Structure-preserving doubling (Chu, Fan, Lin 2005): quadratic convergence to the stabilising
// solution when (A, B) is stabilisable and (A, Q) detectable; diverges or stalls otherwise,
// which the closed-loop check below turns into an error.
DareSolution solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Ak = A;
  Eigen::MatrixXd Gk = B * R.llt().solve(B.transpose());
  Eigen::MatrixXd Hk = Q;
  constexpr int kMaxDoublings = 200;
  bool converged = false;
  for (int it = 0; it < kMaxDoublings; ++it) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(I + Gk * Hk);
    const Eigen::MatrixXd W1 = lu.solve(Ak);  // (I + G H)^{-1} A
    const Eigen::MatrixXd W2 = lu.solve(Gk);  // (I + G H)^{-1} G
    const Eigen::MatrixXd Hn = Hk + Ak.transpose() * Hk * W1;
    Gk = Gk + Ak * W2 * Ak.transpose();
    Ak = Ak * W1;
    if (!Hn.allFinite()) break;
    const double change = (Hn - Hk).norm() / std::max(1.0, Hn.norm());
    Hk = 0.5 * (Hn + Hn.transpose());
    if (change < tol::kDare) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    throw InputError(
        "terminal: lqr: the Riccati equation has no stabilising solution "
        "((A, B) not stabilisable or (A, Q) not detectable)");
  }
  DareSolution s;
  s.P = Hk;
  s.K = (R + B.transpose() * s.P * B).ldlt().solve(B.transpose() * s.P * A);
  const Eigen::MatrixXd closed = A - B * s.K;
  const double rho = closed.eigenvalues().cwiseAbs().maxCoeff();
  if (!(rho < 1.0)) {
    throw InputError("terminal: lqr: (A, B) is not stabilisable (closed-loop spectral radius " +
                     std::to_string(rho) + ")");
  }
  return s;
}

}  // namespace plcbc
