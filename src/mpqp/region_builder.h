#pragma once
#include <Eigen/Dense>
#include <cstddef>
#include <vector>

#include "mpqp/polytope.h"
#include "mpqp/scaled_mpqp.h"

namespace plcbc {

/// Where a region row comes from: the multiplier of active row `index` (lambda_index >= 0),
/// the primal feasibility of inactive row `index`, or the box (index = 2 j + {0: theta_j <= 1,
/// 1: -theta_j <= 1}).
enum class RowKind : char { Dual, Primal, Box };
struct RowTag {
  RowKind kind;
  int index;
};

/// A critical region in the scaled coordinates theta of a ScaledMpqp:
///   on { theta : A theta <= b }  (facets only, unit rows)   z*(theta) = Z theta + z0.
struct ThetaRegion {
  std::vector<int> active;  // rows of the ScaledMpqp active on the region, ascending
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  std::vector<RowTag> tags;                   // per row of A
  std::vector<Eigen::VectorXd> facet_points;  // per row of A: a point in its facet's interior
  Eigen::MatrixXd Z;
  Eigen::VectorXd z0;
  Eigen::VectorXd center;  // Chebyshev centre in theta
  double radius = 0.0;
};

/// The affine KKT maps of an active set, as functions of [1; theta]:
///   y(theta) = Y [1; theta]  (z = L^{-T} y),   lambda_A(theta) = Lam [1; theta].
/// From one column-pivoted QR Ghat_A' P = Q1 R (its rank decides independence):
///   lambda = -P (R'R)^{-1} P' b_A(theta),   y = Q1 R^{-T} P' b_A(theta).
/// independent is false if the rows are more than nv or dependent (tolerances.rank_relative).
struct ActiveMaps {
  bool independent = false;
  Eigen::MatrixXd Y, Lam;
};
ActiveMaps active_maps(const ScaledMpqp& sp, const std::vector<int>& active);

/// A multiplier row whose norm is at most tolerances.dual times this is zero (weakly active).
double dual_zero_scale(const ScaledMpqp& sp);

/// Dependent: the active rows are linearly dependent (LICQ fails) or more than nv.
/// Empty / LowerDimensional: no region (lp::has_interior, the scale-free tol::kRadiusRoundOff).
/// Redirect: some active row has a multiplier that is zero on the whole region (weakly active);
/// the region is that of `redirect` (the active set without those rows), which is canonical.
enum class BuildStatus { Ok, Dependent, Empty, LowerDimensional, Redirect };

struct BuildResult {
  BuildStatus status = BuildStatus::Empty;
  ThetaRegion region;         // Ok only
  ActiveMaps maps;            // Ok only: the region's own KKT maps (for kkt_at while crossing)
  std::vector<int> redirect;  // Redirect only
  std::size_t n_lps = 0;
  std::size_t n_ldps = 0;
};

/// `test`: how the facets are told from the redundant rows (lp::find_facets).
BuildResult build_region(const ScaledMpqp& sp, const std::vector<int>& active,
                         lp::RedundancyTest test = lp::RedundancyTest::Lp);

/// The KKT solution of active set `active` at the point theta: z, the multipliers, and whether
/// it is optimal there (independent rows, lambda >= -kDual, every row primal feasible).
struct KktPoint {
  bool independent = false;
  bool optimal = false;
  Eigen::VectorXd z, lambda;
};
KktPoint kkt_at(const ScaledMpqp& sp, const std::vector<int>& active, const Eigen::VectorXd& theta);
/// The same from the maps of the active set (active_maps(sp, active)), already computed.
KktPoint kkt_at(const ScaledMpqp& sp, const ActiveMaps& maps, const Eigen::VectorXd& theta);

}  // namespace plcbc
