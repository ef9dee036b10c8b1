#include "control/condense.h"

#include <cmath>

namespace plcbc {

MpQp condense(const MpcProblem& p) {
  const int n = p.nx(), m = p.nu(), N = p.horizon;
  const Eigen::VectorXd c = p.c.size() == n ? p.c : Eigen::VectorXd::Zero(n);

  // Predictions X = [x_1; ...; x_N] = Phi x + Gamma U + drift.
  Eigen::MatrixXd Phi(N * n, n), Gamma = Eigen::MatrixXd::Zero(N * n, N * m);
  Eigen::VectorXd drift(N * n);
  Eigen::MatrixXd Ak = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd dk = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < N; ++k) {
    dk = p.A * dk + c;  // drift of x_{k+1}
    Ak = p.A * Ak;      // A^{k+1}
    Phi.middleRows(k * n, n) = Ak;
    drift.segment(k * n, n) = dk;
    Eigen::MatrixXd AjB = p.B;  // A^{k-j} B for j = k, k-1, ..., 0
    for (int j = k; j >= 0; --j) {
      Gamma.block(k * n, j * m, n, m) = AjB;
      AjB = p.A * AjB;
    }
  }
  // Stage weights on x_1..x_{N-1}, terminal weight on x_N (zero for `none`).
  Eigen::MatrixXd Qbar = Eigen::MatrixXd::Zero(N * n, N * n);
  for (int k = 0; k + 1 < N; ++k) Qbar.block(k * n, k * n, n, n) = p.Q;
  if (p.terminal != TerminalKind::None) Qbar.block((N - 1) * n, (N - 1) * n, n, n) = p.P;
  Eigen::MatrixXd Rbar = Eigen::MatrixXd::Zero(N * m, N * m);
  for (int k = 0; k < N; ++k) Rbar.block(k * m, k * m, m, m) = p.R;

  MpQp qp;
  qp.nx = n;
  qp.nu = m;
  qp.horizon = N;
  const Eigen::MatrixXd QG = Qbar * Gamma;
  qp.H = 2.0 * (Gamma.transpose() * QG + Rbar);
  qp.H = 0.5 * (qp.H + qp.H.transpose());
  qp.F = 2.0 * Phi.transpose() * QG;
  qp.f = 2.0 * QG.transpose() * drift;
  qp.Y = 2.0 * (Phi.transpose() * Qbar * Phi + p.Q);
  qp.theta_min = p.theta_min;
  qp.theta_max = p.theta_max;

  // Count finite bounds, then fill G U <= W + E x row by row.
  std::vector<Eigen::VectorXd> g_rows, e_rows;
  std::vector<double> w;
  auto add = [&](const Eigen::VectorXd& g, double wi, const Eigen::VectorXd& e, MpQp::RowOrigin o) {
    g_rows.push_back(g);
    w.push_back(wi);
    e_rows.push_back(e);
    qp.row_origin.push_back(o);
  };
  const Eigen::VectorXd zero_n = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < N; ++k) {
    for (int j = 0; j < m; ++j) {
      Eigen::VectorXd g = Eigen::VectorXd::Zero(N * m);
      g[k * m + j] = 1.0;
      if (std::isfinite(p.u_max[j])) add(g, p.u_max[j], zero_n, {0, k, j});
      if (std::isfinite(p.u_min[j])) add(-g, -p.u_min[j], zero_n, {1, k, j});
    }
  }
  for (int k = 0; k < N; ++k) {
    for (int j = 0; j < n; ++j) {
      const int row = k * n + j;
      const Eigen::VectorXd g = Gamma.row(row).transpose();
      const Eigen::VectorXd phi = Phi.row(row).transpose();
      if (std::isfinite(p.x_max[j])) add(g, p.x_max[j] - drift[row], -phi, {2, k + 1, j});
      if (std::isfinite(p.x_min[j])) add(-g, -p.x_min[j] + drift[row], phi, {3, k + 1, j});
    }
  }
  const int nc = static_cast<int>(w.size());
  qp.G.resize(nc, N * m);
  qp.W.resize(nc);
  qp.E.resize(nc, n);
  for (int i = 0; i < nc; ++i) {
    qp.G.row(i) = g_rows[i].transpose();
    qp.W[i] = w[i];
    qp.E.row(i) = e_rows[i].transpose();
  }
  return qp;
}

}  // namespace plcbc
