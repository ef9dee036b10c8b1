#include "mpqp/ldp.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/tolerances.h"

namespace plcbc::ldp {

LdpResult solve_ldp(const Eigen::MatrixXd& M, const Eigen::VectorXd& d, double feasibility) {
  LdpResult out;
  const Eigen::Index m = M.rows(), n = M.cols();
  if (m == 0) {
    out.status = LdpStatus::Optimal;
    out.u = Eigen::VectorXd::Zero(n);
    return out;
  }
  // Gx >= h with G = -M, h = -d:  E = [G'; h'] ((n+1) x m), e = [0; 1]. NNLS min |E y - e|.
  Eigen::MatrixXd E(n + 1, m);
  E.topRows(n) = -M.transpose();
  E.row(n) = -d.transpose();
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n + 1);
  e[n] = 1.0;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m);
  std::vector<char> in_set(static_cast<std::size_t>(m), 0);
  // A row whose weight comes out <= 0 right after it enters (round-off: its gradient entry was
  // barely positive) is blocked until the working set changes, else it would re-enter forever.
  std::vector<char> blocked(static_cast<std::size_t>(m), 0);
  std::vector<Eigen::Index> working;
  working.reserve(static_cast<std::size_t>(n + 1));
  const double scale = std::max(1.0, E.cwiseAbs().maxCoeff());
  const double gradient_tol = tol::kLdpGradient * scale;
  Eigen::VectorXd residual = e;  // e - E y
  Eigen::MatrixXd EP(n + 1, n + 1);
  Eigen::VectorXd s;
  const int max_iterations = static_cast<int>(3 * m + 3 * n + 10);
  while (out.iterations++ < max_iterations) {
    // The most violated dual condition among the rows outside the working set.
    const Eigen::VectorXd w = E.transpose() * residual;
    Eigen::Index t = -1;
    double best = gradient_tol;
    for (Eigen::Index j = 0; j < m; ++j) {
      if (!in_set[static_cast<std::size_t>(j)] && !blocked[static_cast<std::size_t>(j)] &&
          w[j] > best) {
        best = w[j];
        t = j;
      }
    }
    if (t < 0 || static_cast<Eigen::Index>(working.size()) > n) break;
    working.push_back(t);
    in_set[static_cast<std::size_t>(t)] = 1;
    bool first = true;
    for (;;) {  // least squares on the working set; step back while a weight would go negative
      const Eigen::Index p = static_cast<Eigen::Index>(working.size());
      EP.resize(n + 1, p);
      for (Eigen::Index k = 0; k < p; ++k) EP.col(k) = E.col(working[static_cast<std::size_t>(k)]);
      s = EP.householderQr().solve(e);  // independent columns (NNLS keeps them so)
      if (first && !(s[p - 1] > 0.0)) {  // the entering row cannot take a positive weight
        working.pop_back();
        in_set[static_cast<std::size_t>(t)] = 0;
        blocked[static_cast<std::size_t>(t)] = 1;
        break;
      }
      if (first) std::fill(blocked.begin(), blocked.end(), 0);
      first = false;
      double alpha = 1.0;
      Eigen::Index drop = -1;
      for (Eigen::Index k = 0; k < p; ++k) {
        if (s[k] <= 0.0) {
          const double yk = y[working[static_cast<std::size_t>(k)]];
          const double a = yk / (yk - s[k]);
          if (a < alpha) {
            alpha = a;
            drop = k;
          }
        }
      }
      if (drop < 0) {
        for (Eigen::Index k = 0; k < p; ++k) y[working[static_cast<std::size_t>(k)]] = s[k];
        break;
      }
      for (Eigen::Index k = 0; k < p; ++k) {
        const Eigen::Index j = working[static_cast<std::size_t>(k)];
        y[j] += alpha * (s[k] - y[j]);
      }
      // Leave the working set: the row that reached zero (and any other at zero).
      std::vector<Eigen::Index> kept;
      for (Eigen::Index k = 0; k < p; ++k) {
        const Eigen::Index j = working[static_cast<std::size_t>(k)];
        if (k == drop || y[j] <= 0.0) {
          y[j] = 0.0;
          in_set[static_cast<std::size_t>(j)] = 0;
        } else {
          kept.push_back(j);
        }
      }
      working = std::move(kept);
      if (working.empty()) break;
    }
    residual = e - E * y;
  }
  // r = E y - e; the LDP solution is u_j = -r_j / r_{n+1} when r_{n+1} < 0 (Lawson & Hanson,
  // Theorem 23.27). In G-coordinates x = u solves min |x| s.t. Gx >= h, i.e. M x <= d.
  const Eigen::VectorXd r = -residual;
  if (!(r[n] < -tol::kLdpResidual)) return out;
  out.u = -r.head(n) / r[n];
  // That formula loses digits to cancellation (seen: 6e-10 on a region 5e-8 thin). The rows of
  // the final working set hold with equality at the solution: its least-norm point
  // u = M_P' (M_P M_P')^{-1} d_P, computed directly, is kept when it is more feasible.
  if (!working.empty() && (M * out.u - d).maxCoeff() > feasibility) {
    const Eigen::Index p = static_cast<Eigen::Index>(working.size());
    Eigen::MatrixXd MP(p, n);
    Eigen::VectorXd dP(p);
    for (Eigen::Index k = 0; k < p; ++k) {
      MP.row(k) = M.row(working[static_cast<std::size_t>(k)]);
      dP[k] = d[working[static_cast<std::size_t>(k)]];
    }
    const Eigen::VectorXd polished = MP.completeOrthogonalDecomposition().solve(dP);
    if (polished.allFinite() && (M * polished - d).maxCoeff() < (M * out.u - d).maxCoeff()) {
      out.u = polished;
    }
  }
  if (!out.u.allFinite() || (M * out.u - d).maxCoeff() > feasibility) return out;
  out.status = LdpStatus::Optimal;
  return out;
}

}  // namespace plcbc::ldp
