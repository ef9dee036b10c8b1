#include "control/mpc_problem.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/errors.h"
#include "common/tolerances.h"
#include "control/dare.h"

namespace plcbc {
namespace {

std::string dims(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

void require_size(const Eigen::MatrixXd& M, Eigen::Index rows, Eigen::Index cols,
                  const std::string& field) {
  if (M.rows() != rows || M.cols() != cols) {
    throw InputError("field '" + field + "' must be " + std::to_string(rows) + "x" +
                     std::to_string(cols) + ", got " + dims(M));
  }
}

void require_length(const Eigen::VectorXd& v, Eigen::Index n, const std::string& field) {
  if (v.size() != n) {
    throw InputError("field '" + field + "' must have " + std::to_string(n) + " entries, got " +
                     std::to_string(v.size()));
  }
}

void require_no_nan(const Eigen::MatrixXd& M, const std::string& field, bool allow_inf) {
  for (Eigen::Index i = 0; i < M.size(); ++i) {
    const double v = M.data()[i];
    if (std::isnan(v) || (!allow_inf && std::isinf(v))) {
      throw InputError("field '" + field + "' has a " + (std::isnan(v) ? "NaN" : "infinite") +
                       " entry");
    }
  }
}

// Smallest eigenvalue relative to the largest magnitude; requires symmetry first.
double relative_min_eigenvalue(const Eigen::MatrixXd& M, const std::string& field) {
  const double scale = std::max(1.0, M.cwiseAbs().maxCoeff());
  if ((M - M.transpose()).cwiseAbs().maxCoeff() > tol::kEigen * scale) {
    throw InputError("field '" + field + "' must be symmetric");
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M, Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff() / scale;
}

void require_bounds_ordered(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                            const std::string& lo_name, const std::string& hi_name) {
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    if (lo[i] > hi[i]) {
      std::ostringstream os;
      os << lo_name << "[" << i << "] = " << lo[i] << " exceeds " << hi_name << "[" << i
         << "] = " << hi[i] << ": the problem has no feasible point";
      throw InputError(os.str());
    }
  }
}

}  // namespace

void require_magnitude(const Eigen::MatrixXd& M, const std::string& field) {
  for (Eigen::Index idx = 0; idx < M.size(); ++idx) {
    const double v = M.data()[idx];
    if (std::isfinite(v) && std::abs(v) > kMaxProblemMagnitude) {
      std::ostringstream os;
      os << "field '" << field << "' has the entry " << v << " (row " << idx % M.rows()
         << ", column " << idx / M.rows() << "), beyond the magnitude limit "
         << kMaxProblemMagnitude << " of the solver and its certificate (rescale the units)";
      throw InputError(os.str());
    }
  }
}

void validate(const MpcProblem& p) {
  const Eigen::Index n = p.A.rows();
  if (n == 0) throw InputError("field 'A' is empty");
  require_size(p.A, n, n, "A");
  if (p.B.rows() != n || p.B.cols() == 0) {
    throw InputError("field 'B' must have " + std::to_string(n) +
                     " rows (one per state) and at least one column, got " + dims(p.B));
  }
  const Eigen::Index m = p.B.cols();
  require_length(p.c, n, "c");
  require_size(p.Q, n, n, "Q");
  require_size(p.R, m, m, "R");
  for (auto [M, f] : {std::pair{&p.A, "A"}, {&p.B, "B"}, {&p.Q, "Q"}, {&p.R, "R"}}) {
    require_no_nan(*M, f, false);
  }
  require_no_nan(p.c, "c", false);
  for (auto [M, f] : {std::pair{&p.A, "A"}, {&p.B, "B"}, {&p.Q, "Q"}, {&p.R, "R"}})
    require_magnitude(*M, f);
  require_magnitude(p.c, "c");
  if (p.horizon < 1) throw InputError("field 'horizon' must be >= 1");
  if (static_cast<long>(p.horizon) * m > kMaxDecisionVariables)
    throw InputError("field 'horizon': N = " + std::to_string(p.horizon) + " with " +
                     std::to_string(m) + " input(s) gives " +
                     std::to_string(static_cast<long>(p.horizon) * m) +
                     " condensed decision variables; at most " +
                     std::to_string(kMaxDecisionVariables) + " are supported");
  if (relative_min_eigenvalue(p.Q, "Q") < -tol::kEigen) {
    throw InputError("field 'Q' must be positive semidefinite");
  }
  if (relative_min_eigenvalue(p.R, "R") <= tol::kEigen) {
    throw InputError("field 'R' must be positive definite");
  }
  if (p.terminal != TerminalKind::None) {
    require_size(p.P, n, n, "terminal");
    require_no_nan(p.P, "terminal", false);
    require_magnitude(p.P, "terminal");
    if (relative_min_eigenvalue(p.P, "terminal") < -tol::kEigen) {
      throw InputError("field 'terminal' must be positive semidefinite");
    }
  }
  require_length(p.x_min, n, "x_min");
  require_length(p.x_max, n, "x_max");
  require_length(p.u_min, m, "u_min");
  require_length(p.u_max, m, "u_max");
  require_length(p.theta_min, n, "parameter_box.min");
  require_length(p.theta_max, n, "parameter_box.max");
  for (auto [v, f] : {std::pair{&p.x_min, "x_min"},
                      {&p.x_max, "x_max"},
                      {&p.u_min, "u_min"},
                      {&p.u_max, "u_max"}}) {
    require_no_nan(*v, f, true);
  }
  require_no_nan(p.theta_min, "parameter_box.min", false);
  require_no_nan(p.theta_max, "parameter_box.max", false);
  for (auto [v, f] : {std::pair{&p.x_min, "x_min"},
                      {&p.x_max, "x_max"},
                      {&p.u_min, "u_min"},
                      {&p.u_max, "u_max"},
                      {&p.theta_min, "parameter_box.min"},
                      {&p.theta_max, "parameter_box.max"}})
    require_magnitude(*v, f);
  require_bounds_ordered(p.x_min, p.x_max, "x_min", "x_max");
  require_bounds_ordered(p.u_min, p.u_max, "u_min", "u_max");
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(p.theta_min[i] < p.theta_max[i])) {
      std::ostringstream os;
      os << "parameter_box is empty in component " << i << ": min " << p.theta_min[i]
         << " is not below max " << p.theta_max[i];
      throw InputError(os.str());
    }
  }
}

double input_scale(const MpcProblem& p) {
  double scale = 0.0;
  for (const Eigen::VectorXd* v : {&p.u_min, &p.u_max})
    for (Eigen::Index j = 0; j < v->size(); ++j)
      if (std::isfinite((*v)[j])) scale = std::max(scale, std::abs((*v)[j]));
  return scale;
}

void complete_and_validate(MpcProblem& p) {
  if (p.terminal == TerminalKind::Lqr) {
    MpcProblem sizes = p;  // sizes and weights before the Riccati equation sees them
    sizes.terminal = TerminalKind::None;
    validate(sizes);
    p.P = solve_dare(p.A, p.B, p.Q, p.R).P;
  }
  validate(p);
}

}  // namespace plcbc
