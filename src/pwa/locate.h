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

/// The "safe answer" outside the domain: with v_r = max_i (H_r x - k_r)_i, the LOWEST r with
/// v_r <= min_s v_s + tol::kContainment. Near-ties go to the lowest index on purpose: neighbouring
/// regions often share a hyperplane whose stored rows differ in the last bits, and a strict
/// minimum would then follow floating-point rounding (and differ between the law and its clone).
/// For a state inside the domain it is a containing region.
int least_violation_region(const PwaLaw& law, const Eigen::VectorXd& x);

/// The law's answer everywhere, the one the clone and the MPC baseline reproduce: inside the
/// domain, locate_sequential's region and its u0; outside, least_violation_region and its u0
/// clipped to [u_min, u_max]. `region` and `inside` (optional) report which case applied.
Eigen::VectorXd law_safe_action(const PwaLaw& law, const Eigen::VectorXd& x, int* region = nullptr,
                                bool* inside = nullptr);

}  // namespace plcbc
