#include "rl/deploy_filter.h"

#include <sstream>

#include "common/tolerances.h"
#include "pwa/export_c.h"
#include "pwa/locate.h"
#include "rl/c_literals.h"

namespace plcbc::rl {

namespace {

/// The C export of one filter law (its own locator tables) under `prefix`.
std::string law_c(const PwaLaw& law, const std::string& prefix) {
  CExportSettings s;
  s.prefix = prefix;
  s.locator = default_locator(law) == Locator::Bst ? Locator::Bst : Locator::Sequential;
  return export_c(law, s);
}

/// The Goldfarb-Idnani solver of control/active_set_qp.cpp in C, the same steps: start from the
/// unconstrained minimiser -H^{-1} f, add the most violated row (unit normals, lowest index on
/// ties), drop the active row whose multiplier reaches zero first; directions from a Householder
/// QR of J'N recomputed each iteration. Rows of zero norm are checked directly.
std::string qp_solver_c(const std::string& P, int n_max, int c_max) {
  const std::string N = std::to_string(n_max), C = std::to_string(c_max);
  std::ostringstream c;
  c << "/* min 1/2 z'Hz + f'z s.t. A z <= b, n variables, nc rows, by Goldfarb-Idnani's dual\n"
    << " * active set (as control/active_set_qp.cpp): J = L^{-T} (n x n, row-major, H = L L'),\n"
    << " * nrm row i = -A_i / |A_i| (n values), scale[i] = |A_i| (below " << c_number(tol::kZero)
    << ": a zero row, then\n * b_i >= -" << c_number(tol::kPrimalFeas)
    << " or infeasible). Returns 0 (optimal, z), 1 (infeasible) or 2 (1000 iterations). */\n"
    << "/* d <- (I - tau v v') d, v = (1, col[j+1..n-1]) on rows j.. (a Householder reflector). */\n"
    << "static inline void " << P << "_reflect(int n, int j, const double *col, double tau, double *d) {\n"
    << "  double w = d[j];\n"
    << "  int i;\n"
    << "  for (i = j + 1; i < n; ++i) w += col[i] * d[i];\n"
    << "  w *= tau;\n"
    << "  d[j] -= w;\n"
    << "  for (i = j + 1; i < n; ++i) d[i] -= w * col[i];\n"
    << "}\n\n"
    << "static inline int " << P << "_qp(int n, int nc, const double *J, const double *nrm,\n"
    << "    const double *scale, const double *f, const double *b, double *z) {\n"
    << "  const double zero = " << c_number(tol::kZero) << ", feas = " << c_number(tol::kPrimalFeas)
    << ", inf = 1.7976931348623157e308;\n"
    << "  double bn[" << C << "], W[" << N << " * " << N << "], tau[" << N << "], u[" << N
    << "], v[" << N << "], d[" << N << "], dz[" << N << "], r[" << N << "];\n"
    << "  int active[" << N << "], in_active[" << C << "], q = 0, it = 0, i, j, k, p;\n"
    << "  for (i = 0; i < n; ++i) {\n"
    << "    double s = 0.0;\n"
    << "    for (k = 0; k < n; ++k) s += J[k * n + i] * f[k];\n"
    << "    v[i] = s;\n"
    << "  }\n"
    << "  for (i = 0; i < n; ++i) {\n"
    << "    double s = 0.0;\n"
    << "    for (k = 0; k < n; ++k) s += J[i * n + k] * v[k];\n"
    << "    z[i] = -s;\n"
    << "  }\n"
    << "  for (i = 0; i < nc; ++i) {\n"
    << "    in_active[i] = 0;\n"
    << "    if (scale[i] < zero) {\n"
    << "      if (b[i] < -feas) return 1;\n"
    << "      bn[i] = 0.0;\n"
    << "    } else {\n"
    << "      bn[i] = -b[i] / scale[i];\n"
    << "    }\n"
    << "  }\n"
    << "  for (;;) {\n"
    << "    double worst = -feas, up = 0.0;\n"
    << "    const double *np;\n"
    << "    p = -1;\n"
    << "    for (i = 0; i < nc; ++i) {\n"
    << "      double s = 0.0;\n"
    << "      if (scale[i] < zero || in_active[i]) continue;\n"
    << "      for (k = 0; k < n; ++k) s += nrm[i * n + k] * z[k];\n"
    << "      s -= bn[i];\n"
    << "      if (s < worst) { worst = s; p = i; }\n"
    << "    }\n"
    << "    if (p < 0) return 0;\n"
    << "    np = nrm + p * n;\n"
    << "    for (;;) {\n"
    << "      double t1 = inf, t2 = inf, t, zn = 0.0, slack = -bn[p], dd = 0.0;\n"
    << "      int kdrop = 0, c2;\n"
    << "      if (++it > 1000) return 2;\n"
    << "      for (i = 0; i < n; ++i) {\n"
    << "        double s = 0.0;\n"
    << "        for (k = 0; k < n; ++k) s += J[k * n + i] * np[k];\n"
    << "        v[i] = s;\n"
    << "      }\n"
    << "      for (i = 0; i < n; ++i) d[i] = v[i];\n"
    << "      if (q > 0) {\n"
    << "        /* W = J'N (n x q, column-major), factorised in place: R above the diagonal,\n"
    << "         * the Householder vectors (1, W[c+1..n-1, c]) below, tau[c] their weights. */\n"
    << "        for (j = 0; j < q; ++j)\n"
    << "          for (i = 0; i < n; ++i) {\n"
    << "            double s = 0.0;\n"
    << "            for (k = 0; k < n; ++k) s += J[k * n + i] * nrm[active[j] * n + k];\n"
    << "            W[j * n + i] = s;\n"
    << "          }\n"
    << "        for (j = 0; j < q; ++j) {\n"
    << "          double *col = W + j * n, c0 = col[j], tail = 0.0;\n"
    << "          for (i = j + 1; i < n; ++i) tail += col[i] * col[i];\n"
    << "          if (tail <= 2.2250738585072014e-308) {\n"
    << "            tau[j] = 0.0;\n"
    << "          } else {\n"
    << "            double beta = sqrt(c0 * c0 + tail);\n"
    << "            if (c0 >= 0.0) beta = -beta;\n"
    << "            for (i = j + 1; i < n; ++i) col[i] /= c0 - beta;\n"
    << "            tau[j] = (beta - c0) / beta;\n"
    << "            col[j] = beta;\n"
    << "          }\n"
    << "          for (c2 = j + 1; c2 < q; ++c2) " << P << "_reflect(n, j, col, tau[j], W + c2 * n);\n"
    << "        }\n"
    << "        for (j = 0; j < q; ++j) " << P << "_reflect(n, j, W + j * n, tau[j], d); /* d = Q'v */\n"
    << "        for (j = q - 1; j >= 0; --j) { /* r = R^{-1} d1 */\n"
    << "          double s = d[j];\n"
    << "          for (c2 = j + 1; c2 < q; ++c2) s -= W[c2 * n + j] * r[c2];\n"
    << "          r[j] = s / W[j * n + j];\n"
    << "        }\n"
    << "        for (j = 0; j < q; ++j) d[j] = 0.0;\n"
    << "        for (j = q - 1; j >= 0; --j) " << P << "_reflect(n, j, W + j * n, tau[j], d); /* d = Q [0; d2] */\n"
    << "      }\n"
    << "      for (i = 0; i < n; ++i) {\n"
    << "        double s = 0.0;\n"
    << "        for (k = 0; k < n; ++k) s += J[i * n + k] * d[k];\n"
    << "        dz[i] = s;\n"
    << "      }\n"
    << "      for (j = 0; j < q; ++j)\n"
    << "        if (r[j] > zero && u[j] / r[j] < t1) { t1 = u[j] / r[j]; kdrop = j; }\n"
    << "      for (i = 0; i < n; ++i) {\n"
    << "        zn += dz[i] * np[i];\n"
    << "        slack += np[i] * z[i];\n"
    << "        dd += dz[i] * dz[i];\n"
    << "      }\n"
    << "      if (sqrt(dd) > zero && zn > zero) t2 = -slack / zn;\n"
    << "      t = t1 < t2 ? t1 : t2;\n"
    << "      if (t >= inf) return 1; /* no step satisfies row p */\n"
    << "      if (t2 < inf) for (i = 0; i < n; ++i) z[i] += t * dz[i];\n"
    << "      for (j = 0; j < q; ++j) u[j] -= t * r[j];\n"
    << "      up += t;\n"
    << "      if (t2 < inf && t == t2) { /* row p joins the active set */\n"
    << "        active[q] = p;\n"
    << "        u[q] = up;\n"
    << "        ++q;\n"
    << "        in_active[p] = 1;\n"
    << "        break;\n"
    << "      }\n"
    << "      in_active[active[kdrop]] = 0;\n"
    << "      for (j = kdrop; j + 1 < q; ++j) { active[j] = active[j + 1]; u[j] = u[j + 1]; }\n"
    << "      --q;\n"
    << "    }\n"
    << "  }\n"
    << "}\n\n";
  return c.str();
}

/// J = L^{-T} of H = L L', as DenseQp computes it; row-major.
Eigen::MatrixXd inverse_factor(const Eigen::MatrixXd& H) {
  const Eigen::LLT<Eigen::MatrixXd> llt(H);
  return llt.matrixU().solve(Eigen::MatrixXd::Identity(H.rows(), H.rows()));
}

/// Unit normals -A_i / |A_i| (rows; zero for a row below tol::kZero) and the norms |A_i|.
void normals(const Eigen::MatrixXd& A, Eigen::MatrixXd& nrm, Eigen::VectorXd& scale) {
  nrm = Eigen::MatrixXd::Zero(A.rows(), A.cols());
  scale.resize(A.rows());
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    scale[i] = A.row(i).norm();
    if (scale[i] >= tol::kZero) nrm.row(i) = -A.row(i) / scale[i];
  }
}

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::string matrix(const std::string& name, const Eigen::MatrixXd& M) {
  if (M.size() == 0) return "static const double " + name + "[] = {0.0};\n";
  const RowMajor R = M;
  return "static const double " + name + "[] = {" + c_table(R) + "};\n";
}

}  // namespace

std::string explicit_filter_c(const ExplicitFilterLaws& laws, const SafetyFilter& filter,
                              const std::string& P) {
  const std::string A = P + "_faccept", R = P + "_fproj", U = c_upper(P), RU = c_upper(R);
  std::ostringstream c;
  c << law_c(laws.accept, A) << "\n"
    << law_c(laws.projection, R) << "\n"
    << dense_filter_c(filter, P, P + "_filter_dense")
    << "/* The MPC safety filter in explicit form (ExplicitFilter::filter): theta = (x, c), c = u\n"
    << " * clipped to the input bounds. theta in a region of " << A << " (the proposal keeps\n"
    << " * the constraints satisfiable over the horizon): u unchanged, returns 0. Else in region\n"
    << " * r of " << R << " (the projection QP's law): u = clip(u0_r(theta)), returns 1.\n"
    << " * Else (x outside the MPC's feasible set): u = c, returns 2. For x beyond the laws' box\n"
    << " * (the MPC's parameter box), where they have no regions, " << P << "_filter_dense. */\n"
    << "static inline int " << P << "_filter(const double *x, double *u) {\n"
    << "  double th[" << U << "_X_DIM + " << U << "_U_DIM];\n"
    << "  int i, j, r;\n"
    << "  for (j = 0; j < " << U << "_X_DIM; ++j) {\n"
    << "    if (x[j] < " << R << "_theta_min[j] - " << RU << "_CONTAINMENT || x[j] > " << R
    << "_theta_max[j] + " << RU << "_CONTAINMENT)\n"
    << "      return " << P << "_filter_dense(x, u);\n"
    << "    th[j] = x[j];\n"
    << "  }\n"
    << "  for (i = 0; i < " << U << "_U_DIM; ++i) {\n"
    << "    const double lo = " << R << "_theta_min[" << U << "_X_DIM + i], hi = " << R
    << "_theta_max[" << U << "_X_DIM + i];\n"
    << "    th[" << U << "_X_DIM + i] = u[i] > hi ? hi : (u[i] < lo ? lo : u[i]);\n"
    << "  }\n"
    << "  if (" << A << "_locate(th) >= 0) return 0;\n"
    << "  r = " << R << "_locate(th);\n"
    << "  if (r < 0) {\n"
    << "    for (i = 0; i < " << U << "_U_DIM; ++i) u[i] = th[" << U << "_X_DIM + i];\n"
    << "    return 2;\n"
    << "  }\n"
    << "  for (i = 0; i < " << U << "_U_DIM; ++i) {\n"
    << "    const double *f = &" << R << "_f0[(r * " << U << "_U_DIM + i) * " << RU << "_NX];\n"
    << "    const double lo = " << R << "_theta_min[" << U << "_X_DIM + i], hi = " << R
    << "_theta_max[" << U << "_X_DIM + i];\n"
    << "    double s = " << R << "_g0[r * " << U << "_U_DIM + i];\n"
    << "    for (j = 0; j < " << RU << "_NX; ++j) s += f[j] * th[j];\n"
    << "    u[i] = s > hi ? hi : (s < lo ? lo : s);\n"
    << "  }\n"
    << "  return 1;\n"
    << "}\n\n";
  return c.str();
}

std::string dense_filter_c(const SafetyFilter& filter, const std::string& P,
                           const std::string& name) {
  if (filter.outside() != FilterOutside::Pass)
    throw InputError("deploy: the run's filter applies the least-violation input outside the "
                     "feasible set, which the header does not hold");
  const MpQp& qp = filter.condensed();
  const int m = qp.nu, nv = qp.n_vars(), nc = qp.n_constraints(), rest = nv - m;
  const std::string F = P + "_fqp", U = c_upper(P);
  Eigen::MatrixXd nrm_p, nrm_a;
  Eigen::VectorXd scale_p, scale_a;
  normals(qp.G, nrm_p, scale_p);
  normals(qp.G.rightCols(rest), nrm_a, scale_a);
  std::ostringstream c;
  c << "/* The MPC safety filter as the trainer runs it (SafetyFilter::filter): the condensed\n"
    << " * constraints G U <= W + E x (" << nc << " rows, " << nv
    << " inputs over the horizon), the acceptance test and the projection as dense QPs. */\n"
    << matrix(F + "_G", qp.G) << matrix(F + "_W", qp.W) << matrix(F + "_E", qp.E)
    << matrix(F + "_u_min", filter.u_min()) << matrix(F + "_u_max", filter.u_max())
    << matrix(F + "_h0", filter.hessian().diagonal().head(m))
    << "/* projection: J = L^{-T} of its Hessian, the unit normals of G */\n"
    << matrix(F + "_Jp", inverse_factor(filter.hessian())) << matrix(F + "_np", nrm_p)
    << matrix(F + "_sp", scale_p)
    << "/* acceptance test over U_{m:} (Hessian I): the unit normals of G's last columns */\n"
    << matrix(F + "_Ja", Eigen::MatrixXd::Identity(rest, rest)) << matrix(F + "_na", nrm_a)
    << matrix(F + "_sa", scale_a) << "\n"
    << qp_solver_c(F, nv, nc)
    << "/* u filtered in place at x: 0 accepted (u unchanged), 1 projected (u the clipped first\n"
    << " * input of the projection), 2 x outside the MPC's feasible set (u clipped). */\n"
    << "static inline int " << name << "(const double *x, double *u) {\n"
    << "  double rhs[" << nc << "], c[" << m << "], z[" << nv << "], f[" << nv << "];\n"
    << "  int i, j, accepted = 1;\n"
    << "  for (i = 0; i < " << m << "; ++i) {\n"
    << "    double v = u[i] < " << F << "_u_min[i] ? " << F << "_u_min[i] : u[i];\n"
    << "    c[i] = v > " << F << "_u_max[i] ? " << F << "_u_max[i] : v;\n"
    << "  }\n"
    << "  for (i = 0; i < " << nc << "; ++i) {\n"
    << "    double s = " << F << "_W[i];\n"
    << "    for (j = 0; j < " << U << "_X_DIM; ++j) s += " << F << "_E[i * " << U
    << "_X_DIM + j] * x[j];\n"
    << "    rhs[i] = s;\n"
    << "  }\n"
    << "  { /* accepted: G_{:,m:} U_{m:} <= rhs - G_{:,:m} c is feasible */\n"
    << "    double slack[" << nc << "];\n"
    << "    for (i = 0; i < " << nc << "; ++i) {\n"
    << "      double s = rhs[i];\n"
    << "      for (j = 0; j < " << m << "; ++j) s -= " << F << "_G[i * " << nv << " + j] * c[j];\n"
    << "      slack[i] = s;\n"
    << "    }\n";
  if (rest == 0)
    c << "    for (i = 0; i < " << nc << "; ++i)\n"
      << "      if (slack[i] < -" << c_number(tol::kPrimalFeas) << ") accepted = 0;\n";
  else
    c << "    for (i = 0; i < " << rest << "; ++i) f[i] = 0.0;\n"
      << "    accepted = " << F << "_qp(" << rest << ", " << nc << ", " << F << "_Ja, " << F
      << "_na, " << F << "_sa, f, slack, z) == 0;\n";
  c << "  }\n"
    << "  if (accepted) return 0;\n"
    << "  for (i = 0; i < " << nv << "; ++i) f[i] = 0.0;\n"
    << "  for (i = 0; i < " << m << "; ++i) f[i] = -(" << F << "_h0[i] * c[i]);\n"
    << "  if (" << F << "_qp(" << nv << ", " << nc << ", " << F << "_Jp, " << F << "_np, " << F
    << "_sp, f, rhs, z) != 0) {\n"
    << "    for (i = 0; i < " << m << "; ++i) u[i] = c[i];\n"
    << "    return 2;\n"
    << "  }\n"
    << "  for (i = 0; i < " << m << "; ++i) {\n"
    << "    double v = z[i] < " << F << "_u_min[i] ? " << F << "_u_min[i] : z[i];\n"
    << "    u[i] = v > " << F << "_u_max[i] ? " << F << "_u_max[i] : v;\n"
    << "  }\n"
    << "  return 1;\n"
    << "}\n\n";
  return c.str();
}

}  // namespace plcbc::rl
