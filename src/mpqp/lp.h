#pragma once
#include <Eigen/Dense>
#include <memory>

// The one LP interface of the explicit solver, implemented over CLP. Every call owns its own
// ClpSimplex, so calls from different threads never share solver state.
namespace plcbc::lp {

enum class LpStatus { Optimal, Infeasible, Unbounded, Error };
const char* to_string(LpStatus s);

struct LpResult {
  LpStatus status = LpStatus::Error;
  Eigen::VectorXd x;       // minimiser (Optimal only)
  double objective = 0.0;  // c'x (Optimal only)
};

/// CLP's algorithms. On the small dense LPs with free columns of the explicit solver each of
/// them was seen to return a wrong status on some LP where the others were right (e.g.
/// initialSolve: "infeasible" for a region of radius 0.038), so Auto retries.
enum class LpAlgorithm {
  Auto,            // Dual; if not optimal, PrimalUnscaled; if still not optimal, Initial
  Dual,            // dual simplex from the slack basis, default scaling
  PrimalUnscaled,  // primal simplex, no scaling
  Initial,         // ClpSimplex::initialSolve (presolve, CLP's own choice)
};

/// min c'x  s.t.  A x <= b,  lb <= x <= ub. Entries of b, lb, ub may be +-infinity (a free
/// variable has lb = -inf, ub = +inf). Quiet; thread-safe (one solver per call).
LpResult solve_lp(const Eigen::VectorXd& c, const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                  const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                  LpAlgorithm algorithm = LpAlgorithm::Auto);

/// Many LPs over the same polytope {x : H x <= k} (x free) that differ in the objective and
/// in the right-hand sides, as in redundancy removal: the CLP model is built once and each
/// solve warm-starts from the previous basis. Not thread-safe; use one per thread.
class PolytopeLp {
 public:
  PolytopeLp(const Eigen::MatrixXd& H, const Eigen::VectorXd& k);
  ~PolytopeLp();
  PolytopeLp(const PolytopeLp&) = delete;
  PolytopeLp& operator=(const PolytopeLp&) = delete;

  /// Right-hand side of row i (+inf removes the row).
  void set_rhs(int i, double rhs);
  /// max d'x over the current polytope; `objective` is the maximum.
  LpResult maximise(const Eigen::VectorXd& d);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace plcbc::lp
