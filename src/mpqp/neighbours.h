#pragma once
#include <vector>

#include "mpqp/region_builder.h"

namespace plcbc {

/// The active sets of the regions across each non-box facet of `region`. For facet f with a
/// point q in its relative interior, the neighbour is the optimal active set at
/// p = q + eps * a_f (just outside the facet; eps = tol::kFacetStep, capped at half of q's slack
/// to the other facets). The textbook guess (drop the row whose multiplier vanishes on f, or add
/// the row that becomes primal-tight) is accepted if its KKT conditions hold at p; otherwise
/// (LICQ failure, degenerate facet) the QP is solved at p and its active set is taken.
/// Facets on the border of the feasible parameter set (QP infeasible at p) give nothing.
/// The result is sorted and unique.
std::vector<std::vector<int>> neighbour_active_sets(const ScaledMpqp& sp,
                                                    const ThetaRegion& region);

/// Optimal active set of the QP at theta (solve_qp), or false if the QP is infeasible there.
bool active_set_at(const ScaledMpqp& sp, const Eigen::VectorXd& theta, std::vector<int>& active);

}  // namespace plcbc
