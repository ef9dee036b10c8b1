#include "mpqp/region_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/tolerances.h"
#include "mpqp/polytope.h"

namespace plcbc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct RawRows {
  std::vector<Eigen::VectorXd> h;
  std::vector<double> k;
  std::vector<RowTag> tags;
};

// Adds h theta <= k unless it is constant; returns false if it is a constant violated row.
bool add_row(RawRows& rows, const Eigen::VectorXd& h, double k, RowTag tag, double feas) {
  const double norm = h.norm();
  if (norm < tol::kZeroRow) return k >= -feas;
  const Eigen::VectorXd u = h / norm;
  const double ku = k / norm;
  const double reach = u.lpNorm<1>();                        // max of u'theta over the box
  if (tag.kind != RowKind::Box && reach <= ku) return true;  // never binding inside the box
  if (-reach > ku + feas) return false;                      // excludes the whole box
  for (std::size_t r = 0; r < rows.h.size(); ++r) {          // merge duplicates: keep tightest
    if ((rows.h[r] - u).cwiseAbs().maxCoeff() <= tol::kSameRow) {
      if (ku < rows.k[r]) {
        rows.k[r] = ku;
        rows.tags[r] = tag;
      }
      return true;
    }
  }
  rows.h.push_back(u);
  rows.k.push_back(ku);
  rows.tags.push_back(tag);
  return true;
}

}  // namespace

namespace {

/// The equality-constrained KKT system of `active` for the right-hand sides B (a x k: one column
/// per b_A, Eigen::MatrixXd for the maps' 1 + n columns, Eigen::VectorXd for one b_A(theta)):
/// Y (nv x k) the scaled minimisers, Lam (a x k) the multipliers; false if Ghat_A has rank < a.
/// One factorisation, Ghat_A' P = Q R (column pivoting), decides the rank and gives both:
/// Ghat_A = P R' Q1', so y = Q1 R^{-T} P' b_A and lambda = -P R^{-1} R^{-T} P' b_A. Its storage
/// is kept per thread.
template <class Rhs>
bool solve_active(const ScaledMpqp& sp, const std::vector<int>& active, const Rhs& B, Rhs& Y,
                  Rhs& Lam) {
  const Eigen::Index nv = sp.n_vars(), a = static_cast<Eigen::Index>(active.size());
  if (a == 0) {
    Y = Rhs::Zero(nv, B.cols());
    Lam.resize(0, B.cols());
    return true;
  }
  if (a > nv) return false;
  thread_local Eigen::MatrixXd GAt;
  thread_local Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr;
  GAt.resize(nv, a);
  for (Eigen::Index r = 0; r < a; ++r)
    GAt.col(r) = sp.Ghat.row(active[static_cast<std::size_t>(r)]).transpose();
  qr.setThreshold(sp.tol.rank_relative);
  qr.compute(GAt);
  if (qr.rank() < a) return false;
  const auto R = qr.matrixQR().topLeftCorner(a, a).triangularView<Eigen::Upper>();
  Rhs X = qr.colsPermutation().transpose() * B;
  R.transpose().solveInPlace(X);
  Y = Rhs::Zero(nv, B.cols());
  Y.topRows(a) = X;
  Y.applyOnTheLeft(qr.householderQ());
  R.solveInPlace(X);
  Lam = -(qr.colsPermutation() * X);
  return true;
}

/// KKT point at theta from its z and lambda: optimal when the multipliers are >= 0 and z
/// satisfies every row, within the solver's tolerances.
void judge_optimal(const ScaledMpqp& sp, const Eigen::VectorXd& theta, KktPoint& p) {
  const bool dual_ok =
      p.lambda.size() == 0 || p.lambda.minCoeff() >= -sp.tol.dual * dual_zero_scale(sp);
  const Eigen::VectorXd viol = sp.G * p.z - sp.w - sp.S * theta;
  p.optimal = dual_ok && (viol.size() == 0 || viol.maxCoeff() <= sp.tol.primal_feasibility);
}

}  // namespace

ActiveMaps active_maps(const ScaledMpqp& sp, const std::vector<int>& active) {
  const Eigen::Index n = sp.n_params(), a = static_cast<Eigen::Index>(active.size());
  Eigen::MatrixXd Bw(a, 1 + n);
  for (Eigen::Index r = 0; r < a; ++r) {
    const int i = active[static_cast<std::size_t>(r)];
    Bw(r, 0) = sp.w[i];
    Bw.row(r).tail(n) = sp.S.row(i);
  }
  ActiveMaps m;
  m.independent = solve_active(sp, active, Bw, m.Y, m.Lam);
  if (!m.independent) {
    m.Y.resize(0, 0);
    m.Lam.resize(0, 0);
  }
  return m;
}

double dual_zero_scale(const ScaledMpqp& sp) { return std::max(1.0, sp.H.cwiseAbs().maxCoeff()); }

BuildResult build_region(const ScaledMpqp& sp, const std::vector<int>& active,
                         lp::RedundancyTest test) {
  BuildResult out;
  ActiveMaps maps = active_maps(sp, active);
  if (!maps.independent) {
    out.status = BuildStatus::Dependent;
    return out;
  }
  const Eigen::Index n = sp.n_params(), nc = sp.n_rows();
  // Weakly active rows: a multiplier that is identically zero means the same region (and law)
  // belongs to the active set without that row; redirect there so each region has one name.
  const double dual_scale = dual_zero_scale(sp);
  std::vector<int> strong;
  for (std::size_t r = 0; r < active.size(); ++r) {
    if (maps.Lam.row(static_cast<Eigen::Index>(r)).norm() > sp.tol.dual * dual_scale) {
      strong.push_back(active[r]);
    }
  }
  if (strong.size() < active.size()) {
    out.status = BuildStatus::Redirect;
    out.redirect = strong;
    return out;
  }

  RawRows rows;
  bool feasible = true;
  for (std::size_t r = 0; r < active.size() && feasible; ++r) {
    const Eigen::Index ri = static_cast<Eigen::Index>(r);
    feasible = add_row(rows, -maps.Lam.row(ri).tail(n).transpose(), maps.Lam(ri, 0),
                       {RowKind::Dual, active[r]}, sp.tol.primal_feasibility);
  }
  const Eigen::MatrixXd GY = sp.Ghat * maps.Y;  // row j: G_j z(theta) as [1; theta] coefficients
  std::vector<char> is_active(static_cast<std::size_t>(nc), 0);
  for (int i : active) is_active[static_cast<std::size_t>(i)] = 1;
  for (Eigen::Index j = 0; j < nc && feasible; ++j) {
    if (is_active[static_cast<std::size_t>(j)]) continue;
    feasible = add_row(rows, (GY.row(j).tail(n) - sp.S.row(j)).transpose(), sp.w[j] - GY(j, 0),
                       {RowKind::Primal, static_cast<int>(j)}, sp.tol.primal_feasibility);
  }
  for (Eigen::Index j = 0; j < n && feasible; ++j) {
    add_row(rows, Eigen::VectorXd::Unit(n, j), 1.0, {RowKind::Box, static_cast<int>(2 * j)},
            sp.tol.primal_feasibility);
    add_row(rows, -Eigen::VectorXd::Unit(n, j), 1.0, {RowKind::Box, static_cast<int>(2 * j + 1)},
            sp.tol.primal_feasibility);
  }
  if (!feasible) {
    out.status = BuildStatus::Empty;
    return out;
  }

  const Eigen::Index m = static_cast<Eigen::Index>(rows.h.size());
  Eigen::MatrixXd A(m, n);
  Eigen::VectorXd b(m);
  for (Eigen::Index r = 0; r < m; ++r) {
    A.row(r) = rows.h[static_cast<std::size_t>(r)].transpose();
    b[r] = rows.k[static_cast<std::size_t>(r)];
  }
  const Eigen::VectorXd unbounded = Eigen::VectorXd::Constant(n, kInf);
  lp::ChebyshevBall ball = lp::chebyshev_ball(A, b, -unbounded, unbounded, out.n_lps);
  if (!ball.feasible) {
    out.status = BuildStatus::Empty;
    return out;
  }
  if (!lp::has_interior(A, b, ball, sp.tol.radius_round_off)) {
    out.status = BuildStatus::LowerDimensional;
    return out;
  }
  const lp::Facets facets =
      lp::find_facets(A, b, ball.center, out.n_lps, sp.tol.redundancy, test);
  out.n_ldps = facets.n_ldps;

  ThetaRegion& reg = out.region;
  reg.active = active;
  const Eigen::Index nf = static_cast<Eigen::Index>(facets.rows.size());
  reg.A.resize(nf, n);
  reg.b.resize(nf);
  for (Eigen::Index f = 0; f < nf; ++f) {
    const int r = facets.rows[static_cast<std::size_t>(f)];
    reg.A.row(f) = A.row(r);
    reg.b[f] = b[r];
    reg.tags.push_back(rows.tags[static_cast<std::size_t>(r)]);
  }
  reg.facet_points = facets.points;
  reg.Z = sp.L_inv_t * maps.Y.rightCols(n);
  reg.z0 = sp.L_inv_t * maps.Y.col(0);
  reg.center = ball.center;
  reg.radius = ball.radius;
  out.maps = std::move(maps);
  out.status = BuildStatus::Ok;
  return out;
}

KktPoint kkt_at(const ScaledMpqp& sp, const std::vector<int>& active,
                const Eigen::VectorXd& theta) {
  // active_maps' solve for the one right-hand side b_A(theta) instead of its 1 + n columns
  // (then evaluated at [1; theta]): the same decisions, vectors instead of the nv x (1 + n) maps.
  const Eigen::Index a = static_cast<Eigen::Index>(active.size());
  Eigen::VectorXd bA(a);
  for (Eigen::Index r = 0; r < a; ++r) {
    const int i = active[static_cast<std::size_t>(r)];
    bA[r] = sp.w[i] + sp.S.row(i).dot(theta);
  }
  KktPoint out;
  Eigen::VectorXd y;
  if (!solve_active(sp, active, bA, y, out.lambda)) return KktPoint{};
  out.independent = true;
  out.z = sp.L_inv_t * y;
  judge_optimal(sp, theta, out);
  return out;
}

KktPoint kkt_at(const ScaledMpqp& sp, const ActiveMaps& maps, const Eigen::VectorXd& theta) {
  KktPoint out;
  if (!maps.independent) return out;
  out.independent = true;
  Eigen::VectorXd one_theta(theta.size() + 1);
  one_theta << 1.0, theta;
  out.z = sp.L_inv_t * (maps.Y * one_theta);
  out.lambda = maps.Lam * one_theta;
  judge_optimal(sp, theta, out);
  return out;
}

}  // namespace plcbc
