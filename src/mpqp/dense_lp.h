#pragma once
#include <Eigen/Dense>

// A small dense LP, the common case of the Chebyshev LPs (2 per region, a few hundred rows,
// n + 1 <= 13 free variables), where building a CLP model per LP cost more than the solve:
//     max c'y   s.t.   A y <= b,   y free,
// by the primal active-set method for LP (Nocedal & Wright, "Numerical Optimization", 2nd ed.,
// sec. 16.5 with a zero Hessian) from a feasible start y0: the working set W holds
// independent rows at equality; y moves along the projection of c onto the null space of A_W
// until a row blocks (it enters W); where that projection vanishes, c = A_W' lambda and y is
// optimal if lambda >= 0, else the row of the most negative multiplier leaves W (the smallest
// such row index after many iterations: Bland's rule, no cycling). Each step refactorises A_W'
// (at most 16 x 16: no heap). A failure (iteration limit, the final point infeasible) is
// reported, never hidden: the caller keeps CLP for it.
namespace plcbc::dense_lp {

enum class Status { Optimal, Unbounded, Failed };

/// Larger problems are not attempted (Status::Failed): the working set lives on the stack.
inline constexpr Eigen::Index kMaxVariables = 16;

struct Result {
  Status status = Status::Failed;
  Eigen::VectorXd y;  // the optimum (Optimal); the last point otherwise
  int iterations = 0;
};

/// Solves max c'y s.t. A y <= b from y0, which must satisfy A y0 <= b (up to round-off).
/// `Optimal` only for a point checked feasible (A y <= b + tol::kPrimalFeas (1 + |b|_max)) with
/// multipliers >= -tol::kDenseLpDual |c|.
Result maximise(const Eigen::Ref<const Eigen::MatrixXd>& A,
                const Eigen::Ref<const Eigen::VectorXd>& b,
                const Eigen::Ref<const Eigen::VectorXd>& c,
                const Eigen::Ref<const Eigen::VectorXd>& y0);

}  // namespace plcbc::dense_lp
