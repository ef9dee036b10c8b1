#pragma once
// The MPC safety filter of a deployed run as C (PREFIX_filter in the `plcbc deploy` header), by
// one of two routes:
//   explicit  the filter's two explicit laws (pwa/explicit_filter.h), located (and the dense QP
//             for a state beyond their box);
//   dense QP  the online filter's own algorithm, the Goldfarb-Idnani QP of
//             control/active_set_qp.cpp, on fixed-size arrays (no allocation), for filters whose
//             explicit form is too large to solve.
#include <string>

#include "control/safety_filter.h"
#include "pwa/explicit_filter.h"

namespace plcbc::rl {

/// C99 of
///   static inline int NAME(const double *x, double *u);
/// which filters the proposal u (U_DIM values, in place) at the MPC state x (X_DIM values) and
/// returns 0 (accepted: u unchanged), 1 (projected: u the clipped nearest admissible input) or 2
/// (outside the MPC's feasible set: u clipped to the input bounds). Uses the macros
/// PREFIX_UPPER_X_DIM and PREFIX_UPPER_U_DIM of the deploy header.
/// explicit_filter_c: NAME = PREFIX_filter from the laws of `filter` (solve_explicit_filter),
/// with the dense QP (PREFIX_filter_dense) for a state beyond their box.
/// dense_filter_c: the dense QP alone. InputError for FilterOutside::LeastViolation (the
/// least-violation QP is not exported).
std::string explicit_filter_c(const ExplicitFilterLaws& laws, const SafetyFilter& filter,
                              const std::string& prefix);
std::string dense_filter_c(const SafetyFilter& filter, const std::string& prefix,
                           const std::string& name);

}  // namespace plcbc::rl
