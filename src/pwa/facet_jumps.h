#pragma once
// How much a piecewise-affine law jumps across the facets its regions share: what `plcbc deploy`
// reports for a fine-tuned law (the MPC's own law is continuous, a retuned one need not be).
#include <vector>

#include "pwa/pwa_law.h"

namespace plcbc {

/// Regions r < s sharing part of a facet, and the largest |u_r(x) - u_s(x)| (max over inputs)
/// over that shared part.
struct FacetJump {
  int region = 0, neighbour = 0;
  double jump = 0.0;
};

struct FacetJumps {
  std::vector<FacetJump> pairs;  // one per pair (r, s), ascending
  double max_jump = 0.0;
  int lp_failures = 0;  // LPs that did not end optimal (their facet is left out)
};

/// For each region r and each facet (row j of H_r): the neighbour s is the region located a
/// step tol::kFacetStep out of the facet's centre (the Chebyshev centre within the facet; none
/// beyond the parameter box or the feasible set), and the jump is max |(F_r - F_s) x + g_r - g_s|
/// over {x in P_r with H_rj x = k_rj} intersected with P_s (widened by tol::kContainment), two
/// LPs per input. A facet shared with several regions counts the one across its centre.
FacetJumps facet_jumps(const PwaLaw& law);

}  // namespace plcbc
