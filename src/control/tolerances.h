#pragma once

// Every numerical tolerance of the explicit-MPC side, named once. All in double precision.
namespace plcbc::tol {

/// |v| below this counts as zero (pivots, normalised row norms).
inline constexpr double kZero = 1e-12;
/// Primal feasibility of a constraint row G_i U <= W_i + E_i x (absolute, after row scaling).
inline constexpr double kPrimalFeas = 1e-9;
/// A Lagrange multiplier below this is treated as zero (weakly active constraint).
inline constexpr double kDual = 1e-9;
/// A critical region whose Chebyshev radius is below this is lower-dimensional and dropped.
inline constexpr double kMinChebyshevRadius = 1e-7;
/// Point-in-region test: H x <= k + kContainment (regions are closed; facets are shared).
inline constexpr double kContainment = 1e-9;
/// Largest |u_law - u_qp| accepted by certification.
inline constexpr double kLawError = 1e-6;
/// KKT certificate of a region (pwa/kkt_certificate.h): over the whole region every multiplier,
/// every inactive row's slack and the residuals of the affine identities (stationarity, active
/// rows at equality), each divided by max(1, norm of its x-coefficients), must stay within this.
inline constexpr double kCertifyKkt = 1e-6;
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

/// MPC safety filter (control/safety_filter.h): weight of the rest of the horizon in the filter's QP (only to make it strictly convex).
inline constexpr double kFilterTailWeight = 1e-8;

}  // namespace plcbc::tol
