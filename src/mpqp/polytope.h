#pragma once
#include <Eigen/Dense>
#include <cstddef>
#include <vector>

#include "common/tolerances.h"

// Polytope helpers over the LP layer: Chebyshev ball and redundancy removal. Each counts the
// LPs it solves into `n_lps` (MpqpInfo::n_lps).
namespace plcbc::lp {

/// Largest ball inside {x : H x <= k, lo <= x <= hi} (lo/hi entries may be +-inf; rows of H need
/// not be normalised). feasible = false if the set is empty; radius may be +inf if unbounded.
/// Solved by the dense LP (mpqp/dense_lp.h) from `start` (a point near the centre, or 0 if
/// null); CLP on any failure, for unbounded or empty sets, and for a ball below
/// tol::kRecheckRadius whose radius re-measured from the rows at its centre is not positive.
/// Where the centre is not unique (a slab) the two pick different centres.
struct ChebyshevBall {
  bool feasible = false;
  Eigen::VectorXd center;
  double radius = 0.0;
};
ChebyshevBall chebyshev_ball(const Eigen::MatrixXd& H, const Eigen::VectorXd& k,
                             const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                             std::size_t& n_lps, const Eigen::VectorXd* start = nullptr);

/// The one lower-dimensionality rule (tol::kRadiusRoundOff) for {x : A x <= b}, rows of unit
/// norm, given its Chebyshev ball from chebyshev_ball (lo/hi infinite): re-measures the radius
/// at the ball's centre from the rows themselves (into ball.radius) and returns true if the
/// set has an interior, i.e. that radius is above the round-off of A, b and the centre.
bool has_interior(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, ChebyshevBall& ball,
                  double radius_round_off = tol::kRadiusRoundOff);

/// The facets of P = {x : H x <= k}, for P bounded with a known interior point `center` whose
/// ball of radius `radius` lies in P, and rows of H of unit norm with no duplicates. Row i is
/// redundant iff max { H_i x : x in P without row i } <= k_i + `redundancy`. Rows are
/// first certified as facets for free by shooting rays from the centre (a row that a ray hits
/// first, alone, is a facet); the rest take one warm-started LP each.
/// The rest are decided by LP (maximise H_i x with row i relaxed, CLP) or by a least-distance
/// problem (is {H_j x <= k_j (j != i), H_i x >= k_i + redundancy} non-empty? mpqp/ldp.h; the
/// same rule, counted in n_ldps; the combinatorial explorer's choice).
enum class RedundancyTest { Lp, Ldp };
struct Facets {
  std::vector<int> rows;                // indices of the non-redundant rows, ascending
  std::vector<Eigen::VectorXd> points;  // per row: a point in the relative interior of the facet
  std::size_t n_ldps = 0;               // RedundancyTest::Ldp: the LDPs solved
};
Facets find_facets(const Eigen::MatrixXd& H, const Eigen::VectorXd& k,
                   const Eigen::VectorXd& center, std::size_t& n_lps,
                   double redundancy = tol::kRedundancy, RedundancyTest test = RedundancyTest::Lp);

/// Indices of the rows of H that are not redundant in {x : H x <= k, lo <= x <= hi}; empty if
/// the set has no interior. Rows may have any norm (zero rows are redundant or make P empty).
std::vector<int> nonredundant_rows(const Eigen::MatrixXd& H, const Eigen::VectorXd& k,
                                   const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                   std::size_t& n_lps);

}  // namespace plcbc::lp
