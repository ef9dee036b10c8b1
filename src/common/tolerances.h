#pragma once
#include <algorithm>

// Every numerical tolerance of the explicit-MPC side, named once. All in double precision.
// The mpQP solver's own decisions (the block below "mpQP solver") are defaults of
// MpqpTolerances (mpqp/mpqp_solver.h), which MpqpSettings exposes.
namespace plcbc::tol {

/// |v| below this counts as zero (pivots, normalised row norms).
inline constexpr double kZero = 1e-12;
/// Primal feasibility of a constraint row G_i U <= W_i + E_i x (absolute, after row scaling).
inline constexpr double kPrimalFeas = 1e-9;
/// A Lagrange multiplier below this (times max(1, max |H_ij|)) is zero (weakly active row).
inline constexpr double kDual = 1e-9;
/// Point-in-region test: H x <= k + kContainment (regions are closed; facets are shared).
inline constexpr double kContainment = 1e-9;
/// Largest |u_law - u_qp| accepted by certification, relative to the problem's input scale
/// (law_error_tolerance).
inline constexpr double kLawError = 1e-6;
/// Symmetric-matrix eigenvalue tests (PSD / PD), relative to the largest |eigenvalue|.
inline constexpr double kEigen = 1e-10;
/// DARE fixed-point convergence (relative change of P).
inline constexpr double kDare = 1e-12;
/// Symmetry of the mpQP's H: |H - H'| <= kSymmetry * (1 + max |H_ij|).
inline constexpr double kSymmetry = 1e-9;

/// The law-error bound of certification for inputs of magnitude `input_scale` (the largest
/// finite |u_min|, |u_max|; 0 if none): kLawError * max(1, input_scale). An absolute 1e-6 is
/// round-off for inputs bounded by 1e4 and far too loose for inputs bounded by 1e-4.
inline double law_error_tolerance(double input_scale) {
  return kLawError * std::max(1.0, input_scale);
}

// ---- mpQP solver (defaults of MpqpTolerances) ----

/// The parameters are normalised on the parameter box unless the feasible parameter set spans
/// less than 1 / kFeasibleBoxShare of it in a component; that component is then normalised on
/// the feasible set's extent (mpqp/scaled_mpqp.cpp). A box within this factor of the feasible
/// set keeps the tolerances below within a factor 10 of their meaning on the box.
inline constexpr double kFeasibleBoxShare = 10.0;
/// The feasible set's extent is widened by this fraction of its width on each side (the LPs
/// that find it are accurate to ~kLpTolerance; regions beyond it are empty anyway).
inline constexpr double kFeasibleBoxSlack = 1e-6;

/// Lower-dimensional polytopes (scale-free rule, lp::has_interior): {x : A x <= b} with rows
/// of unit norm has no interior when the radius of its Chebyshev ball, re-measured at the LP's
/// centre c as r = min_i (b_i - A_i c), is at most kRadiusRoundOff * max(|b_i| + |A_i|_1 |c|)
/// over the binding rows (slack <= 2 r): the round-off of the numbers that define the slacks.
/// Neither the region's width nor the parameter box's enters, so slivers are kept.
inline constexpr double kRadiusRoundOff = 1e-10;
/// mpQP redundancy removal: row i of a region is redundant if max of its left-hand side over the
/// other rows is <= k_i + kRedundancy (parameters normalised to [-1,1]^n, rows of unit norm).
inline constexpr double kRedundancy = 1e-8;
/// mpQP exploration: a neighbour across a facet is found at a point this far (normalised units)
/// beyond a point of the facet's relative interior (capped at half that point's slack to the
/// region's other rows): far above round-off, yet small; thinner regions are searched apart.
inline constexpr double kFacetStep = 1e-6;
/// Smallest such step, and the probe just across a facet's point (far above round-off).
inline constexpr double kMinFacetStep = 1e-9;
/// LICQ: the active rows of Ghat are independent if the pivoted QR's rank at this relative
/// pivot threshold is their number.
inline constexpr double kRankRelative = 1e-9;
/// A region row with a smaller norm is constant in theta (kept out; 0 <= k checked instead).
inline constexpr double kZeroRow = 1e-10;
/// Two unit region rows closer than this (max norm) are one row (the tighter kept).
inline constexpr double kSameRow = 1e-11;
/// Two scaled constraint rows (G, S, w) closer than kDuplicateRow * (1 + |w| + |S|_max) are one.
inline constexpr double kDuplicateRow = 1e-12;
/// Two unit rows closer than this (max norm) are merged in lp::nonredundant_rows.
inline constexpr double kSameDirection = 1e-9;
/// Ray shooting certifies a facet only if the first hit t1 is unique with a margin:
/// t2 > t1 (1 + kUniqueHit) + kRedundancy.
inline constexpr double kUniqueHit = 1e-6;
/// A Chebyshev LP that ends infeasible or below this radius is re-solved by every CLP algorithm
/// (CLP's path only: a certified dense-LP ball below it is taken if its re-measured radius > 0).
inline constexpr double kRecheckRadius = 1e-5;
/// Dense Chebyshev LP (mpqp/dense_lp.h; CLP stays the fallback): the working set is stationary
/// when the projection of the objective onto its null space is below kDenseLpDirection times
/// |c| (round-off of a QR of <= 16 unit-scale columns is ~1e-15; 1000x that).
inline constexpr double kDenseLpDirection = 1e-12;
/// Dense LP ratio test: a row blocks the move d only when cos(row, d) > kDenseLpCosine; a row
/// closer to parallel would make the working set ill-conditioned, and lets the point drift by
/// at most kDenseLpCosine |row| per unit of step (checked at the end against kPrimalFeas).
inline constexpr double kDenseLpCosine = 1e-10;
/// Dense LP optimality: multipliers >= -kDenseLpDual |c|. Chebyshev multipliers sum to
/// 1 / |row|, so O(0.1); round-off is ~1e-15, and a looser value would only stop at a
/// vertex whose radius is below the optimum by < kDenseLpDual x (a step of O(1)).
inline constexpr double kDenseLpDual = 1e-10;
/// CLP's primal and dual stopping tolerances (CLP's defaults, 1e-7, are too loose for facets
/// decided at kRedundancy).
inline constexpr double kLpTolerance = 1e-10;
/// LP matrix entries below this fraction of their row's largest are round-off and dropped.
inline constexpr double kRoundOffEntry = 1e-13;

// ---- combinatorial mpQP explorer (mpqp/combinatorial_explorer.h, mpqp/ldp.h) ----

/// (The combinatorial explorer's full-dimensional test reuses kRadiusRoundOff: a candidate's
/// region is full-dimensional if its rows, each tightened by kRadiusRoundOff * (|d_i| +
/// |M_i|_1) - the bound of the reference's rule with |centre| <= 1 in the box -, still meet.)
/// NNLS (the LDP's dual): a dual gradient entry below this (times the data's largest entry) is
/// zero, so the row does not enter the working set.
inline constexpr double kLdpGradient = 1e-12;
/// NNLS: the LDP is infeasible when the last residual component is above -kLdpResidual; for a
/// feasible LDP it is -1 / (1 + |u|^2) <= -1 / (1 + n) in the unit box, far below.
inline constexpr double kLdpResidual = 1e-10;

/// Facets by LDP (lp::RedundancyTest::Ldp): the LDP's point may violate a row by this much
/// (far below kRedundancy, the margin by which it must lie beyond the tested row).
inline constexpr double kLdpFacetFeasibility = 1e-11;
/// Facets by LDP: the facet point is sought this far inside the other rows (capped at half their
/// slack at the centre), 2 x kFacetStep, so the step out of the facet stays off its ridges.
inline constexpr double kLdpFacetPointMargin = 2e-6;

// ---- pwa ----

/// KKT certificate of a region (pwa/kkt_certificate.h): over the whole region every multiplier
/// and every inactive row's slack, each divided by max(1, norm of its x-coefficients), and the
/// residuals of the affine identities (stationarity, active rows at equality), each relative to
/// the size of its terms over the parameter box, must stay within this. The identities are thus
/// judged independently of the problem's scale (their round-off is ~1e-15 of their terms).
inline constexpr double kCertifyKkt = 1e-6;
/// An identity's terms count as at least this share of the largest terms of the region's
/// identities: where variables are fixed at 0 by active bounds, their identities' terms are
/// round-off themselves and would make round-off look like 100 %.
inline constexpr double kKktIdentityFloor = 1e-3;

/// A law whose smallest region has a Chebyshev radius below this in the solver's normalised
/// parameters (MpqpInfo::min_normalised_radius) is KKT-certified before it counts as solved
/// (confirm_fine_law): its regions are within 10 x of the solver's own decisions (kRedundancy,
/// kContainment, kMinFacetStep), where a facet can be lost. Measured on the double integrator
/// without state bounds (smallest region radius 0.0033): boxes +-1e4 and +-1e5 (3.3e-7, 3.3e-8
/// normalised) give correct laws, +-1e6 (3.3e-9) and wider lose facets; the shipped laws' finest
/// region is 6.3e-8 (mass_spring_2m_n10), so their solve is not slowed.
inline constexpr double kFineRegionRadius = 1e-8;
/// A law whose largest unit-row right-hand side over the normalised box
/// (MpqpInfo::max_normalised_rhs) exceeds this is KKT-certified the same way: the solver's
/// absolute tolerances (1e-9) are then within 1e3 x of the round-off of its row values.
inline constexpr double kLargeRowRhs = 1e6;

/// The deployed header against the trainer's evaluation action, affine part: the same products
/// summed in another order (C loop vs Eigen) differ by a few ulps of |F x|, far below this.
inline constexpr double kDeployAffine = 1e-9;
/// With the residual h (float32 in both): its sums in another order differ by float round-off,
/// a few 1e-7 relative through two hidden layers; actions of order 1 stay within this.
inline constexpr double kDeployFloat = 1e-5;

/// Two hyperplanes of the location tree closer than this (max norm, normalised) are one.
inline constexpr double kSamePlane = 1e-12;

/// The location tree's LP box of a region is widened by this (relative + absolute,
/// kBstBoxSlack * (1 + |v|)) so that it is a safe outer bound despite LP round-off.
inline constexpr double kBstBoxSlack = 1e-7;

/// Active-set locator (pwa/active_set_locator.h): a row is taken as active at the online QP's
/// optimum when its multiplier exceeds this (times the dual scale) or its slack is below it (times
/// max(1, row norm)). Generous on purpose: a larger value only adds candidates (each confirmed by
/// a membership check); a smaller one could miss a region that contains x within kContainment.
inline constexpr double kRouteActive = 1e-6;

/// Active-set locator: within this distance (unit rows) of a facet of the region the QP route
/// found, the flat scan decides (1000 x kContainment, so only regions with corners sharper than
/// ~1/1000 rad could be missed).
inline constexpr double kRouteMargin = 1e-6;


// ---- control ----

/// MPC safety filter (control/safety_filter.h): weight of the rest of the horizon in the
/// filter's QP (only to make it strictly convex; it does not change which u0 are feasible).
inline constexpr double kFilterTailWeight = 1e-8;
/// The safety filter in explicit form (pwa/explicit_filter.h) against the online filter: the
/// same decision (accepted, projected, outside) and u0 within this. A projected u0 is the
/// projection law's against the online QP's minimiser of the same QP, each to the solver's
/// tolerances: the bound `verify --certify` holds a law to against its QP (kLawError).
inline constexpr double kExplicitFilter = kLawError;

// ---- envs ----

/// A state beyond its bound by more than this counts as a constraint violation (quadcopter
/// attitude, pendulum speed). The safety filter's projection puts the next state on the bound,
/// where round-off leaves it ~1e-16 on either side: counted strictly, a state at 30.0000000
/// degrees was a violation. 1e-6 is 1000x the filter's feasibility tolerance (kPrimalFeas).
inline constexpr double kViolation = 1e-6;

}  // namespace plcbc::tol
