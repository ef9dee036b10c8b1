#include "control/mpqp_problem.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

#include "common/errors.h"
#include "common/tolerances.h"
#include "control/mpc_problem.h"

namespace plcbc {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw InputError("field '" + field + "' " + what);
}

void require_size(const Eigen::MatrixXd& M, Eigen::Index rows, Eigen::Index cols,
                  const std::string& field, const std::string& why) {
  if (M.rows() != rows || M.cols() != cols)
    fail(field, "must be " + std::to_string(rows) + "x" + std::to_string(cols) + " (" + why +
                    "), got " + std::to_string(M.rows()) + "x" + std::to_string(M.cols()));
}

void require_finite(const Eigen::MatrixXd& M, const std::string& field) {
  for (Eigen::Index i = 0; i < M.size(); ++i)
    if (!std::isfinite(M.data()[i]))
      fail(field,
           std::string("has a ") + (std::isnan(M.data()[i]) ? "NaN" : "infinite") + " entry");
}

}  // namespace

void validate(const MpqpProblem& p) {
  const Eigen::Index nz = p.H.rows(), nt = p.theta_min.size(), m = p.A.rows();
  if (nz == 0) fail("H", "is empty");
  if (nz > kMaxDecisionVariables)
    fail("H", "has " + std::to_string(nz) + " variables; at most " +
                  std::to_string(kMaxDecisionVariables) + " are supported");
  require_size(p.H, nz, nz, "H", "square");
  if (nt == 0) fail("theta_min", "is empty: the problem needs at least one parameter");
  if (nt > kMaxMpqpParameters)
    fail("theta_min", "has " + std::to_string(nt) + " parameters; at most " +
                          std::to_string(kMaxMpqpParameters) + " are supported");
  if (p.theta_max.size() != nt)
    fail("theta_max", "must have " + std::to_string(nt) + " entries (as theta_min), got " +
                          std::to_string(p.theta_max.size()));
  if (p.f.size() != nz)
    fail("f", "must have " + std::to_string(nz) + " entries (one per variable of H), got " +
                  std::to_string(p.f.size()));
  require_size(p.F, nz, nt, "F", "one row per variable, one column per entry of theta_min");
  if (m == 0) fail("A", "is empty: give at least one constraint row");
  if (m > kMaxMpqpConstraints)
    fail("A", "has " + std::to_string(m) + " rows; at most " + std::to_string(kMaxMpqpConstraints) +
                  " are supported");
  require_size(p.A, m, nz, "A", "one column per variable of H");
  if (p.b.size() != m)
    fail("b", "must have " + std::to_string(m) + " entries (one per row of A), got " +
                  std::to_string(p.b.size()));
  require_size(p.B, m, nt, "B", "one row per row of A, one column per entry of theta_min");
  // Every number finite and within kMaxProblemMagnitude, naming the field.
  for (auto [M, field] : {std::pair<const Eigen::MatrixXd*, const char*>{&p.H, "H"},
                          {&p.F, "F"},
                          {&p.A, "A"},
                          {&p.B, "B"}}) {
    require_finite(*M, field);
    require_magnitude(*M, field);
  }
  for (auto [v, field] : {std::pair<const Eigen::VectorXd*, const char*>{&p.f, "f"},
                          {&p.b, "b"},
                          {&p.theta_min, "theta_min"},
                          {&p.theta_max, "theta_max"}}) {
    require_finite(*v, field);
    require_magnitude(*v, field);
  }
  const double scale = std::max(1.0, p.H.cwiseAbs().maxCoeff());
  if ((p.H - p.H.transpose()).cwiseAbs().maxCoeff() > tol::kSymmetry * (1.0 + scale))
    fail("H", "must be symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(p.H, Eigen::EigenvaluesOnly);
  if (es.eigenvalues().minCoeff() <= tol::kEigen * scale)
  {
    std::ostringstream os;
    os << "must be positive definite: its smallest eigenvalue " << es.eigenvalues().minCoeff()
       << " is not above " << tol::kEigen << " times its largest entry " << scale;
    fail("H", os.str());
  }
  for (Eigen::Index i = 0; i < nt; ++i)
    if (!(p.theta_min[i] < p.theta_max[i])) {
      std::ostringstream os;
      os << "is not below theta_max in component " << i << " (" << p.theta_min[i]
         << " >= " << p.theta_max[i] << "): the parameter box is empty";
      fail("theta_min", os.str());
    }
  if (p.output < 1 || p.output > nz)
    fail("output", "must be in 1.." + std::to_string(nz) + " (the number of variables), got " +
                       std::to_string(p.output));
}

MpQp to_mpqp(const MpqpProblem& p) {
  MpQp qp;
  qp.H = 0.5 * (p.H + p.H.transpose());
  qp.F = p.F.transpose();
  qp.f = p.f;
  qp.Y = Eigen::MatrixXd::Zero(p.n_parameters(), p.n_parameters());
  qp.G = p.A;
  qp.W = p.b;
  qp.E = p.B;
  qp.theta_min = p.theta_min;
  qp.theta_max = p.theta_max;
  qp.nx = p.n_parameters();
  qp.nu = p.output;
  qp.horizon = 1;
  for (int i = 0; i < p.n_constraints(); ++i) qp.row_origin.push_back({4, 0, i});
  return qp;
}

}  // namespace plcbc
