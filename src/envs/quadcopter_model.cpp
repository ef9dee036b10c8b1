#include "envs/quadcopter_model.h"

#include <cmath>
#include <string>

#include "common/errors.h"

namespace plcbc {

QuadcopterModel quadcopter_model() {
  using namespace quad;
  QuadcopterModel q;
  Eigen::MatrixXd& A = q.A;
  A = Eigen::MatrixXd::Identity(12, 12);
  A(kTheta, kDTheta) = A(kPhi, kDPhi) = A(kPsi, kDPsi) = 0.1;
  A(kX, kTheta) = 0.048796904784020358;
  A(kX, kDTheta) = 0.0016286677095802384;
  A(kX, kDX) = 0.099227008502894037;
  A(kY, kPhi) = -0.048796904784020358;
  A(kY, kDPhi) = -0.0016286677095802384;
  A(kY, kDY) = 0.099227008502894037;
  A(kZ, kDZ) = 0.099227008502894037;
  A(kDX, kTheta) = 0.97341695339720358;
  A(kDX, kDTheta) = 0.048796904784020365;
  A(kDX, kDX) = 0.98458010745875779;
  A(kDY, kPhi) = -0.97341695339720358;
  A(kDY, kDPhi) = -0.048796904784020365;
  A(kDY, kDY) = 0.98458010745875779;
  A(kDZ, kDZ) = 0.98458010745875779;

  const double b1 = 0.072557889088606692, b2 = 0.015242687241146231, b3 = 5.9132196206377067e-4,
               b4 = 0.010562982230699777, b5 = 1.4511577817721337, b6 = 0.3048537448229246,
               b7 = 0.023634538206783601, b8 = 0.21071389727087173;
  Eigen::MatrixXd& B = q.B;
  B = Eigen::MatrixXd::Zero(12, 4);
  B.row(kTheta) << 0, -b1, 0, b1;
  B.row(kPhi) << -b1, 0, b1, 0;
  B.row(kPsi) << -b2, b2, -b2, b2;
  B.row(kX) << 0, -b3, 0, b3;
  B.row(kY) << b3, 0, -b3, 0;
  B.row(kZ) << b4, b4, b4, b4;
  B.row(kDTheta) << 0, -b5, 0, b5;
  B.row(kDPhi) << -b5, 0, b5, 0;
  B.row(kDPsi) << -b6, b6, -b6, b6;
  B.row(kDX) << 0, -b7, 0, b7;
  B.row(kDY) << b7, 0, -b7, 0;
  B.row(kDZ) << b8, b8, b8, b8;
  return q;
}

QuadcopterPlant quadcopter_plant(const QuadcopterModel& model, double mass_error) {
  using namespace quad;
  if (!(mass_error >= 0.0 && mass_error < 1.0)) {
    throw InputError("quadcopter: mass error " + std::to_string(mass_error) +
                     " must be in [0, 1) (the true mass is (1 - eps) times the model's)");
  }
  const double rho = 1.0 / (1.0 - mass_error);  // m0 / m
  QuadcopterPlant p{model.A, model.B, Eigen::VectorXd::Zero(12)};
  p.B.row(kZ) *= rho;
  p.B.row(kDZ) *= rho;
  const double a = model.gravity * (rho - 1.0);
  const double delta = -std::log(model.A(kDZ, kDZ)) / model.Ts;
  const double hold = model.A(kZ, kDZ);  // (1 - e^{-delta Ts}) / delta
  p.c[kDZ] = a * hold;
  p.c[kZ] = a * (model.Ts - hold) / delta;
  return p;
}

}  // namespace plcbc
