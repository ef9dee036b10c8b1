#pragma once
#include <Eigen/Dense>

#include "pwa/pwa_law.h"

namespace plcbc {

/// Returned by point location for a state that no region contains.
inline constexpr int kOutside = -1;

/// Point-location strategies behind one signature.
enum class Locator { Sequential, Bst };

/// Tie rule (shared facets): the answer is the LOWEST region index r with
/// H_r x <= k_r + tol::kContainment. Every locator (sequential, BST, the network clone, the C
/// export) returns exactly this region, or kOutside when there is none.
int locate_sequential(const PwaLaw& law, const Eigen::VectorXd& x);

/// Index of the region of least constraint violation max_i (H_r x - k_r)_i, ties to the lowest
/// index. For a state inside the domain it is a containing region; the "safe answer" outside.
int least_violation_region(const PwaLaw& law, const Eigen::VectorXd& x);

}  // namespace plcbc
