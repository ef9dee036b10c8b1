#include "mpqp/neighbours.h"

#include <algorithm>

#include "control/active_set_qp.h"
#include "control/tolerances.h"

namespace plcbc {

bool active_set_at(const ScaledMpqp& sp, const Eigen::VectorXd& theta, std::vector<int>& active) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(sp.n_vars());
  const QpSolution sol = solve_qp(sp.H, zero, sp.G, sp.w + sp.S * theta);
  if (sol.status != QpStatus::Optimal) return false;
  active = sol.active;
  std::sort(active.begin(), active.end());
  return true;
}

std::vector<std::vector<int>> neighbour_active_sets(const ScaledMpqp& sp, const ThetaRegion& reg) {
  std::vector<std::vector<int>> out;
  const Eigen::Index nf = reg.A.rows();
  for (Eigen::Index f = 0; f < nf; ++f) {
    const RowTag tag = reg.tags[static_cast<std::size_t>(f)];
    if (tag.kind == RowKind::Box) continue;
    const Eigen::VectorXd& q = reg.facet_points[static_cast<std::size_t>(f)];
    const Eigen::VectorXd slack = reg.b - reg.A * q;
    double min_slack = tol::kFacetStep * 2.0;
    for (Eigen::Index j = 0; j < nf; ++j) {
      if (j != f) min_slack = std::min(min_slack, slack[j]);
    }
    const double eps = std::max(std::min(tol::kFacetStep, 0.5 * min_slack), 1e3 * tol::kZero);
    const Eigen::VectorXd p = q + eps * reg.A.row(f).transpose();
    if (p.cwiseAbs().maxCoeff() > 1.0) continue;  // beyond the parameter box

    std::vector<int> guess = reg.active;
    if (tag.kind == RowKind::Dual) {
      guess.erase(std::find(guess.begin(), guess.end(), tag.index));
    } else {
      guess.insert(std::upper_bound(guess.begin(), guess.end(), tag.index), tag.index);
    }
    if (kkt_at(sp, guess, p).optimal) {
      out.push_back(std::move(guess));
      continue;
    }
    std::vector<int> active;
    if (active_set_at(sp, p, active)) out.push_back(std::move(active));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace plcbc
