#pragma once
// Hand-built explicit laws for the clone tests (no solver needed).
#include <Eigen/Dense>
#include <algorithm>
#include <random>
#include <vector>

#include "pwa/pwa_law.h"

namespace plcbc::test {

inline MpcProblem minimal_problem(int n, int m, double box, double u_bound) {
  MpcProblem p;
  p.name = "hand-built";
  p.A = Eigen::MatrixXd::Identity(n, n);
  p.B = Eigen::MatrixXd::Ones(n, m);
  p.c = Eigen::VectorXd::Zero(n);
  p.Q = Eigen::MatrixXd::Identity(n, n);
  p.R = Eigen::MatrixXd::Identity(m, m);
  p.horizon = 2;
  p.u_min = Eigen::VectorXd::Constant(m, -u_bound);
  p.u_max = Eigen::VectorXd::Constant(m, u_bound);
  p.x_min = p.theta_min = Eigen::VectorXd::Constant(n, -box);
  p.x_max = p.theta_max = Eigen::VectorXd::Constant(n, box);
  return p;
}

/// Axis-aligned box region [lo, hi] with the law U = F x + g (F, g: 2m rows, horizon 2).
inline CriticalRegion box_region(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                 const Eigen::MatrixXd& F, const Eigen::VectorXd& g) {
  const int n = static_cast<int>(lo.size());
  CriticalRegion cr;
  cr.H.resize(2 * n, n);
  cr.k.resize(2 * n);
  cr.H.setZero();
  for (int j = 0; j < n; ++j) {
    cr.H(2 * j, j) = 1.0;
    cr.k(2 * j) = hi(j);
    cr.H(2 * j + 1, j) = -1.0;
    cr.k(2 * j + 1) = -lo(j);
  }
  cr.F = F;
  cr.g = g;
  cr.chebyshev_center = 0.5 * (lo + hi);
  cr.chebyshev_radius = 0.5 * (hi - lo).minCoeff();
  return cr;
}

/// u = -x on |x| <= 1 (region 0), u = -1 on [1, 5] (region 1), u = +1 on [-5, -1] (region 2).
inline PwaLaw law_1d() {
  PwaLaw law;
  law.problem = minimal_problem(1, 1, 5.0, 1.0);
  auto v = [](double a) { return Eigen::VectorXd::Constant(1, a); };
  auto F = [](double a) { return Eigen::MatrixXd::Constant(2, 1, a); };
  law.regions.push_back(box_region(v(-1), v(1), F(-1), Eigen::VectorXd::Zero(2)));
  law.regions.push_back(box_region(v(1), v(5), F(0), Eigen::VectorXd::Constant(2, -1)));
  law.regions.push_back(box_region(v(-5), v(-1), F(0), Eigen::VectorXd::Constant(2, 1)));
  return law;
}

/// cells x cells grid of boxes over [-2, 2]^2, random affine laws with m inputs, |u| <= 0.5.
/// Region order is row-major, so shared facets have a known lowest index. Cells listed in
/// `holes` (row-major index) are left out, so the domain is the box minus those cells.
inline PwaLaw law_grid(int cells, unsigned seed, int m = 1, std::vector<int> holes = {}) {
  PwaLaw law;
  law.problem = minimal_problem(2, m, 2.0, 0.5);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coef(-2.0, 2.0);
  const double h = 4.0 / cells;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j) {
      if (std::find(holes.begin(), holes.end(), i * cells + j) != holes.end()) continue;
      Eigen::Vector2d lo(-2.0 + j * h, -2.0 + i * h);
      Eigen::Vector2d hi = lo + Eigen::Vector2d::Constant(h);
      Eigen::MatrixXd F(2 * m, 2);
      Eigen::VectorXd g(2 * m);
      for (int r = 0; r < 2 * m; ++r) {
        F(r, 0) = coef(rng);
        F(r, 1) = coef(rng);
        g(r) = coef(rng);
      }
      law.regions.push_back(box_region(lo, hi, F, g));
    }
  return law;
}

/// Uniform states in [-a, a]^n, one per column.
inline Eigen::MatrixXd uniform_states(int n, int count, double a, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-a, a);
  Eigen::MatrixXd X(n, count);
  for (int s = 0; s < count; ++s)
    for (int j = 0; j < n; ++j) X(j, s) = u(rng);
  return X;
}

}  // namespace plcbc::test
