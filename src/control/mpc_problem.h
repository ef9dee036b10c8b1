#pragma once
#include <Eigen/Dense>
#include <string>

namespace plcbc {

/// Terminal cost choice: none (no x_N term), the LQR cost-to-go (DARE), or a given matrix.
enum class TerminalKind { None, Lqr, Matrix };

/// A linear MPC problem with box constraints, as in the paper's Section 3:
///   min  sum_{k=0}^{N-1} (x_k' Q x_k + u_k' R u_k) + x_N' P x_N
///   s.t. x_{k+1} = A x_k + B u_k + c,  x_min <= x_k <= x_max (k = 1..N),
///        u_min <= u_k <= u_max (k = 0..N-1),
/// solved for every parameter x_0 = x in the box [theta_min, theta_max].
/// Bounds may be +-infinity (no bound).
struct MpcProblem {
  std::string name;
  Eigen::MatrixXd A;  // n x n
  Eigen::MatrixXd B;  // n x m
  Eigen::VectorXd c;  // n, constant drift of the dynamics (zero unless given; e.g. traffic demand)
  Eigen::MatrixXd Q;  // n x n, symmetric PSD
  Eigen::MatrixXd R;  // m x m, symmetric PD
  int horizon = 1;    // N >= 1
  TerminalKind terminal = TerminalKind::None;
  Eigen::MatrixXd P;             // n x n terminal weight (filled for Lqr/Matrix; empty for None)
  Eigen::VectorXd x_min, x_max;  // n
  Eigen::VectorXd u_min, u_max;  // m
  Eigen::VectorXd theta_min, theta_max;  // n, the parameter box explored by the mpQP

  int nx() const { return static_cast<int>(A.rows()); }
  int nu() const { return static_cast<int>(B.cols()); }
};

/// The bound on the horizon: N m <= kMaxDecisionVariables, so an absurd N is an InputError
/// naming the field instead of an out-of-memory failure. The condensed QP has N m decision
/// variables, a dense N m x N m Hessian and 2 N (n + m) constraint rows of N m entries
/// (N m = 1000, n = 2: about 50 MB).
inline constexpr long kMaxDecisionVariables = 1000;

/// The largest magnitude of any finite number of a problem (A, B, c, Q, R, P, the bounds and the
/// parameter box). The condensed QP multiplies them (B'A'QAB over the horizon) and CLP takes
/// 1e30 for infinity, so c = 1e290 or R = 1e50 made CLP abort and R = 1e300 gave a wrong law;
/// within 1e12 the condensed numbers stay far below CLP's infinity. A problem beyond it is an
/// InputError naming the field: express it in other units.
inline constexpr double kMaxProblemMagnitude = 1e12;
/// InputError naming `field`, the entry and its position if a finite entry of M is beyond
/// kMaxProblemMagnitude (+-inf is left to the caller's own rule). Both problem kinds use it.
void require_magnitude(const Eigen::MatrixXd& M, const std::string& field);

/// Checks sizes, the horizon bound above, the magnitude limit above, symmetry, Q PSD, R PD, P PSD, bound ordering,
/// a finite non-empty parameter box.
/// Throws InputError naming the field on the first problem found.
void validate(const MpcProblem& p);

/// Fills P for TerminalKind::Lqr (the DARE, once the sizes are validated), then validate(p):
/// what a reader does with a problem it has just built (the YAML reader, the Python package).
void complete_and_validate(MpcProblem& p);

/// The problem's input scale: the largest finite |u_min_j|, |u_max_j| (0 if no input is bounded).
/// Law errors are judged relative to it (tol::law_error_tolerance).
double input_scale(const MpcProblem& p);

}  // namespace plcbc
