#pragma once
// A random general mpQP, used by more than one test, written once.
#include <Eigen/Dense>
#include <random>
#include <string>

#include "control/mpqp_problem.h"

namespace plcbc::testing {

// min 1/2 z'Hz + (f + F th)'z s.t. A z <= b + B th, th in [-1, 1]^nt: H = M'M + I and
// b >= slack, so z = 0 is feasible near th = 0.
inline MpqpProblem random_problem(unsigned seed, int nz, int m, int nt, double slack) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto randn = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) M(i, j) = normal(gen);
    return M;
  };
  MpqpProblem p;
  p.name = "random" + std::to_string(seed);
  const Eigen::MatrixXd M = randn(nz, nz);
  p.H = M.transpose() * M + Eigen::MatrixXd::Identity(nz, nz);
  p.f = randn(nz, 1);
  p.F = randn(nz, nt);
  p.A = randn(m, nz);
  p.b = slack * Eigen::VectorXd::Ones(m) + randn(m, 1).cwiseAbs();
  p.B = randn(m, nt);
  p.theta_min = -Eigen::VectorXd::Ones(nt);
  p.theta_max = Eigen::VectorXd::Ones(nt);
  p.output = nz;
  validate(p);
  return p;
}

}  // namespace plcbc::testing
