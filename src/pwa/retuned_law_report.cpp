#include "pwa/retuned_law_report.h"

#include <cmath>

#include "common/errors.h"
#include "common/tolerances.h"
#include "mpqp/lp.h"

namespace plcbc {

namespace {

/// min and max of d'x + e over the region of `lp`; false if an LP is not optimal.
bool range(lp::PolytopeLp& lp, const Eigen::VectorXd& d, double e, double& lo, double& hi) {
  const lp::LpResult up = lp.maximise(d), down = lp.maximise(-d);
  if (up.status != lp::LpStatus::Optimal || down.status != lp::LpStatus::Optimal) return false;
  hi = up.objective + e;
  lo = -down.objective + e;
  return true;
}

}  // namespace

RetunedLawReport retuned_law_report(const PwaLaw& original, const PwaLaw& tuned) {
  const MpcProblem& p = tuned.problem.require_mpc("the per-region report");
  if (original.regions.size() != tuned.regions.size())
    throw InputError("per-region report: the laws have different regions");
  const int m = p.nu(), n = p.nx();
  RetunedLawReport rep;
  for (std::size_t r = 0; r < tuned.regions.size(); ++r) {
    const CriticalRegion& cr = tuned.regions[r];
    const CriticalRegion& orig = original.regions[r];
    if (cr.H != orig.H || cr.k != orig.k)
      throw InputError("per-region report: region " + std::to_string(r) + " differs in H, k");
    const Eigen::MatrixXd F = cr.F.topRows(m);
    const Eigen::VectorXd g = cr.g.head(m);
    RetunedRegion out;
    out.dF = (F - orig.F.topRows(m)).cwiseAbs().maxCoeff();
    out.dF_norm = (F - orig.F.topRows(m)).norm();
    out.dg = (g - orig.g.head(m)).cwiseAbs().maxCoeff();
    out.u_low = out.u_high = Eigen::VectorXd::Constant(m, std::nan(""));  // null until solved
    lp::PolytopeLp lp(cr.H, cr.k);
    bool ok = true;
    for (int i = 0; i < m && ok; ++i) {
      ok = range(lp, F.row(i).transpose(), g(i), out.u_low(i), out.u_high(i));
      if (!ok) break;
      if (std::isfinite(p.u_max(i))) out.u_excess = std::max(out.u_excess, out.u_high(i) - p.u_max(i));
      if (std::isfinite(p.u_min(i))) out.u_excess = std::max(out.u_excess, p.u_min(i) - out.u_low(i));
    }
    // x+ = (A + B F) x + (B g + c), row by row against the finite state bounds.
    const Eigen::MatrixXd Ac = p.A + p.B * F;
    const Eigen::VectorXd ec = p.B * g + p.c;
    for (int j = 0; j < n && ok; ++j) {
      if (!std::isfinite(p.x_min(j)) && !std::isfinite(p.x_max(j))) continue;
      double lo = 0.0, hi = 0.0;
      ok = range(lp, Ac.row(j).transpose(), ec(j), lo, hi);
      if (!ok) break;
      if (std::isfinite(p.x_max(j))) out.x_excess = std::max(out.x_excess, hi - p.x_max(j));
      if (std::isfinite(p.x_min(j))) out.x_excess = std::max(out.x_excess, p.x_min(j) - lo);
    }
    out.lp_failed = !ok;
    out.u_within = ok && out.u_excess <= tol::kPrimalFeas;
    out.x_within = ok && out.x_excess <= tol::kPrimalFeas;
    rep.u_within += out.u_within;
    rep.x_within += out.x_within;
    rep.lp_failures += out.lp_failed;
    rep.worst_u_excess = std::max(rep.worst_u_excess, out.u_excess);
    rep.worst_x_excess = std::max(rep.worst_x_excess, out.x_excess);
    rep.max_dF = std::max(rep.max_dF, out.dF);
    rep.max_dg = std::max(rep.max_dg, out.dg);
    rep.regions.push_back(std::move(out));
  }
  return rep;
}

nlohmann::json to_json(const RetunedLawReport& r, bool per_region) {
  nlohmann::json j = {{"regions", r.regions.size()},
                      {"u_within", r.u_within},
                      {"x_within", r.x_within},
                      {"lp_failures", r.lp_failures},
                      {"worst_u_excess", r.worst_u_excess},
                      {"worst_x_excess", r.worst_x_excess},
                      {"max_dF", r.max_dF},
                      {"max_dg", r.max_dg},
                      {"tolerance", tol::kPrimalFeas}};
  if (!per_region) return j;
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < r.regions.size(); ++i) {
    const RetunedRegion& g = r.regions[i];
    rows.push_back({{"region", i},
                    {"u_low", std::vector<double>(g.u_low.data(), g.u_low.data() + g.u_low.size())},
                    {"u_high", std::vector<double>(g.u_high.data(), g.u_high.data() + g.u_high.size())},
                    {"u_within", g.u_within},
                    {"u_excess", g.u_excess},
                    {"x_within", g.x_within},
                    {"x_excess", g.x_excess},
                    {"dF", g.dF},
                    {"dF_norm", g.dF_norm},
                    {"dg", g.dg},
                    {"lp_failed", g.lp_failed}});
  }
  j["per_region"] = rows;
  return j;
}

}  // namespace plcbc
