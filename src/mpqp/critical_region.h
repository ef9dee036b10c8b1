#pragma once
#include <Eigen/Dense>
#include <vector>

namespace plcbc {

/// One critical region of the explicit law (paper eqs. (3)-(4)):
///   on P^r = { x : H x <= k }   the optimiser is   U*(x) = F x + g,
/// and u0*(x) = F.topRows(m) x + g.head(m). H has its redundant rows removed and each row
/// scaled to unit 2-norm. `active_set` lists the indices of the rows of the MpQp's G that are
/// active (equality) in this region, sorted ascending; it identifies the region.
struct CriticalRegion {
  Eigen::MatrixXd H;  // n_c x n
  Eigen::VectorXd k;  // n_c
  Eigen::MatrixXd F;  // (N m) x n
  Eigen::VectorXd g;  // N m
  std::vector<int> active_set;
  Eigen::VectorXd chebyshev_center;  // n, centre of the largest ball inside the region
  double chebyshev_radius = 0.0;     // its radius (> 0: lp::has_interior in theta)

  int n_constraints() const { return static_cast<int>(H.rows()); }
};

}  // namespace plcbc
