#pragma once
#include <Eigen/Dense>

namespace plcbc {

/// The linearised quadcopter of MPT3's demo (Bemporad, Pascucci, Rocchi 2009 family),
/// reference/quadcopter.md. Ts = 0.1 s. States (12): pitch theta, roll phi, yaw psi, x, y, z,
/// d(theta), d(phi), d(psi), dx, dy, dz. Inputs (4): rotor commands as deviations from hover
/// u0 = 10.5916; absolute bounds 9.6..13, so deviations in [-0.9916, 2.4084].
struct QuadcopterModel {
  Eigen::MatrixXd A;  // 12 x 12
  Eigen::MatrixXd B;  // 12 x 4
  double Ts = 0.1;
  double u_min = -0.9916, u_max = 2.4084;
  double gravity = 9.81;  // implied by the matrices (reference)
};

/// State indices (0-based).
namespace quad {
inline constexpr int kTheta = 0, kPhi = 1, kPsi = 2, kX = 3, kY = 4, kZ = 5;
inline constexpr int kDTheta = 6, kDPhi = 7, kDPsi = 8, kDX = 9, kDY = 10, kDZ = 11;
}  // namespace quad

QuadcopterModel quadcopter_model();

/// The true plant x+ = A x + B_true u + c_true when the real mass is m = (1 - eps) m0 while
/// the model (and the MPC) keeps m0. With rho = m0 / m and gravity folded into u0:
///   ddz = rho * (thrust deviation effect) + g (rho - 1) - delta dz.
/// Discretised exactly (zero-order hold): the rows z, dz of B are scaled by rho, and the
/// constant acceleration a = g (rho - 1) adds c_dz = a (1 - e^{-delta Ts}) / delta = a A(z, dz)
/// and c_z = a (Ts - A(z, dz)) / delta, with the drag delta = -ln(A(dz, dz)) / Ts.
/// Attitude and horizontal dynamics are unchanged (as in the reference). eps must be in [0, 1).
struct QuadcopterPlant {
  Eigen::MatrixXd A, B;
  Eigen::VectorXd c;
};
QuadcopterPlant quadcopter_plant(const QuadcopterModel& model, double mass_error);

}  // namespace plcbc
