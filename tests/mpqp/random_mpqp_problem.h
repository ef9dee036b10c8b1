#pragma once
// Random mpQPs, used by more than one test, written once.
#include <Eigen/Dense>
#include <random>
#include <string>

#include "control/mpqp_problem.h"

namespace plcbc::testing {

/// Matrices of standard normal entries, row by row, from one seeded stream (one distribution
/// object throughout: it keeps the second value of each pair it draws).
class NormalMatrices {
 public:
  explicit NormalMatrices(unsigned seed) : gen_(seed) {}
  Eigen::MatrixXd operator()(int rows, int cols) {
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) m(i, j) = normal_(gen_);
    return m;
  }

 private:
  std::mt19937 gen_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// min 1/2 z'Hz + (f + F th)'z s.t. A z <= b + B th, th in [-1, 1]^nt: H = M'M + I and
// b >= slack, so z = 0 is feasible near th = 0.
inline MpqpProblem random_problem(unsigned seed, int nz, int m, int nt, double slack) {
  NormalMatrices randn(seed);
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
