#include "mpqp/scaled_mpqp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/errors.h"
#include "common/tolerances.h"
#include "mpqp/lp.h"

namespace plcbc {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("mpQP: " + what);
}

void check_sizes(const MpQp& qp) {
  const Eigen::Index nv = qp.H.rows(), n = qp.F.rows(), nc = qp.G.rows();
  require(nv > 0 && qp.H.cols() == nv, "H must be square and non-empty");
  require(n > 0, "F must have one row per parameter (n > 0)");
  require(qp.F.cols() == nv, "F must be n x " + std::to_string(nv));
  require(qp.f.size() == 0 || qp.f.size() == nv, "f must have " + std::to_string(nv) + " entries");
  require(qp.G.cols() == nv || nc == 0, "G must have " + std::to_string(nv) + " columns");
  require(qp.W.size() == nc, "W must have one entry per row of G");
  require(qp.E.rows() == nc && (qp.E.cols() == n || nc == 0), "E must be nc x n");
  require(qp.theta_min.size() == n && qp.theta_max.size() == n,
          "theta_min/theta_max must have n entries");
  require(qp.H.allFinite() && qp.F.allFinite() && qp.f.allFinite() && qp.G.allFinite() &&
              qp.W.allFinite() && qp.E.allFinite(),
          "H, F, f, G, W, E must be finite");
  for (Eigen::Index j = 0; j < n; ++j) {
    require(std::isfinite(qp.theta_min[j]) && std::isfinite(qp.theta_max[j]) &&
                qp.theta_min[j] < qp.theta_max[j],
            "parameter box [theta_min, theta_max] must be finite with theta_min < theta_max "
            "(component " +
                std::to_string(j) + ")");
  }
}

// The box the parameters are normalised on: the parameter box, except in a component where the
// feasible parameter set (the x for which some U meets G U <= W + E x) spans less than
// 1 / tol::kFeasibleBoxShare of it. There the solver's tolerances, absolute in the normalised
// parameters, would be coarser than the law (on the box 1e12 wide around a feasible set 20
// wide they make one region of the law), so that component is normalised on the feasible set's extent, widened by
// tol::kFeasibleBoxSlack of it; outside it the QP is infeasible, so no region is lost. The LPs
// are solved in the user's units, where the box only bounds the variables.
void normalisation_box(const MpQp& qp, Eigen::VectorXd& lo, Eigen::VectorXd& hi) {
  lo = qp.theta_min;
  hi = qp.theta_max;
  const Eigen::Index nv = qp.H.rows(), n = qp.F.rows(), nc = qp.G.rows();
  if (nc == 0) return;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd A(nc, nv + n);
  A << qp.G, -qp.E;
  Eigen::VectorXd lb = Eigen::VectorXd::Constant(nv + n, -kInf), ub = -lb;
  lb.tail(n) = qp.theta_min;
  ub.tail(n) = qp.theta_max;
  for (Eigen::Index j = 0; j < n; ++j) {
    double ext[2];
    for (int side = 0; side < 2; ++side) {
      Eigen::VectorXd c = Eigen::VectorXd::Zero(nv + n);
      c[nv + j] = side == 0 ? 1.0 : -1.0;
      const lp::LpResult r = lp::solve_lp(c, A, qp.W, lb, ub);
      if (r.status != lp::LpStatus::Optimal) return;  // the solver reports an empty set itself
      ext[side] = r.x[nv + j];
    }
    const double width = ext[1] - ext[0];
    if (!(width > 0.0) || width * tol::kFeasibleBoxShare >= qp.theta_max[j] - qp.theta_min[j])
      continue;
    const double slack = tol::kFeasibleBoxSlack * width;
    lo[j] = std::max(qp.theta_min[j], ext[0] - slack);
    hi[j] = std::min(qp.theta_max[j], ext[1] + slack);
  }
}

}  // namespace

ScaledMpqp scale_mpqp(const MpQp& qp, const MpqpTolerances& tolerances) {
  check_sizes(qp);
  const Eigen::Index nv = qp.H.rows(), n = qp.F.rows(), nc = qp.G.rows();
  const Eigen::MatrixXd Hs = 0.5 * (qp.H + qp.H.transpose());
  require((Hs - qp.H).cwiseAbs().maxCoeff() <= tol::kSymmetry * (1.0 + qp.H.cwiseAbs().maxCoeff()),
          "H must be symmetric");
  const Eigen::LLT<Eigen::MatrixXd> llt(Hs);
  require(llt.info() == Eigen::Success, "H must be positive definite");
  const Eigen::VectorXd f = qp.f.size() == nv ? qp.f : Eigen::VectorXd::Zero(nv);

  ScaledMpqp s;
  s.tol = tolerances;
  s.H = Hs;
  Eigen::VectorXd lo, hi;
  normalisation_box(qp, lo, hi);
  s.center = 0.5 * (hi + lo);
  s.scale = 0.5 * (hi - lo);
  s.Hinv_Ft = llt.solve(qp.F.transpose());
  s.Hinv_f = llt.solve(f);
  s.L_inv_t = llt.matrixU().solve(Eigen::MatrixXd::Identity(nv, nv));

  // Gz <= W + G H^{-1} f + (E + G H^{-1} F') x, then x = center + scale .* theta.
  Eigen::MatrixXd G = qp.G,
                  Ex = nc ? Eigen::MatrixXd(qp.E + qp.G * s.Hinv_Ft) : Eigen::MatrixXd(0, n);
  Eigen::VectorXd w =
      nc ? Eigen::VectorXd(qp.W + qp.G * s.Hinv_f + Ex * s.center) : Eigen::VectorXd(0);
  Eigen::MatrixXd S = Ex * s.scale.asDiagonal();
  for (Eigen::Index i = 0; i < nc; ++i) {
    const double norm = G.row(i).norm();
    const double by = norm > tol::kZero ? norm : std::max(S.row(i).norm(), tol::kZero);
    G.row(i) /= by;
    S.row(i) /= by;
    w[i] /= by;
  }
  // Merge duplicate rows (same G, S, w after scaling); keep the first as representative.
  std::vector<int> keep;
  for (Eigen::Index i = 0; i < nc; ++i) {
    bool dup = false;
    for (std::size_t r = 0; r < keep.size() && !dup; ++r) {
      const int j = keep[r];
      const double d =
          std::max({(G.row(i) - G.row(j)).cwiseAbs().maxCoeff(),
                    (S.row(i) - S.row(j)).cwiseAbs().maxCoeff(), std::abs(w[i] - w[j])});
      if (d <= tol::kDuplicateRow * (1.0 + std::abs(w[j]) + S.row(j).cwiseAbs().maxCoeff())) {
        s.original_rows[r].push_back(static_cast<int>(i));
        dup = true;
      }
    }
    if (dup) continue;
    keep.push_back(static_cast<int>(i));
    s.original_rows.push_back({static_cast<int>(i)});
  }
  const Eigen::Index m = static_cast<Eigen::Index>(keep.size());
  s.G.resize(m, nv);
  s.S.resize(m, n);
  s.w.resize(m);
  for (Eigen::Index r = 0; r < m; ++r) {
    s.G.row(r) = G.row(keep[static_cast<std::size_t>(r)]);
    s.S.row(r) = S.row(keep[static_cast<std::size_t>(r)]);
    s.w[r] = w[keep[static_cast<std::size_t>(r)]];
    s.max_rhs = std::max(s.max_rhs, std::abs(s.w[r]) + s.S.row(r).lpNorm<1>());
  }
  s.Ghat = s.G * s.L_inv_t;
  s.qp = std::make_shared<const DenseQp>(s.H, s.G);
  return s;
}

}  // namespace plcbc
