#include "control/mpc_formulation.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

#include "common/errors.h"
#include "common/tolerances.h"

namespace plcbc {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw InputError("field '" + field + "' " + what);
}

void require_length(const Eigen::VectorXd& v, Eigen::Index n, const std::string& field) {
  if (v.size() != n)
    fail(field, "must have " + std::to_string(n) + " entries, got " + std::to_string(v.size()));
}

void require_psd(const Eigen::MatrixXd& M, Eigen::Index n, const std::string& field) {
  if (M.rows() != n || M.cols() != n)
    fail(field, "must be " + std::to_string(n) + "x" + std::to_string(n));
  if (!M.allFinite()) fail(field, "must be finite");
  const double scale = std::max(1.0, M.cwiseAbs().maxCoeff());
  if ((M - M.transpose()).cwiseAbs().maxCoeff() > tol::kEigen * scale)
    fail(field, "must be symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M, Eigen::EigenvaluesOnly);
  if (es.eigenvalues().minCoeff() < -tol::kEigen * scale)
    fail(field, "must be positive semidefinite");
}

void require_box(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, Eigen::Index n,
                 const std::string& lo_name, const std::string& hi_name, bool finite) {
  require_length(lo, n, lo_name);
  require_length(hi, n, hi_name);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (auto [v, name] : {std::pair{lo[i], &lo_name}, {hi[i], &hi_name}})
      if (std::isnan(v) || (finite && !std::isfinite(v)))
        fail(*name, std::string("must be ") + (finite ? "finite" : "a number") + " in component " +
                        std::to_string(i));
    if (finite ? !(lo[i] < hi[i]) : lo[i] > hi[i])
      fail(lo_name, "is not below " + hi_name + " in component " + std::to_string(i));
  }
}

}  // namespace

void validate(const MpcProblem& p, const MpcFormulation& form) {
  const Eigen::Index n = p.nx(), m = p.nu();
  if (const auto& t = form.tracking) {
    if (t->C.cols() != n || t->C.rows() == 0 || !t->C.allFinite())
      fail("tracking.C", "must have " + std::to_string(n) + " columns (one per state), finite");
    const Eigen::Index q = t->C.rows();
    require_psd(t->weight, q, "tracking.weight");
    require_box(t->y_min, t->y_max, q, "tracking.y_min", "tracking.y_max", false);
    if (t->has_reference())
      require_box(t->reference_min, t->reference_max, q, "tracking.reference_box.min",
                  "tracking.reference_box.max", true);
    if (p.terminal != TerminalKind::None)
      fail("terminal", "must be none with tracking (the weight applies to y_1..y_N)");
  }
  if (const auto& r = form.rate) {
    require_psd(r->weight, m, "rate.weight");
    require_box(r->du_min, r->du_max, m, "rate.du_min", "rate.du_max", false);
    require_box(r->previous_min, r->previous_max, m, "rate.previous_box.min",
                "rate.previous_box.max", true);
  }
  if (const auto& s = form.soft) {
    if (!(std::isfinite(s->linear) && s->linear > 0)) fail("soft_states.linear", "must be > 0");
    if (!(std::isfinite(s->quadratic) && s->quadratic > 0))
      fail("soft_states.quadratic", "must be > 0");
    require_magnitude(Eigen::VectorXd::Constant(1, s->linear), "soft_states.linear");
    require_magnitude(Eigen::VectorXd::Constant(1, s->quadratic), "soft_states.quadratic");
  }
  if (const auto& t = form.tracking)
    for (auto [M, f] : {std::pair<const Eigen::MatrixXd*, const char*>{&t->C, "tracking.C"},
                        {&t->weight, "tracking.weight"}})
      require_magnitude(*M, f);
  if (const auto& t = form.tracking)
    for (auto [v, f] :
         {std::pair<const Eigen::VectorXd*, const char*>{&t->y_min, "tracking.y_min"},
          {&t->y_max, "tracking.y_max"},
          {&t->reference_min, "tracking.reference_box.min"},
          {&t->reference_max, "tracking.reference_box.max"}})
      require_magnitude(*v, f);
  if (const auto& r = form.rate) {
    require_magnitude(r->weight, "rate.weight");
    for (auto [v, f] : {std::pair<const Eigen::VectorXd*, const char*>{&r->du_min, "rate.du_min"},
                        {&r->du_max, "rate.du_max"},
                        {&r->previous_min, "rate.previous_box.min"},
                        {&r->previous_max, "rate.previous_box.max"}})
      require_magnitude(*v, f);
  }
}

MpqpProblem compile_mpc(const MpcProblem& p, const MpcFormulation& form) {
  validate(p, form);
  const int n = p.nx(), m = p.nu(), N = p.horizon, nu_all = N * m;
  const Eigen::VectorXd c = p.c.size() == n ? p.c : Eigen::VectorXd::Zero(n);
  // Predictions X = [x_1; ...; x_N] = Phi x + Gamma U + d.
  Eigen::MatrixXd Phi(N * n, n), Gamma = Eigen::MatrixXd::Zero(N * n, nu_all);
  Eigen::VectorXd d(N * n);
  Eigen::MatrixXd Ak = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd dk = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < N; ++k) {
    dk = p.A * dk + c;
    Ak = p.A * Ak;
    Phi.middleRows(k * n, n) = Ak;
    d.segment(k * n, n) = dk;
    Eigen::MatrixXd AjB = p.B;
    for (int j = k; j >= 0; --j) {
      Gamma.block(k * n, j * m, n, m) = AjB;
      AjB = p.A * AjB;
    }
  }
  const OutputTracking* tr = form.tracking ? &*form.tracking : nullptr;
  const InputRate* rt = form.rate ? &*form.rate : nullptr;
  const int q = tr ? static_cast<int>(tr->C.rows()) : 0;
  const int nr = tr && tr->has_reference() ? q : 0, np = rt ? m : 0;
  const int nt = n + nr + np, ne = form.soft ? 1 : 0, nz = nu_all + ne;
  const int col_r = n, col_prev = n + nr;  // columns of r and u_{-1} in theta

  // The tracked quantity V = MU U + Mth theta + m0 with weight Wv: y_1..y_N - r with tracking,
  // else x_1..x_N with Q on x_1..x_{N-1} and P on x_N (x_0's term is constant).
  Eigen::MatrixXd MU, Mth, Wv;
  Eigen::VectorXd m0;
  if (tr) {
    Eigen::MatrixXd Cbar = Eigen::MatrixXd::Zero(N * q, N * n);
    for (int k = 0; k < N; ++k) Cbar.block(k * q, k * n, q, n) = tr->C;
    MU = Cbar * Gamma;
    Mth = Eigen::MatrixXd::Zero(N * q, nt);
    Mth.leftCols(n) = Cbar * Phi;
    if (nr)
      for (int k = 0; k < N; ++k) Mth.block(k * q, col_r, q, q) = -Eigen::MatrixXd::Identity(q, q);
    m0 = Cbar * d;
    Wv = Eigen::MatrixXd::Zero(N * q, N * q);
    for (int k = 0; k < N; ++k) Wv.block(k * q, k * q, q, q) = tr->weight;
  } else {
    MU = Gamma;
    Mth = Eigen::MatrixXd::Zero(N * n, nt);
    Mth.leftCols(n) = Phi;
    m0 = d;
    Wv = Eigen::MatrixXd::Zero(N * n, N * n);
    for (int k = 0; k + 1 < N; ++k) Wv.block(k * n, k * n, n, n) = p.Q;
    if (p.terminal != TerminalKind::None) Wv.block((N - 1) * n, (N - 1) * n, n, n) = p.P;
  }
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nz, nz), F = Eigen::MatrixXd::Zero(nz, nt);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(nz);
  H.topLeftCorner(nu_all, nu_all) = 2.0 * MU.transpose() * Wv * MU;
  F.topRows(nu_all) = 2.0 * MU.transpose() * Wv * Mth;
  f.head(nu_all) = 2.0 * MU.transpose() * Wv * m0;
  for (int k = 0; k < N; ++k) H.block(k * m, k * m, m, m) += 2.0 * p.R;
  // Rates: dU = D U - Eprev u_{-1}.
  Eigen::MatrixXd D = Eigen::MatrixXd::Identity(nu_all, nu_all), Eprev;
  for (int k = 1; k < N; ++k) D.block(k * m, (k - 1) * m, m, m) = -Eigen::MatrixXd::Identity(m, m);
  if (rt) {
    Eprev = Eigen::MatrixXd::Zero(nu_all, nt);
    Eprev.block(0, col_prev, m, m) = Eigen::MatrixXd::Identity(m, m);
    Eigen::MatrixXd Sbar = Eigen::MatrixXd::Zero(nu_all, nu_all);
    for (int k = 0; k < N; ++k) Sbar.block(k * m, k * m, m, m) = rt->weight;
    H.topLeftCorner(nu_all, nu_all) += 2.0 * D.transpose() * Sbar * D;
    F.topRows(nu_all) -= 2.0 * D.transpose() * Sbar * Eprev;
  }
  if (ne) {
    H(nu_all, nu_all) = 2.0 * form.soft->quadratic;
    f(nu_all) = form.soft->linear;
  }

  // Constraints a'z <= b + B theta, one row per finite bound.
  std::vector<Eigen::VectorXd> rows_a, rows_B;
  std::vector<double> rows_b;
  auto add = [&](Eigen::VectorXd a, double b, Eigen::VectorXd B) {
    rows_a.push_back(std::move(a));
    rows_b.push_back(b);
    rows_B.push_back(std::move(B));
  };
  auto pad = [&](const Eigen::VectorXd& u_part, double slack) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(nz);
    a.head(nu_all) = u_part;
    if (ne) a(nu_all) = slack;
    return a;
  };
  const Eigen::VectorXd zero_t = Eigen::VectorXd::Zero(nt);
  for (int i = 0; i < nu_all; ++i) {
    const int j = i % m;
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(nu_all, i);
    if (std::isfinite(p.u_max[j])) add(pad(e, 0), p.u_max[j], zero_t);
    if (std::isfinite(p.u_min[j])) add(pad(-e, 0), -p.u_min[j], zero_t);
  }
  const double soft = ne ? -1.0 : 0.0;  // the slack loosens every state bound
  for (int i = 0; i < N * n; ++i) {
    const int j = i % n;
    Eigen::VectorXd B = zero_t;
    B.head(n) = -Phi.row(i).transpose();
    if (std::isfinite(p.x_max[j])) add(pad(Gamma.row(i).transpose(), soft), p.x_max[j] - d[i], B);
    if (std::isfinite(p.x_min[j])) add(pad(-Gamma.row(i).transpose(), soft), d[i] - p.x_min[j], -B);
  }
  if (tr)
    for (int k = 0; k < N; ++k)
      for (int j = 0; j < q; ++j) {
        const Eigen::VectorXd cg = (tr->C.row(j) * Gamma.middleRows(k * n, n)).transpose();
        const double cd = tr->C.row(j).dot(d.segment(k * n, n));
        Eigen::VectorXd B = zero_t;
        B.head(n) = -(tr->C.row(j) * Phi.middleRows(k * n, n)).transpose();
        if (std::isfinite(tr->y_max[j])) add(pad(cg, 0), tr->y_max[j] - cd, B);
        if (std::isfinite(tr->y_min[j])) add(pad(-cg, 0), cd - tr->y_min[j], -B);
      }
  if (rt)
    for (int i = 0; i < nu_all; ++i) {
      const int j = i % m;
      const Eigen::VectorXd B = Eprev.row(i).transpose();
      if (std::isfinite(rt->du_max[j])) add(pad(D.row(i).transpose(), 0), rt->du_max[j], B);
      if (std::isfinite(rt->du_min[j])) add(pad(-D.row(i).transpose(), 0), -rt->du_min[j], -B);
    }
  if (ne) add(pad(Eigen::VectorXd::Zero(nu_all), -1.0), 0.0, zero_t);  // e >= 0

  MpqpProblem out;
  out.name = p.name;
  out.H = 0.5 * (H + H.transpose());
  out.f = f;
  out.F = F;
  const int nc = static_cast<int>(rows_b.size());
  out.A.resize(nc, nz);
  out.b.resize(nc);
  out.B.resize(nc, nt);
  for (int i = 0; i < nc; ++i) {
    out.A.row(i) = rows_a[i].transpose();
    out.b(i) = rows_b[i];
    out.B.row(i) = rows_B[i].transpose();
  }
  out.theta_min.resize(nt);
  out.theta_max.resize(nt);
  out.theta_min.head(n) = p.theta_min;
  out.theta_max.head(n) = p.theta_max;
  if (nr) {
    out.theta_min.segment(col_r, nr) = tr->reference_min;
    out.theta_max.segment(col_r, nr) = tr->reference_max;
  }
  if (np) {
    out.theta_min.segment(col_prev, np) = rt->previous_min;
    out.theta_max.segment(col_prev, np) = rt->previous_max;
  }
  out.output = m;
  validate(out);
  return out;
}

}  // namespace plcbc
