#include "envs/problem_yaml_export.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace plcbc {

namespace {
std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

std::string list(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + number(v[i]);
  return s + "]";
}

void matrix(std::ostringstream& out, const std::string& key, const Eigen::MatrixXd& M) {
  out << key << ":\n";
  for (Eigen::Index r = 0; r < M.rows(); ++r) out << "  - " << list(M.row(r).transpose()) << "\n";
}

// A diagonal weight is written as a list (the file's diagonal shorthand), otherwise as rows.
void weight(std::ostringstream& out, const std::string& key, const Eigen::MatrixXd& M) {
  const Eigen::MatrixXd off = M - Eigen::MatrixXd(M.diagonal().asDiagonal());
  if (off.cwiseAbs().maxCoeff() == 0.0) {
    out << key << ": " << list(M.diagonal()) << "\n";
  } else {
    matrix(out, key, M);
  }
}
}  // namespace

std::string problem_to_yaml(const MpcProblem& p, const std::string& comment) {
  std::ostringstream out;
  if (!comment.empty()) {
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  }
  out << "name: " << p.name << "\n";
  matrix(out, "A", p.A);
  matrix(out, "B", p.B);
  if (p.c.size() > 0 && p.c.cwiseAbs().maxCoeff() != 0.0) out << "c: " << list(p.c) << "\n";
  weight(out, "Q", p.Q);
  weight(out, "R", p.R);
  out << "horizon: " << p.horizon << "\n";
  switch (p.terminal) {
    case TerminalKind::None:
      out << "terminal: none\n";
      break;
    case TerminalKind::Lqr:
      out << "terminal: lqr\n";
      break;
    case TerminalKind::Matrix:
      weight(out, "terminal", p.P);
      break;
  }
  out << "x_min: " << list(p.x_min) << "\n";
  out << "x_max: " << list(p.x_max) << "\n";
  out << "u_min: " << list(p.u_min) << "\n";
  out << "u_max: " << list(p.u_max) << "\n";
  out << "parameter_box:\n";
  out << "  min: " << list(p.theta_min) << "\n";
  out << "  max: " << list(p.theta_max) << "\n";
  return out.str();
}

}  // namespace plcbc
