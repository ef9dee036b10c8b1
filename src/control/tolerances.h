#pragma once

// Every numerical tolerance of the explicit-MPC side, named once. All in double precision.
namespace plcbc::tol {

/// |v| below this counts as zero (pivots, normalised row norms).
inline constexpr double kZero = 1e-12;
/// Primal feasibility of a constraint row G_i U <= W_i + E_i x (absolute, after row scaling).
inline constexpr double kPrimalFeas = 1e-9;
/// A Lagrange multiplier below this is treated as zero (weakly active constraint).
inline constexpr double kDual = 1e-9;
/// Lower-dimensional polytopes (scale-free rule, lp::has_interior): {x : A x <= b} with rows
/// of unit norm has no interior when the radius of its Chebyshev ball, re-measured at the LP's
/// centre c as r = min_i (b_i - A_i c), is at most kRadiusRoundOff * max(|b_i| + |A_i|_1 |c|)
/// over the binding rows (slack <= 2 r): the round-off of the numbers that define the slacks.
/// Neither the region's width nor the parameter box's enters, so slivers are kept.
inline constexpr double kRadiusRoundOff = 1e-10;
/// Point-in-region test: H x <= k + kContainment (regions are closed; facets are shared).
inline constexpr double kContainment = 1e-9;
/// Largest |u_law - u_qp| accepted by certification.
inline constexpr double kLawError = 1e-6;
/// Symmetric-matrix eigenvalue tests (PSD / PD), relative to the largest |eigenvalue|.
inline constexpr double kEigen = 1e-10;
/// DARE fixed-point convergence (relative change of P).
inline constexpr double kDare = 1e-12;

/// mpQP redundancy removal: row i of a region is redundant if max of its left-hand side over the
/// other rows is <= k_i + kRedundancy (parameters normalised to [-1,1]^n, rows of unit norm).
inline constexpr double kRedundancy = 1e-8;
/// mpQP exploration: a neighbour across a facet is found at a point this far (normalised units)
/// beyond a point of the facet's relative interior (capped at half that point's slack to the
/// region's other rows): far above round-off, yet small enough not to step over thin regions.
inline constexpr double kFacetStep = 1e-6;
/// Smallest such step (far above round-off on [-1,1]^n).
inline constexpr double kMinFacetStep = 1e-9;

}  // namespace plcbc::tol
