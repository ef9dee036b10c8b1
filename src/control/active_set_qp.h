#pragma once
#include <Eigen/Dense>
#include <vector>

namespace plcbc {

/// Result of a dense strictly convex QP  min 1/2 z'Hz + f'z  s.t.  A z <= b.
enum class QpStatus { Optimal, Infeasible, MaxIterations };

struct QpSolution {
  QpStatus status = QpStatus::Infeasible;
  Eigen::VectorXd z;        // primal solution
  Eigen::VectorXd lambda;   // multipliers (>= 0), one per row of A
  std::vector<int> active;  // indices of the active rows at the solution, sorted
  int iterations = 0;
  double objective = 0.0;  // 1/2 z'Hz + f'z
};

/// Goldfarb-Idnani dual active-set method (Math. Programming 27, 1983): starts from the
/// unconstrained minimiser and adds violated constraints, dropping ones whose multiplier
/// would go negative. Exact for strictly convex H; detects primal infeasibility.
/// This is the online (implicit) MPC controller and the oracle for certification.
QpSolution solve_qp(const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::MatrixXd& A,
                    const Eigen::VectorXd& b, int max_iterations = 1000);

/// solve_qp for many QPs over the same H and A (different f, b): the Cholesky factor and the
/// unit constraint normals are computed once (the mpQP solver's QPs at step-out points). The
/// same arithmetic as solve_qp, which is DenseQp(H, A).solve(f, b). solve is const and
/// thread-safe.
class DenseQp {
 public:
  DenseQp(const Eigen::MatrixXd& H, const Eigen::MatrixXd& A);
  QpSolution solve(const Eigen::VectorXd& f, const Eigen::VectorXd& b,
                   int max_iterations = 1000) const;
  /// solve started from the rows `active` instead of none: z must minimise the objective with
  /// those rows held as equalities and `lambda` (one per row of `active`, all >= 0) be their
  /// multipliers, the pair Goldfarb-Idnani keeps at every step. Falls back to solve otherwise
  /// (a negative multiplier, a zero row).
  QpSolution solve_from(const Eigen::VectorXd& f, const Eigen::VectorXd& b,
                        const std::vector<int>& active, const Eigen::VectorXd& z,
                        const Eigen::VectorXd& lambda, int max_iterations = 1000) const;

 private:
  QpSolution run(const Eigen::VectorXd& f, const Eigen::VectorXd& b, Eigen::VectorXd z,
                 std::vector<int> active, Eigen::VectorXd u, int max_iterations) const;

  Eigen::MatrixXd H_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::MatrixXd J_;           // L^{-T}
  Eigen::MatrixXd Nall_;        // column i: -A_i / |A_i| (zero for a zero row)
  Eigen::VectorXd scale_;       // |A_i|
  std::vector<char> usable_;    // |A_i| >= tol::kZero
};

}  // namespace plcbc
