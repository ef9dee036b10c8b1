#pragma once
#include "common/tolerances.h"

namespace plcbc {

/// The explicit solver's decisions, in the normalised parameters theta in [-1, 1]^n (rows of
/// unit norm). Defaults and meaning: common/tolerances.h.
struct MpqpTolerances {
  double primal_feasibility = tol::kPrimalFeas;    // KKT check of a row at a point
  double dual = tol::kDual;                        // multiplier counted zero (weakly active)
  double rank_relative = tol::kRankRelative;       // LICQ test of the active rows
  double radius_round_off = tol::kRadiusRoundOff;  // lower-dimensional regions
  double redundancy = tol::kRedundancy;            // redundant region rows
  double facet_step = tol::kFacetStep;             // step across a facet to find its neighbour
  double min_facet_step = tol::kMinFacetStep;      // smallest step; probe across a facet point
  double containment = tol::kContainment;          // point-in-region test of the facet check
};

}  // namespace plcbc
