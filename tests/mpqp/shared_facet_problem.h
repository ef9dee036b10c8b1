#pragma once
// A test problem used by more than one mpqp test, written once.
#include "control/condense.h"

namespace plcbc::testing {

/// One variable, two parameters: min 1/2 u^2 - 3u s.t. u <= 1 + x1, u <= 1 + x2, -u <= 5, on
/// [-1, 1]^2. Both upper bounds are active on the line x1 = x2, where LICQ fails: the active set
/// {0, 1} is dependent, and the law has two regions, {0} and {1}.
inline MpQp two_upper_bounds_on_one_line() {
  MpQp qp;
  qp.H = Eigen::MatrixXd::Identity(1, 1);
  qp.F = Eigen::MatrixXd::Zero(2, 1);
  qp.f = Eigen::VectorXd::Constant(1, -3.0);
  qp.G.resize(3, 1);
  qp.G << 1, 1, -1;
  qp.W = Eigen::Vector3d(1, 1, 5);
  qp.E.resize(3, 2);
  qp.E << 1, 0, 0, 1, 0, 0;
  qp.theta_min = -Eigen::Vector2d::Ones();
  qp.theta_max = Eigen::Vector2d::Ones();
  return qp;
}

}  // namespace plcbc::testing
