#pragma once
#include <Eigen/Dense>

// A small dense least-distance problem (LDP), the feasibility test of the combinatorial mpQP
// explorer:   min 1/2 |u|^2   s.t.   M u <= d,
// solved by its dual, a non-negative least-squares problem (Lawson & Hanson, "Solving Least
// Squares Problems", 1974, ch. 23): min |E y - e|, y >= 0, with E = [M'; d'] and e = -e_{n+1}.
// The NNLS is a dual active-set method: each step adds one row to the working set or removes
// one, and only |working set| <= n + 1 columns are factorised, so the cost is O(rows * n^2).
namespace plcbc::ldp {

enum class LdpStatus { Optimal, Infeasible };

struct LdpResult {
  LdpStatus status = LdpStatus::Infeasible;
  Eigen::VectorXd u;  // the least-norm point (Optimal only)
  int iterations = 0;
};

/// Solves the LDP; `Optimal` is only returned for a point u that satisfies M u <= d up to
/// `feasibility` (checked on the returned point, so a numerical failure reads as infeasible).
/// Not reentrant within a thread (per-thread workspace); safe across threads.
LdpResult solve_ldp(const Eigen::Ref<const Eigen::MatrixXd>& M,
                    const Eigen::Ref<const Eigen::VectorXd>& d, double feasibility);

/// The same LDP given by the NNLS's own columns, E = [-M'; -d'] ((n + 1) x m, column j:
/// [-M_j'; -d_j]), for callers that hold the rows transposed already (no copy of M): the same
/// NNLS on the same numbers as solve_ldp(M, d, feasibility).
LdpResult solve_ldp_columns(const Eigen::Ref<const Eigen::MatrixXd>& E, double feasibility);

}  // namespace plcbc::ldp
