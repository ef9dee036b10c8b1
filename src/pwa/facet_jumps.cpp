#include "pwa/facet_jumps.h"

#include <algorithm>
#include <limits>
#include <map>

#include "common/tolerances.h"
#include "mpqp/lp.h"
#include "pwa/locate.h"

namespace plcbc {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The centre of facet j of {H x <= k} (rows of unit norm): max t with H_i x + |h_i - (h_i'h_j)
/// h_j| t <= k_i for i != j and H_j x = k_j, t <= 1; nullopt when the facet has no relative
/// interior.
std::optional<Eigen::VectorXd> facet_centre(const Eigen::MatrixXd& H, const Eigen::VectorXd& k,
                                            int j) {
  const int nc = static_cast<int>(H.rows()), n = static_cast<int>(H.cols());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(nc + 1, n + 1);
  Eigen::VectorXd b(nc + 1);
  for (int i = 0; i < nc; ++i) {
    A.row(i).head(n) = H.row(i);
    b[i] = k[i];
    if (i != j) A(i, n) = (H.row(i) - H.row(i).dot(H.row(j)) * H.row(j)).norm();
  }
  A.row(nc).head(n) = -H.row(j);  // with row j: H_j x = k_j
  b[nc] = -k[j];
  Eigen::VectorXd c = Eigen::VectorXd::Zero(n + 1), lb = Eigen::VectorXd::Constant(n + 1, -kInf),
                  ub = Eigen::VectorXd::Constant(n + 1, kInf);
  c[n] = -1.0;
  ub[n] = 1.0;
  const lp::LpResult r = lp::solve_lp(c, A, b, lb, ub);
  if (r.status != lp::LpStatus::Optimal || r.x[n] <= tol::kContainment) return std::nullopt;
  return r.x.head(n);
}

}  // namespace

FacetJumps facet_jumps(const PwaLaw& law) {
  FacetJumps out;
  const PointLocator locator(law);
  const int n = law.nx(), m = law.nu();
  std::map<std::pair<int, int>, double> jumps;
  for (int r = 0; r < static_cast<int>(law.regions.size()); ++r) {
    const CriticalRegion& R = law.regions[static_cast<std::size_t>(r)];
    for (int j = 0; j < R.n_constraints(); ++j) {
      const auto q = facet_centre(R.H, R.k, j);
      if (!q) continue;
      const Eigen::VectorXd p = *q + tol::kFacetStep * R.H.row(j).transpose();
      const int s = beyond_box(law.problem, p.data()) ? kOutside : locator.locate(p);
      if (s == kOutside || s == r) continue;
      const CriticalRegion& S = law.regions[static_cast<std::size_t>(s)];
      // The shared part: P_r's rows, H_j x >= k_j (with H_j x <= k_j: the facet), P_s's rows.
      const int nr = R.n_constraints(), ns = S.n_constraints();
      Eigen::MatrixXd A(nr + 1 + ns, n);
      Eigen::VectorXd b(nr + 1 + ns);
      A << R.H, -R.H.row(j), S.H;
      b << R.k, -R.k[j], S.k.array() + tol::kContainment;
      const Eigen::VectorXd lb = Eigen::VectorXd::Constant(n, -kInf), ub = -lb;
      double jump = 0.0;
      for (int i = 0; i < m; ++i) {
        const Eigen::VectorXd d = (R.F.row(i) - S.F.row(i)).transpose();
        const double e = R.g[i] - S.g[i];
        const lp::LpResult hi = lp::solve_lp(-d, A, b, lb, ub), lo = lp::solve_lp(d, A, b, lb, ub);
        if (hi.status != lp::LpStatus::Optimal || lo.status != lp::LpStatus::Optimal) {
          ++out.lp_failures;
          jump = -1.0;
          break;
        }
        jump = std::max({jump, std::abs(-hi.objective + e), std::abs(lo.objective + e)});
      }
      if (jump < 0.0) continue;
      double& best = jumps[{std::min(r, s), std::max(r, s)}];
      best = std::max(best, jump);
    }
  }
  for (const auto& [pair, jump] : jumps) {
    out.pairs.push_back({pair.first, pair.second, jump});
    out.max_jump = std::max(out.max_jump, jump);
  }
  return out;
}

}  // namespace plcbc
